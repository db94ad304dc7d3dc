"""Predicted against measured height for one trace: alignment, peaks, NRMSE, free-decay frequency.

Windows on the measurement clock, after the fitted time shift s (:mod:`.time_alignment`):
``motion`` is the commanded motion [t_start + s, t_end + s]; ``decay`` runs from the motion end to the
end of the record; the free-decay fits start ``DECAY_SETTLE`` after the motion end. The prediction is
interpolated onto the measured samples.

NRMSE = RMS(predicted − measured) / RMS(measured) over the window: 0 is a perfect match, 1 is no better
than predicting a flat surface.
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from sloshtray.control.slosh_measures import nrmse, peak_and_residual
from sloshtray.sim.replay.drive import Replay
from sloshtray.sim.replay.measured_trace import MeasuredTrace
from sloshtray.sim.replay.stokes_damping import DecayFit, fit_decay
from sloshtray.sim.replay.time_alignment import TimeAlignment, align

DECAY_SETTLE = 1.0  # [s] after the motion end before the free decay is fitted


@dataclass(frozen=True)
class TraceComparison:
    """Per-trace figures (SI units; frequencies in Hz where the name says so)."""

    stem: str
    motion_type: str
    model_frequency_hz: float
    peak_predicted: float
    residual_predicted: float
    max_tilt: float
    max_vertical_acceleration_ratio: float
    tracked_point_height: float
    damping_ratios: list[float]
    shift: float | None = None
    coarse_shift: float | None = None
    alignment_correlation: float | None = None
    peak_measured: float | None = None
    nrmse_motion: float | None = None
    nrmse_decay: float | None = None
    decay_frequency_measured_hz: float | None = None
    decay_frequency_predicted_hz: float | None = None
    decay_damping_measured: float | None = None
    decay_amplitude_measured: float | None = None
    decay_amplitude_predicted: float | None = None
    decay_window: float | None = None

    def record(self) -> dict[str, Any]:
        """A flat JSON-ready dict, as ``replay --json`` writes it: the heights in mm (named so)."""
        return in_mm(asdict(self))


HEIGHTS = (
    "peak_predicted",
    "residual_predicted",
    "peak_measured",
    "decay_amplitude_measured",
    "decay_amplitude_predicted",
)
"""The fields that are wall heights [m]; the JSON gives them in mm, as every file gives elevations."""


def in_mm(fields: dict[str, Any]) -> dict[str, Any]:
    """``fields`` with each height of :data:`HEIGHTS` [m] renamed ``<name>_mm`` and in mm."""
    return {
        f"{key}_mm" if key in HEIGHTS else key: value * 1e3
        if key in HEIGHTS and value is not None
        else value
        for key, value in fields.items()
    }


def motion_type(stem: str) -> str:
    """The motion type of an AntiSloshing stem: the part before ``_2D``/``_3D`` (e.g. ``Tilt_RD``)."""
    match = re.match(r"(.+?)_[23]D(_|$)", stem)
    return match.group(1) if match else stem


def window_nrmse(measured: np.ndarray, predicted: np.ndarray) -> float | None:
    """RMS(predicted − measured) / RMS(measured) over a window, as
    :func:`~sloshtray.control.slosh_measures.nrmse` (same argument order); None for an empty or
    all-zero window."""
    if measured.size == 0 or not np.any(measured):
        return None
    return nrmse(measured, predicted)


def predicted_decay(prediction: Replay, start: float, end: float, omega: float) -> DecayFit | None:
    """Free-decay fit of the larger predicted wall component over [start, end] (trajectory clock)."""
    inside = (prediction.t >= start) & (prediction.t <= end)
    components = prediction.elevation[inside]
    if components.shape[0] == 0:
        return None
    strongest = int(np.argmax(np.sqrt(np.mean(components**2, axis=0))))
    return fit_decay(prediction.t[inside][::4], components[::4, strongest], omega)


def compare(trace: MeasuredTrace, prediction: Replay, model_omega: float) -> TraceComparison:
    """All per-trace figures; the measured ones only when the trace has a height.

    ``model_omega`` [rad/s] is the model's first-mode frequency, the guess of the decay fits.
    """
    start, end = prediction.motion_window
    # DESIGN.md's measures; the height is zero before the motion starts, so "t ≤ end" is the move.
    peaks, residuals = peak_and_residual(
        prediction.t, prediction.height, end, 2 * np.pi / model_omega
    )
    peak, residual = float(peaks), float(residuals)
    base = TraceComparison(
        stem=trace.stem,
        motion_type=motion_type(trace.stem),
        model_frequency_hz=model_omega / (2 * np.pi),
        peak_predicted=peak,
        residual_predicted=residual,
        max_tilt=float(np.max(np.abs(prediction.tilt))),
        max_vertical_acceleration_ratio=prediction.max_vertical_acceleration_ratio,
        tracked_point_height=prediction.tracked_point_height,
        damping_ratios=[float(z) for z in prediction.damping_ratios],
    )
    if not trace.has_height:
        return base
    alignment = align(prediction.t, prediction.height, trace.height_t, trace.height, start, end)
    return measured_figures(base, trace, prediction, alignment, model_omega)


def measured_figures(
    base: TraceComparison,
    trace: MeasuredTrace,
    prediction: Replay,
    alignment: TimeAlignment,
    model_omega: float,
) -> TraceComparison:
    """``base`` completed with the figures that need the measured height and the alignment."""
    s = alignment.shift
    tm, hm = trace.height_t, trace.height
    start, end = prediction.motion_window
    hp = np.interp(tm - s, prediction.t, prediction.height)
    motion = (tm >= start + s) & (tm <= end + s)
    decay = tm > end + s
    free = tm >= end + s + DECAY_SETTLE
    measured_fit = fit_decay(tm[free], hm[free], model_omega)
    predicted_fit = (
        predicted_decay(prediction, end + DECAY_SETTLE, tm[-1] - s, model_omega)
        if free.any()
        else None
    )
    fields = asdict(base)
    fields.update(
        shift=s,
        coarse_shift=alignment.coarse_shift,
        alignment_correlation=alignment.correlation,
        peak_measured=float(hm[motion].max()) if motion.any() else None,
        nrmse_motion=window_nrmse(hm[motion], hp[motion]),
        nrmse_decay=window_nrmse(hm[decay], hp[decay]),
        decay_window=float(tm[-1] - (end + s + DECAY_SETTLE)),
    )
    if measured_fit is not None:
        fields.update(
            decay_frequency_measured_hz=measured_fit.frequency_hz,
            decay_damping_measured=measured_fit.zeta,
            decay_amplitude_measured=measured_fit.amplitude,
        )
    if predicted_fit is not None:
        fields.update(
            decay_frequency_predicted_hz=predicted_fit.frequency_hz,
            decay_amplitude_predicted=predicted_fit.amplitude,
        )
    return TraceComparison(**fields)
