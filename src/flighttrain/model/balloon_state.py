"""Balloon size, gas and added mass at a time and altitude (paper Sec. II.A, V.A)."""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import (
    B_CA,
    B_ENV,
    B_FRAC,
    B_GAS_MASS,
    B_RLIFT,
    B_SUPERHEAT,
    B_T0,
    B_VMAX,
    BI_KIND,
    BI_TAB0,
    BI_TABN,
    INFLATION_RADIUS,
)
from flighttrain.model.lookup import atmosphere, piecewise_linear
from flighttrain.physics.balloon import added_mass, gas_mass
from flighttrain.physics.gas import gas_density, sphere_radius, sphere_volume
from flighttrain.physics.jit import jit


@jit
def balloon_properties(
    t: float,
    h: float,
    vz: float,
    bi: NDArray[np.int64],
    bf: NDArray[np.float64],
    infl: NDArray[np.float64],
    atm: NDArray[np.float64],
) -> tuple[float, float, float, float, float, float, float, float, float, float]:
    """(radius [m], volume [m^3], dV/dt [m^3/s], inertial mass [kg], gravitating mass [kg],
    added mass [kg], d(added mass)/dt [kg/s], rho_ambient [kg/m^3], ambient-gas intake
    [kg/s], g [m/s^2]) of one balloon.

    Radius table: V = (4/3) pi R(t)^3. Gas-mass table: the lift gas of mass m(t) fills the
    fraction a of V at its local density, V = m / (a rho_lift(h)) (Sec. V.A), up to the
    envelope's full volume B_VMAX if one is given; from there on it is a superpressure
    sphere of that volume holding m(t). The table's clock starts at B_T0. The
    added-mass rate d(C_a rho V)/dt = C_a (rho dV/dt + V drho/dh vz) enters the force
    -d/dt(m_a (v - U)) (Ohl, Tijink & Prosperetti 2003, JFM 482).

    The ambient gas inside is the ambient density scaled to the gas temperature, so an
    envelope of ambient gas at ambient temperature is exactly neutral. While the volume
    grows, its ambient fraction (1 - a) is drawn from the surrounding air: the intake
    (1 - a) rho_amb,gas max(dV/dt, 0) arrives at the wind velocity and must be brought to
    the balloon's (momentum balance of a variable-mass body); the lift gas comes from
    the inflation system, which moves with the train, and brings no momentum flux.
    """
    temp, p, rho, dtemp, dlnp, dlnr, g = atmosphere(atm, h)
    t_gas = temp + bf[B_SUPERHEAT]
    rho_lift = gas_density(p, bf[B_RLIFT], t_gas)
    rho_amb_gas = rho * temp / t_gas  # ambient gas at p and T_gas: rho T = p / R
    value, slope = piecewise_linear(infl, bi[BI_TAB0], bi[BI_TABN], t - bf[B_T0])
    frac = bf[B_FRAC]
    full = False
    if bi[BI_KIND] == INFLATION_RADIUS:
        radius = value
        volume = sphere_volume(radius)
        volume_rate = 4.0 * math.pi * radius * radius * slope
    else:
        volume = value / (frac * rho_lift)
        radius = sphere_radius(volume)
        # d ln rho_lift / dt = (dlnp/dh - dT/dh / T_gas) vz at constant superheat
        dln_rho_lift = (dlnp - dtemp / t_gas) * vz
        volume_rate = slope / (frac * rho_lift) - volume * dln_rho_lift
        if bf[B_VMAX] > 0.0 and volume >= bf[B_VMAX]:
            # full: a superpressure sphere of fixed volume holding all the gas given
            full = True
            volume = bf[B_VMAX]
            radius = sphere_radius(volume)
            volume_rate = 0.0
    m_gas = gas_mass(volume, frac, rho_lift, rho_amb_gas)
    if bf[B_GAS_MASS] > 0.0:
        m_gas = bf[B_GAS_MASS]  # superpressure: the envelope holds a fixed gas mass
    elif full:
        m_gas = value  # lift_gas_fraction is 1 (schema): all of it lift gas
    m_add = added_mass(rho, volume, bf[B_CA])
    m_add_rate = bf[B_CA] * (rho * volume_rate + volume * rho * dlnr * vz)
    m_grav = bf[B_ENV] + m_gas
    intake = (1.0 - frac) * rho_amb_gas * volume_rate if volume_rate > 0.0 else 0.0
    return radius, volume, volume_rate, m_grav + m_add, m_grav, m_add, m_add_rate, rho, intake, g
