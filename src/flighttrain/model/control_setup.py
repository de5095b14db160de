"""Complete the controller table ctl_f from the scenario and the initial state: gains
from (frequency, damping, inertia), the held attitude, the camera command and target.

The design inertia "model" is read from the mass matrix at the initial state: for the
wheel loop the body-axis diagonal of the Schur complement of M's omega block with the
wheels and gimbals eliminated (what a body torque accelerates when the wheels and the
camera turn freely); for the camera loop the inner-gimbal diagonal M[phi, phi].
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import control as ct
from flighttrain.model import gondola as gd
from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.scenario.load import ScenarioError
from flighttrain.scenario.schema import LoopGains


def _unit(az_deg: float, el_deg: float) -> NDArray[np.float64]:
    a, e = math.radians(az_deg), math.radians(el_deg)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def design_inertias(model: Model, y0: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """(wheel-loop inertias about b1, b2, b3, camera-loop inertia) [kg m^2] at y0."""
    o = int(model.layout.node_offset[0])
    gw = np.zeros((lay.GW_ROWS, lay.N_SPEEDS))
    gd.rigid_system(y0, o, model.gon_f, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, gw, np.zeros((3, 3)))
    m = gw[lay.GW_M : lay.GW_M + lay.N_SPEEDS]
    w, r = slice(3, 6), slice(6, 11)
    schur = m[w, w] - m[w, r] @ np.linalg.solve(m[r, r], m[r, w])
    return np.diag(schur).copy(), float(m[10, 10])


def _gains(loop: LoopGains, inertia: float) -> tuple[float, float]:
    j = inertia if loop.inertia == "model" else float(loop.inertia)
    kp, kd = ct.derive_gains(loop.frequency_hz, loop.damping_ratio, j)
    return (loop.proportional or kp), (loop.derivative or kd)


def control_array(model: Model, y0: NDArray[np.float64]) -> NDArray[np.float64]:
    """ctl_f for `model` started from y0 (all zero, control off, without [control])."""
    cf = np.zeros(lay.CF_COLS)
    ctl = model.scenario.control
    if ctl is None or not model.rigid:
        return cf
    o = int(model.layout.node_offset[0])
    cf[lay.CF_MODE] = lay.MODE_CONTINUOUS if ctl.mode == "continuous" else lay.MODE_HELD
    j_wheel, j_cam = design_inertias(model, y0)
    cf[lay.CF_W_ON] = float(ctl.wheels.enabled)
    for i in range(3):
        cf[lay.CF_W_KP + i], cf[lay.CF_W_KD + i] = _gains(ctl.wheels, j_wheel[i])
    cf[lay.CF_W_FL] = float(ctl.wheels.feedback_linearization)
    q0 = y0[o + lay.RS_QUAT : o + lay.RS_QUAT + 4]
    cf[lay.CF_W_QUAT : lay.CF_W_QUAT + 4] = q0 if ctl.attitude == "initial" else ctl.attitude
    cf[lay.CF_C_ON] = float(ctl.camera.enabled)
    cf[lay.CF_C_KP], cf[lay.CF_C_KD] = _gains(ctl.camera, j_cam)
    cf[lay.CF_C_FL] = float(ctl.camera.feedback_linearization)
    cmd = ctl.command
    d0 = _unit(cmd.azimuth_deg, cmd.elevation_deg)
    cf[lay.CF_C_DIR0 : lay.CF_C_DIR0 + 3] = d0
    cf[lay.CF_C_DIR1 : lay.CF_C_DIR1 + 3] = _unit(cmd.step_azimuth_deg, cmd.step_elevation_deg)
    cf[lay.CF_C_TSTEP] = math.inf if cmd.step_time is None else cmd.step_time
    accel = {"none": lay.ACCEL_NONE, "gondola": lay.ACCEL_GONDOLA, "camera": lay.ACCEL_CAMERA}
    cf[lay.CF_C_ACCEL] = accel[cmd.acceleration]
    if cmd.kind == "target":
        cf[lay.CF_C_MODE] = 1.0
        gw = np.zeros((lay.GW_ROWS, lay.N_SPEEDS))
        gd.rigid_system(y0, o, model.gon_f, (0.0,) * 3, (0.0,) * 3, 0.0, gw, np.zeros((3, 3)))
        pos = np.array(ct.camera_kinematics(y0, o, model.gon_f, gw)[0])
        if cmd.point is not None:
            target = np.asarray(cmd.point, dtype=float)
            if target[2] >= pos[2]:
                raise ScenarioError(
                    f"control.command.point = {list(cmd.point)}: the target is not below the "
                    f"camera (altitude {pos[2]:.6g} m); a ground point is required"
                )
        else:
            s = (model.scenario.ground_altitude - pos[2]) / d0[2]
            target = pos + s * d0
        cf[lay.CF_C_TARGET : lay.CF_C_TARGET + 3] = target
    return cf
