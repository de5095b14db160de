"""The output loop, compiled: the solver's step function called from compiled code, once
per output time, so a sample costs the method's interpolation and no Python.

It takes the C addresses of four entry points (F_* below), so it serves any method
whose calls have CVODE's forms (CVode, CVodeGetNumSteps, CVodeSetMaxNumSteps,
CVodeGetCurrentTime; ARKODE's ARKodeEvolve and getters have the same ones).
"""

import numpy as np
from numpy.typing import NDArray

from flighttrain.physics.jit import jit
from flighttrain.sim import sundials as sd
from flighttrain.sim.native import call_p_l, call_step

F_STEP = 0  #: address of the step function (CVode)
F_GET_STEPS = 1  #: CVodeGetNumSteps
F_SET_MAX_STEPS = 2  #: CVodeSetMaxNumSteps
F_GET_TIME = 3  #: CVodeGetCurrentTime
F_SIZE = 4

NORMAL, TSTOP_RETURN = sd.CV_NORMAL, sd.CV_TSTOP_RETURN  # the method's flags, as sd declares them
ROOT_RETURN, TOO_MUCH_WORK = sd.CV_ROOT_RETURN, sd.CV_TOO_MUCH_WORK


@jit
def _steps_taken(fns: NDArray[np.int64], mem: int, count: NDArray[np.int64]) -> int:
    call_p_l(fns[F_GET_STEPS], mem, count.ctypes.data)
    return count[0]


@jit
def advance_outputs(
    fns: NDArray[np.int64],
    mem: int,
    y_handle: int,
    y: NDArray[np.float64],
    tret: NDArray[np.float64],
    count: NDArray[np.int64],
    outputs: NDArray[np.float64],
    i: int,
    t_out: NDArray[np.float64],
    y_out: NDArray[np.float64],
    k: int,
    limit: int,
    t_stop: float,
) -> tuple[int, int, int, int]:
    """Integrate through outputs[i:], storing each reached output in t_out[k], y_out[k]
    (y is the NumPy view of the N_Vector y_handle), with at most `limit` (>= 0) steps in
    all: CVode's own step limit is set to what is left before each call. Outputs that
    need no further step (at or before CVODE's internal time) are still taken once the
    steps are used up.

    Returns (i, k, flag, steps taken) after the first CVode flag that ends the loop: a
    failure (< 0), a root, the stop time, the last output, or the step limit
    (CV_TOO_MUCH_WORK, inside an output interval or between two). tret[0] and y then
    hold where CVODE is; tret[1] and count are scratch.
    """
    start = _steps_taken(fns, mem, count)
    allowed = -1
    flag = 0
    while i < len(outputs):
        left = limit - (_steps_taken(fns, mem, count) - start)
        if left <= 0:
            call_p_l(fns[F_GET_TIME], mem, tret.ctypes.data + 8)  # into tret[1]
            if outputs[i] > tret[1]:
                flag = TOO_MUCH_WORK
                break
            left = 1  # CVode interpolates there without a step (0 would mean 500)
        if left != allowed:
            call_p_l(fns[F_SET_MAX_STEPS], mem, left)
            allowed = left
        flag = call_step(fns[F_STEP], mem, outputs[i], y_handle, tret.ctypes.data, NORMAL)
        if flag == TOO_MUCH_WORK:
            break
        t_out[k] = tret[0]
        y_out[k, :] = y
        k += 1
        i += 1
        if flag < 0 or flag == ROOT_RETURN or flag == TSTOP_RETURN:
            break
        if outputs[i - 1] >= t_stop:
            break
    return i, k, flag, _steps_taken(fns, mem, count) - start
