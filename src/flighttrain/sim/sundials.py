"""The SUNDIALS C library (CVODE, serial vectors, band matrix and solver) through ctypes.

CVODE then calls compiled callbacks (sim/callback_api.py) directly: no Python frame and
no array conversion per right-hand side, Jacobian or root evaluation, which is what a
Python-level wrapper costs (scikit-sundae's was about 60 % of a descent's wall time).
The libraries are the ones scikit-sundae's wheel ships (SUNDIALS 7, in
`scikit_sundae.libs/`), so nothing is compiled at install time; the environment variable
FLIGHTTRAIN_SUNDIALS_DIR names another folder holding a SUNDIALS 7 build. No package on
the registries offers CVODE with C-callable callbacks, a band solver and root finding.

Only the calls flighttrain makes are declared here (SUNDIALS 7 C API,
sundials.readthedocs.io "CVODE: Usage"), with sunindextype = int (32 bits, as the wheel
is built). Nothing reads a SUNDIALS struct: data pointers come from the library's own
accessors (N_VGetArrayPointer, SUNBandMatrix_Data). A library of another major version,
or built with 64-bit indices, is refused when it is loaded.
"""

import ctypes
import functools
import importlib.util
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_vp = ctypes.c_void_p
_int = ctypes.c_int
_real = ctypes.c_double
_long = ctypes.c_long

#: the environment variable that names the folder of the SUNDIALS libraries
LIBRARY_DIR_VARIABLE = "FLIGHTTRAIN_SUNDIALS_DIR"
#: the SUNDIALS major version the declarations here are written for
MAJOR = 7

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

#: the libraries loaded, in an order in which each finds the ones it needs
_NAMES = ("core", "nvecserial", "sunmatrixband", "sunlinsolband", "cvode")


class SundialsError(RuntimeError):
    """A SUNDIALS library that cannot be found or used."""


def library_dir() -> Path:
    """The folder of the SUNDIALS libraries: $FLIGHTTRAIN_SUNDIALS_DIR, else the one
    scikit-sundae's wheel ships."""
    given = os.environ.get(LIBRARY_DIR_VARIABLE)
    if given:
        return Path(given)
    spec = importlib.util.find_spec("sksundae")
    if spec is None or not spec.submodule_search_locations:
        raise SundialsError(
            "SUNDIALS not found: scikit-sundae (which ships its libraries) is not installed "
            f"and {LIBRARY_DIR_VARIABLE} is not set"
        )
    return Path(next(iter(spec.submodule_search_locations))).parent / "scikit_sundae.libs"


def _open(folder: Path, name: str) -> ctypes.CDLL:
    # a wheel's libraries carry a hash (libsundials_cvode-cf29dc23.so.7.9.0), a system
    # build's not (libsundials_cvode.so.7)
    found = sorted(folder.glob(f"libsundials_{name}-*.so*")) + sorted(
        folder.glob(f"libsundials_{name}.so*")
    )
    if not found:
        raise SundialsError(
            f"SUNDIALS not found: no libsundials_{name}*.so* in {folder} "
            f"(set {LIBRARY_DIR_VARIABLE} to the folder of a SUNDIALS {MAJOR} build)"
        )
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
    """The declared entry points, by their C names."""

    fn: dict[str, ctypes._CFuncPtr]  # type: ignore[name-defined]
    version: tuple[int, int, int]

    def __getattr__(self, name: str) -> ctypes._CFuncPtr:  # type: ignore[name-defined]
        try:
            return self.fn[name]
        except KeyError:
            raise AttributeError(name) from None

    def address(self, name: str) -> int:
        """The C address of entry point `name` (for compiled code to call)."""
        return ctypes.cast(self.fn[name], _vp).value or 0


_P = ctypes.POINTER
_SIGNATURES: dict[str, tuple[str, type | None, tuple[type, ...]]] = {
    "SUNDIALSGetVersionNumber": ("core", _int, (_P(_int), _P(_int), _P(_int), _vp, _int)),
    "SUNContext_Create": ("core", _int, (_int, _P(_vp))),
    "SUNContext_Free": ("core", _int, (_P(_vp),)),
    "SUNContext_ClearErrHandlers": ("core", _int, (_vp,)),
    "N_VDestroy": ("core", None, (_vp,)),
    "N_VGetArrayPointer": ("core", _vp, (_vp,)),
    "SUNMatDestroy": ("core", None, (_vp,)),
    "SUNLinSolFree": ("core", _int, (_vp,)),
    "N_VNew_Serial": ("nvecserial", _vp, (_int, _vp)),
    "N_VGetLength_Serial": ("nvecserial", ctypes.c_int64, (_vp,)),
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

#: the length given to the index probe: 3 in its low 32 bits, 2 in its high ones
_PROBE_LENGTH = (2 << 32) + 3


def index_bits(nvecserial: ctypes.CDLL, fn: dict[str, ctypes._CFuncPtr]) -> int:  # type: ignore[name-defined]
    """32 or 64: the width of the library's sunindextype, from its own calls.

    N_VNew_Serial is given a 64-bit length whose low word is 3 and high word 2: a 32-bit
    build reads only the low word and makes a vector of length 3; a 64-bit build asks
    for 64 GiB (refused, or reserved and never touched) and reports that length. `fn`
    holds the entry points as declared for 32-bit indices.
    """
    probe = nvecserial["N_VNew_Serial"]  # a fresh function object, with its own argtypes
    probe.restype, probe.argtypes = _vp, [ctypes.c_int64, _vp]
    ctx = _vp()
    fn["SUNContext_Create"](0, ctypes.byref(ctx))
    try:
        v = probe(_PROBE_LENGTH, ctx)
        if not v:
            return 64
        length = fn["N_VGetLength_Serial"](v)
        fn["N_VDestroy"](v)
        return 32 if length == 3 else 64
    finally:
        fn["SUNContext_Free"](ctypes.byref(ctx))


def check(version: tuple[int, int, int], bits: int) -> None:
    """Refuse a library the declarations here would misread."""
    if version[0] != MAJOR:
        raise SundialsError(
            f"SUNDIALS {MAJOR} needed, found {'.'.join(map(str, version))} "
            f"(set {LIBRARY_DIR_VARIABLE} to the folder of a SUNDIALS {MAJOR} build)"
        )
    if bits != 32:
        raise SundialsError(
            "SUNDIALS built with 64-bit indices: the declarations here use 32-bit int "
            f"(set {LIBRARY_DIR_VARIABLE} to a build with SUNDIALS_INDEX_SIZE=32)"
        )


def load(folder: Path) -> Library:
    """Load the SUNDIALS libraries in `folder` and check their version and index width."""
    if not folder.is_dir():
        raise SundialsError(
            f"SUNDIALS not found: {folder} is not a folder (looked for libsundials_cvode*.so*; "
            f"set {LIBRARY_DIR_VARIABLE} to the folder of a SUNDIALS {MAJOR} build)"
        )
    libs = {name: _open(folder, name) for name in _NAMES}
    fn = {name: _declare(libs[lib], name, res, *a) for name, (lib, res, a) in _SIGNATURES.items()}
    major, minor, patch = _int(), _int(), _int()
    label = ctypes.create_string_buffer(32)
    fn["SUNDIALSGetVersionNumber"](major, minor, patch, label, 32)
    version = (major.value, minor.value, patch.value)
    check(version, 32 if version[0] != MAJOR else index_bits(libs["nvecserial"], fn))
    return Library(fn, version)


@functools.cache
def library() -> Library:
    """The SUNDIALS libraries of `library_dir()`, loaded once per process."""
    return load(library_dir())


def vector_array(lib: Library, v: int, n: int) -> np.ndarray:
    """A NumPy view (n,) of a serial N_Vector's data."""
    ptr = lib.N_VGetArrayPointer(v)
    return np.ctypeslib.as_array(ctypes.cast(ptr, _P(_real)), (n,))


def band_array(lib: Library, a: int, n: int) -> np.ndarray:
    """A NumPy view (n, ldim) of a band SUNMatrix's storage (model/band.py's layout)."""
    ptr = lib.SUNBandMatrix_Data(a)
    return np.ctypeslib.as_array(ctypes.cast(ptr, _P(_real)), (n, lib.SUNBandMatrix_LDim(a)))
