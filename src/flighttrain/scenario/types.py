"""The building blocks every scenario model shares: a strict frozen base and the number
types with their ranges (SI units; the field's comment says which).

Strict means: no type is coerced (`mass = "5"`, `mass = true` and `segments = "20"` are
refused; an integer where a number is expected is a number, `mass = 5`), no number may
be infinite or NaN, and no unknown key is allowed. The ranges below are what a careful
engineer could mean, with margin: a bound is there to refuse a typing slip (an exponent
off by ten, a unit off by a thousand) before it overflows the physics or the memory,
never to judge a design. docs/scenario.md lists them with their reasons.
"""

from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

#: unknown keys are errors, no type is coerced, every number is finite; a validated
#: scenario does not change
STRICT = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

# --- the bounds (docs/scenario.md, "Ranges") ----------------------------------------------

#: heaviest body [kg]: a thousand tonnes, far above any balloon payload
MAX_MASS = 1e6
#: longest link, altitude span [m]: 100 km
MAX_LENGTH = 1e5
#: largest radius of a balloon or parachute [m]
MAX_RADIUS = 1e3
#: largest altitude magnitude [m]: 10,000 km (the environment's own table is checked too)
MAX_ALTITUDE = 1e7
#: longest time [s]: about 116 days
MAX_TIME = 1e7
#: highest rate [Hz] (output samples, controller ticks)
MAX_RATE = 1e6
#: fastest wind or prescribed speed component [m/s]
MAX_SPEED = 1e3
#: largest axial stiffness EA [N] or spring constant [N/m]
MAX_STIFFNESS = 1e12
#: largest force [N]
MAX_FORCE = 1e9
#: largest dimensionless aerodynamic or added-mass coefficient
MAX_COEFFICIENT = 100.0
#: largest superheat magnitude [K]
MAX_SUPERHEAT = 1e3
#: largest torque [N m], wheel speed [rad/s], gain or inertia (generous, finite)
MAX_ACTUATOR = 1e6
MAX_GAIN = 1e12

# --- number types ---------------------------------------------------------------------------

Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
#: (0, 1): relative and absolute integration tolerances
Fraction = Annotated[float, Field(gt=0.0, lt=1.0)]
Mass = Annotated[float, Field(gt=0.0, le=MAX_MASS)]  #: [kg]
MassOrZero = Annotated[float, Field(ge=0.0, le=MAX_MASS)]  #: [kg]
Length = Annotated[float, Field(gt=0.0, le=MAX_LENGTH)]  #: [m]
Radius = Annotated[float, Field(gt=0.0, le=MAX_RADIUS)]  #: [m]
DragArea = Annotated[float, Field(ge=0.0, le=MAX_RADIUS**2)]  #: C_D S [m^2]
#: a displaced volume [m^3], up to a sphere of MAX_RADIUS
VolumeOrZero = Annotated[float, Field(ge=0.0, le=4.2 * MAX_RADIUS**3)]
Altitude = Annotated[float, Field(ge=-MAX_ALTITUDE, le=MAX_ALTITUDE)]  #: [m]
Duration = Annotated[float, Field(gt=0.0, le=MAX_TIME)]  #: [s]
Time = Annotated[float, Field(ge=0.0, le=MAX_TIME)]  #: [s] from the start
Rate = Annotated[float, Field(gt=0.0, le=MAX_RATE)]  #: [Hz]
Speed = Annotated[float, Field(ge=0.0, le=MAX_SPEED)]  #: [m/s]
Stiffness = Annotated[float, Field(gt=0.0, le=MAX_STIFFNESS)]  #: [N] or [N/m]
Force = Annotated[float, Field(gt=0.0, le=MAX_FORCE)]  #: [N]
Coefficient = Annotated[float, Field(gt=0.0, le=MAX_COEFFICIENT)]  #: dimensionless, > 0
CoefficientOrZero = Annotated[float, Field(ge=0.0, le=MAX_COEFFICIENT)]  #: dimensionless
#: a signed aerodynamic derivative [1/rad]
Slope = Annotated[float, Field(ge=-MAX_COEFFICIENT, le=MAX_COEFFICIENT)]
Damping = Annotated[float, Field(ge=0.0, le=MAX_STIFFNESS)]  #: [N s] or [N s/m]
DampingRatio = Annotated[float, Field(ge=0.0, le=MAX_COEFFICIENT)]
Tilt = Annotated[float, Field(ge=-180.0, le=180.0)]  #: [deg]
Azimuth = Annotated[float, Field(ge=-360.0, le=360.0)]  #: [deg]
Elevation = Annotated[float, Field(ge=-90.0, le=90.0)]  #: [deg]
Torque = Annotated[float, Field(ge=0.0, le=MAX_ACTUATOR)]  #: [N m], 0 = unlimited
Actuator = Annotated[float, Field(ge=0.0, le=MAX_ACTUATOR)]  #: speeds, frictions
Gain = Annotated[float, Field(gt=0.0, le=MAX_GAIN)]  #: loop gains, design inertias
Inertia = Annotated[float, Field(gt=0.0, le=MAX_GAIN)]  #: [kg m^2]
InertiaOrZero = Annotated[float, Field(ge=0.0, le=MAX_GAIN)]  #: [kg m^2]
Superheat = Annotated[float, Field(ge=-MAX_SUPERHEAT, le=MAX_SUPERHEAT)]  #: [K]
Seed = Annotated[int, Field(ge=0)]


def fixed_items(n: int, what: str) -> Any:
    """A before-validator: a TOML array (a list) of `n` items becomes a tuple, so that
    strict mode takes it; any other length is refused naming what was expected."""

    def convert(v: Any) -> Any:
        if isinstance(v, list):
            if len(v) != n:
                raise ValueError(f"expected {what}, got {len(v)} item{'s' * (len(v) != 1)}")
            return tuple(v)
        return v

    return BeforeValidator(convert)


#: [x, y, z]: any finite numbers (the field's comment says which frame and unit)
Vector3 = Annotated[tuple[float, float, float], fixed_items(3, "3 numbers [x, y, z]")]
#: a quaternion, scalar first (checked unit where it is one)
Quaternion = Annotated[
    tuple[float, float, float, float], fixed_items(4, "4 numbers [q0, q1, q2, q3], scalar first")
]
#: a 3x3 matrix, rows of Vector3
Matrix3 = Annotated[tuple[Vector3, Vector3, Vector3], fixed_items(3, "3 rows of 3 numbers")]
#: a pair [a, b]
Pair = Annotated[tuple[float, float], fixed_items(2, "2 numbers")]


class Strict(BaseModel):
    """The base of every scenario model (config STRICT)."""

    model_config = STRICT
