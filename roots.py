"""One root finder for a sign change in a bracket, vectorised: a scan repeated on the bracket it finds.

Light on purpose (numpy only): the tray tuning and the profile cut run in every ``sloshtray plan``,
and ``scipy.optimize`` costs more to import than the whole plan takes to compute.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

SCAN_POINTS = 32  # points per pass: each pass shrinks the bracket 31x
_EPS = float(np.finfo(float).eps)


def bracketed_root(
    values: Callable[[np.ndarray], np.ndarray],
    low: float,
    high: float,
    ends: tuple[float, float] | None = None,
    xtol: float = 1e-15,
) -> float:
    """A root of f on [low, high], where f changes sign; ``values`` evaluates f on an array.

    ``ends`` = (f(low), f(high)) when known. Each pass evaluates f at :data:`SCAN_POINTS` points of
    the bracket at once and keeps the first sign change, until the bracket is narrower than
    ``xtol`` + 4 ulp of ``high``; the secant inside it is returned (within the bracket).
    """
    f_low, f_high = ends if ends is not None else values(np.array([low, high]))
    if f_low == 0.0:
        return float(low)
    if f_high == 0.0:
        return float(high)
    if np.sign(f_low) == np.sign(f_high):
        raise ValueError(f"no sign change on [{low!r}, {high!r}]")
    while high - low > xtol + 4 * _EPS * abs(high):
        points = np.linspace(low, high, SCAN_POINTS)
        sampled = np.concatenate([[f_low], np.asarray(values(points[1:-1]), float), [f_high]])
        k = int(np.flatnonzero(np.sign(sampled[1:]) * np.sign(sampled[:-1]) <= 0)[0])
        if sampled[k] == 0.0:
            return float(points[k])
        low, high, f_low, f_high = points[k], points[k + 1], sampled[k], sampled[k + 1]
    return float(low - f_low * (high - low) / (f_high - f_low))
