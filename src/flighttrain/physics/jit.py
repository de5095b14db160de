"""The one place that chooses Numba's compile options for the numeric core.

Numba's on-disk cache checks only the source file of the function it caches, not the
files of the functions it calls, so a changed force law in `physics/` would leave a
stale `model.forces.rhs` in the cache. The cache directory is therefore keyed by a hash
of the source of the subpackages with compiled code: any edit there starts a fresh cache
(one compile, about 5 s).
It lives under $NUMBA_CACHE_DIR if set, else ~/.cache/flighttrain (XDG_CACHE_HOME).
"""

import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])


#: the subpackages that hold compiled code (and everything it calls)
_COMPILED = ("physics", "model", "sim")


def _source_hash() -> str:
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(p for sub in _COMPILED for p in (root / sub).rglob("*.py")):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _cache_dir() -> str:
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "flighttrain"
    )
    return os.path.join(base, f"numba-{numba.__version__}-{_source_hash()}")


numba.config.CACHE_DIR = _cache_dir()  # type: ignore[attr-defined]


def jit(fn: F) -> F:
    """Compile `fn` in nopython mode, cached on disk so no run pays the compile twice.
    A call releases the GIL (it touches no Python object), so runs in threads, such as a
    Dask worker's, integrate in parallel."""
    return cast(F, numba.njit(cache=True, nogil=True, fastmath=False, error_model="numpy")(fn))


def jit_inline(fn: F) -> F:
    """`jit`, and inlined into each caller at Numba's IR level, for a function called once
    per right-hand side whose arguments cost more to pass than its body takes to run
    (the commanded torques: 0.1 us of the gondola's 1.2 us)."""
    return cast(
        F,
        numba.njit(cache=True, nogil=True, fastmath=False, error_model="numpy", inline="always")(
            fn
        ),
    )
