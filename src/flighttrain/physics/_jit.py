"""The one place that chooses Numba's compile options for the numeric core."""

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])


def jit(fn: F) -> F:
    """Compile `fn` in nopython mode, cached on disk so no run pays the compile twice."""
    return cast(F, numba.njit(cache=True, fastmath=False, error_model="numpy")(fn))
