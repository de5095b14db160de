"""What the integrator can resolve: the floor below which a computed pointing error is
the solver's own error, not the system's.

CVODE keeps each step's local error in state i within rtol |y_i| + atol_i (a weighted
RMS norm <= 1; sim/driver.py sets the per-state atol). The pointing error is computed
from the gondola attitude and the two gimbal angles, so it cannot be resolved below the
sum of their tolerances:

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


def pointing_floor_arcsec(rtol: float, atol_angle: float, gimbal_max_rad: float) -> float:
    """Resolution floor of the pointing error [arcsec] (module docstring).

    rtol: the solver's relative tolerance; atol_angle: its absolute tolerance on the
    gondola and gimbal angles [rad]; gimbal_max_rad: the sum of the largest |theta| and
    |phi| over the run [rad]."""
    return float(((2.0 + gimbal_max_rad) * rtol + 3.0 * atol_angle) * ARCSEC_PER_RAD)
