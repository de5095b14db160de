"""The rigid gondola as a compound pendulum: whole simulations against analytic mechanics.

A rigid gondola (no [control]: wheel motors and gimbal motors off, frictionless
bearings) hangs from a fixed anchor by a very short, very stiff tether and swings in
the x-z plane about b2 = n2. Everything the prediction needs is derived here:

Mass centre. Structure and wheels (m_b = m_s + 3 m_w + the tether's lumped end half)
sit at G+, the camera m_C at its hinge h_C (offset d_C = 0), so the system mass centre
is c = m_C h_C / M from G+, M = m_b + m_C, and d = |h1 - c| is its distance below H1.

Effective inertia about H1 for a swing about b2:

* structure: J_G,22 + m_b |h1|^2 (h1, h_C on the b3 axis here);
* wheels 1 and 3 (axes b1, b3) are carried round the b2 axis: each adds J_t;
* wheel 2 spins about b2 on a frictionless bearing with no motor torque: its absolute
  axial spin omega_2 + Omega_2 stays 0 (J_a d/dt(omega_2 + Omega_2) = 0 for a
  symmetric rotor), so it does not turn with the swing and adds no J_a;
* camera: at theta = 0 the inner gimbal axis e_phi = (sin theta, -cos theta, 0) = -b2
  is the swing axis and the camera's mass centre is on it, so a frictionless inner
  gimbal passes no torque about b2: the camera keeps its inertial attitude (phi follows
  the pitch angle) and its rotational inertia does not take part; its mass m_C at the
  hinge does: m_C |h1 - h_C|^2.

I_eff = J_G,22 + 2 J_t + m_b |h1|^2 + m_C |h1 - h_C|^2, and the ideal pivot gives
T0 = 2 pi sqrt(I_eff / (M g d)).

The tether is not an ideal pivot: H1 hangs a length l (1 mm, stretched by the static
tension) below the anchor on a massless link, i.e. a double pendulum with a massless
first link. Linearised, with alpha the link angle and beta the body angle,

    M [[l^2, l d], [l d, I_eff/M]] (alpha, beta)'' + M g [[l, 0], [0, d]] (alpha, beta) = 0,

whose slow frequency is below the pivot value by dw^2/w^2 = -l d^3 M^2 / I_eff^2 to
first order in l (3.5e-4 in T for l = 1 mm, far above the 2e-5 tolerance: it is solved
exactly below, with l at its static stretch, and two lengths, 1 mm and 0.1 mm, check
that it scales with l). The gondola is released at rest in the slow mode shape (tether
tilt alpha = beta w^2 d / (g - w^2 l)), so the fast (link) mode is barely excited; the
axial bounce from the unstretched start is critically damped by the tether's
strain-rate damping.

Amplitude: T(theta0) = T_lin (1 + theta0^2 / 16 + ...) for a compound pendulum as for a
simple one (same equation theta'' + w^2 sin theta = 0); the next term, 11 theta0^4/3072,
is 5e-9 at 2 deg. The remaining errors (tether axial compliance, the weak fast mode,
integration at rtol 1e-9, zero-crossing interpolation of 200-Hz samples) are all
well below 1e-5; the tolerance is 2e-5, far below the effects that a wrong inertia
would cause: counting wheel 2's J_a would give +2.4e-3, the camera's J_C,22 +7.1e-4
(the test checks that these alternatives are rejected).
"""

import math

import numpy as np
import pytest

from conftest import G0, anchor, scenario_dict, tether, zero_crossings
from flighttrain.model import layout as lay
from flighttrain.model.build import build_model
from flighttrain.scenario.load import parse_scenario
from flighttrain.sim.driver import integrate

# the gondola (SI; G axes)
M_S = 8.5
J_G = ((0.9, 0.0, 0.0), (0.0, 1.1, 0.0), (0.0, 0.0, 0.8))
H1 = (0.0, 0.0, 0.3)
M_W, J_A, J_T = 0.5, 0.01, 0.005
M_C = 0.3
J_C = ((2.0e-3, 0.0, 0.0), (0.0, 3.0e-3, 0.0), (0.0, 0.0, 4.0e-3))
H_C = (0.0, 0.0, -0.25)
# the tether: nearly a pivot
EA = 1.0e4  # [N]: axial mode sqrt(EA / (l M)) ~ 1e3 rad/s against ~4 rad/s of the swing
RHO_L = 1.0e-6  # [kg/m]
#: axial damping ratio of the gondola on the tether spring, given as the strain-rate
#: coefficient C = 2 zeta sqrt(k M) l: the schema's `damping_ratio` refers to the
#: segment's own (here 1e-9 kg) mass and would leave the bounce undamped
ZETA_AXIAL = 1.0
THETA0_DEG = 2.0
N_PERIODS = 8
TOL = 2e-5  #: relative, on the period


def gondola_item() -> dict[str, object]:
    return {
        "type": "rigid_gondola",
        "name": "gondola",
        "mass": M_S,
        "inertia": [list(r) for r in J_G],
        "attach": list(H1),
        "drag_area": 0.0,
        "wheels": {
            "mass": M_W,
            "axial_inertia": J_A,
            "transverse_inertia": J_T,
            "viscous_friction": 0.0,
            "coulomb_friction": 0.0,
        },
        "camera": {
            "mass": M_C,
            "inertia": [list(r) for r in J_C],
            "hinge": list(H_C),
            "offset": [0.0, 0.0, 0.0],
        },
    }


def prediction(length: float, extra_inertia: float = 0.0) -> dict[str, float]:
    """Ideal-pivot and massless-link periods, and the slow mode's link/body angle ratio;
    `extra_inertia` [kg m^2] is added to I_eff (for the rejected alternatives)."""
    m_end = 0.5 * RHO_L * length  # the segment's lumped half at the gondola
    m_b = M_S + 3 * M_W + m_end
    m = m_b + M_C
    h1, hc = np.array(H1), np.array(H_C)
    c = M_C * hc / m
    d = float(np.linalg.norm(h1 - c))
    i_eff = J_G[1][1] + 2 * J_T + m_b * h1 @ h1 + M_C * (h1 - hc) @ (h1 - hc) + extra_inertia
    t_pivot = 2 * math.pi * math.sqrt(i_eff / (m * G0 * d))
    # the link at its static stretch (tension = weight; segment mass negligible)
    l_eff = length * (1.0 + m * G0 / EA)
    mass = m * np.array([[l_eff**2, l_eff * d], [l_eff * d, i_eff / m]])
    stiff = m * G0 * np.array([[l_eff, 0.0], [0.0, d]])
    w2 = float(np.min(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real))
    ratio = w2 * d / (G0 - w2 * l_eff)
    return {
        "d": d,
        "i_eff": i_eff,
        "mass": m,
        "t_pivot": t_pivot,
        "t_link": 2 * math.pi / math.sqrt(w2),
        "ratio": ratio,
    }


def run_pendulum(length: float, theta0: float, pred: dict[str, float], t_end: float):
    damping = 2.0 * ZETA_AXIAL * math.sqrt(EA / length * pred["mass"]) * length
    train = [
        gondola_item(),
        tether("tether", length, 1, RHO_L, EA, damping=damping),
        anchor("anchor"),
    ]
    data = scenario_dict(
        train,
        altitude=1000.0,
        velocity=(0.0, 0.0, 0.0),
        tilt_deg=math.degrees(pred["ratio"] * theta0),
        t_end=t_end,
        output_rate=200.0,
        rtol=1e-9,
        atol=1e-10,
        name="gondola-pendulum",
    )
    data["initial"]["attitude"] = [math.cos(theta0 / 2), 0.0, math.sin(theta0 / 2), 0.0]
    data["initial"]["gimbal_deg"] = [0.0, 0.0]
    data["solver"]["atol_angle"] = 1e-10
    model = build_model(parse_scenario(data))
    run = integrate(model)
    assert run.complete, run.message
    o = int(model.layout.node_offset[0])
    return run.t, run.y[:, o : o + lay.RS_SIZE]


def measured_period(t: np.ndarray, pitch: np.ndarray) -> float:
    z = zero_crossings(t, pitch)
    assert len(z) >= 2 * N_PERIODS - 1
    # least-squares slope of crossing time vs half-period index
    k = np.arange(len(z))
    return float(2.0 * np.polyfit(k, z, 1)[0])


@pytest.fixture(scope="module")
def swings() -> dict[float, tuple[dict[str, float], float, np.ndarray, np.ndarray]]:
    theta0 = math.radians(THETA0_DEG)
    out = {}
    for length in (1e-3, 1e-4):
        pred = prediction(length)
        t, x = run_pendulum(length, theta0, pred, N_PERIODS * pred["t_link"] + 0.2)
        pitch = 2.0 * np.arctan2(x[:, lay.RS_QUAT + 2], x[:, lay.RS_QUAT])
        out[length] = (pred, measured_period(t, pitch), t, x)
    return out


@pytest.mark.parametrize("length", [1e-3, 1e-4])
def test_compound_pendulum_period(swings, length: float) -> None:
    pred, t_meas, _, _ = swings[length]
    theta0 = math.radians(THETA0_DEG)
    t_expected = pred["t_link"] * (1.0 + theta0**2 / 16.0)
    rel = t_meas / t_expected - 1.0
    print(
        f"\nl = {length:g} m: d = {pred['d']:.6f} m, I_eff = {pred['i_eff']:.6f} kg m^2, "
        f"T_pivot = {pred['t_pivot']:.7f} s, T_link = {pred['t_link']:.7f} s, "
        f"expected (amplitude) {t_expected:.7f} s, measured {t_meas:.7f} s, rel {rel:+.2e}; "
        f"vs pivot formula {t_meas / (pred['t_pivot'] * (1 + theta0**2 / 16)) - 1:+.2e}"
    )
    assert abs(rel) < TOL
    # the alternatives: wheel 2 turning with the gondola, the camera locked to it
    for extra in (J_A, J_C[1][1]):
        alt = prediction(length, extra)["t_link"] * (1.0 + theta0**2 / 16.0)
        assert abs(t_meas / alt - 1.0) > 10 * TOL


def test_swing_is_planar_and_internal_rotors_stay_inertial(swings) -> None:
    """What the inertia derivation relies on: a planar swing about b2, wheel 2 and the
    camera not turning with it (absolute rates about b2 zero), wheels 1 and 3 idle."""
    pred, _, t, x = swings[1e-3]
    q = x[:, lay.RS_QUAT : lay.RS_QUAT + 4]
    w = x[:, lay.RS_OMEGA : lay.RS_OMEGA + 3]
    om = x[:, lay.RS_WHEEL_RATE : lay.RS_WHEEL_RATE + 3]
    swing_rate = float(np.max(np.abs(w[:, 1])))
    pitch = 2.0 * np.arctan2(q[:, 2], q[:, 0])
    out_of_plane = float(np.max(np.abs(q[:, [1, 3]])))
    wheel2_abs = float(np.max(np.abs(w[:, 1] + om[:, 1])))
    others = float(np.max(np.abs(om[:, [0, 2]])))
    # camera: omega_C . b2 = omega_2 - phi-dot (e_phi = -b2 at theta = 0), i.e. phi - pitch
    # stays at its initial value -theta0 (phi starts at 0)
    cam_abs = float(np.max(np.abs(w[:, 1] - x[:, lay.RS_PHI_RATE])))
    cam_angle = float(np.max(np.abs(x[:, lay.RS_PHI] - pitch + pitch[0])))
    theta = float(np.max(np.abs(x[:, lay.RS_THETA])))
    # no dissipation to speak of: the amplitude over the last period is still theta0
    last = t > t[-1] - pred["t_link"]
    amp = float(np.max(np.abs(pitch[last]))) / math.radians(THETA0_DEG) - 1.0
    print(
        f"\nmax |omega_2| {swing_rate:.3e}, out of plane |q1|,|q3| {out_of_plane:.1e}, "
        f"wheel 2 absolute {wheel2_abs:.1e}, wheels 1,3 {others:.1e}, camera absolute "
        f"{cam_abs:.1e} rad/s, |phi - pitch + pitch0| {cam_angle:.1e}, |theta| {theta:.1e}, "
        f"amplitude change {amp:+.1e}"
    )
    assert abs(amp) < 1e-4
    assert swing_rate > 0.05
    assert out_of_plane < 1e-9
    assert wheel2_abs < 1e-9
    assert others < 1e-8
    assert cam_abs < 1e-6 * swing_rate
    assert cam_angle < 1e-7
    assert theta < 1e-9
