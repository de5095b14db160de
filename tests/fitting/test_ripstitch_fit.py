"""Fitting the ripstitch law to a measured pull (docs/ripstitch-fit.md).

Recovery. A pull is generated here, independently of the fitting code: either by a
zig-zag written from the law's definition (elastic line of slope k_e from dx_offset up to
f_max, then straight lines through f_min at every half period and f_max at every full
period of dx_stitch, `np.interp` through those vertices), or by the other law,
`physics.ripstitch.stateful`, whose torn state follows the monotone pull (so it is on
its envelope), with `with_damper`. The samples are uniform in time at a speed varying by
+-50 %, so the elongation is sampled unevenly, and Gaussian noise of sigma = 2 % of f_max
is added to the force.

Tolerances. For least squares with independent noise sigma, a parameter's standard error
follows from the Jacobian; for this law it is, to leading order (M samples past the tear
start, n stitch periods seen, drop = f_max - f_min, over a period the zig-zag's basis
functions tri and 1 - tri have mean squares 1/3 and mean product 1/6):

- f_min, f_max: the 2x2 normal matrix M [[1/3, 1/6], [1/6, 1/3]] has inverse diagonal
  4 / M, so se = 2 sigma / sqrt(M);
- dx_stitch: dF/d(dx_stitch) = -+2 drop s / dx_stitch^2 at torn length s; with the phase
  free, s varies about its mean by L^2 / 12 over the torn length L = n dx_stitch, so
  se = sqrt(3) sigma dx_stitch / (drop n sqrt(M));
- c: dF/dc = rate, so se = sigma / (std(rate) sqrt(M)).

Each recovered parameter must lie within 4 of its reported standard errors (a 4-sigma
event has probability 6e-5) AND within 8 of these a-priori errors (4, doubled for the
correlations between parameters that the formulas leave out); the reported errors must be
within a factor 0.5-2.5 of the a-priori ones, so neither can pass by being inflated.
Seeded. A Monte Carlo over 100 other seeds of this set-up (with and without the damper)
gave |error| / reported se at most 3.1 with a standard deviation of 0.94-1.07 for every
parameter, |error| at most 0.74 of the a-priori bound, and reported / a-priori errors of
0.78-2.02 (the high end: f_min and f_max with the damper, which correlates with them).
"""

import csv
import json
import math
import tomllib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from flighttrain.cli import main
from flighttrain.fitting.ripstitch import (
    MIN_ROWS,
    FitError,
    PullData,
    _law_force,
    _model,
    fit_ripstitch,
    read_pull_csv,
)
from flighttrain.physics.ripstitch import stateful, with_damper

Array = NDArray[np.float64]

F_MIN, F_MAX, DX_STITCH, K_E, OFFSET, C = 3000.0, 5000.0, 0.05, 2.0e5, 0.01, 400.0
SIGMA = 0.02 * F_MAX  # [N] force noise
N_SAMPLES = 3000
PERIODS = 6.6  # stitch periods past the tear start at the mean speed
TEAR_START = OFFSET + F_MAX / K_E


def zigzag_force(x: Array) -> Array:
    """The envelope from its written definition: straight lines between vertices."""
    vx = [OFFSET, TEAR_START]
    vf = [0.0, F_MAX]
    k = 1
    while vx[-1] < x[-1]:
        vx.append(TEAR_START + 0.5 * k * DX_STITCH)
        vf.append(F_MIN if k % 2 else F_MAX)
        k += 1
    return np.where(x <= OFFSET, 0.0, np.interp(x, vx, vf))


def stateful_force(x: Array, rate: Array | None) -> Array:
    """The other law along the pull, its torn state the largest elongation reached."""
    out = np.empty(x.size)
    torn = 0.0
    for i, xi in enumerate(x):
        dx = float(xi) - OFFSET
        torn = max(torn, dx)
        spring, slope = stateful(dx, torn, F_MIN, F_MAX, DX_STITCH, math.inf, K_E, 0.0)
        v = 0.0 if rate is None else float(rate[i])
        out[i] = with_damper(spring, slope, v, C if rate is not None else 0.0)[0]
    return out


def pull(seed: int, law: str, with_rate: bool) -> PullData:
    """A noisy pull from slack (dx = 0 < dx_offset) through PERIODS stitch periods."""
    rng = np.random.default_rng([seed, law == "stateful"])
    t = np.linspace(0.0, 1.0, N_SAMPLES)
    length = TEAR_START + PERIODS * DX_STITCH  # [m] pulled in 1 s on average
    rate = length * (1.0 + 0.5 * np.sin(2.0 * np.pi * 2.5 * t + rng.uniform(0.0, 2.0 * np.pi)))
    x = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    if law == "zigzag":
        f = zigzag_force(x)
        if with_rate:
            f = np.where(x > OFFSET, f + C * rate, 0.0)
    else:
        f = stateful_force(x, rate if with_rate else None)
    f = f + rng.normal(0.0, SIGMA, x.size)
    return PullData(f"{law}-{seed}", x, f, rate if with_rate else None)


def periods_seen(data: PullData) -> float:
    """Stitch periods between the tear start and the last sample."""
    return float(data.elongation[-1] - TEAR_START) / DX_STITCH


def a_priori_stderr(data: PullData) -> dict[str, float]:
    """The leading-order standard errors of the module docstring."""
    m = np.count_nonzero(data.elongation >= TEAR_START)
    n = periods_seen(data)
    out = {
        "f_min": 2.0 * SIGMA / math.sqrt(m),
        "f_max": 2.0 * SIGMA / math.sqrt(m),
        "dx_stitch": math.sqrt(3.0) * SIGMA * DX_STITCH / ((F_MAX - F_MIN) * n * math.sqrt(m)),
    }
    if data.rate is not None:
        loaded = data.rate[data.elongation > OFFSET]
        out["damping"] = SIGMA / (float(np.std(loaded)) * math.sqrt(m))
    return out


@pytest.mark.parametrize("with_rate", [False, True], ids=["no-rate", "rate"])
@pytest.mark.parametrize("law", ["zigzag", "stateful"])
@pytest.mark.parametrize("seed", [1, 2])
def test_fit_recovers_parameters_within_tolerance(seed: int, law: str, with_rate: bool) -> None:
    data = pull(seed, law, with_rate)
    fit = fit_ripstitch(data)
    true = {"f_min": F_MIN, "f_max": F_MAX, "dx_stitch": DX_STITCH, "damping": C}
    for key, se0 in a_priori_stderr(data).items():
        value, se = getattr(fit, key), fit.stderr[key]
        err = abs(value - true[key])
        assert 0.5 * se0 <= se <= 2.5 * se0, (key, se, se0)
        assert err <= 4.0 * se, (key, value, se)
        assert err <= 8.0 * se0, (key, value, se0)
    # the elastic line: within 4 reported standard errors (no a-priori bound derived)
    assert abs(fit.k_e - K_E) <= 4.0 * fit.stderr["k_e"] <= 0.05 * K_E
    assert abs(fit.dx_offset - OFFSET) <= 4.0 * fit.stderr["dx_offset"] <= 0.1 * DX_STITCH
    assert (fit.damping is None) == (not with_rate)
    # the residuals are the noise: RMS within 5 % of sigma, one per sample
    assert fit.residuals.shape == data.force.shape
    assert abs(fit.rms / SIGMA - 1.0) < 0.05
    assert fit.n_periods == pytest.approx(periods_seen(data), abs=0.05)


def test_the_two_generators_agree() -> None:
    """The written-out zig-zag is the law: on a monotone pull the stateful law is on its
    envelope, so the two generators give the same force (no noise, no damper)."""
    x = np.linspace(-0.005, TEAR_START + PERIODS * DX_STITCH, 5001)
    np.testing.assert_allclose(zigzag_force(x), stateful_force(x, None), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize(
    ("periods", "c"),
    [(40.0, 0.0), (2.2, 0.0), (40.0, 4000.0)],
    ids=["40-periods", "2.2-periods", "damper-swamps-zigzag"],
)
def test_fit_finds_the_period(periods: float, c: float) -> None:
    """Many periods (an optimum in dx_stitch 1/40 of the FFT's resolution wide), barely
    two, and a damper force whose swing with the pull speed (c * 0.5 * 2 m/s, 4000 N)
    outweighs the zig-zag's 2000 N: the period is found each time."""
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.0, 6000)
    length = TEAR_START + periods * DX_STITCH
    rate = length * (1.0 + 0.5 * np.sin(2.0 * np.pi * 2.5 * t))
    x = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    f = np.where(x > OFFSET, zigzag_force(x) + c * rate, 0.0) + rng.normal(0.0, SIGMA, x.size)
    fit = fit_ripstitch(PullData("p", x, f, rate if c > 0.0 else None))
    assert abs(fit.dx_stitch - DX_STITCH) <= 4.0 * fit.stderr["dx_stitch"]
    assert abs(fit.f_min - F_MIN) <= 4.0 * fit.stderr["f_min"]
    assert abs(fit.f_max - F_MAX) <= 4.0 * fit.stderr["f_max"]
    if c > 0.0:
        assert fit.damping is not None and abs(fit.damping - c) <= 4.0 * fit.stderr["damping"]


def test_model_is_the_law_and_its_jacobian_is_exact() -> None:
    """The least squares runs on a vectorised transcription of physics.ripstitch: it
    must equal the law, and its closed-form Jacobian central differences of the law."""
    rng = np.random.default_rng(0)
    x = np.sort(rng.uniform(-0.01, 0.4, 400))
    rate = rng.uniform(0.2, 1.5, x.size)
    theta = np.array([F_MIN, F_MAX, DX_STITCH, K_E, OFFSET, C])
    force, jac = _model(theta, x, rate)
    np.testing.assert_array_equal(force, _law_force(theta, x, rate))
    for j in range(theta.size):
        h = np.zeros(theta.size)
        h[j] = 1e-7 * theta[j]
        fd = (_law_force(theta + h, x, rate) - _law_force(theta - h, x, rate)) / (2 * h[j])
        # a sample within h of a kink differs; there is none at this h
        np.testing.assert_allclose(jac[:, j], fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


# --- the command line ------------------------------------------------------------------------


def write_csv(path: Path, header: list[str], rows: list[list[str]]) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def good_rows(with_rate: bool = True, seed: int = 5) -> tuple[list[str], list[list[str]]]:
    data = pull(seed, "zigzag", with_rate)
    header = ["time_s", "elongation_m", "force_N"] + (["elongation_rate_m_s"] * with_rate)
    cols = [np.linspace(0.0, 1.0, data.force.size), data.elongation, data.force]
    if data.rate is not None:
        cols.append(data.rate)
    return header, [[repr(float(v)) for v in row] for row in zip(*cols, strict=True)]


def _rename_force(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    return [c if c != "force_N" else "force" for c in h], r


def _back_step(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    r[10][1] = r[8][1]  # data row 10 is on line 12 (the header is line 1)
    return h, r


def _text(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    r[5][2] = "12.5 kN"
    return h, r


def _nan(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    r[5][3] = "nan"
    return h, r


def _few(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    return h, r[: MIN_ROWS - 1]


def _constant_rate(h: list[str], r: list[list[str]]) -> tuple[list[str], list[list[str]]]:
    return h, [[*row[:3], "0.3"] for row in r]


Mutation = Callable[[list[str], list[list[str]]], tuple[list[str], list[list[str]]]]


@pytest.mark.parametrize(
    ("mutate", "expected"),
    [
        (_rename_force, ["missing column 'force_N'", "'force'"]),
        (_back_step, ["line 12", "column 'elongation_m'", "increase strictly"]),
        (_text, ["line 7", "column 'force_N'", "'12.5 kN' is not a number"]),
        (_nan, ["line 7", "column 'elongation_rate_m_s'", "'nan' is not a finite number"]),
        (_few, [f"{MIN_ROWS - 1} data rows", f"at least {MIN_ROWS}"]),
        (_constant_rate, ["column 'elongation_rate_m_s' is nearly constant"]),
    ],
    ids=["missing-column", "non-monotone", "text", "nan", "too-few-rows", "constant-rate"],
)
def test_bad_csv_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], mutate: Mutation, expected: list[str]
) -> None:
    f = write_csv(tmp_path / "pull.csv", *mutate(*good_rows()))
    out = tmp_path / "never"
    assert main(["ripstitch", "fit", str(f), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err
    assert err.startswith(f"flighttrain: error: {f}: ")
    for text in expected:
        assert text in err
    assert not out.exists()


def test_missing_file_and_a_record_without_tearing_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["ripstitch", "fit", str(tmp_path / "nope.csv"), "-o", str(tmp_path / "o")]) == 2
    assert "nope.csv: does not exist" in capsys.readouterr().err
    x = np.linspace(0.0, 0.1, 200)  # an elastic strap: the force only rises
    f = write_csv(
        tmp_path / "strap.csv", ["elongation_m", "force_N"], [[f"{v}", f"{1e5 * v}"] for v in x]
    )
    assert main(["ripstitch", "fit", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "strap.csv" in err and "tearing" in err


def test_cli_writes_fit_and_refuses_to_overwrite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = write_csv(tmp_path / "pull.csv", *good_rows())
    out = tmp_path / "fit"
    assert main(["ripstitch", "fit", str(f), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert (out / "fit.png").stat().st_size > 10_000
    record = json.loads((out / "fit.json").read_text())
    params = record["parameters"]
    assert set(params) == {"f_min", "f_max", "dx_stitch", "k_e", "dx_offset", "damping"}
    assert params["f_max"]["units"] == "N" and params["damping"]["stderr"] > 0.0
    assert len(record["residual_N"]) == len(record["elongation_m"]) == N_SAMPLES
    # the TOML fragment is printed and stored; its keys are the ripstitch link's
    fragment = record["toml"]
    assert fragment in printed
    link = tomllib.loads(fragment)
    assert set(link) == {"f_min", "f_max", "dx_stitch", "elastic_stiffness", "damping"}
    assert link["f_max"] == pytest.approx(params["f_max"]["value"], rel=1e-5)
    assert link["elastic_stiffness"] == pytest.approx(params["k_e"]["value"], rel=1e-5)
    assert link["damping"] == pytest.approx(C, rel=0.1)
    assert "residual RMS" in printed and "+-" in printed
    # an existing directory is left alone without --overwrite
    before = (out / "fit.json").stat().st_mtime_ns
    assert main(["ripstitch", "fit", str(f), "-o", str(out)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert (out / "fit.json").stat().st_mtime_ns == before
    assert main(["ripstitch", "fit", str(f), "-o", str(out), "--overwrite"]) == 0


def test_without_rate_column_damping_is_not_fitted(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    header, rows = good_rows(with_rate=False)
    data = read_pull_csv(write_csv(tmp_path / "pull.csv", header, rows))
    assert data.rate is None and data.elongation.size == N_SAMPLES  # time_s is ignored
    assert main(["ripstitch", "fit", str(tmp_path / "pull.csv"), "-o", str(tmp_path / "o")]) == 0
    link = tomllib.loads(json.loads((tmp_path / "o" / "fit.json").read_text())["toml"])
    assert "damping" not in link and link["dx_stitch"] == pytest.approx(DX_STITCH, rel=1e-3)
    with pytest.raises(FitError, match="does not exist"):
        read_pull_csv(tmp_path / "missing.csv")


def test_fit_of_a_simulated_pull_returns_a_fragment_the_schema_accepts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # end to end: the ripstitch-pull preset (no back-off) simulated, its force and
    # elongation written as a test-machine CSV, fitted, and the fragment validated
    import tomllib

    import flighttrain
    from flighttrain.cli import main
    from flighttrain.scenario.load import load_scenario
    from flighttrain.scenario.schema import Ripstitch

    base = load_scenario("ripstitch-pull")
    anchor = base.train[0].model_copy(update={"velocity_changes": []})
    ds = flighttrain.simulate(base.model_copy(update={"train": [anchor, *base.train[1:]]}))
    dx = ds.ripstitch_elongation.values[:, 0]
    force = ds.link_tension.values[:, 0]
    keep = (dx > 0.0) & (dx < 0.025 + 1.75)  # before the strap: a pull stops there
    csv = tmp_path / "pull.csv"
    rows = "\n".join(f"{a:.9g},{b:.9g}" for a, b in zip(dx[keep], force[keep], strict=True))
    csv.write_text("elongation_m,force_N\n" + rows + "\n")
    assert main(["ripstitch", "fit", str(csv), "-o", str(tmp_path / "fit")]) == 0
    out = capsys.readouterr().out
    fragment = out[out.index("# ripstitch link fitted") : out.index("results in")]
    fields = tomllib.loads(fragment)
    rs = Ripstitch.model_validate(
        {"type": "ripstitch", "name": "r", "length": 0.5, "dx_max": 1.75, **fields}
    )
    truth = base.train[1]
    for key in ("f_min", "f_max", "dx_stitch", "elastic_stiffness"):
        # noise-free: only the 0.25-mm sample spacing limits the fit
        assert getattr(rs, key) == pytest.approx(getattr(truth, key), rel=1e-2), key
