"""One BLAS thread for the project's dense algebra, on the command line and through the API alike.

Every dense matrix here is small (the planner's, the condensed FE surface's, the IK's 6x6): extra
BLAS threads only contend for the cores, and on a busy 2-core machine they made a 4x4 ``expm`` 100x
slower and scipy's spinning pool took 24-69 ms of a core in each of an episode's first runs.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


@functools.cache
def _controller() -> Any:
    """threadpoolctl's view of the loaded BLAS libraries (built once: scanning them costs ms)."""
    import numpy  # noqa: F401  (both libraries loaded before the controller looks for them)
    import scipy.linalg  # noqa: F401
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def one_blas_thread() -> Any:
    """Context manager: BLAS limited to one thread inside it, restored after (12 µs a use)."""
    return _controller().limit(limits=1, user_api="blas")


def single_blas_thread(function: F) -> F:
    """``function`` run under :func:`one_blas_thread` (the public API's functions)."""

    @functools.wraps(function)
    def limited(*args: Any, **kwargs: Any) -> Any:
        with one_blas_thread():
            return function(*args, **kwargs)

    return limited  # type: ignore[return-value]
