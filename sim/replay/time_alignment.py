"""The time shift between a measured height and the prediction on the trajectory's clock.

The AntiSloshing height and trajectory share no clock (data README, caveat 1). The shift is found here,
never set by hand, in two steps:

1. coarse: the measured onset (first of three consecutive samples above the threshold) minus the
   predicted onset (first instant the predicted height passes the same threshold);
2. fine: the normalised cross-correlation r = Σ p m / √(Σ p² Σ m²) of the predicted height p with the
   measured one m from 0.5 s of rest before the motion start to the motion end (trajectory clock),
   maximised over shifts within ±1.5 s of the coarse one (a grid of at most 2 ms that divides the
   trajectory's step, then a parabola through the best three). The correlation is not centred: both heights are zero at rest, and that quiet start pins
   the onset (a centred, Pearson correlation cannot tell a smooth rise from a shifted one).

Why the whole motion and not only its first second or two: on the 48 AntiSloshing traces the measured
rise through the first few millimetres is slower and noisier than the linear one (the onset threshold
alone puts the measurement 0.1-0.9 s late), and a window that short left the mean NRMSE during the
motion at 0.44-0.48; correlating over the whole motion gives 0.38 (the shift then rests on all the
waves of the motion, the onset included).

``shift`` s maps trajectory time to measurement time: t_measured = t_trajectory + s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError

ONSET_THRESHOLD = 3e-3  # [m] as in the data README's onset estimate
ONSET_RUN = 3  # consecutive samples above the threshold
QUIET_LEAD = 0.5  # [s] of rest correlated before the motion start
SEARCH_HALF_WIDTH = 1.5  # [s] around the coarse shift
SEARCH_STEP = 2e-3  # [s]


@dataclass(frozen=True)
class TimeAlignment:
    """Fitted shift s [s] (t_measured = t_trajectory + s), its coarse start and the correlation."""

    shift: float
    coarse_shift: float
    correlation: float
    window: tuple[float, float]  # correlated span on the trajectory clock [s]


def first_run_above(t: np.ndarray, values: np.ndarray, threshold: float, run: int) -> float | None:
    """First t at which ``run`` consecutive |values| exceed ``threshold``; None if never."""
    above = np.abs(values) > threshold
    if above.size < run:
        return None
    runs = np.convolve(above.astype(int), np.ones(run, dtype=int), mode="valid") == run
    hits = np.flatnonzero(runs)
    return float(t[hits[0]]) if hits.size else None


def align(
    predicted_t: npt.ArrayLike,
    predicted: npt.ArrayLike,
    measured_t: npt.ArrayLike,
    measured: npt.ArrayLike,
    motion_start: float,
    motion_end: float,
) -> TimeAlignment:
    """Shift that lines the measured height up with the predicted one (both [m]) over the motion."""
    tp, hp = np.asarray(predicted_t, float), np.asarray(predicted, float)
    tm, hm = np.asarray(measured_t, float), np.asarray(measured, float)
    threshold = min(ONSET_THRESHOLD, 0.5 * float(np.max(np.abs(hp))))
    predicted_onset = first_run_above(tp, hp, threshold, 1)
    measured_onset = first_run_above(tm, hm, threshold, ONSET_RUN)
    if predicted_onset is None or threshold <= 0:
        raise InputError(
            "The predicted height never leaves zero, so there is no onset to align on."
        )
    if measured_onset is None:
        raise InputError(
            f"The measured height never exceeds {threshold * 1e3:.3g} mm for {ONSET_RUN} samples, "
            "so there is no onset to align on."
        )
    coarse = measured_onset - predicted_onset
    window = (motion_start - QUIET_LEAD, motion_end)
    inside = (tp >= window[0]) & (tp <= window[1])
    shifts, scores = _correlations(tp[inside], hp[inside], tm, hm, coarse)
    best = int(np.nanargmax(scores))
    shift, step = float(shifts[best]), float(shifts[1] - shifts[0])
    if 0 < best < shifts.size - 1:
        left, centre, right = scores[best - 1 : best + 2]
        curvature = left - 2 * centre + right
        if curvature < 0:
            shift += 0.5 * step * (left - right) / curvature
    return TimeAlignment(shift, float(coarse), float(scores[best]), window)


def _correlations(
    t_window: np.ndarray, reference: np.ndarray, tm: np.ndarray, hm: np.ndarray, coarse: float
) -> tuple[np.ndarray, np.ndarray]:
    """The shifts within ±SEARCH_HALF_WIDTH of ``coarse`` and the correlation r of each.

    The shift grid divides the (uniform) trajectory step into q ≤ SEARCH_STEP parts, so every shifted
    sample t_i + s_k lies on one fine grid: the measured height is interpolated there once, and the
    sums Σ p m and Σ m² for all shifts are strided dot products (nan where m is zero).
    """
    n = t_window.size
    dt = (t_window[-1] - t_window[0]) / (n - 1) if n > 1 else SEARCH_STEP
    q = max(1, int(np.ceil(dt / SEARCH_STEP - 1e-6)))
    step = dt / q
    half = round(SEARCH_HALF_WIDTH / step)
    shifts = coarse + step * np.arange(-half, half + 1)
    grid = t_window[0] + shifts[0] + step * np.arange(q * (n - 1) + 2 * half + 1)
    measured = np.interp(grid, tm, hm)
    samples = np.lib.stride_tricks.sliding_window_view(measured, q * (n - 1) + 1)[:, ::q]
    product = np.einsum("kn,n->k", samples, reference)
    scale = np.sqrt(np.einsum("kn,kn->k", samples, samples) * (reference @ reference))
    with np.errstate(invalid="ignore", divide="ignore"):
        return shifts, np.where(scale > 0, product / scale, np.nan)
