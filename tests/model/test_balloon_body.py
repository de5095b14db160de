"""The finite balloon (balloon.body = "sphere", model/balloon_body.py) against an
independent derivation, and its limit as a point.

1. Statics and small oscillations of a hanging train, anchor - riser - sphere - tether -
   gondola, in still air of constant density: the straight train at the static stretch
   is an equilibrium of the right-hand side, and the frequencies of its linearisation
   (central differences of the right-hand side, eigenvalues) are those of a sympy
   Lagrangian of the same planar system (a rigid sphere with buoyancy and added mass
   for its translation, two elastic links attached at its bottom and top points), to
   1e-6.
2. As its radius and inertia go to zero the sphere's trajectory tends to the point
   balloon's, the difference falling in proportion to the radius.
3. Large three-dimensional motion without drag or damping keeps the train's energy,
   computed here from the masses and the attachment geometry.
"""

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import flighttrain
from conftest import G0, R_HE, scenario_dict
from flighttrain.model import layout as lay
from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.scenario.load import parse_scenario
from flighttrain.sim.driver import integrate

RHO, TEMP = 1.2, 288.15  #: the still air [kg/m^3, K]
R_AIR = 8314.46 / 28.9645
C_A = 0.5
#: the train (all SI): radius, envelope, gondola, riser and tether lengths and EAs
RADIUS, M_ENV, M_GON = 1.0, 9.0, 3.0
L_RISER, L_TETHER, EA_RISER, EA_TETHER = 2.0, 4.0, 5e3, 3e3
RHO_L = 1e-6  #: tether linear density [kg/m]: its end halves ride on the bodies
BELOW, ABOVE = 0.3, 0.1  #: attachment offsets below the bottom and above the top [m]


def _environment(tmp_path: Path) -> str:
    """A table of still air of constant density from 0 to 5 km (Earth's gas and g)."""
    path = tmp_path / "still.csv"
    path.write_text(
        "# name: still\n# planet: earth\n# source: a test: still air of constant density\n"
        "# h_min_m: 0\n# h_max_m: 5000\n"
        "altitude_m,temperature_K,density_kg_m3\n"
        f"0,{TEMP},{RHO}\n5000,{TEMP},{RHO}\n"
    )
    return str(path)


def _train(body: str, radius: float = RADIUS) -> list[dict]:
    def link(name: str, length: float, ea: float) -> dict:
        return {
            "type": "tether", "name": name, "length": length, "segments": 1,
            "linear_density": RHO_L, "axial_stiffness": ea, "damping_ratio": 0.0,
        }  # fmt: skip

    return [
        {"type": "point_mass", "name": "gondola", "mass": M_GON},
        link("tether", L_TETHER, EA_TETHER),
        {
            "type": "balloon",
            "name": "balloon",
            "envelope_mass": M_ENV,
            "body": body,
            "attach_below": BELOW,
            "attach_above": ABOVE,
            "lift_gas": "helium",
            "inflation": {"kind": "radius", "times": [0.0], "values": [radius]},
            "drag_coefficient": 0.0,
            "shedding_coefficient": 0.0,
            "added_mass_coefficient": C_A,
        },
        link("riser", L_RISER, EA_RISER),
        {"type": "anchor", "name": "anchor"},
    ]


def _model(tmp_path: Path, body: str = "sphere", **kw: object) -> Model:
    data = scenario_dict(_train(body, **kw), altitude=1000.0, **{"t_end": 1.0})
    data["environment"] = _environment(tmp_path)
    return build_model(parse_scenario(data))


# --- the independent derivation ------------------------------------------------------


def _masses() -> tuple[float, float, float, float, float]:
    """(envelope with the links' end halves, gas, gondola with its half, buoyancy
    rho V, added mass) [kg], from the ideal gas."""
    volume = 4.0 / 3.0 * math.pi * RADIUS**3
    m_gas = volume * (RHO * R_AIR * TEMP) / (R_HE * TEMP)  # helium at the air's p, T
    m_env = M_ENV + RHO_L * (L_RISER + L_TETHER) / 2
    m_gon = M_GON + RHO_L * L_TETHER / 2
    return m_env, m_gas, m_gon, RHO * volume, C_A * RHO * volume


def _sympy_frequencies() -> list[float]:
    """Planar small-oscillation frequencies [rad/s] about the straight hanging state."""
    m_env, m_gas, m_gon, m_air, m_add = _masses()
    xb, zb, th, xg, zg = sp.symbols("xb zb th xg zg")
    q = sp.Matrix([xb, zb, th, xg, zg])
    k1, k2 = EA_RISER / L_RISER, EA_TETHER / L_TETHER
    u = sp.Matrix([sp.sin(th), sp.cos(th)])  # b3 in the x-z plane
    top = sp.Matrix([xb, zb]) + (RADIUS + ABOVE) * u
    bottom = sp.Matrix([xb, zb]) - (RADIUS + BELOW) * u
    anchor = sp.Matrix([0, 0])
    l1 = sp.sqrt(((anchor - top).T * (anchor - top))[0])
    l2 = sp.sqrt(((bottom - sp.Matrix([xg, zg])).T * (bottom - sp.Matrix([xg, zg])))[0])
    potential = (
        (m_env + m_gas - m_air) * G0 * zb
        + m_gon * G0 * zg
        + sp.Rational(1, 2) * k1 * (l1 - L_RISER) ** 2
        + sp.Rational(1, 2) * k2 * (l2 - L_TETHER) ** 2
    )
    m_b = m_env + m_gas + m_add  # translation: the added mass too
    inertia = 2.0 / 3.0 * m_env * RADIUS**2  # the shell; gas and added rotation: none
    mass = np.diag([m_b, m_b, inertia, m_gon, m_gon])
    # the static state: each link carries the net weight below it
    t2 = m_gon * G0
    t1 = t2 + (m_env + m_gas - m_air) * G0
    z_top = -(L_RISER + t1 * L_RISER / EA_RISER)
    z_b = z_top - (RADIUS + ABOVE)
    z_g = z_b - (RADIUS + BELOW) - (L_TETHER + t2 * L_TETHER / EA_TETHER)
    rest = {xb: 0, zb: z_b, th: 0, xg: 0, zg: z_g}
    grad = sp.Matrix([potential]).jacobian(q)
    assert max(abs(float(g.subs(rest))) for g in grad) < 1e-9  # an equilibrium
    stiffness = np.array(grad.jacobian(q).subs(rest), dtype=float)
    w2 = np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real
    assert (w2 > 0.0).all()
    return sorted(np.sqrt(w2))


# --- the model -------------------------------------------------------------------------


def _equilibrium(model: Model) -> np.ndarray:
    """The straight train at its static stretch, from the statics of `_masses`."""
    m_env, m_gas, m_gon, m_air, _ = _masses()
    t2 = m_gon * G0
    t1 = t2 + (m_env + m_gas - m_air) * G0
    off = model.layout.node_offset
    y = np.zeros(model.layout.size)
    z_anchor = 1000.0 + L_TETHER + L_RISER + 2 * RADIUS + BELOW + ABOVE + 1.0
    z_top = z_anchor - (L_RISER + t1 * L_RISER / EA_RISER)
    z_b = z_top - (RADIUS + ABOVE)
    z_g = z_b - (RADIUS + BELOW) - (L_TETHER + t2 * L_TETHER / EA_TETHER)
    for node, z in ((0, z_g), (1, z_b), (2, z_anchor)):
        y[off[node] + 2] = z
    y[off[1] + lay.BS_QUAT] = 1.0
    return y


def test_the_straight_hanging_train_is_an_equilibrium(tmp_path: Path) -> None:
    model = _model(tmp_path)
    assert model.sphere == 1 and model.layout.block[1] == lay.BS_SIZE
    y = _equilibrium(model)
    ydot = np.zeros_like(y)
    rhs(0.0, y, ydot, model.core())
    # accelerations of the order of the forces' round-off: EA strain ~ 1e-13 N
    np.testing.assert_allclose(ydot, 0.0, atol=1e-9)


def test_small_oscillations_match_an_independent_lagrangian(tmp_path: Path) -> None:
    model = _model(tmp_path)
    y0 = _equilibrium(model)
    core = model.core()
    n = len(y0)
    jac = np.zeros((n, n))
    fp, fm = np.zeros(n), np.zeros(n)
    for k in range(n):
        h = 1e-6 * max(1.0, abs(y0[k]))
        yp, ym = y0.copy(), y0.copy()
        yp[k] += h
        ym[k] -= h
        rhs(0.0, yp, fp, core)
        rhs(0.0, ym, fm, core)
        jac[:, k] = (fp - fm) / (2 * h)
    eig = np.linalg.eigvals(jac)
    # oscillatory modes: +-i w; the out-of-plane swing and rocking repeat the in-plane
    # ones, turning about b3 and the quaternion's norm are not oscillations
    w = np.sort(eig.imag[eig.imag > 1e-3])
    distinct = [w[0]]
    for v in w[1:]:
        if v > distinct[-1] * (1 + 1e-7):
            distinct.append(v)
    expected = _sympy_frequencies()
    assert len(distinct) == len(expected) == 5
    # central differences of h = 1e-6 relative: truncation ~h^2 of the entries, 1e-12;
    # round-off ~1e-16 |f| / h against entries ~EA / (l m) ~ 1e3: 1e-7 relative at worst
    np.testing.assert_allclose(distinct, expected, rtol=1e-6)


@pytest.mark.slow
def test_a_small_sphere_moves_as_the_point_balloon(tmp_path: Path) -> None:
    """The same train tilted 10 deg and let go: the gondola's path with a sphere of
    radius r against the point balloon of radius r, for r = 0.2, 0.1, 0.05 m: the
    difference falls in proportion to r (its attachment offsets and inertia vanish)."""
    gaps = []
    for r in (0.2, 0.1, 0.05):
        paths = []
        for body in ("sphere", "point"):
            train = _train(body, radius=r)
            train[2]["attach_below"] = train[2]["attach_above"] = 0.0
            data = scenario_dict(train, altitude=1000.0, t_end=3.0, tilt_deg=10.0)
            data["environment"] = _environment(tmp_path)
            model = build_model(parse_scenario(data))
            run = integrate(model)
            assert run.complete
            paths.append(run.y[:, model.layout.node_offset[0] : model.layout.node_offset[0] + 3])
        gaps.append(float(np.abs(paths[0] - paths[1]).max()))
    assert gaps[0] > gaps[1] > gaps[2]
    # first order in r: each halving of r halves the gap (to 20 %)
    for a, b in itertools.pairwise(gaps):
        assert 1.6 < a / b < 2.5


def test_a_sphere_inflated_by_the_timeline_hangs_its_gondola_by_its_weight(
    tmp_path: Path,
) -> None:
    """The sphere's radius (and so its bottom point) follows an inflation the timeline
    starts: the tether's tension in the dataset, over the last of 20 s, is the
    gondola's weight (the tension of a link between the points it is attached to)."""
    train = _train("sphere")
    train[2]["inflation"] = {"kind": "radius", "times": [0.0, 1.0], "values": [0.5, 1.0]}
    # strain-rate damping that makes the bodies' bounces on the links about critical
    # (a damping ratio would be the segments', of their microgram nodes)
    train[1]["damping"] = 2.0 * math.sqrt(EA_TETHER / L_TETHER * M_GON) * L_TETHER
    train[3]["damping"] = 2.0 * math.sqrt(EA_RISER / L_RISER * 20.0) * L_RISER
    data = scenario_dict(train, altitude=1000.0, t_end=20.0)
    data["environment"] = _environment(tmp_path)
    data["timeline"] = [
        {
            "name": "fill",
            "delay": 0.5,
            "actions": [{"kind": "start_inflation", "target": "balloon"}],
        }
    ]
    ds = flighttrain.simulate(parse_scenario(data))
    assert ds.attrs["status"] == "complete"
    assert float(ds.balloon_radius[-1]) == pytest.approx(1.0)
    last = ds.link_tension.sel(link="tether[0]").where(ds.time > 19.0, drop=True)
    _, _, m_gon, _, _ = _masses()
    # the bounces ring down in a few of their periods (under a second)
    assert float(last.mean()) == pytest.approx(m_gon * G0, rel=1e-3)


def _energy(model: Model, y: np.ndarray) -> float:
    """Kinetic + potential energy [J] of the anchored train in still air without drag:
    translation (the sphere's with its added mass), the shell's rotation, gravity less
    buoyancy, and the links' elastic energy (zero while slack), from `_masses` and the
    attachment geometry, not from the model's forces."""
    m_env, m_gas, m_gon, m_air, m_add = _masses()
    off = model.layout.node_offset
    g, b, a = (y[off[k] : off[k] + 3] for k in range(3))
    vg, vb = y[off[0] + 3 : off[0] + 6], y[off[1] + lay.BS_VEL : off[1] + lay.BS_VEL + 3]
    q = y[off[1] + lay.BS_QUAT : off[1] + lay.BS_QUAT + 4]
    w = y[off[1] + lay.BS_OMEGA : off[1] + lay.BS_OMEGA + 3]
    q0, qv = q[0], q[1:]
    b3 = np.array([0.0, 0.0, 1.0])
    b3 = b3 + 2 * q0 * np.cross(qv, b3) + 2 * np.cross(qv, np.cross(qv, b3))  # q b3 q*
    top, bottom = b + (RADIUS + ABOVE) * b3, b - (RADIUS + BELOW) * b3
    kinetic = 0.5 * m_gon * vg @ vg + 0.5 * (m_env + m_gas + m_add) * vb @ vb
    kinetic += 0.5 * (2.0 / 3.0 * m_env * RADIUS**2) * w @ w
    potential = m_gon * G0 * g[2] + (m_env + m_gas - m_air) * G0 * b[2]
    for p, r, length, ea in ((a, top, L_RISER, EA_RISER), (bottom, g, L_TETHER, EA_TETHER)):
        stretch = max(float(np.linalg.norm(p - r)) - length, 0.0)
        potential += 0.5 * ea / length * stretch**2
    return float(kinetic + potential)


def test_a_tumbling_sphere_conserves_energy(tmp_path: Path) -> None:
    """Large three-dimensional motion of the anchored train without drag or damping: the
    gondola thrown sideways, the sphere spinning about all three axes and tilting past
    45 degrees, its attachment points swinging the links round. The right-hand side,
    integrated by scipy's DOP853 (an integrator independent of the model's), keeps the
    energy of `_energy`: a conservation law that checks the rotation's coupling through
    the attachment points (r x F and the kinematics of the quaternion) at large angles,
    which the small-oscillation test cannot."""
    from scipy.integrate import solve_ivp

    model = _model(tmp_path)
    core = model.core()
    off = model.layout.node_offset
    y0 = _equilibrium(model)
    y0[off[0] + 3 : off[0] + 6] = (2.0, 1.0, 0.5)  # the gondola thrown [m/s]
    y0[off[1] + lay.BS_VEL : off[1] + lay.BS_VEL + 3] = (-0.5, 0.3, 0.0)
    y0[off[1] + lay.BS_OMEGA : off[1] + lay.BS_OMEGA + 3] = (4.0, -3.0, 2.0)  # [rad/s]

    def f(t: float, y: np.ndarray) -> np.ndarray:
        ydot = np.zeros_like(y)
        rhs(t, y, ydot, core)
        return ydot

    sol = solve_ivp(f, (0.0, 5.0), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    ys = sol.sol(np.linspace(0.0, 5.0, 501)).T
    tilt = [np.degrees(np.arccos(1 - 2 * (y[off[1] + 7] ** 2 + y[off[1] + 8] ** 2))) for y in ys]
    assert max(tilt) > 45.0  # the sphere turns far from upright: large angles are tested
    energy = np.array([_energy(model, y) for y in ys])
    moving = energy[0] - _energy(model, _equilibrium(model))  # what was thrown in, ~100 J
    # DOP853 at rtol 1e-12 over 5 s, and the quaternion's norm drifting by as much (the
    # model renormalises it only between CVODE segments): 1e-9 of the motion's energy
    # (measured 3e-11), against a lever arm or torque in error, which trades energy
    # with the links at the scale of the motion itself
    assert np.ptp(energy) < 1e-9 * moving


@pytest.mark.parametrize(
    ("body", "radius"), [("sphere", RADIUS), ("point", RADIUS), ("point", 5.0)]
)
def test_the_envelope_clearance_is_the_gondolas_distance_outside_the_sphere(
    tmp_path: Path, body: str, radius: float
) -> None:
    """At the start (links unstretched, the train straight) the gondola hangs the tether's
    length below the bottom point of a sphere, BELOW + L outside the envelope; below the
    centre of a point balloon, L - R outside, inside once R > L (the summary warns, a
    sweep flags it)."""
    from flighttrain.results.summary import format_summary, summarize
    from flighttrain.sweep.metrics import case_metrics
    from flighttrain.sweep.spec import MetricOptions

    train = _train(body, radius=radius)
    data = scenario_dict(train, altitude=1000.0, t_end=0.2)
    data["environment"] = _environment(tmp_path)
    ds = flighttrain.simulate(parse_scenario(data))
    expected = L_TETHER + BELOW if body == "sphere" else L_TETHER - radius
    assert list(ds.payload.values) == ["gondola"]
    # positions of order 1000 m: a few ulp of them
    assert float(ds.envelope_clearance_m[0, 0]) == pytest.approx(expected, abs=1e-9)
    s = summarize(ds)
    flagged = case_metrics(ds, data, MetricOptions())["flag_inside_envelope"]
    if expected < 0:
        assert s.inside_envelope["gondola"][0] == 0.0
        assert s.inside_envelope["gondola"][1] >= -expected - 1e-9
        assert "gondola inside the balloon's envelope" in format_summary(s) and flagged
    else:
        assert not s.inside_envelope and not flagged
