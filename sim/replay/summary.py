"""The batch summary: per-trace records grouped by motion type, as rows and as a Markdown table."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from sloshtray.sim.replay.trace_comparison import TraceComparison, in_mm


def _mean(values: Sequence[float | None]) -> float | None:
    present = [v for v in values if v is not None]
    return float(np.mean(present)) if present else None


def summary_rows(comparisons: Sequence[TraceComparison]) -> list[dict[str, Any]]:
    """One row per motion type (in order of first appearance): counts and means of the figures
    (heights in mm, named ``_mm``)."""
    groups: dict[str, list[TraceComparison]] = {}
    for c in comparisons:
        groups.setdefault(c.motion_type, []).append(c)
    rows = []
    for name, members in groups.items():
        ratios = [
            c.peak_predicted / c.peak_measured for c in members if c.peak_measured is not None
        ]
        rows.append(
            in_mm(
                {
                    "motion_type": name,
                    "traces": len(members),
                    "peak_measured": _mean([c.peak_measured for c in members]),
                    "peak_predicted": _mean([c.peak_predicted for c in members]),
                    "peak_ratio_mean": _mean(ratios),
                    "peak_ratio_min": min(ratios) if ratios else None,
                    "peak_ratio_max": max(ratios) if ratios else None,
                    "nrmse_motion": _mean([c.nrmse_motion for c in members]),
                    "nrmse_decay": _mean([c.nrmse_decay for c in members]),
                    "decay_frequency_measured_hz": _mean(
                        [c.decay_frequency_measured_hz for c in members]
                    ),
                    "model_frequency_hz": _mean([c.model_frequency_hz for c in members]),
                    "decay_damping_measured": _mean([c.decay_damping_measured for c in members]),
                    "damping_model": _mean([c.damping_ratios[0] for c in members]),
                    "decay_amplitude_measured": _mean(
                        [c.decay_amplitude_measured for c in members]
                    ),
                    "decay_amplitude_predicted": _mean(
                        [c.decay_amplitude_predicted for c in members]
                    ),
                }
            )
        )
    return rows


def _cell(value: float | None, scale: float = 1.0, digits: int = 1) -> str:
    return "–" if value is None else f"{value * scale:.{digits}f}"


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """The summary rows as a Markdown table (heights in mm)."""
    header = (
        "| motion type | n | peak meas. mm | peak pred. mm | pred/meas (min–max) | NRMSE motion "
        "| NRMSE decay | f1 decay meas. Hz | f1 model Hz | ζ1 fitted | ζ1 model | decay amp. "
        "meas./pred. mm |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    )
    lines = [header]
    for r in rows:
        ratio = (
            "–"
            if r["peak_ratio_mean"] is None
            else f"{r['peak_ratio_mean']:.2f} ({r['peak_ratio_min']:.2f}–{r['peak_ratio_max']:.2f})"
        )
        lines.append(
            f"| {r['motion_type']} | {r['traces']} | {_cell(r['peak_measured_mm'])} "
            f"| {_cell(r['peak_predicted_mm'])} | {ratio} | {_cell(r['nrmse_motion'], digits=2)} "
            f"| {_cell(r['nrmse_decay'], digits=2)} "
            f"| {_cell(r['decay_frequency_measured_hz'], digits=3)} "
            f"| {_cell(r['model_frequency_hz'], digits=3)} "
            f"| {_cell(r['decay_damping_measured'], digits=4)} "
            f"| {_cell(r['damping_model'], digits=4)} "
            f"| {_cell(r['decay_amplitude_measured_mm'])} / "
            f"{_cell(r['decay_amplitude_predicted_mm'])} |"
        )
    return "\n".join(lines)
