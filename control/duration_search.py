"""The shortest duration of a move whose plan passes a test: doubling, then bisection.

A plan's limits (pitch, acceleration, the robot's joints, the residual slosh) are monotone in the
duration in practice, not in principle, so the search finds a duration that passes with a shorter
one, ``tolerance`` before it, that does not: the fastest within the tolerance where the limits are
monotone. Used by the straight line's :func:`~sloshtray.control.planner.fastest_duration` and the
task's :mod:`~sloshtray.control.task.fastest`.
"""

from __future__ import annotations

from collections.abc import Callable

from sloshtray.errors import InputError


def shortest_duration(ok: Callable[[float], bool], tolerance: float, what: str) -> float:
    """The shortest duration [s] with ``ok(duration)`` (within ``tolerance``), by doubling from 1 s
    (halving when 1 s is ok already) then bisection; ``what`` names the move in the refusal."""
    low, high = first_ok_duration(ok, 1.0, 1.0, what)
    if low is None:
        low = high / 2
        while ok(low):
            high, low = low, low / 2
            if low < tolerance:
                return high
    return bisect_duration(ok, low, high, tolerance)


def first_ok_duration(
    ok: Callable[[float], bool], start: float, step: float, what: str
) -> tuple[float | None, float]:
    """The first ``ok`` duration [s] of start, start + step, start + 3 step, ... (the steps doubling)
    and the one before it (None when ``start`` is ok); refused beyond 1000 s."""
    low, high = None, start
    while not ok(high):
        low, high, step = high, high + step, 2 * step
        if high > 1e3:
            raise InputError(f"No duration up to 1000 s meets the limits for {what}.")
    return low, high


def bisect_duration(
    ok: Callable[[float], bool], low: float, high: float, tolerance: float
) -> float:
    """The shortest ``ok`` duration [s] between ``low`` (not ok) and ``high`` (ok), to ``tolerance``."""
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        low, high = (low, middle) if ok(middle) else (middle, high)
    return high
