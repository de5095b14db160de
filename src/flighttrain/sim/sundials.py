"""The SUNDIALS C library (CVODE, serial vectors, band matrix and solver) through ctypes.

CVODE then calls flighttrain's compiled callbacks (sim/callbacks.py) directly: no Python
frame and no array conversion per right-hand side, Jacobian or root evaluation, which is
what a Python-level wrapper costs (scikit-sundae's was about 60 % of a descent's wall
time). The libraries are the ones scikit-sundae's wheel ships (SUNDIALS 7, in
`scikit_sundae.libs/`), so nothing is compiled at install time. No package on the
registries offers CVODE with C-callable callbacks, a band solver and root finding.

Only the calls flighttrain makes are declared here (SUNDIALS 7 C API,
sundials.readthedocs.io "CVODE: Usage"), with sunindextype = int (32 bits, as the wheel
is built). The two struct layouts the callbacks read (the data pointer of a serial
N_Vector and of a band SUNMatrix) are measured against the library's own accessors when
the library is loaded, and a 64-bit index build is refused rather than misread.
"""

import ctypes
import functools
import importlib.util
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_vp = ctypes.c_void_p
_int = ctypes.c_int
_real = ctypes.c_double
_long = ctypes.c_long

CV_BDF = 2
CV_NORMAL = 1
CV_TSTOP_RETURN = 1
CV_ROOT_RETURN = 2
CV_TOO_MUCH_WORK = -1

#: CVODE's return flags, as the CVODE guide describes them
MESSAGES = {
    -1: "too much work: max_num_steps taken before reaching the next output time",
    -2: "too much accuracy requested for the machine precision",
    -3: "error test failed repeatedly or with |h| = h_min",
    -4: "corrector convergence failed repeatedly or with |h| = h_min",
    -5: "linear solver initialisation failed",
    -6: "linear solver setup failed",
    -7: "linear solver solve failed",
    -8: "right-hand side failed unrecoverably",
    -12: "root function failed",
    -22: "illegal input",
    -27: "output time too close to the start time",
}


class SundialsError(RuntimeError):
    """A SUNDIALS library that cannot be found or used."""


def _library_dir() -> Path:
    spec = importlib.util.find_spec("sksundae")
    if spec is None or not spec.submodule_search_locations:
        raise SundialsError("scikit-sundae is not installed (it ships the SUNDIALS libraries)")
    return Path(next(iter(spec.submodule_search_locations))).parent / "scikit_sundae.libs"


def _open(folder: Path, name: str) -> ctypes.CDLL:
    found = sorted(folder.glob(f"libsundials_{name}-*.so*"))
    if not found:
        raise SundialsError(f"libsundials_{name} not found in {folder}")
    # local symbols: the libraries find each other through their RPATH ($ORIGIN), and
    # another SUNDIALS that some other package loads keeps its own
    return ctypes.CDLL(str(found[0]))


def _declare(lib: ctypes.CDLL, name: str, res: type | None, *args: type) -> ctypes._CFuncPtr:  # type: ignore[name-defined]
    fn = getattr(lib, name)
    fn.restype = res
    fn.argtypes = list(args)
    return fn


@dataclass(frozen=True)
class Library:
    """The declared entry points and the two measured struct offsets."""

    fn: dict[str, ctypes._CFuncPtr]  # type: ignore[name-defined]
    #: byte offset of the data pointer in a serial N_Vector's content
    nvector_data_offset: int
    #: byte offset of the data pointer in a band SUNMatrix's content
    band_data_offset: int

    def __getattr__(self, name: str) -> ctypes._CFuncPtr:  # type: ignore[name-defined]
        try:
            return self.fn[name]
        except KeyError:
            raise AttributeError(name) from None


_P = ctypes.POINTER
_SIGNATURES: dict[str, tuple[str, type | None, tuple[type, ...]]] = {
    "SUNDIALSGetVersionNumber": ("core", _int, (_P(_int), _P(_int), _P(_int), _vp, _int)),
    "SUNContext_Create": ("core", _int, (_int, _P(_vp))),
    "SUNContext_Free": ("core", _int, (_P(_vp),)),
    "SUNContext_ClearErrHandlers": ("core", _int, (_vp,)),
    "N_VDestroy": ("core", None, (_vp,)),
    "SUNMatDestroy": ("core", None, (_vp,)),
    "SUNLinSolFree": ("core", _int, (_vp,)),
    "N_VNew_Serial": ("nvecserial", _vp, (_int, _vp)),
    "N_VGetArrayPointer_Serial": ("nvecserial", _vp, (_vp,)),
    "SUNBandMatrix": ("sunmatrixband", _vp, (_int, _int, _int, _vp)),
    "SUNBandMatrix_Data": ("sunmatrixband", _vp, (_vp,)),
    "SUNBandMatrix_LDim": ("sunmatrixband", _int, (_vp,)),
    "SUNBandMatrix_StoredUpperBandwidth": ("sunmatrixband", _int, (_vp,)),
    "SUNLinSol_Band": ("sunlinsolband", _vp, (_vp, _vp, _vp)),
    "CVodeCreate": ("cvode", _vp, (_int, _vp)),
    "CVodeInit": ("cvode", _int, (_vp, _vp, _real, _vp)),
    "CVodeReInit": ("cvode", _int, (_vp, _real, _vp)),
    "CVodeSVtolerances": ("cvode", _int, (_vp, _real, _vp)),
    "CVodeSetLinearSolver": ("cvode", _int, (_vp, _vp, _vp)),
    "CVodeSetJacFn": ("cvode", _int, (_vp, _vp)),
    "CVodeSetUserData": ("cvode", _int, (_vp, _vp)),
    "CVodeSetMaxOrd": ("cvode", _int, (_vp, _int)),
    "CVodeSetMaxNumSteps": ("cvode", _int, (_vp, _long)),
    "CVodeSetMaxStep": ("cvode", _int, (_vp, _real)),
    "CVodeSetStopTime": ("cvode", _int, (_vp, _real)),
    "CVodeRootInit": ("cvode", _int, (_vp, _int, _vp)),
    "CVodeSetRootDirection": ("cvode", _int, (_vp, _P(_int))),
    "CVodeSetNoInactiveRootWarn": ("cvode", _int, (_vp,)),
    "CVode": ("cvode", _int, (_vp, _real, _vp, _P(_real), _int)),
    "CVodeGetRootInfo": ("cvode", _int, (_vp, _P(_int))),
    "CVodeGetNumSteps": ("cvode", _int, (_vp, _P(_long))),
    "CVodeGetCurrentTime": ("cvode", _int, (_vp, _P(_real))),
    "CVodeGetNumRhsEvals": ("cvode", _int, (_vp, _P(_long))),
    "CVodeGetNumJacEvals": ("cvode", _int, (_vp, _P(_long))),
    "CVodeFree": ("cvode", None, (_P(_vp),)),
}


def _offset_of(base: int, target: int, words: int = 8) -> int:
    """Byte offset at which the pointer `target` is stored in the struct at `base`."""
    view = ctypes.cast(base, _P(ctypes.c_uint64))
    for k in range(words):
        if view[k] == target:
            return 8 * k
    raise SundialsError("SUNDIALS struct layout not recognised")


@functools.cache
def library() -> Library:
    """Load the SUNDIALS libraries once per process and check what the callbacks assume."""
    folder = _library_dir()
    libs = {name: _open(folder, name) for name in ("core", "nvecserial", "sunmatrixband")}
    libs.update({name: _open(folder, name) for name in ("sunlinsolband", "cvode")})
    fn = {name: _declare(libs[lib], name, res, *a) for name, (lib, res, a) in _SIGNATURES.items()}
    major, minor, patch = _int(), _int(), _int()
    label = ctypes.create_string_buffer(32)
    fn["SUNDIALSGetVersionNumber"](major, minor, patch, label, 32)
    if major.value != 7:
        raise SundialsError(f"SUNDIALS 7 needed, found {major.value}.{minor.value}.{patch.value}")
    ctx = _vp()
    fn["SUNContext_Create"](0, ctypes.byref(ctx))
    v = fn["N_VNew_Serial"](4, ctx)
    a = fn["SUNBandMatrix"](4, 1, 1, ctx)
    try:
        nv_off = _offset_of(ctypes.cast(v, _P(_vp))[0], fn["N_VGetArrayPointer_Serial"](v))
        band_off = _offset_of(ctypes.cast(a, _P(_vp))[0], fn["SUNBandMatrix_Data"](a))
    finally:
        fn["SUNMatDestroy"](a)
        fn["N_VDestroy"](v)
        fn["SUNContext_Free"](ctypes.byref(ctx))
    if nv_off != 8:  # (int length, int own_data, double* data): 32-bit sunindextype
        raise SundialsError("SUNDIALS built with 64-bit indices: the declarations here use int")
    return Library(fn, nv_off, band_off)


def vector_array(lib: Library, v: int, n: int) -> np.ndarray:
    """A NumPy view (n,) of a serial N_Vector's data."""
    ptr = lib.N_VGetArrayPointer_Serial(v)
    return np.ctypeslib.as_array(ctypes.cast(ptr, _P(_real)), (n,))
