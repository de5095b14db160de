"""Earth: the 1976 U.S. Standard Atmosphere (NASA-TM-X-74335).

Backed by the maintained `ambiance` package (ICAO 1993, identical to USSA76 below 86 km;
checked against the report's Table I in tests/environment/test_earth.py).
"""

import numpy as np
from ambiance import Atmosphere
from numpy.typing import NDArray

from flighttrain.constants import G0_EARTH, MOLAR_MASS, R_EARTH, specific_gas_constant
from flighttrain.environment.base import EnvironmentState


class EarthUSSA76:
    """USSA 1976 at geometric altitude, -5 km to 81 km (ambiance's validity range)."""

    name = "earth"
    gas_constant = specific_gas_constant(MOLAR_MASS["earth_air"])
    g0 = G0_EARTH
    radius = R_EARTH
    h_min = -5000.0
    h_max = 81020.0

    def state(self, altitude: NDArray[np.float64] | float) -> EnvironmentState:
        """Ambient state at geometric altitude(s) [m]."""
        h = np.atleast_1d(np.asarray(altitude, dtype=float))
        bad = (h < self.h_min) | (h > self.h_max)
        if np.any(bad):
            raise ValueError(
                f"altitude {h[bad][0]:g} m outside the USSA76 range "
                f"[{self.h_min:g}, {self.h_max:g}] m"
            )
        atm = Atmosphere(h)
        return EnvironmentState(
            pressure=np.asarray(atm.pressure, dtype=float),
            temperature=np.asarray(atm.temperature, dtype=float),
            density=np.asarray(atm.density, dtype=float),
            gravity=np.asarray(atm.grav_accel, dtype=float),
        )
