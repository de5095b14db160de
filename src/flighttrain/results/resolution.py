"""What the integrator can resolve: the floor below which a computed pointing error is
the solver's own error, not the system's.

CVODE keeps each step's local error in state i within rtol |y_i| + atol_i (a weighted
RMS norm <= 1; sim/driver.py sets the per-state atol). The Radau method holds its
estimate to RADAU5's transformed tolerances instead (`held_tolerances`). The pointing
error is computed from the gondola attitude and the two gimbal angles, so it cannot be
resolved below the sum of their tolerances:

- attitude: each quaternion component is held to rtol |q_i| + atol_angle / 2 with
  |q| = 1, a rotation of twice that: 2 rtol + atol_angle [rad];
- gimbal angles theta and phi: rtol |angle| + atol_angle each [rad].

The floor is a lower bound on the run's error, not an estimate of it: the global error
after many steps can be larger. A number below the floor is not a result; compare it
with nothing. The gyro and star-tracker estimator puts its own noise far above it
(docs/control.md, "The estimator").
"""

import numpy as np

ARCSEC_PER_RAD = 180.0 / np.pi * 3600.0


def held_tolerances(method: str, rtol: float, atol: float) -> tuple[float, float]:
    """The rtol and atol a step's error estimate is held to by `method` (solver.method):
    the scenario's, but for "radau5" RADAU5's transformation of them
    (sim.radau.internal_tolerances: 0.1 rtol^(2/3), 10 times looser at rtol 1e-6)."""
    if method != "radau5":
        return rtol, atol
    from flighttrain.sim.radau import internal_tolerances  # loaded by the run already

    inner, (outer,) = internal_tolerances(rtol, np.array([atol]))
    return inner, float(outer)


def pointing_floor_arcsec(rtol: float, atol_angle: float, gimbal_max_rad: float) -> float:
    """Resolution floor of the pointing error [arcsec] (module docstring).

    rtol: the solver's relative tolerance; atol_angle: its absolute tolerance on the
    gondola and gimbal angles [rad]; gimbal_max_rad: the sum of the largest |theta| and
    |phi| over the run [rad]."""
    return float(((2.0 + gimbal_max_rad) * rtol + 3.0 * atol_angle) * ARCSEC_PER_RAD)
