"""Metrics of one case, computed from its results dataset (docs/sweep.md, "Metrics").

The swing and peak-tension numbers are those of `flighttrain.results.summary.summarize`;
this module adds what a sweep compares across cases: the swing's decay rate, minimum
tension, margin to strength, slack events, slack time and snap loads, event times,
pointing error RMS, and the failure flags (whipping among them). Column names carry the
unit; per-link columns end in `.LINK` (the link's name in the train).
"""

from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flighttrain.results.summary import Summary, summarize
from flighttrain.sweep.spec import ExtraMetric, MetricOptions
from flighttrain.sweep.stability import stability_metrics

#: peaks of the swing angle below this are numerical rest, not an oscillation [deg]
SWING_PEAK_FLOOR_DEG = 1e-3
#: fewest swing peaks a decay rate is fitted to
MIN_PEAKS = 3

#: the failure flags every case carries (False unless the failure happened)
FLAGS = (
    "flag_over_strength",
    "flag_slack_snap",
    "flag_whipping",
    "flag_recontact",
    "flag_past_horizontal",
    "flag_inside_envelope",
    "flag_controller_saturation",
    "flag_integration_failure",
)

#: the events that cut the balloon-parachute link (flighttrain.sim.events)
RELEASE_EVENTS = ("release_slack", "release_altitude")
#: a snap load is the largest tension within this time of a slack link turning taut
#: again [s]: several axial periods of the presets' tethers (2 pi sqrt(m L / EA) = 0.24 s
#: for a 5-kg gondola on 20 m of 66-kN cord), far below a pendulum period (9 s)
SNAP_WINDOW_S = 0.5
#: whipping: some link slack for longer than this in all after the inflation ends [s]
#: (docs/sweep.md: a taut pendulum is never slack; a whipping one is for tens of seconds)
WHIP_SLACK_S = 1.0

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]


class MetricError(ValueError):
    """A user metric that cannot be computed from the dataset (one line)."""


def swing_decay_rate(t: Array, swing: Array) -> float:
    """Exponential decay rate of the swing [1/s]: minus the least-squares slope of
    ln(peak) over the local maxima of the swing angle from the largest one on (over all
    of them if fewer than MIN_PEAKS follow it: a swing growing to the end). Positive:
    the swing dies out; negative: it grows (an oscillatory instability). NaN with
    fewer than MIN_PEAKS peaks above SWING_PEAK_FLOOR_DEG."""
    ok = np.isfinite(swing)
    t, s = t[ok], swing[ok]
    if s.size < 3:
        return float("nan")
    inner = (s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])
    peaks = np.flatnonzero(inner) + 1
    peaks = peaks[s[peaks] > SWING_PEAK_FLOOR_DEG]
    if peaks.size >= MIN_PEAKS:
        after = peaks[peaks >= peaks[int(np.argmax(s[peaks]))]]
        # a swing that grows to the end has its largest peak last: fit all the peaks
        peaks = after if after.size >= MIN_PEAKS else peaks
    if peaks.size < MIN_PEAKS:
        return float("nan")
    slope = np.polyfit(t[peaks], np.log(s[peaks]), 1)[0]
    return float(-slope)


def _link_groups(ds: xr.Dataset) -> dict[str, list[int]]:
    names = [str(n) for n in ds.link_name.values]
    groups: dict[str, list[int]] = {}
    for j, n in enumerate(names):
        groups.setdefault(n.split("[")[0], []).append(j)
    return groups


def slack_mask(tension: Array, active: Array) -> Mask:
    """Samples where a link (its segments' tensions (time, seg)) is slack: some active
    segment at zero tension, counted from the first sample it is fully taut on (a link
    still unloaded at the start is not slack; a cut one, inactive, is neither)."""
    on = active.astype(bool)
    live = on.any(axis=1)
    slack = live & np.any(on & (tension <= 0.0), axis=1)
    seen_taut = np.maximum.accumulate(live & ~slack)
    return np.asarray(slack & seen_taut)


def slack_episodes(tension: Array, active: Array) -> tuple[int, int | None]:
    """Slack episodes of one link (its segments' tensions (time, seg)): the number of
    samples where it turns slack (some active segment at zero tension) after having
    been fully taut, and the sample of the first."""
    slack = slack_mask(tension, active)
    starts = np.flatnonzero(slack[1:] & ~slack[:-1]) + 1
    return int(starts.size), (int(starts[0]) if starts.size else None)


def slack_time(t: Array, slack: Mask, after: float = -np.inf) -> float:
    """Time [s] a link is slack: each slack sample counts for the interval to the next
    sample, over the intervals that start at or after `after`."""
    dt = np.diff(t)
    return float(dt[slack[:-1] & (t[:-1] >= after)].sum())


def snap_tension(t: Array, tension: Array, slack: Mask, window: float = SNAP_WINDOW_S) -> float:
    """The largest tension [N] (`tension` per sample, the link's largest segment) within
    `window` seconds of a slack link turning taut again, over every episode; NaN if it
    never turns taut after a slack one."""
    ends = np.flatnonzero(slack[:-1] & ~slack[1:]) + 1
    peak = float("nan")
    for k in ends:
        stop = np.searchsorted(t, t[k] + window, side="right")
        v = float(np.nanmax(tension[k:stop]))
        peak = v if np.isnan(peak) or v > peak else peak
    return peak


def inflation_end(scenario: dict[str, Any]) -> float:
    """When the balloon's inflation table ends [s] (its last time, counted from the run's
    start); 0 without a balloon."""
    ends = [float(it["inflation"]["times"][-1]) for it in scenario.get("train", [])
            if it.get("type") == "balloon"]  # fmt: skip
    return max(ends, default=0.0)


def _link_metrics(
    ds: xr.Dataset, s: Summary, options: MetricOptions, scenario: dict[str, Any]
) -> dict[str, Any]:
    out: dict[str, Any] = {}
    t = ds.time.values
    tension = ds.link_tension.values
    active = ds.link_active.values
    late = inflation_end(scenario)
    over = snap = whip = False
    for name, idx in _link_groups(ds).items():
        ten, act = tension[:, idx], active[:, idx]
        worst = np.where(act.astype(bool), ten, np.nan)
        live = np.isfinite(worst).any(axis=1)
        peak = s.peak_tension[name][0]
        out[f"peak_tension_N.{name}"] = peak
        out[f"min_tension_N.{name}"] = float(np.nanmin(worst[live])) if live.any() else np.nan
        if name in options.strength:
            margin = options.strength[name] - peak
            out[f"margin_N.{name}"] = margin
            over |= margin < 0.0
        count, first = slack_episodes(ten, act)
        out[f"slack_events.{name}"] = count
        slack = slack_mask(ten, act)
        out[f"slack_time_s.{name}"] = slack_time(t, slack)
        late_slack = out[f"slack_time_after_inflation_s.{name}"] = slack_time(t, slack, late)
        whip |= late_slack > WHIP_SLACK_S
        largest = np.nanmax(np.where(act.astype(bool), ten, -np.inf), axis=1)
        out[f"snap_tension_N.{name}"] = snap_tension(t, largest, slack)
        ratio = float("nan")
        if first is not None:
            typical = float(np.nanmedian(np.nanmax(worst[live], axis=1)))
            after = float(np.nanmax(worst[first:]))
            ratio = after / typical if typical > 0.0 else float("inf")
            snap |= ratio > options.snap_ratio
        out[f"snap_ratio.{name}"] = ratio
    out["flag_over_strength"] = bool(over)
    out["flag_slack_snap"] = bool(snap)
    out["flag_whipping"] = bool(whip)
    return out


def _recontact(ds: xr.Dataset, scenario: dict[str, Any]) -> dict[str, Any]:
    """Closest approach of the parachute to the balloon's envelope after the release:
    the distance between them less the balloon radius [m], the parachute being the
    point mass the model makes it. Negative: it came inside the envelope (recontact;
    without contact forces the bodies pass through each other, with them it is the
    penetration of the contact plus the parachute's radius)."""
    release = scenario.get("release")
    out: dict[str, Any] = {"min_clearance_balloon_parachute_m": float("nan")}
    events = zip(ds.event_name.values, ds.event_time.values, strict=True)
    cut = [float(tv) for n, tv in events if str(n) in RELEASE_EVENTS]
    nodes = [str(n) for n in ds.node_name.values]
    if release is None or not cut or release["parachute"] not in nodes:
        return out
    late = ds.time.values >= cut[0]
    if not late.any():
        return out
    x = ds.node_position.values[late]
    gap = np.linalg.norm(
        x[:, nodes.index(release["parachute"])] - x[:, nodes.index(release["balloon"])], axis=-1
    )
    clearance = gap - ds.balloon_radius.values[late]
    out["min_clearance_balloon_parachute_m"] = float(np.nanmin(clearance))
    return out


def _contact(ds: xr.Dataset) -> dict[str, Any]:
    """The largest contact force on the ground and between balloon and parachute [N]
    (results/contact.py; NaN without contact forces or without such a contact)."""
    out = {
        "peak_ground_contact_force_N": float("nan"),
        "peak_balloon_contact_force_N": float("nan"),
    }
    if "contact_peak_force" not in ds:
        return out
    peak = ds.contact_peak_force.values
    for kind, key in (("ground", "peak_ground_contact_force_N"),
                      ("balloon_parachute", "peak_balloon_contact_force_N")):  # fmt: skip
        sel = (ds.contact_kind.values == kind) & np.isfinite(peak)
        if sel.any():
            out[key] = float(peak[sel].max())
    return out


def _gimbal_limited(ds: xr.Dataset) -> bool:
    """Some gimbal torque was held at its limit: commanded beyond what was applied."""
    if "gimbal_torque_commanded" not in ds:
        return False
    cmd = np.abs(ds.gimbal_torque_commanded.values)
    app = np.abs(ds.gimbal_torque.values)
    return bool(np.any(cmd > app * (1 + 1e-9) + 1e-12))


def _pointing(ds: xr.Dataset, s: Summary) -> dict[str, Any]:
    if s.pointing is None:
        return {
            "pointing_error_peak_arcsec": float("nan"),
            "pointing_error_rms_arcsec": float("nan"),
            "pointing_error_post_gust_arcsec": float("nan"),
            "wheel_limited_fraction": float("nan"),
        }
    err = ds.pointing_error_arcsec.values
    return {
        "pointing_error_peak_arcsec": s.pointing["peak_error_arcsec"],
        "pointing_error_rms_arcsec": float(np.sqrt(np.nanmean(err**2))),
        "pointing_error_post_gust_arcsec": s.pointing["post_gust_error_arcsec"],
        "wheel_limited_fraction": s.pointing["wheel_limited_fraction"],
    }


def _select(da: xr.DataArray, dim: str, key: int | str, name: str) -> xr.DataArray:
    """`da` at index `key` along `dim`, or at label `key` of a coordinate along `dim`
    (its index, or a label coordinate such as `link_name` on `link`)."""
    if isinstance(key, int):
        if not -da.sizes[dim] <= key < da.sizes[dim]:
            raise MetricError(f"metric {name!r}: {dim} index {key} is out of range")
        return da.isel({dim: key})
    for coord in da.coords.values():
        labels = [str(v) for v in coord.values] if coord.dims == (dim,) else []
        if key in labels:
            return da.isel({dim: labels.index(key)})
    raise MetricError(f"metric {name!r}: {dim} = {key!r} is not in the results")


def extra_metric(ds: xr.Dataset, m: ExtraMetric) -> float:
    """A user metric: `m.reduction` of `m.variable` after `m.select`; MetricError if the
    variable, a dimension or a label is not in the dataset."""
    if m.variable not in ds.data_vars:
        raise MetricError(f"metric {m.name!r}: no variable {m.variable!r} in the results")
    da = ds[m.variable]
    for dim, key in m.select.items():
        if dim not in da.dims:
            raise MetricError(f"metric {m.name!r}: {m.variable} has no dimension {dim!r}")
        da = _select(da, dim, key, m.name)
    if m.reduction in ("final", "time_of_max") and "time" not in da.dims:
        raise MetricError(f"metric {m.name!r}: {m.reduction} needs a variable over time")
    v = da.values.astype(float)
    if m.reduction == "max":
        return float(np.nanmax(v))
    if m.reduction == "min":
        return float(np.nanmin(v))
    if m.reduction == "mean":
        return float(np.nanmean(v))
    if m.reduction == "rms":
        return float(np.sqrt(np.nanmean(v**2)))
    over_time = da.transpose("time", ...).values.reshape(da.sizes["time"], -1)
    if m.reduction == "final":
        if over_time.shape[1] != 1:
            raise MetricError(f"metric {m.name!r}: final needs select down to one series")
        return float(over_time[-1, 0])
    peak = np.nanmax(over_time, axis=1)
    return float(ds.time.values[int(np.nanargmax(peak))])


def case_metrics(
    ds: xr.Dataset, scenario: dict[str, Any], options: MetricOptions
) -> dict[str, Any]:
    """Every metric of one run (module docstring); keys are Parquet column names."""
    s = summarize(ds)
    out: dict[str, Any] = {
        "max_swing_deg": s.max_swing_deg,
        "residual_swing_deg": s.residual_swing_deg,
        "swing_decay_rate_per_s": swing_decay_rate(ds.time.values, ds.swing_angle_deg.values),
        "t_final_s": float(ds.time.values[-1]),
    }
    out.update(_link_metrics(ds, s, options, scenario))
    for name, tv in s.events:
        out.setdefault(f"event_time_s.{name}", tv)
    out.update(_pointing(ds, s))
    out.update(_recontact(ds, scenario))
    out.update(_contact(ds))
    # the model's own located event (sim.driver: the released parachute within balloon
    # radius + parachute radius of the balloon, or, with contact forces, its located
    # impact on the balloon), not the sampled clearance above
    out["flag_recontact"] = bool(np.any(ds.event_name.values == "recontact"))
    out["flag_past_horizontal"] = bool(s.past_horizontal)
    # a payload inside the balloon's envelope (results.dataset: envelope_clearance_m)
    out["flag_inside_envelope"] = bool(s.inside_envelope)
    out["flag_controller_saturation"] = bool(
        out["wheel_limited_fraction"] > 0.0 or _gimbal_limited(ds)
    )
    out["flag_integration_failure"] = s.status != "complete"
    stability = stability_metrics(scenario)  # from the eigenvalues (sweep.stability)
    out.update({k: v for k, v in stability.items() if k != "stability_message"})
    for m in options.extra:
        out[m.name] = extra_metric(ds, m)
    return out
