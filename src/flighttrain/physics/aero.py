"""Aerodynamic drag laws (paper Sec. II.A; docs/model.md)."""

import math

from flighttrain.physics.jit import jit


@jit
def quadratic_drag(
    rho: float, vx: float, vy: float, vz: float, drag_area: float
) -> tuple[float, float, float]:
    """Drag -0.5 rho |v| v C_D S along the relative flow [N] (paper Sec. II.A, D_b).

    rho [kg/m^3]; (vx, vy, vz) body velocity relative to the air [m/s];
    drag_area = C_D S [m^2].
    """
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    k = -0.5 * rho * drag_area * speed
    return k * vx, k * vy, k * vz


@jit
def cylinder_normal_drag(
    rho: float,
    vx: float,
    vy: float,
    vz: float,
    ex: float,
    ey: float,
    ez: float,
    cd_diameter_length: float,
) -> tuple[float, float, float]:
    """Cross-flow drag on a cylinder segment from the flow normal to its axis [N].

    Independence principle (Hoerner, Fluid-Dynamic Drag, ch. 3): only the velocity
    component normal to the axis e (unit) loads the cylinder; F = -0.5 rho C_D d l |v_n| v_n.
    cd_diameter_length = C_D d l [m^2]; v relative to the air [m/s].
    """
    vt = vx * ex + vy * ey + vz * ez
    nx = vx - vt * ex
    ny = vy - vt * ey
    nz = vz - vt * ez
    vn = math.sqrt(nx * nx + ny * ny + nz * nz)
    k = -0.5 * rho * cd_diameter_length * vn
    return k * nx, k * ny, k * nz
