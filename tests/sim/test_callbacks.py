"""The C callbacks CVODE calls (sim/callbacks.py) against the model's kernels called
from Python: the same right-hand side, Jacobian band and root values to the last bit,
on random states, through the SUNDIALS vectors and band matrix the solver itself uses.
The band must also hold every non-zero of the Jacobian (else the solver would drop
couplings silently)."""

import ctypes
from collections.abc import Iterator

import numpy as np
import pytest

from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.model.initial import initial_state
from flighttrain.model.jacobian import jacobian
from flighttrain.scenario.load import load_scenario
from flighttrain.sim import callbacks as cb
from flighttrain.sim import events as ev
from flighttrain.sim import sundials as sd
from flighttrain.sim.driver import bandwidth

PRESETS = ("descent-fast", "pointing-gust", "mars-deployment")


class _Sundials:
    """A context, two vectors and a band matrix, as CVODE would hand them over."""

    def __init__(self, n: int, bands: tuple[int, int]) -> None:
        self.lib = lib = sd.library()
        self.ctx = ctypes.c_void_p()
        lib.SUNContext_Create(0, ctypes.byref(self.ctx))
        self.y, self.f = lib.N_VNew_Serial(n, self.ctx), lib.N_VNew_Serial(n, self.ctx)
        self.a = lib.SUNBandMatrix(n, bands[1], bands[0], self.ctx)
        self.y_np, self.f_np = sd.vector_array(lib, self.y, n), sd.vector_array(lib, self.f, n)
        self.ldim = lib.SUNBandMatrix_LDim(self.a)
        self.smu = lib.SUNBandMatrix_StoredUpperBandwidth(self.a)
        data = ctypes.cast(lib.SUNBandMatrix_Data(self.a), ctypes.POINTER(ctypes.c_double))
        self.band = np.ctypeslib.as_array(data, (n * self.ldim,))

    def pack(self, tables: cb.Tables, bands: tuple[int, int]) -> None:
        t = tables.table
        t[cb.M_NV_OFF], t[cb.M_BAND_OFF] = self.lib.nvector_data_offset, self.lib.band_data_offset
        t[cb.M_LDIM], t[cb.M_SMU] = self.ldim, self.smu
        t[cb.M_ML], t[cb.M_MU] = bands

    def close(self) -> None:
        self.lib.SUNMatDestroy(self.a)
        self.lib.N_VDestroy(self.y)
        self.lib.N_VDestroy(self.f)
        self.lib.SUNContext_Free(ctypes.byref(self.ctx))


def _states(model: Model, rng: np.random.Generator) -> Iterator[np.ndarray]:
    y0 = initial_state(model)
    yield y0
    for _ in range(3):
        yield y0 + 1e-3 * rng.standard_normal(len(y0)) * (1.0 + np.abs(y0))


@pytest.mark.parametrize("preset", PRESETS)
def test_callbacks_equal_the_kernels_bit_for_bit(preset: str) -> None:
    model = build_model(load_scenario(preset))
    n, bands = model.layout.size, bandwidth(model)
    ml, mu = bands
    watched = [
        ev.Event("z", ev.ALTITUDE, 0, value=100.0),
        ev.Event("T", ev.LINK_TENSION, 0, value=10.0),
        ev.Event("d", ev.DISTANCE, 0, model.n_nodes - 1, value=5.0),
    ]
    ints, vals = ev.event_table(watched)
    args = model.args()
    packed = cb.Tables(n)
    packed.bind(args, ints, vals)
    s = _Sundials(n, bands)
    s.pack(packed, bands)
    rng = np.random.default_rng(7)
    c = cb.compiled()
    try:
        for y in _states(model, rng):
            t = float(rng.uniform(0.0, 5.0))
            s.y_np[:] = y
            expected = np.zeros(n)
            rhs(t, y.copy(), expected, *args)
            assert c.rhs.ctypes(t, s.y, s.f, packed.address) == 0
            np.testing.assert_array_equal(s.f_np, expected)

            dense = np.zeros((n, n))
            jacobian(t, y.copy(), dense, *args)
            s.band[:] = np.nan
            c.jacobian.ctypes(t, s.y, s.f, s.a, packed.address, None, None, None)
            i, j = np.nonzero(dense)
            assert np.all((i - j <= ml) & (j - i <= mu)), "Jacobian entries outside the band"
            for col in range(n):
                rows = np.arange(max(0, col - mu), min(n, col + ml + 1))
                stored = s.band[col * s.ldim + s.smu + rows - col]
                np.testing.assert_array_equal(stored, dense[rows, col])

            g = np.zeros(len(vals))
            ya, r = np.zeros(n), np.zeros((3, 3))
            ev.segment_events(args, ints, vals, ya, r, y, g)
            out = np.full(len(vals), np.nan)
            out_p = out.ctypes.data_as(ctypes.c_void_p)
            assert c.root.ctypes(0.0, s.y, out_p, packed.address) == 0
            np.testing.assert_array_equal(out, g)
    finally:
        s.close()


def test_pack_names_a_mistyped_argument() -> None:
    model = build_model(load_scenario("descent-fast"))
    args = list(model.args())
    args[1] = args[1].astype(np.int32)
    with pytest.raises(TypeError, match="model argument 1"):
        cb.Tables(model.layout.size).bind(tuple(args), *ev.event_table([]))
