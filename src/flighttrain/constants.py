"""Physical constants shared by every model. SI units.

Sources are named beside each value; docs/model.md collects them.
"""

#: Universal gas constant [J/(kmol K)] (docs/model.md; CODATA 8314.46).
R_UNIVERSAL = 8314.46

#: Molar masses [kg/kmol] (docs/model.md).
MOLAR_MASS = {
    "helium": 4.0026,
    "hydrogen": 2.016,
    "earth_air": 28.9645,
    "co2": 44.01,
    "n2": 28.013,
}

# Planet constants (surface gravity, radius, ambient gas) are data, not code:
# environment/data/planets.toml.


def specific_gas_constant(molar_mass: float) -> float:
    """Specific gas constant R = R0 / mu [J/(kg K)] (docs/model.md).

    Parameters
    ----------
    molar_mass
        Molar mass of the gas [kg/kmol].
    """
    if molar_mass <= 0.0:
        raise ValueError(f"molar_mass must be positive, got {molar_mass}")
    return R_UNIVERSAL / molar_mass
