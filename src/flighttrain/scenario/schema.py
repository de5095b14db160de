"""The scenario schema: what a TOML scenario file may say, validated with pydantic.

Every quantity is SI (m, kg, s, N, rad unless the name says `_deg`). The flight train is
a list `train` from the bottom up that alternates bodies and links:

    body, link, body, link, body, ...

Bodies: `point_mass`, `balloon`, `parachute` (point mass with drag), `anchor` (fixed or
moving at a constant prescribed velocity). Links: `tether` (lumped-mass viscoelastic
line of `segments` segments).
"""

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
Vector3 = tuple[float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PointMass(_Strict):
    """A point mass (gondola of Sec. V.A, a payload, an inflation system)."""

    type: Literal["point_mass"]
    name: str
    mass: Positive  #: [kg]
    drag_area: NonNegative = 0.0  #: C_D S [m^2]


class Anchor(_Strict):
    """A fixed point, or one moving at a constant prescribed velocity (a test stand)."""

    type: Literal["anchor"]
    name: str
    velocity: Vector3 = (0.0, 0.0, 0.0)  #: [m/s]


class Inflation(_Strict):
    """Inflation profile: a piecewise-linear table of radius or lift-gas mass vs time.

    `kind = "radius"`: values are the balloon radius [m] (Sec. V.A: 0.01 -> 12 m).
    `kind = "gas_mass"`: values are the lift-gas mass [kg]; the volume follows from the
    local lift-gas density (Sec. V.A: "a linear increase of the mass of enclosed gas").
    Before the first time the first value holds; after the last, the last.
    """

    kind: Literal["radius", "gas_mass"] = "radius"
    times: list[float]  #: [s], strictly increasing
    values: list[Positive]  #: [m] or [kg]

    @model_validator(mode="after")
    def _table(self) -> "Inflation":
        if len(self.times) != len(self.values) or len(self.times) < 1:
            raise ValueError("times and values must have the same non-zero length")
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError(f"times must be strictly increasing, got {self.times}")
        return self


class Balloon(_Strict):
    """A spherical balloon as a point mass (paper Sec. II.A)."""

    type: Literal["balloon"]
    name: str = "balloon"
    envelope_mass: Positive  #: [kg]
    inflation: Inflation
    lift_gas: Literal["helium", "hydrogen"] = "helium"
    #: fraction of the volume filled by lift gas (paper a_He); the rest is ambient gas
    lift_gas_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    superheat: float = 0.0  #: gas temperature minus ambient [K]
    drag_coefficient: NonNegative = 0.4  #: C_Db (paper Sec. II.A)
    #: lateral vortex-shedding coefficient C_s; the paper uses C_Db (MODEL.md sec. 4)
    shedding_coefficient: NonNegative = 0.4
    strouhal: Positive = 0.2  #: Sr (paper Sec. II.A)
    added_mass_coefficient: NonNegative = 0.5  #: sphere (paper Sec. II.A)
    #: the shedding force acts along this axis' component normal to the relative flow
    shedding_axis: Vector3 = (1.0, 0.0, 0.0)

    @field_validator("shedding_axis")
    @classmethod
    def _axis(cls, v: Vector3) -> Vector3:
        if sum(c * c for c in v) == 0.0:
            raise ValueError("shedding_axis must be a non-zero vector")
        return v


class Parachute(_Strict):
    """Point-mass parachute with drag 0.5 rho V^2 C_D S_p (paper Sec. V.A)."""

    type: Literal["parachute"]
    name: str = "parachute"
    mass: Positive  #: canopy and lines [kg]
    radius: Positive  #: nominal radius, S_p = pi R^2 [m]
    drag_coefficient: Positive = 0.75  #: C_D0 on the nominal area (Knacke: 0.60-0.85)
    #: apparent mass k_a rho (4/3) pi R^3; 0 keeps the paper's bare point mass
    added_mass_coefficient: NonNegative = 0.0


class Tether(_Strict):
    """A lumped-mass viscoelastic line (paper Sec. II.A-B; MODEL.md sec. 4)."""

    type: Literal["tether"]
    name: str
    length: Positive  #: unstretched length [m]
    segments: Annotated[int, Field(ge=1, le=2000)] = 10
    linear_density: Positive  #: [kg/m]
    axial_stiffness: Positive  #: EA [N]
    #: damping ratio per segment (c = 2 zeta sqrt(k m)); ignored if `damping` is given
    damping_ratio: NonNegative = 0.02
    damping: NonNegative | None = None  #: strain-rate coefficient C [N s]
    diameter: NonNegative = 0.0  #: for cross-flow drag [m]; 0 turns drag off
    drag_coefficient: NonNegative = 1.2  #: cylinder C_D (MODEL.md sec. 4)


BODY_TYPES = (PointMass, Balloon, Parachute, Anchor)

TrainItem = Annotated[
    PointMass | Balloon | Parachute | Anchor | Tether, Field(discriminator="type")
]


class Initial(_Strict):
    """Initial state: the train straight, links at their unstretched length (zero tension)."""

    altitude: float  #: altitude of the bottom body [m]
    #: "terminal": every body descends at the train's terminal velocity; or [vx, vy, vz]
    velocity: Literal["terminal"] | Vector3 = "terminal"
    tilt_deg: float = 0.0  #: tilt of the train from the vertical in the x-z plane [deg]


class Release(_Strict):
    """The balloon-parachute cut rule (paper Sec. V.A; MODEL.md sec. 7)."""

    link: str  #: name of the link that is cut (cut at its lower end)
    balloon: str = "balloon"
    parachute: str = "parachute"
    on_altitude: bool = True  #: cut when the balloon's altitude reaches the parachute's
    on_slack: bool = True  #: cut when that link's tension turns negative after loading
    arm_tension: Positive = 1.0  #: tension that marks the link as loaded [N]


class Solver(_Strict):
    """Integration settings (CVODE BDF through scikit-sundae)."""

    t_end: Positive  #: [s]
    output_rate: Positive = 50.0  #: samples per second [Hz]
    rtol: Annotated[float, Field(gt=0.0, lt=1.0)] = 1e-6
    atol_position: Positive = 1e-6  #: [m]
    atol_velocity: Positive = 1e-6  #: [m/s]
    max_step: NonNegative = 0.0  #: [s]; 0 = unbounded
    max_steps: Annotated[int, Field(ge=100)] = 50_000_000  #: whole run (a runaway guard)


class Scenario(_Strict):
    """A whole simulation set-up."""

    name: str
    description: str = ""
    environment: Literal["earth"] = "earth"
    train: list[TrainItem]
    initial: Initial
    release: Release | None = None
    solver: Solver
    ground_altitude: float = 0.0  #: the run stops when the lowest body reaches it [m]

    @model_validator(mode="after")
    def _chain(self) -> "Scenario":
        items = self.train
        if len(items) < 1 or len(items) % 2 == 0:
            raise ValueError(
                f"train: has {len(items)} items; it must alternate body, link, ..., body"
            )
        for i, item in enumerate(items):
            is_link = isinstance(item, Tether)
            if is_link != (i % 2 == 1):
                want = "a link" if i % 2 else "a body"
                raise ValueError(f"train[{i}].type = {item.type!r}: must be {want}")
        names = [it.name for it in items]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"train: names must be unique, repeated: {sorted(dup)}")
        if self.release is not None:
            kinds = {it.name: it for it in items}
            wanted = {"link": (Tether,), "balloon": BODY_TYPES, "parachute": BODY_TYPES}
            for field, types in wanted.items():
                value = getattr(self.release, field)
                if value not in names:
                    raise ValueError(f"release.{field} = {value!r}: names no item of train")
                if not isinstance(kinds[value], types):
                    what = "tether" if field == "link" else "body"
                    raise ValueError(f"release.{field} = {value!r}: must name a {what}")
        if sum(isinstance(it, Balloon) for it in items) > 1:
            raise ValueError("train: at most one balloon is supported")
        return self
