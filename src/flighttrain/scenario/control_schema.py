"""The `[control]` section of a scenario: the reaction-wheel and camera loops of paper
Eq. 7 (Sec. V.B; docs/control.md)."""

import math
from typing import Annotated, Literal

from pydantic import BaseModel, Field, field_validator, model_validator

from flighttrain.scenario.types import (
    STRICT,
    Azimuth,
    DampingRatio,
    Elevation,
    Gain,
    Quaternion,
    Rate,
    Seed,
    Time,
    Vector3,
)


class _Strict(BaseModel):
    model_config = STRICT


def check_unit_quaternion(v: str | Quaternion) -> None:
    """A quaternion given as numbers must be unit (within 1e-9); a keyword passes."""
    if not isinstance(v, str):
        n = math.sqrt(sum(c * c for c in v))
        if abs(n - 1.0) > 1e-9:
            raise ValueError(f"{list(v)} has norm {n:.12g}; a unit quaternion is required")


class LoopGains(_Strict):
    """One loop of paper Eq. 7: gains from (natural frequency, damping ratio, inertia)
    unless given explicitly."""

    enabled: bool = True
    frequency_hz: Annotated[float, Field(gt=0.0, le=1e4)] = 1.0  #: paper Sec. V.B: 2 pi rad/s
    damping_ratio: Annotated[DampingRatio, Field(gt=0.0)] = 1.0  #: paper Sec. V.B: critical
    #: design inertia [kg m^2]; "model": the loop's own diagonal inertia at the start
    inertia: Literal["model"] | Gain = "model"
    proportional: Gain | None = None  #: Gp [N m/rad]: overrides the design
    derivative: Gain | None = None  #: Gv [N m s/rad]
    feedback_linearization: bool = True  #: add h_cancel (Coriolis/centrifugal terms)


class CameraCommand(_Strict):
    """What the camera points at: a fixed direction (with an optional step), or an
    inertially fixed ground point given directly or by the line of sight at t = 0."""

    kind: Literal["direction", "target"] = "target"
    azimuth_deg: Azimuth = 0.0  #: from n1 towards n2 [deg]
    elevation_deg: Elevation = -10.0  #: above the horizon [deg] (paper Sec. V.B: -10)
    step_time: Time | None = None  #: [s] (direction only)
    step_azimuth_deg: Azimuth = 0.0  #: azimuth after the step [deg]
    step_elevation_deg: Elevation = 0.0  #: elevation after the step [deg]
    #: target point [m]; None: where the initial line of sight meets the ground
    point: Vector3 | None = None
    #: the acceleration the tracking profiler feeds forward: an accelerometer at the
    #: camera ("camera"), the whole gondola's specific force ("gondola"), or "none"
    #: (constant velocity over the look-ahead)
    acceleration: Literal["camera", "gondola", "none"] = "camera"


class Estimator(_Strict):
    """Attitude estimator: ideal (the true state), or gyro + star tracker with a
    complementary filter (needs control.mode = "discrete"); seeded."""

    kind: Literal["ideal", "noisy"] = "ideal"
    gyro_noise: Annotated[float, Field(ge=0.0, le=1.0)] = 1e-6  #: white noise per sample [rad/s]
    gyro_bias: Vector3 = (0.0, 0.0, 0.0)  #: [rad/s]
    #: per axis, per sample [arcsec] (at most 10 degrees)
    star_tracker_noise_arcsec: Annotated[float, Field(ge=0.0, le=36_000.0)] = 1.0
    filter_gain: Annotated[float, Field(gt=0.0, le=1.0)] = 0.05  #: star-tracker blend per tick
    seed: Seed = 0


class Control(_Strict):
    """Reaction-wheel attitude loop and camera pointing loop (paper Sec. V.B, Eq. 7)."""

    #: "continuous": torques are functions of the state inside the ODE (the paper's
    #: Simulink model); "discrete": computed at `rate` and held (zero-order hold)
    mode: Literal["continuous", "discrete"] = "continuous"
    rate: Rate = 100.0  #: controller rate for "discrete" [Hz]
    wheels: LoopGains = LoopGains()
    camera: LoopGains = LoopGains()
    command: CameraCommand = CameraCommand()
    #: gondola attitude the wheels hold: "initial" or a unit quaternion
    attitude: Literal["initial"] | Quaternion = "initial"
    estimator: Estimator = Estimator()

    @field_validator("attitude")
    @classmethod
    def _unit(cls, v: Literal["initial"] | Quaternion) -> Literal["initial"] | Quaternion:
        check_unit_quaternion(v)
        return v

    @model_validator(mode="after")
    def _modes(self) -> "Control":
        if self.estimator.kind == "noisy" and self.mode != "discrete":
            raise ValueError('control.estimator.kind = "noisy" needs control.mode = "discrete"')
        if self.command.kind == "target" and self.command.point is None:
            if self.command.elevation_deg >= 0.0:
                raise ValueError(
                    f"control.command.elevation_deg = {self.command.elevation_deg}: "
                    "a ground target must lie below the horizon"
                )
        if self.command.step_time is not None and self.command.kind != "direction":
            raise ValueError(
                f"control.command.step_time = {self.command.step_time}: "
                'needs control.command.kind = "direction"'
            )
        return self
