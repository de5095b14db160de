"""The results dataset: the public names users' scripts read (see docs/results.md)."""

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr
from numpy.typing import NDArray
from xarray.indexes import PandasIndex

from flighttrain import __version__
from flighttrain.model import layout as lay
from flighttrain.model import parachute as chute
from flighttrain.model.build import Model
from flighttrain.results import diagnostics as diag
from flighttrain.results.contact import contact_law, contact_series, kinds, reported
from flighttrain.results.deployment import deployment_checks
from flighttrain.results.pointing import gondola_series
from flighttrain.results.resolution import held_tolerances, pointing_floor_arcsec
from flighttrain.results.ripstitch import ripstitch_links, ripstitch_series
from flighttrain.results.swing import dataset_suspensions, headline, swing_series
from flighttrain.scenario.load import scenario_to_toml
from flighttrain.sim.arkode import TABLES as ARKODE_TABLES
from flighttrain.sim.driver import Run


def _variable(dims: tuple[str, ...], data: NDArray[Any], attrs: dict[str, str]) -> xr.Variable:
    """An xarray Variable of a NumPy array, built without importing dask.array.

    xarray's normal path (`as_compatible_data`) asks whether the data is a dask array
    and, with dask installed, imports dask.array to find out: about 0.2-0.3 s of a
    fresh process's first run, for a run that has no dask array. For a plain ndarray
    whose dtype that path would not convert (object and datetime kinds) it returns the
    array unchanged, so `fastpath=True` builds the same Variable without the question.
    """
    arr = np.asarray(data)
    fast = type(arr) is np.ndarray and arr.dtype.kind not in "OMm"
    return xr.Variable(dims, arr, attrs=attrs, fastpath=fast)


def _var(dims: tuple[str, ...], data: NDArray[Any], units: str, long_name: str) -> xr.Variable:
    return _variable(dims, data, {"units": units, "long_name": long_name})


def _dimension(
    dim: str, values: NDArray[Any], attrs: dict[str, str]
) -> tuple[xr.Variable, PandasIndex]:
    """The dimension coordinate `dim` and its index, as xarray makes them by default but
    from a pandas Index: cast from an ndarray, the index passes a dask check that
    imports dask (0.1 s of a fresh process)."""
    index = PandasIndex(pd.Index(values), dim, coord_dtype=values.dtype)
    return index.create_variables({dim: _variable((dim,), values, attrs)})[dim], index


def _labels(dim: str, labels: list[str]) -> xr.Coordinates:
    """A dimension coordinate of string labels, to add with `ds.coords.update`."""
    var, index = _dimension(dim, np.array(labels, dtype=str), {})
    return xr.Coordinates({dim: var}, indexes={dim: index})


#: CF time units (a reference time is required): the run starts at this date. The model
#: has no calendar; the date is a convention, and `load_result` reads times back as
#: seconds from the start of the run
TIME_UNITS = "seconds since 2000-01-01 00:00:00"
_TIME_ATTRS = {
    "units": TIME_UNITS,
    "standard_name": "time",
    "axis": "T",
    "long_name": "time from the start of the run",
}


def load_result(path: str | Path) -> xr.Dataset:
    """A saved result.nc with `time` in seconds from the start of the run, as
    `flighttrain.simulate` returns it (xarray alone would decode it to dates from the
    2000-01-01 reference)."""
    return xr.load_dataset(path, decode_times=False)


def node_kinds(model: Model) -> list[str]:
    """Per node, bottom to top: the body's type (`point_mass`, `balloon`, ...), or
    `tether` for a link's interior node."""
    kinds = ["tether"] * model.n_nodes
    for item in model.scenario.train:
        if item.name in model.item_nodes and item.type not in ("tether", "ripstitch"):
            kinds[model.node_index(item.name)] = item.type
    return kinds


def integrator_settings(model: Model) -> str:
    """The integrator and the settings this run used, in words (the `integrator` attribute)."""
    s = model.scenario.solver
    step = f"max step {s.max_step:g} s" if s.max_step > 0.0 else "no max step"
    if s.method == "bdf":
        method = f"SUNDIALS CVODE BDF, max order {s.max_order}"
    elif s.method == "radau5":  # a released part's own system is BDF (sim/detached.py)
        method = "Radau IIA order 5 (flighttrain's, after Hairer and Wanner's RADAU5)"
    else:
        method = f"SUNDIALS ARKODE {ARKODE_TABLES[s.method]}"
    return (
        f"{method}, band linear solver, analytic Jacobian; rtol {s.rtol:g}, "
        f"atol {s.atol_position:g} m (positions), "
        f"{s.atol_velocity:g} m s-1 (velocities), {s.atol_angle:g} rad (gondola and "
        f"parachute angles and rates); {step}; restart at jumps "
        f"{'on' if s.restart_at_jumps else 'off'}; output {s.output_rate:g} Hz"
    )


def build_dataset(model: Model, run: Run) -> xr.Dataset:
    """Assemble the xarray Dataset of a run: states, tensions, angles, events, metadata."""
    t, y = run.t, run.y
    tensions = diag.link_tensions(
        model, y, run.link_active, run.link_state, t=run.t, bal_f=run.bal_f
    )
    names = [e.name for e in run.events]
    time, time_index = _dimension("time", t, dict(_TIME_ATTRS))
    axis, axis_index = _dimension("axis", np.array(["x", "y", "z"]), {"long_name": "axis of N"})
    node_coord, node_index = _dimension(
        "node", np.array(model.node_names, dtype=str), {"long_name": "node, bottom to top"}
    )
    link_coord, link_index = _dimension(
        "link", np.array(model.link_names, dtype=str), {"long_name": "link[segment]"}
    )
    ds = xr.Dataset(
        data_vars={
            "node_position": _var(
                ("time", "node", "axis"),
                model.layout.positions(y),
                "m",
                "node position in N (z up)",
            ),
            "node_velocity": _var(
                ("time", "node", "axis"), model.layout.velocities(y), "m s-1", "node velocity in N"
            ),
            "balloon_radius": _var(
                ("time",), diag.balloon_radius(model, t, y, run.bal_f), "m", "balloon radius"
            ),
            "link_tension": _var(("time", "link"), tensions, "N", "tether segment tension"),
            "link_active": _var(
                ("time", "link"), run.link_active.astype(np.int8), "1", "1 if the link is connected"
            ),
            "link_lower_node": _var(
                ("link",), model.link_i[:, 0].astype(np.int32), "1", "index of the lower end node"
            ),
            "link_upper_node": _var(
                ("link",), model.link_i[:, 1].astype(np.int32), "1", "index of the upper end node"
            ),
            "event_time": _var(
                ("event",), np.array([e.time for e in run.events]), "s", "event time"
            ),
            "event_node_position": _var(
                ("event", "node", "axis"),
                model.layout.positions(np.array([e.y for e in run.events]).reshape(-1, y.shape[1])),
                "m",
                "node positions at each event, located by the root finder",
            ),
            "event_reason": _variable(
                ("event",),
                np.array([e.reason for e in run.events], dtype=str),
                {"long_name": "why"},
            ),
        },
        coords=xr.Coordinates(
            {
                "time": time,
                "node": node_coord,
                "node_name": _label(model.node_names, "node", "node, bottom to top"),
                "node_kind": _label(node_kinds(model), "node", "body type, or tether"),
                "axis": axis,
                "link": link_coord,
                "link_name": _label(model.link_names, "link", "link[segment]"),
                "event_name": _label(names, "event", "event"),
            },
            indexes={
                "time": time_index,
                "axis": axis_index,
                "node": node_index,
                "link": link_index,
            },
        ),
        attrs={
            "title": f"flighttrain run of {model.scenario.name}",
            "flighttrain_version": __version__,
            "scenario_toml": scenario_to_toml(model.scenario),
            "status": "complete" if run.complete else "incomplete",
            "message": run.message,
            "wall_time_s": run.wall_time,
            # the train's solver and the released parts' own (sim.detached), summed
            "steps": run.counters.steps + run.part_counters.steps,
            "rhs_evaluations": run.counters.rhs_evaluations + run.part_counters.rhs_evaluations,
            "jacobian_evaluations": (
                run.counters.jacobian_evaluations + run.part_counters.jacobian_evaluations
            ),
            "steps_released_parts": run.part_counters.steps,
            "released_parts": "; ".join(f"{n} from {t:.6g} s" for n, t, _ in run.detached),
            "integrator": integrator_settings(model),
            "ground_altitude_m": model.scenario.ground_altitude,
            "Conventions": "CF-1.8",
            "history": f"written by flighttrain {__version__}",
            "source": "flighttrain multibody simulation",
        },
    )
    ds.time.encoding["_FillValue"] = None  # CF: no fill value on a coordinate
    if reported(model, run):
        ds.attrs["contact_law"] = contact_law(model)
    add_swing(ds)
    for label, node in _wind_points(model):
        ds[f"wind_{label}"] = _var(
            ("time", "axis"),
            diag.wind_at_node(model, t, y, node),
            "m s-1",
            f"wind velocity at the {label} (N)",
        )
    if model.scenario.timeline:
        _add_timeline(ds, model, run)
    if model.rigid_top:
        _add_parachute(ds, model, run)
    if model.sphere >= 0:
        _add_sphere(ds, model, run)
    if len(model.bal_i):
        _add_envelope_clearance(ds, model)
    if model.rigid:
        _add_gondola(ds, model, run)
    if ripstitch_links(model):
        _add_ripstitch(ds, model, run, tensions)
    if reported(model, run):
        _add_contact(ds, model, run)
    return ds


def _add_contact(ds: xr.Dataset, model: Model, run: Run) -> None:
    """Contact variables (results/contact.py), with units."""
    c = contact_series(model, run)
    ds.coords.update(_labels("contact", model.contact_names))
    ds.coords["contact_kind"] = _label(
        kinds(model), "contact", "ground, balloon_parachute or payload_envelope"
    )
    body = [model.node_names[i] for i in model.con_i[:, lay.CI_NODE]]
    ds.coords["contact_body"] = _label(body, "contact", "the body (node) of the pair")
    dims = ("time", "contact")
    ds["contact_force"] = _var(dims, c.force, "N", "normal contact force (sampled)")
    ds["contact_impulse"] = _var(dims, c.impulse, "N s", "normal impulse from the start")
    ds["contact_dissipated_energy"] = _var(
        dims, c.dissipated, "J", "energy taken out by the normal force's damping and friction"
    )
    ds["contact_impacts"] = _var(
        ("contact",), c.impacts.astype(np.int32), "1", "located contact onsets"
    )
    ds["contact_first_time"] = _var(("contact",), c.first_time, "s", "first onset")
    ds["contact_impact_speed"] = _var(
        ("contact",), c.impact_speed, "m s-1", "largest approach speed at an onset (located)"
    )
    ds["contact_peak_force"] = _var(
        ("contact",), c.peak_force, "N", "largest normal force, at a located peak"
    )
    ds["contact_peak_time"] = _var(("contact",), c.peak_time, "s", "time of that peak")


def _label(values: list[str], dim: str, long_name: str) -> xr.Variable:
    """A coordinate of string labels along `dim` (no units: they are names)."""
    return _variable((dim,), np.array(values, dtype=str), {"long_name": long_name})


def add_swing(ds: xr.Dataset) -> None:
    """Add the swing of every body about its support (`swing_deg`, results/swing.py),
    and the headline body's as `swing_angle_deg` and `swing_angle_xz_deg`, to a dataset
    that has the node, link and time variables."""
    pos, vel = ds.node_position.values, ds.node_velocity.values
    active = ds.link_active.values.astype(bool)
    ground = float(ds.attrs["ground_altitude_m"])
    sus = dataset_suspensions(ds)
    # with ground contact forces a body on the ground has landed (swing.landed)
    contact = "ground:" in str(ds.attrs.get("contact_law", ""))
    series = [swing_series(pos, vel, active, ground, s, contact) for s in sus]
    n = ds.sizes["time"]
    if sus:
        ds.coords.update(_labels("body", [s.body for s in sus]))
        ds.coords["swing_support"] = _label([s.support for s in sus], "body", "support body")
        ds["swing_deg"] = _var(
            ("time", "body"),
            np.stack([a for a, _ in series], axis=1),
            "degree",
            "angle of the body-support line from the upward vertical; NaN when detached",
        )
    name = headline(ds)
    k = [s.body for s in sus].index(name) if name is not None else None
    angle = series[k][0] if k is not None else np.full(n, np.nan)
    planar = series[k][1] if k is not None else np.full(n, np.nan)
    ds["swing_angle_deg"] = _var(
        ("time",), angle, "degree", "swing of the headline body about its support (0-180)"
    )
    ds["swing_angle_xz_deg"] = _var(
        ("time",), planar, "degree", "the same, signed, in the x-z plane (+: body toward +x)"
    )
    if k is not None:
        for v in ("swing_angle_deg", "swing_angle_xz_deg"):
            ds[v].attrs["body"] = sus[k].body
            ds[v].attrs["support"] = sus[k].support


def _add_parachute(ds: xr.Dataset, model: Model, run: Run) -> None:
    """Rigid-parachute attitude and angle of attack (model/parachute.py)."""
    o = int(model.layout.node_offset[-1])
    q = run.y[:, o + lay.PS_QUAT : o + lay.PS_QUAT + 4]
    if "quaternion_component" not in ds.coords:
        ds.coords.update(_labels("quaternion_component", ["q0", "q1", "q2", "q3"]))
    ds["parachute_quaternion"] = _var(
        ("time", "quaternion_component"), q, "1", "parachute attitude, scalar first, P to N"
    )
    alpha = [
        chute.angle_of_attack(yk, o, model.par_f, model.wind, float(tk))
        for tk, yk in zip(run.t, run.y, strict=True)
    ]
    ds["parachute_angle_of_attack_deg"] = _var(
        ("time",), np.degrees(alpha), "degree", "angle between -p3 and the relative flow"
    )


def _add_sphere(ds: xr.Dataset, model: Model, run: Run) -> None:
    """A finite balloon's attitude and angular velocity (model/balloon_body.py)."""
    o = int(model.layout.node_offset[model.sphere])
    q = run.y[:, o + lay.BS_QUAT : o + lay.BS_QUAT + 4]
    if "quaternion_component" not in ds.coords:
        ds.coords.update(_labels("quaternion_component", ["q0", "q1", "q2", "q3"]))
    ds["balloon_quaternion"] = _var(
        ("time", "quaternion_component"),
        q / np.linalg.norm(q, axis=1, keepdims=True),
        "1",
        "balloon attitude, scalar first, balloon axes to N",
    )
    ds["balloon_tilt_deg"] = _var(
        ("time",),
        np.degrees(2.0 * np.arctan2(np.hypot(q[:, 1], q[:, 2]), np.hypot(q[:, 0], q[:, 3]))),
        "degree",
        "angle of the balloon's axis b3 from the vertical",
    )


#: the bodies whose place inside a balloon's envelope the model cannot represent: the
#: payloads (a parachute's recontact is its own event)
PAYLOAD_KINDS = ("point_mass", "rigid_gondola")


def _add_envelope_clearance(ds: xr.Dataset, model: Model) -> None:
    """Each payload body's distance outside the balloon's envelope, |r - r_b| - R [m]:
    negative while it is inside the sphere of the current radius, which the model lets
    happen (no contact between them; a point balloon has its tethers at its centre)."""
    kinds = node_kinds(model)
    bodies = [k for k, kind in enumerate(kinds) if kind in PAYLOAD_KINDS]
    if not bodies:
        return
    pos = ds.node_position.values
    centre = pos[:, [int(model.bal_i[0, lay.BI_NODE])]]
    gap = np.linalg.norm(pos[:, bodies] - centre, axis=2) - ds.balloon_radius.values[:, None]
    ds.coords.update(_labels("payload", [model.node_names[k] for k in bodies]))
    ds["envelope_clearance_m"] = _var(
        ("time", "payload"), gap, "m", "distance outside the balloon's envelope (< 0: inside)"
    )


def _add_timeline(ds: xr.Dataset, model: Model, run: Run) -> None:
    """Flight phases and the deployment checks (results/deployment.py)."""
    names = [p for p, _ in run.phases]
    ds.coords.update(_labels("phase", names))
    ds["phase_start"] = _var(
        ("phase",), np.array([t0 for _, t0 in run.phases]), "s", "start of the flight phase"
    )
    c = deployment_checks(model, run)
    ds.attrs["sequence_duration_s"] = c.duration
    for r in c.releases:
        ds.attrs[f"{r.event}_time_s"] = r.time
        ds.attrs[f"{r.event}_altitude_agl_m"] = r.altitude_agl
    ds.attrs["float_altitude_neutral_m"] = c.float_altitude
    ds.attrs["float_altitude_final_m"] = c.final_altitude
    ds.attrs["float_vertical_speed_final_m_s"] = c.final_vertical_speed
    ds.attrs["float_reached"] = int(c.float_reached)
    ds.attrs["recontacts"] = c.recontacts


def _add_ripstitch(ds: xr.Dataset, model: Model, run: Run, tensions: NDArray[np.float64]) -> None:
    """Ripstitch variables (results/ripstitch.py), with units."""
    r = ripstitch_series(model, run.y, tensions, run.link_state, t=run.t, bal_f=run.bal_f)
    names = [model.link_names[j].split("[")[0] for j in r.links]
    ds.coords.update(_labels("ripstitch", names))
    dims = ("time", "ripstitch")
    ds["ripstitch_link"] = _var(
        ("ripstitch",), np.array(r.links, dtype=np.int32), "1", "link index"
    )
    ds["ripstitch_elongation"] = _var(dims, r.elongation, "m", "elongation l - l0")
    ds["ripstitch_elongation_rate"] = _var(dims, r.elongation_rate, "m s-1", "elongation rate")
    ds["ripstitch_torn_length"] = _var(dims, r.torn_length, "m", "torn length")
    ds["ripstitch_work"] = _var(dims, r.work, "J", "work done on the ripstitch")
    ds["ripstitch_absorbed_energy"] = _var(
        dims, r.absorbed, "J", "work less the elastic energy unloading would return"
    )


def _wind_points(model: Model) -> list[tuple[str, int]]:
    """(name, node) of the points whose wind the dataset reports: gondola, balloon."""
    out = [("gondola", 0)]
    if len(model.bal_i):
        out.append(("balloon", int(model.bal_i[0, lay.BI_NODE])))
    return out


def _add_gondola(ds: xr.Dataset, model: Model, run: Run) -> None:
    """Rigid-gondola variables (results/pointing.py), with units."""
    g = gondola_series(model, run)
    t3 = ("time", "body_axis")
    ds.coords.update(_labels("body_axis", ["b1", "b2", "b3"]))
    ds.coords.update(_labels("quaternion_component", ["q0", "q1", "q2", "q3"]))
    ds.coords.update(_labels("gimbal", ["theta", "phi"]))
    ds["gondola_quaternion"] = _var(
        ("time", "quaternion_component"),
        g.quaternion,
        "1",
        "gondola attitude, scalar first, G to N",
    )
    ds["gondola_angular_velocity"] = _var(
        t3, g.angular_velocity, "rad s-1", "gondola angular velocity in N, gondola axes"
    )
    ds["wheel_speed"] = _var(
        t3, g.wheel_speed, "rad s-1", "wheel spin rate relative to the gondola"
    )
    ds["gimbal_angle"] = _var(
        ("time", "gimbal"), g.gimbal_angle, "rad", "outer (theta, about b3) and inner (phi) gimbal"
    )
    ds["camera_inertial_angle_deg"] = _var(
        ("time",), g.camera_inertial_angle_deg, "degree", "boresight elevation in the x-z plane"
    )
    ds["commanded_angle_deg"] = _var(
        ("time",), g.commanded_angle_deg, "degree", "commanded boresight elevation in x-z"
    )
    ds["pointing_error_arcsec"] = _var(
        ("time",), g.pointing_error_arcsec, "arcsec", "angle from boresight to the command"
    )
    ds["wheel_torque"] = _var(t3, g.wheel_torque, "N m", "applied wheel motor torque")
    ds["wheel_torque_commanded"] = _var(
        t3, g.wheel_torque_commanded, "N m", "wheel motor torque before the limits"
    )
    ds["gimbal_torque"] = _var(("time", "gimbal"), g.gimbal_torque, "N m", "applied gimbal torque")
    ds["gimbal_torque_commanded"] = _var(
        ("time", "gimbal"), g.gimbal_torque_commanded, "N m", "gimbal torque before the limit"
    )
    solver = model.scenario.solver
    gimbal_max = float(np.abs(g.gimbal_angle).max(axis=0).sum()) if len(run.t) else 0.0
    rtol, atol_angle = held_tolerances(solver.method, solver.rtol, solver.atol_angle)
    ds.pointing_error_arcsec.attrs["resolution_floor_arcsec"] = pointing_floor_arcsec(
        rtol, atol_angle, gimbal_max
    )
    control = model.scenario.control
    ds.attrs["control_mode"] = control.mode if control is not None else "none"
    ds.attrs["control_estimator"] = control.estimator.kind if control is not None else "none"
    gusts = model.scenario.wind.gusts
    if gusts:
        ds.attrs["disturbance_end_s"] = max(g.start + g.duration for g in gusts)
    ds.attrs["control_table"] = run.ctl_f.tolist() if len(run.ctl_f) else model.ctl_f.tolist()
