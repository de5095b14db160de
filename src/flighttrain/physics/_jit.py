"""The one place that chooses Numba's compile options for the numeric core."""

from collections.abc import Callable
from typing import Any, TypeVar

import numba

F = TypeVar("F", bound=Callable[..., Any])


def jit(fn: F) -> F:
    """Compile `fn` in nopython mode, cached on disk so no run pays the compile twice."""
    return numba.njit(cache=True, fastmath=False, error_model="numpy")(fn)  # type: ignore[no-any-return]
