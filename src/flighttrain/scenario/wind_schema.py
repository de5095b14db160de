"""The `[wind]` section of a scenario (paper Sec. IV; docs/wind.md)."""

import itertools
from typing import Annotated, Literal

from pydantic import BaseModel, Field, field_validator, model_validator

from flighttrain.scenario.types import (
    MAX_SPEED,
    STRICT,
    Altitude,
    Azimuth,
    Duration,
    Seed,
    Speed,
    Time,
    Vector3,
)


class _Strict(BaseModel):
    model_config = STRICT


class Gust(_Strict):
    """A discrete gust (paper Sec. V.B: 20 m/s along x for 2 s; docs/wind.md).

    "rectangular": a step up at `start` and down after `duration`, each edge an
    integrator restart; "one-minus-cosine": speed (1 - cos(2 pi (t - start) / duration))
    / 2, smooth at both ends."""

    shape: Literal["rectangular", "one-minus-cosine"] = "rectangular"
    speed: Speed  #: peak speed [m/s]
    direction: Vector3 = (1.0, 0.0, 0.0)  #: normalised on use
    start: Time = 0.0  #: [s]
    duration: Duration  #: [s]

    @field_validator("direction")
    @classmethod
    def _dir(cls, v: Vector3) -> Vector3:
        if sum(c * c for c in v) == 0.0:
            raise ValueError("direction must be a non-zero vector")
        return v


class MeanWind(_Strict):
    """Horizontal mean wind: constant, or speed and direction vs altitude (linear).

    `direction_deg` is the azimuth the wind blows toward, from n1 toward n2."""

    speed: Speed | list[Speed] = 0.0  #: [m/s], one per altitude
    direction_deg: Azimuth | list[Azimuth] = 0.0  #: [deg], one per altitude
    altitudes: list[Altitude] | None = None  #: [m], strictly increasing; None: constant

    @model_validator(mode="after")
    def _table(self) -> "MeanWind":
        if self.altitudes is None:
            if isinstance(self.speed, list) or isinstance(self.direction_deg, list):
                raise ValueError("speed and direction_deg lists need altitudes")
            return self
        n = len(self.altitudes)
        for name in ("speed", "direction_deg"):
            v = getattr(self, name)
            if isinstance(v, list) and len(v) != n:
                raise ValueError(f"{name} has {len(v)} values for {n} altitudes")
        if any(b <= a for a, b in itertools.pairwise(self.altitudes)):
            raise ValueError(f"altitudes = {self.altitudes}: must be strictly increasing")
        return self


class Turbulence(_Strict):
    """First-order Gauss-Markov turbulence per axis (paper Sec. IV; docs/wind.md),
    generated once with the exact discretisation and a seed, then interpolated linearly
    in time (its knots are not restarts: the wind is continuous there)."""

    model: Literal["gauss-markov"] = "gauss-markov"
    #: [m/s] per axis (x; x, y; or x, y, z), at most a tenth of the fastest wind
    sigma: list[Annotated[float, Field(ge=0.0, le=MAX_SPEED / 10.0)]]
    correlation_time: list[Duration]  #: T_V = 1 / beta [s] per axis
    seed: Seed = 0
    dt: Duration | None = None  #: sample interval [s]; default T_V / 20 of the fastest axis

    @model_validator(mode="after")
    def _axes(self) -> "Turbulence":
        if not 1 <= len(self.sigma) <= 3 or len(self.correlation_time) != len(self.sigma):
            raise ValueError(
                f"sigma has {len(self.sigma)} and correlation_time {len(self.correlation_time)}"
                " values: give one to three axes, the same number of each"
            )
        return self


class Wind(_Strict):
    """Wind seen by every aerodynamic force, W(t, z) = mean(z) + gusts(t) + turbulence(t)
    + a replayed series(t) (docs/wind.md); uniform in x and y."""

    mean: MeanWind = MeanWind()
    gusts: list[Gust] = []
    turbulence: Turbulence | None = None
    #: a measured series to replay (CSV or NetCDF, docs/wind.md), interpolated in time
    series: str | None = None
    #: the force of the wind's acceleration, rho (V + V_a) DU/Dt, on every body with a
    #: volume (balloon, parachute, a point mass given a volume), and the velocity jump a
    #: rectangular gust edge gives them (docs/model.md, "Fluid acceleration"); false:
    #: drag alone, as before (the wind's time rows then linear, not C1, in time)
    fluid_acceleration: bool = True
