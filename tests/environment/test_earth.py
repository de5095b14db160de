"""Earth atmosphere against USSA 1976 Table I and the tabulated form the core reads."""

import math
import zlib
from decimal import Decimal

import numpy as np
import pytest

from flighttrain.environment import AtmosphereTable, EarthUSSA76
from flighttrain.model.lookup import atmosphere

# NASA-TM-X-74335 (USSA 1976), Table I, geometric altitude, as printed (MODEL.md sec. 10).
TABLE_I = [
    # z [km], T [K], p [Pa], rho [kg/m^3]
    ("0", "288.150", "101325", "1.2250"),
    ("1", "281.651", "89876", "1.1117"),
    ("5", "255.676", "54048", "0.73643"),
    ("11", "216.774", "22700", "0.36480"),
    ("20", "216.650", "5529.3", "0.088910"),
    ("32", "228.490", "889.06", "0.013555"),
]
QUANTITIES = ("temperature", "pressure", "density")

#: USSA76 layer bases, geopotential [km] and lapse rate above them [K/km] (NASA-TM-X-74335)
LAYERS = [
    (0.0, -6.5),
    (11.0, 0.0),
    (20.0, 1.0),
    (32.0, 2.8),
    (47.0, 0.0),
    (51.0, -2.8),
    (71.0, -2.0),
]
R_EARTH_USSA = 6356766.0  #: [m], radius for geopotential altitude (USSA76)


def _geometric(h_geopotential: float) -> float:
    """Geometric altitude [m] of a geopotential altitude [m] (USSA76 eq. 18)."""
    return R_EARTH_USSA * h_geopotential / (R_EARTH_USSA - h_geopotential)


KINKS = [_geometric(1000.0 * base) for base, _ in LAYERS[1:]]


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a table entry."""
    return 0.5 * 10.0 ** Decimal(printed).as_tuple().exponent


@pytest.mark.parametrize(
    ("z_km", "quantity", "printed"),
    [(row[0], q, row[1 + k]) for row in TABLE_I for k, q in enumerate(QUANTITIES)],
    ids=[f"z={row[0]}km-{q}" for row in TABLE_I for q in QUANTITIES],
)
def test_state_matches_ussa76_table_i(z_km: str, quantity: str, printed: str) -> None:
    state = EarthUSSA76().state(1000.0 * float(z_km))
    value = float(getattr(state, quantity)[0])
    # the table is only known to its printed precision: half a unit in the last digit
    assert abs(value - float(printed)) <= _half_unit(printed)


def _table() -> tuple[EarthUSSA76, np.ndarray]:
    env = EarthUSSA76()
    return env, AtmosphereTable.from_environment(env, env.h_min, env.h_max).as_array()


# layer interiors, geometric [m]; mid-cell points at least 10 m (two cells) from a kink
SPANS = {
    "below-sea-level": (-4990.0, -10.0),
    "troposphere": (10.0, KINKS[0] - 10.0),
    "tropopause": (KINKS[0] + 10.0, KINKS[1] - 10.0),
    "stratosphere-1": (KINKS[1] + 10.0, KINKS[2] - 10.0),
    "stratosphere-2": (KINKS[2] + 10.0, KINKS[3] - 10.0),
    "stratopause": (KINKS[3] + 10.0, KINKS[4] - 10.0),
    "mesosphere-1": (KINKS[4] + 10.0, KINKS[5] - 10.0),
    "mesosphere-2": (KINKS[5] + 10.0, 81000.0),
}


@pytest.mark.parametrize("span", sorted(SPANS))
def test_tabulated_core_matches_state_off_grid(span: str) -> None:
    env, tab = _table()
    lo, hi = SPANS[span]
    rng = np.random.default_rng(zlib.crc32(span.encode()))
    # mid-cell points (worst case of linear interpolation) plus random off-grid points
    grid = env.h_min + 5.0 * np.arange(math.ceil((lo - env.h_min) / 5.0), (hi - env.h_min) // 5.0)
    h = np.concatenate([grid[:-1] + 2.5, rng.uniform(lo, hi, 200)])
    h = h[(h > lo) & (h < hi)]
    ref = env.state(h)
    core = np.array([atmosphere(tab, float(x))[:3] for x in h])
    for k, name in enumerate(("temperature", "pressure", "density")):
        rel = np.abs(core[:, k] / getattr(ref, name) - 1.0)
        # log-linear interpolation on 5 m: h^2/8 |(ln p)''| ~ 1e-8; the bound is 1e-7
        assert rel.max() < 1e-7, (
            f"{name}: max rel error {rel.max():.2e} at h = {h[rel.argmax()]:.1f} m"
        )


@pytest.mark.parametrize("k", range(len(KINKS)), ids=[f"kink-{b:g}km" for b, _ in LAYERS[1:]])
def test_tabulated_temperature_at_layer_kinks(k: int) -> None:
    """Across a lapse-rate change the grid (not aligned with it) rounds the corner."""
    env, tab = _table()
    h = KINKS[k] + np.linspace(-7.5, 7.5, 301)
    ref = env.state(h).temperature
    core = np.array([atmosphere(tab, float(x))[0] for x in h])
    jump = abs(LAYERS[k + 1][1] - LAYERS[k][1]) / 1000.0  # slope change [K/m]
    # linear interpolation of a corner with slope change s in a cell dh: error <= s dh / 4;
    # 1e-6 K allows the curvature of T(z) from the geometric/geopotential map
    assert np.abs(core - ref).max() <= jump * 5.0 / 4.0 + 1e-6


@pytest.mark.parametrize("h", [-4000.0, 0.0, 1000.0, 11000.0, 30000.0, 80000.0])
def test_core_gravity_is_uniform_standard_by_default(h: float) -> None:
    _, tab = _table()
    # default table: uniform g = g0 (MODEL.md sec. 1); exact, it is a copied constant
    assert atmosphere(tab, h)[6] == 9.80665


@pytest.mark.parametrize("h", [0.0, 5000.0, 32000.0, 80000.0])
def test_core_inverse_square_gravity(h: float) -> None:
    env = EarthUSSA76()
    tab = AtmosphereTable.from_environment(env, 0.0, 81000.0, inverse_square_gravity=True)
    expected = 9.80665 * (R_EARTH_USSA / (R_EARTH_USSA + h)) ** 2  # USSA76 eq. 17
    # the same closed form evaluated twice: round-off only
    assert atmosphere(tab.as_array(), h)[6] == pytest.approx(expected, rel=1e-13)
