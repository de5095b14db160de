"""Timing, accuracy and provenance helpers shared by the benchmark scripts.

Timing: the wall time of `driver.integrate` alone (the model is built beforehand; a
short warm-up run loads Numba's cache first), best of `repeats`.

Accuracy: every case is compared with a reference run of the same scenario at tightened
tolerances (bench/cases.py), on the common output samples (both runs sample the same
uniform grid, so no interpolation is needed). The error metrics, each the maximum over
the samples:

- `bottom_position_m`: distance between the bottom body's positions [m];
- `swing_deg`: difference of the swing angle (gondola-balloon line from the vertical);
- `tension_rel`: difference of the tension in the top segment of the first tether above
  the gondola, divided by that tension's peak in the reference;
- `attitude_arcsec` (rigid gondola only): rotation angle between the two attitudes.

References are cached in bench/results/reference/ under a hash of the scenario and of
flighttrain's source, so a changed model recomputes them.
"""

import hashlib
import json
import os
import platform
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import flighttrain
from flighttrain.model import layout as lay
from flighttrain.model.build import Model, build_model
from flighttrain.results.diagnostics import link_tensions, swing_angles
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import Run, integrate

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
REFERENCES = RESULTS / "reference"


def timed_runs(model: Model, repeats: int) -> tuple[float, Run]:
    """(best wall time [s] of `repeats` integrations, the last run)."""
    best = np.inf
    run = None
    for _ in range(repeats):
        start = time.perf_counter()
        run = integrate(model)
        best = min(best, time.perf_counter() - start)
    assert run is not None
    return float(best), run


def warm_up(scenario: Scenario) -> float:
    """Integrate 0.1 s of the scenario (loads or compiles the kernels); wall time [s]."""
    start = time.perf_counter()
    short = scenario.model_copy(
        update={"solver": scenario.solver.model_copy(update={"t_end": 0.1})}
    )
    integrate(build_model(short))
    return time.perf_counter() - start


def _source_hash() -> str:
    h = hashlib.sha256()
    src = ROOT / "src" / "flighttrain"
    for path in sorted(src.rglob("*.py")):
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


def observables(model: Model, run: Run, tether: str) -> dict[str, NDArray[np.float64]]:
    """The time series the error metrics compare."""
    pos = model.layout.positions(run.y)[:, 0]
    out = {
        "bottom_position": pos,
        "swing": swing_angles(model, run.y)[0],
        "tension": link_tensions(model, run.y, run.link_active)[:, model.item_links[tether][-1]],
    }
    if model.rigid:
        o = int(model.layout.node_offset[0]) + lay.RS_QUAT
        out["quaternion"] = run.y[:, o : o + 4]
    return out


def reference(model: Model, tether: str) -> dict[str, NDArray[np.float64]]:
    """Observables of the reference run `model` (cached on disk)."""
    key = hashlib.sha256((model.scenario.model_dump_json() + _source_hash()).encode()).hexdigest()[
        :16
    ]
    path = REFERENCES / f"{model.scenario.name}-{key}.npz"
    if path.exists():
        with np.load(path) as f:
            return {k: f[k] for k in f.files}
    obs = observables(model, integrate(model), tether)
    REFERENCES.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **obs)  # type: ignore[arg-type]
    return obs


def errors(
    got: dict[str, NDArray[np.float64]], ref: dict[str, NDArray[np.float64]]
) -> dict[str, float]:
    """The error metrics (module docstring) over the samples both runs have."""
    n = min(len(got["swing"]), len(ref["swing"]))
    out = {
        "bottom_position_m": float(
            np.linalg.norm(got["bottom_position"][:n] - ref["bottom_position"][:n], axis=1).max()
        ),
        "swing_deg": float(np.abs(got["swing"][:n] - ref["swing"][:n]).max()),
        "tension_rel": float(
            np.abs(got["tension"][:n] - ref["tension"][:n]).max() / np.abs(ref["tension"]).max()
        ),
    }
    if "quaternion" in got:
        dot = np.abs(np.einsum("ij,ij->i", got["quaternion"][:n], ref["quaternion"][:n]))
        angle = 2.0 * np.arccos(np.clip(dot, -1.0, 1.0))
        out["attitude_arcsec"] = float(np.degrees(angle).max() * 3600.0)
    return out


def _git(*args: str) -> str:
    try:
        out = subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return out.strip()


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def provenance() -> dict[str, Any]:
    """Machine, versions and git commit, saved with every result."""
    import numba
    import scipy
    import sksundae

    versions = {
        "flighttrain": flighttrain.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "scikit-sundae": getattr(sksundae, "__version__", "unknown"),
    }
    try:
        from importlib.metadata import version

        versions["moordyn"] = version("moordyn")
    except Exception:
        versions["moordyn"] = "not installed"
    return {
        "machine": platform.platform(),
        "cpu": _cpu(),
        "cores": os.cpu_count(),
        "load_average": os.getloadavg(),
        "versions": versions,
        "git_commit": _git("rev-parse", "HEAD"),
        "git_dirty": bool(_git("status", "--porcelain", "--untracked-files=no")),
        "date": time.strftime("%Y-%m-%d %H:%M:%S %z"),
    }


def save(name: str, data: dict[str, Any]) -> Path:
    """Write results as JSON to bench/results/name."""
    path = RESULTS / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2, default=float) + "\n")
    return path
