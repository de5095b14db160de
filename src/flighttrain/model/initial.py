"""Initial state: the train laid out straight and moving as one body, its links
unstretched or (stretch = "taut") at the tensions of that motion; or at rest at its
neutral-buoyancy float altitude in static equilibrium (tethers straight and stretched by
the weight below them). A rigid gondola starts at its hanging attitude
(composite mass centre straight below H1) with the camera on its command."""

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from flighttrain.model import gondola as gd
from flighttrain.model import layout as lay
from flighttrain.model import parachute as chute
from flighttrain.model.balloon_state import balloon_properties
from flighttrain.model.build import Model
from flighttrain.model.forces import assemble
from flighttrain.model.layout import (
    L_ACTIVE,
    L_EA,
    L_FMAX,
    L_KE,
    L_KIND,
    L_L0,
    LI_UPPER,
    LINK_TETHER,
    N_FIXED,
    WK_MASS,
    Core,
)
from flighttrain.model.lookup import atmosphere, table_range
from flighttrain.model.wind_field import wind
from flighttrain.physics import quaternion as quat
from flighttrain.scenario.load import ScenarioError
from flighttrain.scenario.schema import Anchor, RigidGondola


def _straight(
    model: Model,
    velocity: NDArray[np.float64],
    altitude: float | None = None,
    tension: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Train laid out straight from the bottom body at `altitude` (default: the
    scenario's), each link stretched by its `tension` (default: none)."""
    init = model.scenario.initial
    tilt = math.radians(init.tilt_deg)
    up = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    y = np.zeros(model.layout.size)
    z0 = altitude if altitude is not None else init.altitude
    assert not isinstance(z0, str)
    pos = np.array([0.0, 0.0, z0])
    offsets = model.layout.node_offset
    y[offsets[0] : offsets[0] + 3] = pos
    if model.rigid:
        _rigid_block(model, y)
        # the tether leaves from H1, which sits straight above the composite mass centre
        pos = (
            pos
            + quat.dcm(y[offsets[0] + 6 : offsets[0] + 10])
            @ model.gon_f[lay.GF_ATTACH : lay.GF_ATTACH + 3]
        )
    # links are stored bottom to top, each from node k to node k + 1 of the chain
    for j in range(len(model.link_i)):
        pos = pos + (model.link_f[j, L_L0] + _static_stretch(model, j, tension)) * up
        hi = model.link_i[j, LI_UPPER]
        o = offsets[hi]
        y[o : o + 3] = pos
        if hi == model.sphere:  # the link ends at its bottom; the next leaves its top
            pos = _sphere_block(model, y, up, tilt, pos)
    for o in offsets:
        y[o + 3 : o + 6] = velocity
    if model.rigid_top:
        _parachute_block(model, y, up, tilt)
    for item in model.scenario.train:
        if isinstance(item, Anchor):
            o = offsets[model.node_index(item.name)]
            y[o + 3 : o + 6] = item.velocity
    return y


def _sphere_block(
    model: Model,
    y: NDArray[np.float64],
    up: NDArray[np.float64],
    tilt: float,
    bottom: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The finite balloon with its axis b3 along the train's line `up`, its bottom
    attachment point at `bottom`, not rotating; returns its top attachment point."""
    o = int(model.layout.node_offset[model.sphere])
    b = int(np.flatnonzero(model.bal_i[:, lay.BI_NODE] == model.sphere)[0])
    bi, bf = model.bal_i[b], model.bal_f[b]
    radius = 0.0
    for _ in range(2):  # the radius at the centre's altitude (gas tables vary with it)
        z = bottom[2] + (radius + bf[lay.B_BELOW]) * up[2]
        radius = balloon_properties(0.0, z, 0.0, bi, bf, model.infl, model.atm)[0]
    centre = bottom + (radius + bf[lay.B_BELOW]) * up
    y[o : o + 3] = centre
    y[o + lay.BS_QUAT : o + lay.BS_QUAT + 4] = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), tilt)
    y[o + lay.BS_OMEGA : o + lay.BS_OMEGA + 3] = 0.0
    return centre + (radius + bf[lay.B_ABOVE]) * up


def _parachute_block(
    model: Model, y: NDArray[np.float64], up: NDArray[np.float64], tilt: float
) -> None:
    """The rigid parachute (top node) with its axis p3 along the train's line `up` and its
    confluence point where the layout put the top node; not rotating."""
    o = int(model.layout.node_offset[-1])
    q = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), tilt)
    conf = model.par_f[lay.PF_CONF : lay.PF_CONF + 3]
    y[o : o + 3] = y[o : o + 3] - quat.dcm(q) @ conf
    y[o + lay.PS_QUAT : o + lay.PS_QUAT + 4] = q
    y[o + lay.PS_OMEGA : o + lay.PS_OMEGA + 3] = 0.0
    assert np.allclose(up, quat.dcm(q) @ [0.0, 0.0, 1.0])


def _parachute_vertical_force(model: Model, y: NDArray[np.float64]) -> float:
    """Vertical force [N] on a rigid parachute moving straight down (alpha = 0): its
    weight, its axial force C_T(0) q S and the added-mass rate -(d a_t/dt) v_z of
    descending into denser air (paper Sec. II.A; model.parachute)."""
    o = int(model.layout.node_offset[-1])
    pf = model.par_f
    _, _, rho, _, _, dlnr, g = atmosphere(model.atm, y[o + 2])
    c_t = chute.coefficients(pf, 0.0)[0]
    u = wind(model.wind, 0.0, y[o + 2])
    v_rel = y[o + 3 : o + 6] - np.array(u)
    vz = y[o + 5]
    radius = pf[lay.PF_RADIUS]
    a_t = pf[lay.PF_KA] * rho * 4.0 / 3.0 * math.pi * radius**3
    # as the point-mass parachute's: along the relative flow, C_T(0) taken for it
    drag = -0.5 * rho * float(np.linalg.norm(v_rel)) * v_rel[2] * c_t * math.pi * radius**2
    return float(-pf[lay.PF_MASS] * g + drag - a_t * dlnr * vz * v_rel[2])


def _static_stretch(model: Model, j: int, tension: NDArray[np.float64] | None) -> float:
    """Elongation [m] of link j under a static tension [N]: T l0 / EA for a tether, the
    elastic line T / k_e for a ripstitch below its tearing force f_max (above it: an
    error, the stitches would tear from the start)."""
    if tension is None:
        return 0.0
    f = model.link_f[j]
    if f[L_KIND] == LINK_TETHER:
        return float(tension[j] * f[L_L0] / f[L_EA])
    if tension[j] >= f[L_FMAX]:
        raise ScenarioError(
            f"initial: the ripstitch '{model.link_names[j]}' would start at {tension[j]:.4g} N, "
            f"at or above its f_max = {f[L_FMAX]:.4g} N (it would tear from the start)"
        )
    return float(tension[j] / f[L_KE])


def _boresight(model: Model, camera: NDArray[np.float64]) -> NDArray[np.float64]:
    """Initial commanded boresight (unit, N) from the control command, for a camera
    mass centre at `camera` [m] (used when the command is a given target point)."""
    ctl = model.scenario.control
    if ctl is None:
        az, el = 0.0, -10.0
    else:
        cmd = ctl.command
        if cmd.kind == "target" and cmd.point is not None:
            los = np.asarray(cmd.point, dtype=float) - camera
            return los / np.linalg.norm(los)
        stepped = cmd.step_time is not None and cmd.step_time <= 0.0
        az = cmd.step_azimuth_deg if stepped else cmd.azimuth_deg
        el = cmd.step_elevation_deg if stepped else cmd.elevation_deg
    a, e = math.radians(az), math.radians(el)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def _gimbal_for(r: NDArray[np.float64], boresight: NDArray[np.float64]) -> tuple[float, float]:
    """(theta, phi) [rad] putting the camera boresight c1 = (c phi c theta, c phi s theta,
    s phi) (G axes) along `boresight` (N) for gondola attitude matrix r."""
    lg = r.T @ boresight
    return math.atan2(lg[1], lg[0]), math.atan2(lg[2], math.hypot(lg[0], lg[1]))


def _rigid_block(model: Model, y: NDArray[np.float64]) -> None:
    """Attitude, wheel and gimbal states of the rigid gondola at y[node 0], at rest.

    "equilibrium": the attitude whose composite mass centre hangs straight below H1,
    found by fixed-point iteration with the camera kept on its command (4 passes reach
    round-off for offsets small against |h1 - c|)."""
    o = int(model.layout.node_offset[0])
    body = model.scenario.train[0]
    assert isinstance(body, RigidGondola)
    init = model.scenario.initial
    gf = model.gon_f
    q = (
        np.array([1.0, 0.0, 0.0, 0.0])
        if init.attitude == "equilibrium"
        else np.array(init.attitude)
    )
    theta = phi = 0.0
    m_body = gd.body_mass(gf)
    m_cam = gf[lay.GF_CAM_MASS]
    h1 = gf[lay.GF_ATTACH : lay.GF_ATTACH + 3]
    rgc = np.zeros((3, 3))
    for _ in range(4 if init.attitude == "equilibrium" else 2):
        r = quat.dcm(q)
        gd.camera_dcm(theta, phi, rgc, 0)
        cam = (
            gf[lay.GF_HINGE : lay.GF_HINGE + 3]
            + rgc @ gf[lay.GF_CAM_OFFSET : lay.GF_CAM_OFFSET + 3]
        )
        if init.gimbal_deg == "command":
            theta, phi = _gimbal_for(r, _boresight(model, y[o : o + 3] + r @ cam))
        else:
            theta, phi = (math.radians(a) for a in init.gimbal_deg)
        gd.camera_dcm(theta, phi, rgc, 0)
        cam = (
            gf[lay.GF_HINGE : lay.GF_HINGE + 3]
            + rgc @ gf[lay.GF_CAM_OFFSET : lay.GF_CAM_OFFSET + 3]
        )
        centre = m_cam * cam / (m_body + m_cam)
        if init.attitude != "equilibrium":
            break
        u = h1 - centre
        if np.linalg.norm(u) == 0.0:
            raise ScenarioError(
                f"train[0].attach = {list(h1)}: H1 coincides with the mass centre; "
                "the gondola has no hanging attitude"
            )
        u = u / np.linalg.norm(u)
        axis = np.cross(u, [0.0, 0.0, 1.0])
        s = np.linalg.norm(axis)
        ang = math.atan2(s, u[2])
        q = quat.from_axis_angle(axis, ang) if s > 1e-15 else np.array([1.0, 0.0, 0.0, 0.0])
    y[o + lay.RS_QUAT : o + lay.RS_QUAT + 4] = q
    y[o + lay.RS_WHEEL_RATE : o + lay.RS_WHEEL_RATE + 3] = init.wheel_speed
    y[o + lay.RS_THETA] = theta
    y[o + lay.RS_PHI] = phi


def external_forces(
    model: Model,
    y: NDArray[np.float64],
    t: float = 0.0,
    bal_f: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(force (n_nodes, 3) [N], inertial mass (n_nodes,) [kg]) at state y and time t with
    every link removed: weights, buoyancy, drag and added mass of the point nodes
    (`forces.assemble`), with the balloon table `bal_f` (default: the model's)."""
    link_f = model.link_f.copy()
    link_f[:, L_ACTIVE] = 0.0  # no links: external forces only
    return _assembled(model, model.core(link_f=link_f, bal_f=bal_f), y, t)


def _assembled(
    model: Model, core: Core, y: NDArray[np.float64], t: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(force (n_nodes, 3) [N], inertial mass (n_nodes,) [kg]) of `forces.assemble`."""
    assemble(t, y, core)
    n = model.n_nodes
    return core.work[:n, :3].copy(), core.work[:n, WK_MASS].copy()


def static_forces(
    model: Model,
    y: NDArray[np.float64],
    t: float = 0.0,
    bal_f: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Vertical external force [N] on each node at rest at time t (buoyancy, weights; a
    rigid gondola's or parachute's weight on its node), with the balloon table `bal_f`
    (default: the model's; a run's has its inflation clock)."""
    fz = external_forces(model, y, t, bal_f)[0][:, 2].copy()
    if model.rigid:
        gf = model.gon_f
        m = gd.total_mass(gf)
        g = atmosphere(model.atm, y[model.layout.node_offset[0] + 2])[6]
        fz[0] = -m * g
    if model.rigid_top:
        g = atmosphere(model.atm, y[model.layout.node_offset[-1] + 2])[6]
        fz[-1] = -model.par_f[lay.PF_MASS] * g
    return fz


_TAUT_PASSES = 20


def _part_tensions(
    f: NDArray[np.float64], mass: NDArray[np.float64], slack: NDArray[np.bool_], held: int | None
) -> NDArray[np.float64]:
    """Link tensions [N] with the slack links at zero: the train falls apart there into
    parts, each moving as one rigid body, or still if it holds the anchor node `held`.
    f, mass: external force along the line [N] and inertial mass [kg] of each node."""
    n_links = len(slack)
    tension = np.zeros(n_links)
    start = 0
    for j in range(n_links + 1):
        if j < n_links and not slack[j]:
            continue
        fp, mp = f[start : j + 1], mass[start : j + 1]  # nodes start..j, links start..j-1
        below_f = np.cumsum(fp)[:-1]
        if held is not None and start <= held <= j:
            # held still: at the top, each link holds what hangs below it; at the
            # bottom, what pulls above it (the anchor's own force cancels)
            t = -below_f if held == j else fp.sum() - below_f
        else:
            a = fp.sum() / mp.sum() if mp.sum() > 0.0 else 0.0
            t = np.cumsum(mp)[:-1] * a - below_f
        tension[start:j] = t
        start = j + 1
    return tension


def taut_tensions(model: Model, velocity: NDArray[np.float64]) -> NDArray[np.float64]:
    """Tension [N] of each link (bottom to top) when the straight train, at its initial
    velocity, moves as one rigid body under its external forces (d'Alembert on the nodes
    below each link; docs/model.md): T_j = M_j a - F_j, with F_j and M_j the sum of the
    external force along the train's line u and of the inertial mass over nodes 0..j,
    and a = F / M over the whole train. An anchor holds the train still (a = 0): at the
    top, T_j = -F_j; at the bottom, T_j = the force along u on the nodes above link j.

    A link cannot push: while a tension comes out negative, the most negative link is
    made slack (zero) and the parts on either side move on their own, each as one body
    (or held, if it holds the anchor)."""
    init = model.scenario.initial
    if model.rigid or model.rigid_top or model.sphere >= 0:
        raise ScenarioError(
            'initial.stretch = "taut" is for trains of point bodies (a rigid gondola '
            'train starts stretched with initial.altitude = "float"; a rigid parachute '
            'or finite-balloon train starts with stretch = "none")'
        )
    fixed = [i for i in range(model.n_nodes) if model.node_f[i, N_FIXED] != 0.0]
    if fixed not in ([], [0], [model.n_nodes - 1]):
        names = [model.node_names[i] for i in fixed]
        raise ScenarioError(
            f'initial.stretch = "taut": the anchors {names} must be one, at an end of the '
            "train (between two anchors the tension is not set by the forces alone)"
        )
    for item in model.scenario.train:
        if isinstance(item, Anchor) and not np.array_equal(item.velocity, velocity):
            raise ScenarioError(
                f'initial.stretch = "taut": initial.velocity = {list(velocity)} is not the '
                f"velocity {list(item.velocity)} of the anchor '{item.name}' (a train held "
                "taut by an anchor moves with it)"
            )
    held = fixed[0] if fixed else None
    tilt = math.radians(init.tilt_deg)
    up = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    n_links = len(model.link_i)
    tension = np.zeros(n_links)
    # the forces depend on altitude (density, gravity), which the stretch moves: iterate
    # to a fixed point (each pass scales the change by about stretch / scale height)
    for _ in range(_TAUT_PASSES):
        force, mass = external_forces(model, _straight(model, velocity, tension=tension))
        f = force @ up
        slack = np.zeros(n_links, dtype=bool)
        while True:
            new = _part_tensions(f, mass, slack, held)
            worst = int(np.argmin(np.where(slack, np.inf, new))) if n_links else 0
            if not n_links or slack[worst] or new[worst] >= 0.0:
                break
            slack[worst] = True
        previous, tension = tension, np.maximum(new, 0.0)
        if np.abs(tension - previous).max(initial=0.0) <= 1e-14 * np.abs(tension).max(initial=0.0):
            return tension
    raise ScenarioError(
        f'initial.stretch = "taut": the tensions did not settle in {_TAUT_PASSES} passes '
        "(the stretch moves the train through forces that change too fast with altitude)"
    )


def float_state(model: Model) -> tuple[NDArray[np.float64], float]:
    """(y0 at rest in static equilibrium, bottom-body altitude [m]) at neutral buoyancy.

    The tension in link j is the weight of everything below it (minus its buoyancy), the
    links are stretched by it, and the bottom altitude solves sum of forces = 0 (brentq).
    """
    lo, hi = table_range(model.atm)
    h_lo, h_hi = lo + 1.0, hi - 1.0
    zero = np.zeros(3)

    def layout(z: float) -> tuple[NDArray[np.float64], float]:
        y = _straight(model, zero, altitude=z)
        fz = static_forces(model, y)
        tension = np.maximum(-np.cumsum(fz)[: len(model.link_i)], 0.0)
        y = _straight(model, zero, altitude=z, tension=tension)
        fz = static_forces(model, y)
        return y, float(fz.sum())

    top = h_hi - sum(model.link_f[:, L_L0]) * 1.1 - 10.0
    f_lo, f_hi = layout(h_lo)[1], layout(top)[1]
    if f_lo < 0.0 or f_hi > 0.0:
        raise ScenarioError(
            'initial.altitude = "float": no neutral-buoyancy altitude in the atmosphere '
            f"table (net lift {f_lo:.4g} N at {h_lo:g} m, {f_hi:.4g} N at {top:g} m)"
        )
    z = float(brentq(lambda h: layout(h)[1], h_lo, top, xtol=1e-9, rtol=1e-14))
    return layout(z)[0], z


def net_vertical_force(model: Model, descent_speed: float) -> float:
    """Sum of external vertical forces [N] on the train moving straight down at a speed [m/s]."""
    y = _straight(model, np.array([0.0, 0.0, -descent_speed]))
    force = _assembled(model, model.core(), y, 0.0)[0]
    total = float(force[:, 2].sum())
    if model.rigid_top:
        total += _parachute_vertical_force(model, y)
    return total


def terminal_descent_speed(model: Model) -> float:
    """Speed [m/s] at which drag balances net weight (sum of vertical forces zero)."""
    f0 = net_vertical_force(model, 0.0)
    if f0 >= 0.0:
        raise ScenarioError(
            f"initial.velocity = 'terminal': the train is lighter than air at the start "
            f"(net force at rest {f0:.3g} N upward); give a velocity vector instead"
        )
    hi = 1.0
    while net_vertical_force(model, hi) < 0.0:
        hi *= 2.0
        if hi > 1e5:
            raise ScenarioError(
                "initial.velocity = 'terminal': the train has no drag to balance its weight; "
                "give a velocity vector instead"
            )
    return float(brentq(lambda v: net_vertical_force(model, v), 0.0, hi, xtol=1e-12, rtol=1e-12))


def initial_state(model: Model) -> NDArray[np.float64]:
    """y0: the train straight (tilted by initial.tilt_deg), every node at the same velocity,
    links unstretched or (initial.stretch = "taut") at `taut_tensions`."""
    init = model.scenario.initial
    if init.altitude == "float":
        return float_state(model)[0]
    if init.velocity == "terminal":
        if model.rigid:
            raise ScenarioError(
                'initial.velocity = "terminal" is not supported with a rigid_gondola; '
                'give a velocity vector or initial.altitude = "float"'
            )
        velocity = np.array([0.0, 0.0, -terminal_descent_speed(model)])
    else:
        velocity = np.asarray(init.velocity, dtype=float)
    if init.stretch == "taut":
        return _straight(model, velocity, tension=taut_tensions(model, velocity))
    return _straight(model, velocity)
