"""Analytic Jacobian d(dy/dt)/dy of the right-hand side in `model.forces`, written
straight into band storage (model.band), where the solver's band linear solver reads it.

Exact for the tether tension (the stiff part) and for quadratic drag in velocity; the
slow dependences (density on altitude, added-mass rate, tether cross-flow drag, the
shedding force, the balloon's d(mdot)/dv_z) are left out. The integrator uses the
Jacobian only inside its Newton iteration, so leaving them out can cost iterations or a
step retry, never accuracy; tests/model/test_jacobian.py checks the blocks against
finite differences.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import band as bd
from flighttrain.model.balloon_state import balloon_properties
from flighttrain.model.band import Band
from flighttrain.model.forces import (
    link_force,
    link_geometry,
    link_view,
    rhs,
    sphere_of,
    wind_time,
)
from flighttrain.model.layout import (
    B_CD,
    BI_NODE,
    L_ACTIVE,
    LI_LOWER,
    LI_UPPER,
    N_ADDVOL,
    N_CDS,
    N_FIXED,
    N_MASS,
    WK_MASS,
    Core,
)
from flighttrain.model.lookup import atmosphere
from flighttrain.model.wind_field import wind
from flighttrain.physics.jit import jit


@jit
def _drag_block(jac: Band, o: int, k: float, vx: float, vy: float, vz: float) -> None:
    """Add d(-k |v| v)/dv = -k (|v| I + v v^T / |v|) to the velocity rows/cols at o+3."""
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    if speed == 0.0:
        return
    v = (vx, vy, vz)
    for r in range(3):
        for c in range(3):
            d = v[r] * v[c] / speed
            if r == c:
                d += speed
            bd.add(jac, o + 3 + r, o + 3 + c, -k * d)


def dense_jacobian(
    t: float, y: NDArray[np.float64], core: Core, bandwidth: tuple[int, int]
) -> NDArray[np.float64]:
    """The Jacobian as a dense (n, n) array (tests, analysis): `jacobian_add` into a band
    of the given (lower, upper) bandwidth, unpacked."""
    jac = bd.empty(len(y), *bandwidth)
    jacobian_add(t, y, jac, core)
    return bd.to_dense(jac)


@jit
def jacobian_add(t: float, y: NDArray[np.float64], jac: Band, core: Core) -> None:
    """Add the Jacobian at (t, y) into the band matrix jac, which must be all zero on
    entry and wide enough for the train (sim.driver.bandwidth).

    With a rigid gondola (node 0) the columns of its 23 states and of node 1's block are
    forward differences of `rhs` (the rigid block is small and dense; its exact Jacobian
    would repeat the Kane assembly differentiated); so are, with a rigid parachute (the
    top node), the columns of its 13 states and of the node below, and with a finite
    balloon those of its block and of the nodes either side of it; every other column
    is analytic. Only the band of a difference column is stored: the entries outside it are
    exact zeros (tests/sim/test_callbacks.py).
    """
    node_f, node_off, bal_i = core.node_f, core.node_off, core.bal_i
    n_nodes = node_f.shape[0]
    inv_mass = core.work[:n_nodes, WK_MASS]
    rigid = core.gon_f.shape[0] > 0
    rigid_top = core.par_f.shape[0] > 0
    sphere, _ = sphere_of(core)
    y_in = y
    ylo = y
    if rigid or rigid_top or sphere >= 0:
        y = link_view(t, y_in, core).copy()
        ylo = core.yb.copy() if sphere >= 0 else y
    tw = wind_time(t, core.wwin)
    for i in range(n_nodes):
        o = node_off[i]
        _, _, rho, _, _, _, _ = atmosphere(core.atm, y[o + 2])
        inv_mass[i] = node_f[i, N_MASS] + rho * node_f[i, N_ADDVOL]
    for b in range(bal_i.shape[0]):
        i = bal_i[b, BI_NODE]
        o = node_off[i]
        radius, _, _, m_in, _, _, _, rho, _, _ = balloon_properties(
            t, y[o + 2], y[o + 5], bal_i[b], core.bal_f[b], core.infl, core.atm
        )
        inv_mass[i] += m_in
        ux, uy, uz = wind(core.wind, tw, y[o + 2])
        k = 0.5 * rho * core.bal_f[b, B_CD] * math.pi * radius * radius / inv_mass[i]
        _drag_block(jac, o, k, y[o + 3] - ux, y[o + 4] - uy, y[o + 5] - uz)
    for i in range(n_nodes):
        o = node_off[i]
        fixed = node_f[i, N_FIXED] != 0.0 or (rigid and i == 0) or i == sphere
        fixed = fixed or (rigid_top and i == n_nodes - 1)
        inv_mass[i] = 0.0 if fixed else 1.0 / inv_mass[i]
        for k in range(3):
            bd.put(jac, o + k, o + 3 + k, 1.0)
        if node_f[i, N_CDS] > 0.0 and inv_mass[i] > 0.0:
            _, _, rho, _, _, _, _ = atmosphere(core.atm, y[o + 2])
            ux, uy, uz = wind(core.wind, tw, y[o + 2])
            kd = 0.5 * rho * node_f[i, N_CDS] * inv_mass[i]
            _drag_block(jac, o, kd, y[o + 3] - ux, y[o + 4] - uy, y[o + 5] - uz)
    _tether_blocks(ylo, y, jac, core, inv_mass)
    if sphere >= 0:  # the finite balloon and the nodes either side of it
        c1 = node_off[sphere + 2] if sphere + 2 < n_nodes else y_in.shape[0]
        _rigid_columns(t, y_in, jac, node_off[sphere - 1], c1, core)
    if rigid:
        ncol = node_off[2] if n_nodes > 2 else y_in.shape[0]
        _rigid_columns(t, y_in, jac, 0, ncol, core)
    if rigid_top:
        _rigid_columns(t, y_in, jac, node_off[n_nodes - 2], y_in.shape[0], core)


@jit
def _rigid_columns(
    t: float, y: NDArray[np.float64], jac: Band, c0: int, c1: int, core: Core
) -> None:
    """Overwrite columns c0..c1-1 of jac (their band) with forward differences of rhs."""
    n = y.shape[0]
    f0 = np.empty(n)
    f1 = np.empty(n)
    yp = y.copy()
    rhs(t, y, f0, core)
    for k in range(c0, c1):
        h = 1.5e-8 * max(1.0, abs(y[k]))
        yp[k] = y[k] + h
        rhs(t, yp, f1, core)
        yp[k] = y[k]
        lo, hi = bd.rows(jac, k)
        for r in range(lo, hi):
            bd.put(jac, r, k, (f1[r] - f0[r]) / h)


@jit
def _tether_blocks(
    ylo: NDArray[np.float64],
    y: NDArray[np.float64],
    jac: Band,
    core: Core,
    inv_mass: NDArray[np.float64],
) -> None:
    """Add the exact derivatives of the unilateral tether tensions, each link between its
    points (`forces.link_view`: lower ends from ylo, upper ends from y)."""
    node_off, link_i, link_f = core.node_off, core.link_i, core.link_f
    for j in range(link_i.shape[0]):
        if link_f[j, L_ACTIVE] == 0.0:
            continue
        lo = link_i[j, LI_LOWER]
        hi = link_i[j, LI_UPPER]
        ex, ey, ez, length, rate = link_geometry(ylo, y, node_off, lo, hi)
        ten, k_len, k_rate = link_force(link_f, j, length, rate)
        if ten <= 0.0:
            continue
        a = node_off[lo]
        c = node_off[hi]
        e = (ex, ey, ez)
        dv = (y[c + 3] - ylo[a + 3], y[c + 4] - ylo[a + 4], y[c + 5] - ylo[a + 5])
        # force on the lower node F = T e with d = x_hi - x_lo, T(l, ldot):
        # dF/dd = e (T_l e + T_ldot (dv - (e.dv) e)/l)^T + T (I - e e^T)/l ;
        # dF/d(dv) = T_ldot e e^T (a tether: T_l = EA/l0, T_ldot = C/l0)
        for r in range(3):
            for s in range(3):
                grad_t = k_len * e[s] + k_rate * (dv[s] - rate * e[s]) / length
                kx = e[r] * grad_t + ten * ((1.0 if r == s else 0.0) - e[r] * e[s]) / length
                kv = k_rate * e[r] * e[s]
                # rows: lower node gets +F, upper node -F; columns: d = x_hi - x_lo
                bd.add(jac, a + 3 + r, c + s, kx * inv_mass[lo])
                bd.add(jac, a + 3 + r, a + s, -kx * inv_mass[lo])
                bd.add(jac, a + 3 + r, c + 3 + s, kv * inv_mass[lo])
                bd.add(jac, a + 3 + r, a + 3 + s, -kv * inv_mass[lo])
                bd.add(jac, c + 3 + r, c + s, -kx * inv_mass[hi])
                bd.add(jac, c + 3 + r, a + s, kx * inv_mass[hi])
                bd.add(jac, c + 3 + r, c + 3 + s, -kv * inv_mass[hi])
                bd.add(jac, c + 3 + r, a + 3 + s, kv * inv_mass[hi])
