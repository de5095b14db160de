"""Reductions of a case table: what a metric does across the swept parameters.

Only completed cases enter the statistics; failed and incomplete ones are counted and
marked on the maps. Ranking parameters by effect (docs/sweep.md, "Ranking"):

- a grid parameter by its **main-effect range**: the metric's mean over the cases at
  each of its levels (averaging over every other parameter and sample), largest minus
  smallest; in the metric's unit;
- a dispersed (Monte Carlo) parameter by **|Spearman rho|**, the rank correlation of its
  drawn values with the metric (0: no monotone effect, 1: the metric's order is the
  parameter's).
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.stats import spearmanr

from flighttrain.results.swing import HORIZONTAL_DEG

#: the metrics a report shows, when present in the table (per-link ones by prefix)
HEADLINE = (
    "max_swing_deg",
    "residual_swing_deg",
    "swing_decay_rate_per_s",
    "peak_tension_N.",
    "pointing_error_peak_arcsec",
    "pointing_error_rms_arcsec",
)
#: the percentiles a report gives [%]
PERCENTILES = (5, 25, 50, 75, 95)


def report_metrics(table: pd.DataFrame, extra: list[str]) -> list[str]:
    """Headline and user metrics that have at least one finite value."""
    names = []
    for h in HEADLINE:
        names += [c for c in table.columns if c == h or (h.endswith(".") and c.startswith(h))]
    names += [c for c in extra if c in table.columns]
    return [c for c in names if np.isfinite(pd.to_numeric(table[c], errors="coerce")).any()]


def completed(table: pd.DataFrame) -> pd.DataFrame:
    """The cases whose status is complete."""
    return table[table["status"] == "complete"]


def flagged(table: pd.DataFrame) -> pd.Series:
    """Cases with a failure flag other than the integration failure (that one is the
    status): over strength, slack-snap, recontact, controller saturation; and a swing
    past horizontal (max_swing_deg above 90: the body went over its support)."""
    cols = [c for c in table.columns if c.startswith("flag_") and c != "flag_integration_failure"]
    out = table[cols].any(axis=1) if cols else pd.Series(False, index=table.index)
    if "max_swing_deg" in table:
        out = out | (pd.to_numeric(table["max_swing_deg"], errors="coerce") > HORIZONTAL_DEG)
    return out


def percentiles(table: pd.DataFrame, metric: str) -> dict[int, float]:
    """PERCENTILES of the metric over the completed cases (NaN if none)."""
    v = completed(table)[metric].to_numpy(dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return dict.fromkeys(PERCENTILES, float("nan"))
    return {p: float(np.percentile(v, p)) for p in PERCENTILES}


def level_stats(table: pd.DataFrame, parameter: str, metric: str) -> pd.DataFrame:
    """Per level of a grid parameter: mean, min, max of the metric over its completed
    cases, and how many cases at that level did not complete."""
    ok = completed(table)
    g = ok.groupby(parameter)[metric]
    out = pd.DataFrame({"mean": g.mean(), "min": g.min(), "max": g.max()})
    bad = (table["status"] != "complete").groupby(table[parameter]).sum()
    return out.reindex(sorted(table[parameter].unique())).assign(not_complete=bad)


@dataclass(frozen=True)
class Effect:
    """A parameter's effect on a metric (module docstring)."""

    metric: str
    parameter: str
    measure: str  #: "main-effect range" or "|spearman rho|"
    value: float


def ranking(
    table: pd.DataFrame, metric: str, grid: list[str], dispersion: list[str]
) -> list[Effect]:
    """Parameters by effect on `metric`, largest first: grid ones by main-effect range,
    then dispersed ones by |Spearman rho|."""
    ok = completed(table)
    effects = []
    for p in grid:
        means = ok.groupby(p)[metric].mean().to_numpy(dtype=float)
        means = means[np.isfinite(means)]
        value = float(means.max() - means.min()) if means.size else float("nan")
        effects.append(Effect(metric, p, "main-effect range", value))
    for p in dispersion:
        x, y = ok[p].to_numpy(dtype=float), ok[metric].to_numpy(dtype=float)
        keep = np.isfinite(x) & np.isfinite(y)
        rho = float("nan")
        if keep.sum() >= 3 and np.ptp(y[keep]) > 0.0:
            rho = abs(float(spearmanr(x[keep], y[keep]).statistic))
        effects.append(Effect(metric, p, "|spearman rho|", rho))

    def key(e: Effect) -> tuple[int, float]:
        return (e.measure != "main-effect range", -np.nan_to_num(e.value, nan=-np.inf))

    return sorted(effects, key=key)


@dataclass(frozen=True)
class Map:
    """A metric over two grid parameters: mean over completed cases per cell, and the
    cells where some case did not complete or carried a failure flag."""

    x: NDArray[np.float64]  #: levels of the first parameter
    y: NDArray[np.float64]  #: levels of the second
    z: NDArray[np.float64]  #: (len(y), len(x)) cell means
    failed: NDArray[np.bool_]  #: (len(y), len(x)): a case failed or ended incomplete
    flagged: NDArray[np.bool_]  #: (len(y), len(x)): a case carries a failure flag


def stability_map(table: pd.DataFrame, px: str, py: str, metric: str) -> Map:
    """The Map of `metric` over grid parameters `px` (x) and `py` (y)."""
    xs = np.array(sorted(table[px].unique()), dtype=float)
    ys = np.array(sorted(table[py].unique()), dtype=float)
    ok = completed(table)
    mean = ok.groupby([py, px])[metric].mean()
    bad = (table["status"] != "complete").groupby([table[py], table[px]]).any()
    flag = flagged(table).groupby([table[py], table[px]]).any()
    idx = pd.MultiIndex.from_product([ys, xs])
    shape = (ys.size, xs.size)
    return Map(
        xs,
        ys,
        mean.reindex(idx).to_numpy(dtype=float).reshape(shape),
        bad.reindex(idx, fill_value=False).to_numpy(dtype=bool).reshape(shape),
        flag.reindex(idx, fill_value=False).to_numpy(dtype=bool).reshape(shape),
    )
