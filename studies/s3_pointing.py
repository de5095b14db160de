"""S3 study: pointing under a gust (paper Sec. V.B, Figs. 9-10), in the full model and in
the paper's.

Run: `.venv/bin/python studies/s3_pointing.py` (a few minutes). Writes
studies/results/s3_pointing.json and docs/figures/s3-fig9.png, s3-fig9-paper.png,
s3-models.png, s3-fig10a.png, s3-fig10b.png; docs/validation.md quotes the numbers.

- Fig. 9: the `pointing-gust` preset (full model: a finite balloon carried by the air, a
  20 m/s 1-cos gust over 2 s, 5-m tether, gyro + star tracker) and `pointing-gust-paper`
  (the paper's model: point balloon, drag alone, a step gust, ideal sensing).
- The side-by-side: the `pointing-gust` flight with one modelling choice changed at a
  time, from the paper's model to the full one.
- Fig. 10a: `pointing-tether-length` (10 m/s, 100 m) against the same with 5 m.
- Fig. 10b: `pointing-gust-speed` (100 m) with gusts of 1, 2, 5 and 10 m/s.
Figs. 10a-b run in both models; the figures show the full one.
"""

import json
import time
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

import flighttrain
from flighttrain.plots.pointing import inertial_angle_compare, model_compare, pointing_histories
from flighttrain.results.summary import summarize
from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario, Tether

HERE = Path(__file__).parent
FIGS = HERE.parent / "docs" / "figures"
GUSTS = [1.0, 2.0, 5.0, 10.0]
#: (label, balloon body, air's acceleration on, gust shape): the paper's model first,
#: then one change at a time; the fourth is the `pointing-gust` preset
MODELS = [
    ("paper: point, drag alone, step gust", "point", False, "rectangular"),
    ("finite balloon, drag alone, step gust", "sphere", False, "rectangular"),
    ("finite balloon, air's acceleration, step gust", "sphere", True, "rectangular"),
    ("full model (the preset): 1-cos gust", "sphere", True, "one-minus-cosine"),
    ("point balloon, air's acceleration, 1-cos gust", "point", True, "one-minus-cosine"),
]


def variant(base: Scenario, *, length: float | None = None, speed: float | None = None) -> Scenario:
    """`base` with another tether length [m] and/or gust speed [m/s]."""
    train = [
        it.model_copy(update={"length": length}) if isinstance(it, Tether) and length else it
        for it in base.train
    ]
    wind = base.wind
    if speed is not None:
        wind = wind.model_copy(
            update={"gusts": [g.model_copy(update={"speed": speed}) for g in wind.gusts]}
        )
    tag = f"{base.name}-L{length or 'base'}-U{speed or 'base'}"
    return base.model_copy(update={"train": train, "wind": wind, "name": tag})


def model(base: Scenario, body: str, fluid: bool, shape: str) -> Scenario:
    """`base` with the balloon `body`, the air's acceleration on or off, and every gust of
    `shape` (same peak speed, start and duration)."""
    train = [
        it.model_copy(update={"body": body}) if it.type == "balloon" else it for it in base.train
    ]
    gusts = [g.model_copy(update={"shape": shape}) for g in base.wind.gusts]
    wind = base.wind.model_copy(update={"fluid_acceleration": fluid, "gusts": gusts})
    tag = f"{base.name}-{body}-{'air' if fluid else 'drag'}-{shape}"
    return base.model_copy(update={"train": train, "wind": wind, "name": tag})


def paper(base: Scenario) -> Scenario:
    """The paper's model of `base` (the first of MODELS)."""
    return model(base, *MODELS[0][1:])


def swing_decay_time(ds: xr.Dataset, fraction: float = 0.5) -> float:
    """Time after the gust at which the swing envelope (running max of |swing| over one
    pendulum period) last exceeds `fraction` of its peak [s]; inf if it never decays."""
    t = ds.time.values
    swing = np.abs(ds.swing_angle_xz_deg.values - ds.swing_angle_xz_deg.values[0])
    peak = swing.max()
    above = np.flatnonzero(swing > fraction * peak)
    return float(t[above[-1]] - float(ds.attrs.get("disturbance_end_s", 0.0)))


def row(ds: xr.Dataset, cpu_s: float) -> dict[str, Any]:
    """The numbers the docs quote for one run."""
    s = summarize(ds)
    assert s.pointing is not None
    tension = ds.link_tension.isel(link=0).values
    u = ds.node_velocity.sel(node="balloon").isel(axis=0).values
    out = {
        "status": s.status,
        "max_swing_deg": s.max_swing_deg,
        "residual_swing_deg": s.residual_swing_deg,
        "swing_half_decay_s": swing_decay_time(ds),
        "camera_angle_range_deg": float(np.ptp(ds.camera_inertial_angle_deg.values)),
        **s.pointing,
        "first_link_min_tension_N": float(tension.min()),
        "inside_envelope": s.inside_envelope,
        "balloon_peak_speed_x_m_s": float(u.max()),
        "wind_peak_x_m_s": float(ds.wind_balloon.isel(axis=0).values.max()),
        "steps": s.steps,
        "wall_time_s": s.wall_time_s,
        "cpu_time_s": cpu_s,
    }
    if "balloon_tilt_deg" in ds:
        out["balloon_max_tilt_deg"] = float(ds.balloon_tilt_deg.max())
    return out


def run(scenario: Scenario | str) -> tuple[xr.Dataset, float]:
    """The run and its CPU time [s] (this process)."""
    t0 = time.process_time()
    ds = flighttrain.simulate(scenario)
    return ds, time.process_time() - t0


def main() -> None:
    """Run the S3 cases, save figures and the JSON of their numbers."""
    FIGS.mkdir(parents=True, exist_ok=True)
    out: dict[str, Any] = {}
    run("pointing-gust-paper")  # compiles the kernels, so that the CPU times compare
    for name, fig in [
        ("pointing-gust", "s3-fig9.png"),
        ("pointing-gust-paper", "s3-fig9-paper.png"),
    ]:
        ds, cpu = run(name)
        pointing_histories(ds, FIGS / fig)
        out[f"fig9_{name}"] = row(ds, cpu)

    base = load_scenario("pointing-gust")
    side: list[tuple[str, xr.Dataset]] = []
    out["models"] = {}
    for label, body, fluid, shape in MODELS:
        ds, cpu = run(model(base, body, fluid, shape))
        side.append((label, ds))
        out["models"][label] = row(ds, cpu)
    model_compare(side[:4], FIGS / "s3-models.png", "pointing-gust, one model change at a time")

    long = load_scenario("pointing-tether-length")
    gust = load_scenario("pointing-gust-speed")
    for tag, how in [("", lambda s: s), ("_paper", paper)]:
        runs10a = [("5-m tether", run(how(variant(long, length=5.0))))]
        runs10a.append(("100-m tether", run(how(long))))
        runs10b = [(f"{u:g} m/s", run(how(variant(gust, speed=u)))) for u in GUSTS]
        out[f"fig10a{tag}"] = {label: row(*r) for label, r in runs10a}
        out[f"fig10b{tag}"] = {label: row(*r) for label, r in runs10b}
        if not tag:
            title = "10 m/s 1-cos gust over 2 s (paper Fig. 10a), full model"
            inertial_angle_compare([(k, r[0]) for k, r in runs10a], FIGS / "s3-fig10a.png", title)
            title = "100-m tether (paper Fig. 10b), full model"
            inertial_angle_compare([(k, r[0]) for k, r in runs10b], FIGS / "s3-fig10b.png", title)
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "s3_pointing.json").write_text(json.dumps(out, indent=2))
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
