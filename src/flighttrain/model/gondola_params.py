"""The rigid gondola's parameter record and plain-call wrappers (tests, notebooks) around
the compiled Kane assembly of `model.gondola`."""

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flighttrain.model import gondola as gd
from flighttrain.model import layout as lay
from flighttrain.scenario.schema import RigidGondola


@dataclass(frozen=True)
class GondolaParams:
    """Mass properties and geometry of a rigid gondola (SI; G axes unless said)."""

    mass: float  #: gondola structure [kg]
    inertia: ArrayLike  #: J_G about G+ [kg m^2], 3x3
    wheel_mass: float = 0.0  #: each wheel [kg]
    wheel_axial_inertia: float = 0.0  #: [kg m^2]
    wheel_transverse_inertia: float = 0.0  #: [kg m^2]
    attach: ArrayLike = (0.0, 0.0, 0.0)  #: h1 [m]
    hinge: ArrayLike = (0.0, 0.0, 0.0)  #: h_C [m]
    camera_mass: float = 0.0  #: [kg]
    camera_inertia: ArrayLike = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    camera_offset: ArrayLike = (0.0, 0.0, 0.0)  #: d_C, camera axes [m]

    def __post_init__(self) -> None:
        # the wheel and gimbal rows of M are the wheels' axial and the camera's inertia:
        # without them M is singular and every rate would come out NaN
        if self.wheel_axial_inertia <= 0.0:
            raise ValueError(f"wheel_axial_inertia = {self.wheel_axial_inertia}: must be > 0")
        if np.linalg.eigvalsh(np.asarray(self.camera_inertia, dtype=float)).min() <= 0.0:
            raise ValueError(f"camera_inertia = {self.camera_inertia}: must be positive definite")

    def as_array(self) -> NDArray[np.float64]:
        """The gon_f vector (limits, friction and drag left at zero = off)."""
        gf = np.zeros(lay.GF_COLS)
        gf[lay.GF_MASS] = self.mass
        gf[lay.GF_WHEEL_MASS] = self.wheel_mass
        gf[lay.GF_INERTIA : lay.GF_INERTIA + 9] = np.asarray(self.inertia, dtype=float).reshape(9)
        gf[lay.GF_WHEEL_JA] = self.wheel_axial_inertia
        gf[lay.GF_WHEEL_JT] = self.wheel_transverse_inertia
        gf[lay.GF_ATTACH : lay.GF_ATTACH + 3] = self.attach
        gf[lay.GF_HINGE : lay.GF_HINGE + 3] = self.hinge
        gf[lay.GF_CAM_MASS] = self.camera_mass
        gf[lay.GF_CAM_INERTIA : lay.GF_CAM_INERTIA + 9] = np.asarray(
            self.camera_inertia, dtype=float
        ).reshape(9)
        gf[lay.GF_CAM_OFFSET : lay.GF_CAM_OFFSET + 3] = self.camera_offset
        gf[lay.GF_QUAT_GAIN] = 1.0
        return gf


def gondola_array(body: RigidGondola, extra_mass: float = 0.0) -> NDArray[np.float64]:
    """gon_f of a scenario's rigid gondola; `extra_mass` [kg] (the tether's lumped end
    half) is added to the structure at G+."""
    cam = body.camera
    w = body.wheels
    p = GondolaParams(
        mass=body.mass + extra_mass,
        inertia=body.inertia,
        wheel_mass=w.mass,
        wheel_axial_inertia=w.axial_inertia,
        wheel_transverse_inertia=w.transverse_inertia,
        attach=body.attach,
        hinge=cam.hinge,
        camera_mass=cam.mass,
        camera_inertia=cam.inertia,
        camera_offset=cam.offset,
    )
    gf = p.as_array()
    gf[lay.GF_DRAG_AREA] = body.drag_area
    gf[lay.GF_FRICTION_VISCOUS] = w.viscous_friction
    gf[lay.GF_FRICTION_COULOMB] = w.coulomb_friction
    gf[lay.GF_FRICTION_SPEED] = w.coulomb_speed
    gf[lay.GF_WHEEL_TORQUE_MAX] = w.torque_limit
    gf[lay.GF_WHEEL_SPEED_MAX] = w.speed_limit
    gf[lay.GF_GIMBAL_TORQUE_MAX] = cam.torque_limit
    return gf


def accelerations(
    p: GondolaParams,
    x: ArrayLike,
    f_attach: ArrayLike,
    f_centre: ArrayLike,
    wheel_torque: ArrayLike,
    gimbal_torque: ArrayLike,
    g: float,
) -> NDArray[np.float64]:
    """d(state)/dt (23,) of a free rigid gondola under the given loads (see module doc)."""
    gf = p.as_array()
    gf[lay.GF_QUAT_GAIN] = 0.0
    y = np.asarray(x, dtype=float).copy()
    gw = np.zeros((lay.GW_ROWS, lay.N_SPEEDS))
    fa = np.asarray(f_attach, dtype=float)
    fc = np.asarray(f_centre, dtype=float)
    gd.rigid_system(y, 0, gf, (fa[0], fa[1], fa[2]), (fc[0], fc[1], fc[2]), g, gw, np.zeros((3, 3)))
    tau = np.zeros(lay.N_SPEEDS)
    tau[6:9] = wheel_torque
    tau[9:11] = gimbal_torque
    out = np.zeros(lay.RS_SIZE)
    gd.solve_speeds(gw, tau, np.zeros((lay.N_SPEEDS, lay.N_SPEEDS)))
    gd.write_rates(y, 0, gf, gw, out)
    return out


def mass_matrix(p: GondolaParams, x: ArrayLike) -> NDArray[np.float64]:
    """The 11 x 11 mass matrix M (paper Eq. 2) at state x."""
    gw = np.zeros((lay.GW_ROWS, lay.N_SPEEDS))
    y = np.asarray(x, dtype=float).copy()
    gd.rigid_system(y, 0, p.as_array(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, gw, np.zeros((3, 3)))
    return gw[lay.GW_M : lay.GW_M + lay.N_SPEEDS].copy()
