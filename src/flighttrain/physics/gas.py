"""Ideal-gas relations for lift gas and ambient gas (docs/model.md, paper Sec. II.A)."""

import math

from flighttrain.physics.jit import jit


@jit
def gas_density(pressure: float, gas_constant: float, temperature: float) -> float:
    """Ideal-gas density rho = p / (R T) [kg/m^3] (paper Sec. II.A).

    pressure [Pa], gas_constant [J/(kg K)], temperature [K].
    """
    return pressure / (gas_constant * temperature)


@jit
def sphere_volume(radius: float) -> float:
    """Volume of a sphere (4/3) pi R^3 [m^3]; radius [m]."""
    return 4.0 / 3.0 * math.pi * radius**3


@jit
def sphere_radius(volume: float) -> float:
    """Radius of a sphere of the given volume [m]; volume [m^3]."""
    return (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)
