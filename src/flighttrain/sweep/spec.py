"""The sweep file (TOML): a base scenario, the parameters to vary and the metrics to keep.

docs/sweep.md describes every field with an example. Validation errors are one line
naming the parameter (its dotted path) and the offending value.
"""

import math
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, Field, ValidationError, model_validator

from flighttrain.checks import read_text
from flighttrain.errors import ScenarioError, did_you_mean
from flighttrain.scenario.load import parse_toml
from flighttrain.scenario.messages import one_line
from flighttrain.scenario.types import STRICT, fixed_items

_PRESETS = "flighttrain.sweep.presets"

#: most cases one sweep may expand to: each is validated and held in memory before the
#: first runs (about 1 ms and 10 kB each); split a bigger study into several sweeps
MAX_CASES = 100_000

Positive = Annotated[float, Field(gt=0.0)]
#: [start, stop, num]; start and stop stay integers if given as integers
RangeSpec = Annotated[
    tuple[int | float, int | float, Annotated[int, Field(le=MAX_CASES)]],
    fixed_items(3, "3 items [start, stop, num]"),
]
#: user metric names become Parquet columns: a plain identifier
MetricName = Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")]


class SweepError(ScenarioError):
    """A sweep file or sweep directory that cannot be used (one line; the CLI exits 2)."""


class _Strict(BaseModel):
    model_config = STRICT


class GridParameter(_Strict):
    """One swept parameter: explicit `values`, or `range` / `log_range` = [start, stop,
    num] (num points, both ends included; `log_range` evenly spaced in log)."""

    path: str
    values: list[Any] | None = None
    range: RangeSpec | None = None
    log_range: RangeSpec | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> "GridParameter":
        given = [k for k in ("values", "range", "log_range") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of values, range, log_range (got {given})")
        if self.values is not None and not self.values:
            raise ValueError("values = []: a grid needs at least one value")
        spec = self.range or self.log_range
        if spec is not None:
            start, stop, num = spec
            if num < 1:
                raise ValueError(f"{given[0]} = {list(spec)}: needs num >= 1 (no values)")
            if not (math.isfinite(start) and math.isfinite(stop)):
                raise ValueError(f"{given[0]} = {list(spec)}: start and stop must be finite")
            if self.log_range is not None and (start <= 0.0 or stop <= 0.0):
                raise ValueError(f"log_range = {list(spec)}: start and stop must be positive")
        return self

    def levels(self) -> list[Any]:
        """The values this parameter takes, in order."""
        if self.values is not None:
            return list(self.values)
        if self.range is not None:
            start, stop, num = self.range
            n = max(num - 1, 1)
            if isinstance(start, int) and isinstance(stop, int) and (stop - start) % n == 0:
                return [start + (stop - start) // n * k for k in range(num)]  # an int field's
            return [start + (stop - start) * k / n for k in range(num)]
        assert self.log_range is not None
        start, stop, num = self.log_range
        ratio = stop / start
        return [start * ratio ** (k / max(num - 1, 1)) for k in range(num)]


class Dispersion(_Strict):
    """A Monte Carlo dispersion of one parameter.

    normal: mean + sigma N(0, 1); uniform: on [low, high]; truncated_normal: the normal
    restricted to [low, high] (either bound may be left out). `mean` defaults to the base
    scenario's value at `path`."""

    path: str
    distribution: Literal["normal", "uniform", "truncated_normal"]
    mean: float | None = None
    sigma: Positive | None = None
    low: float | None = None
    high: float | None = None

    @model_validator(mode="after")
    def _parameters(self) -> "Dispersion":
        d = self.distribution
        if d in ("normal", "truncated_normal") and self.sigma is None:
            raise ValueError(f"{d} needs sigma")
        if d == "uniform" and (self.low is None or self.high is None):
            raise ValueError("uniform needs low and high")
        if d == "truncated_normal" and self.low is None and self.high is None:
            raise ValueError("truncated_normal needs low, high or both")
        if d == "normal" and (self.low is not None or self.high is not None):
            raise ValueError("normal takes no low/high; use truncated_normal")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"low = {self.low}: must be below high = {self.high}")
        return self


class ExtraMetric(_Strict):
    """A metric named by the user: `reduction` of output `variable`, after `select`
    (dimension -> index (int) or coordinate label (str))."""

    name: MetricName
    variable: str
    reduction: Literal["max", "min", "mean", "rms", "final", "time_of_max"]
    select: dict[str, int | str] = {}


class MetricOptions(_Strict):
    """What the metrics compare against."""

    #: breaking strength per link name [N]: margin = strength - peak tension
    strength: dict[str, Positive] = {}
    #: slack-snap: peak tension after a slack episode above this multiple of the link's
    #: median tension
    snap_ratio: Annotated[float, Field(gt=1.0)] = 2.0
    extra: list[ExtraMetric] = []


class SweepSpec(_Strict):
    """A whole sweep file."""

    name: str
    description: str = ""
    base: str  #: preset name or scenario file (relative to the sweep file)
    seed: Annotated[int, Field(ge=0)] = 0  #: master seed
    combine: Literal["factorial", "zip"] = "factorial"
    #: Monte Carlo cases per grid point
    samples: Annotated[int, Field(ge=1, le=MAX_CASES)] = 1
    #: "per-case": turbulence and estimator seeds derived from each case's seed;
    #: "base": as in the base scenario (the same realisation in every case)
    scenario_seeds: Literal["per-case", "base"] = "per-case"
    set: dict[str, Any] = {}  #: fixed overrides, dotted path -> value
    grid: list[GridParameter] = []
    dispersion: list[Dispersion] = []
    metrics: MetricOptions = MetricOptions()

    @model_validator(mode="after")
    def _distinct(self) -> "SweepSpec":
        paths = [g.path for g in self.grid] + [d.path for d in self.dispersion]
        dup = sorted({p for p in paths if paths.count(p) > 1})
        if dup:
            raise ValueError(f"parameter {dup[0]!r}: varied twice (grid or dispersion)")
        if self.combine == "zip" and self.grid:
            sizes = {g.path: len(g.levels()) for g in self.grid}
            if len(set(sizes.values())) > 1:
                raise ValueError(f"combine = 'zip' needs grids of one length, got {sizes}")
        names = [m.name for m in self.metrics.extra]
        if len(set(names)) != len(names):
            raise ValueError(f"metrics.extra: names must be unique, got {names}")
        if self.n_cases > MAX_CASES:
            raise ValueError(
                f"samples = {self.samples} on {self.n_cases // self.samples} grid points make "
                f"{self.n_cases} cases; a sweep has at most {MAX_CASES} (split the study)"
            )
        return self

    @property
    def n_cases(self) -> int:
        """How many cases the sweep expands to (grid points times samples)."""
        sizes = [len(g.levels()) for g in self.grid]
        if not sizes:
            points = 1
        elif self.combine == "zip":
            points = sizes[0]
        else:
            points = math.prod(sizes)
        return points * self.samples

    @property
    def parameters(self) -> list[str]:
        """The varied paths, grid first, in file order."""
        return [g.path for g in self.grid] + [d.path for d in self.dispersion]


def _one_line_naming(err: ValidationError, data: dict[str, Any]) -> str:
    """The loader's one-line message, led by the parameter's path when the error sits in
    a grid or dispersion entry."""
    msg = one_line(err, SweepSpec, whole="sweep file")
    loc = err.errors()[0]["loc"]
    if len(loc) >= 2 and loc[0] in ("grid", "dispersion") and isinstance(loc[1], int):
        entries = data.get(str(loc[0]))
        if isinstance(entries, list) and loc[1] < len(entries):
            entry = entries[loc[1]]
            if isinstance(entry, dict) and "path" in entry:
                return f"parameter {entry['path']!r}: {msg}"
    return msg


def parse_sweep(data: dict[str, Any]) -> SweepSpec:
    """Validate a sweep-file mapping; SweepError with one line on failure."""
    try:
        return SweepSpec.model_validate(data)
    except ValidationError as err:
        raise SweepError(f"sweep file: {_one_line_naming(err, data)}") from None


def list_sweep_presets() -> list[str]:
    """Names of the shipped sweep files."""
    files = resources.files(_PRESETS).iterdir()
    return sorted(f.name.removesuffix(".toml") for f in files if f.name.endswith(".toml"))


def read_sweep_text(path_or_preset: str | Path) -> tuple[str, Path | None]:
    """The TOML text of a sweep file or preset, and the folder relative paths start from
    (None for a preset)."""
    p = Path(path_or_preset)
    if p.suffix == ".toml" or p.exists() or p.is_symlink() or len(p.parts) > 1:
        return read_text(p, "sweep file", SweepError), p.parent
    names = list_sweep_presets()
    if str(path_or_preset) not in names:
        raise SweepError(
            f"sweep: {str(path_or_preset)!r} is neither a file nor a sweep preset "
            f"({names}){did_you_mean(str(path_or_preset), names)}"
        )
    return resources.files(_PRESETS).joinpath(f"{path_or_preset}.toml").read_text(), None


def load_sweep_text(text: str, source: str = "sweep file") -> SweepSpec:
    """Parse sweep TOML text."""
    return parse_sweep(parse_toml(text, source, SweepError))
