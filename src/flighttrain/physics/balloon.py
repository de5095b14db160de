"""Balloon forces and masses (paper Sec. II.A; docs/model.md).

The balloon is a sphere of volume V filled with a fraction a of lift gas by volume, the
rest ambient gas, both at ambient pressure and the gas temperature.
"""

import math

from flighttrain.physics.jit import jit


@jit
def gas_mass(volume: float, lift_fraction: float, rho_lift: float, rho_ambient_gas: float) -> float:
    """Enclosed gas mass M_He + M_air = a V rho_He + (1 - a) V rho_air [kg] (paper Sec. II.A).

    volume [m^3]; lift_fraction a [-]; rho_lift, rho_ambient_gas at gas temperature [kg/m^3].
    """
    return volume * (lift_fraction * rho_lift + (1.0 - lift_fraction) * rho_ambient_gas)


@jit
def buoyancy(rho_ambient: float, volume: float, g: float) -> float:
    """Archimedes' force rho V g, upward [N] (paper Sec. II.A, B; gas weight counted apart)."""
    return rho_ambient * volume * g


@jit
def added_mass(rho_ambient: float, volume: float, coefficient: float) -> float:
    """Added mass C_a rho V [kg]; C_a = 0.5 for a sphere (paper Sec. II.A)."""
    return coefficient * rho_ambient * volume


@jit
def shedding_frequency(speed: float, diameter: float, strouhal: float) -> float:
    """Vortex-shedding frequency f = Sr V / D [Hz] (paper Sec. II.A; Sr = 0.2 for a sphere)."""
    return strouhal * speed / diameter


@jit
def shedding_force_magnitude(
    rho_ambient: float, speed: float, coefficient: float, area: float, phase: float
) -> float:
    """Lateral force 0.5 rho V^2 C_s S sin(phase) [N] (paper Sec. II.A, "S_b").

    phase [rad] is integrated as phase_dot = 2 pi f so that a changing V is honoured.
    """
    return 0.5 * rho_ambient * speed * speed * coefficient * area * math.sin(phase)
