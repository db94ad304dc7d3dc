"""Bounds on what one command may allocate, checked from an estimate before any allocation.

A sample rate, a duration, a mesh size or a mode count that is valid but absurd (a 0.1 mm mesh of
the Martini glass, 10⁹ plan samples) would otherwise run for hours or die of memory. Every size
that grows with the user's numbers is estimated first and refused above the limit with one
sentence giving the estimate; ``--max-memory GB`` (every command has it) raises the limit for
someone who means it.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

from sloshtray.errors import InputError

DEFAULT_MEMORY_LIMIT = 4e9  # [bytes] a laptop's comfortable share

_limit = DEFAULT_MEMORY_LIMIT


@contextlib.contextmanager
def memory_limit(nbytes: float) -> Iterator[None]:
    """The limit :func:`check_memory` enforces within the block (``--max-memory``: one command's);
    the previous one is back after it."""
    global _limit
    previous, _limit = _limit, float(nbytes)
    try:
        yield
    finally:
        _limit = previous


def check_memory(what: str, nbytes: float) -> None:
    """Refuse (InputError) when ``what`` is estimated to need more than the limit."""
    if not (math.isfinite(nbytes) and nbytes <= _limit):  # NaN and inf too, whatever the limit
        raise InputError(
            f"{what} would need about {nbytes / 1e9:.3g} GB, more than the limit of "
            f"{_limit / 1e9:.3g} GB; ask for less"
            + (
                f", or raise the limit with --max-memory {max(nbytes / 1e9 * 1.2, 0.1):.2g} if "
                "you mean it."
                if math.isfinite(nbytes)
                else "."  # --max-memory takes finite numbers only
            )
        )
