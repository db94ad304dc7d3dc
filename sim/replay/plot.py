"""Figures of the replay: measured against predicted height per trace, and the batch summary."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshtray.figures import pyplot
from sloshtray.sim.replay.drive import Replay
from sloshtray.sim.replay.measured_trace import MeasuredTrace
from sloshtray.sim.replay.trace_comparison import TraceComparison

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_paths(folder: Path, stems: Sequence[str]) -> tuple[list[Path], Path]:
    """Where a batch's figures go in ``folder``: one PNG per trace stem, and the summary's."""
    return [folder / f"{stem}.png" for stem in stems], folder / "summary.png"


def trace_figure(trace: MeasuredTrace, prediction: Replay, comparison: TraceComparison) -> Figure:
    """Measured and predicted height [mm] over the measurement clock, the commanded motion shaded."""
    plt = pyplot()
    shift = comparison.shift or 0.0
    start, end = prediction.motion_window
    fig, ax = plt.subplots(figsize=(11, 4))
    if trace.has_height:
        ax.plot(trace.height_t, trace.height * 1e3, lw=0.9, label="measured")
        t_end = trace.height_t[-1]
    else:
        t_end = end + shift + 10.0
    keep = prediction.t + shift <= t_end
    ax.plot(
        prediction.t[keep] + shift,
        prediction.height[keep] * 1e3,
        lw=1.2,
        label="predicted (linear, max over the wall)",
    )
    ax.axvspan(start + shift, end + shift, color="0.9", zorder=0, label="commanded motion")
    ax.set_xlim(max(0.0, start + shift - 2.0), t_end)
    ax.set_xlabel("time on the measurement clock [s]" if trace.has_height else "time [s]")
    ax.set_ylabel("wall height [mm]")
    title = f"{trace.stem}: peak predicted {comparison.peak_predicted * 1e3:.1f} mm"
    if comparison.peak_measured is not None:
        title += (
            f", measured {comparison.peak_measured * 1e3:.1f} mm; NRMSE motion "
            f"{comparison.nrmse_motion:.2f}; shift {shift:.3f} s"
        )
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return fig


def summary_figure(
    comparisons: Sequence[TraceComparison], rows: Sequence[dict[str, Any]]
) -> Figure:
    """Predicted against measured peak per trace, coloured by motion type, and NRMSE per type."""
    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.8))
    types = [r["motion_type"] for r in rows]
    for name in types:
        members = [c for c in comparisons if c.motion_type == name and c.peak_measured is not None]
        left.plot(
            [c.peak_measured * 1e3 for c in members],
            [c.peak_predicted * 1e3 for c in members],
            "o",
            label=name,
        )
    top = max([c.peak_measured or 0 for c in comparisons] + [c.peak_predicted for c in comparisons])
    left.plot(
        [0, top * 1e3 * 1.05], [0, top * 1e3 * 1.05], "k--", lw=0.8, label="predicted = measured"
    )
    left.set_xlabel("measured peak [mm]")
    left.set_ylabel("predicted peak [mm]")
    left.set_title("Peak wall height per trace", fontsize=9)
    left.legend(fontsize=8)
    x = np.arange(len(rows))
    right.bar(x - 0.2, [r["nrmse_motion"] or 0 for r in rows], 0.4, label="during the motion")
    right.bar(x + 0.2, [r["nrmse_decay"] or 0 for r in rows], 0.4, label="free decay")
    right.set_xticks(x, types, rotation=30, fontsize=8)
    right.set_ylabel("NRMSE (RMS error / RMS measured)")
    right.set_title("Mean NRMSE per motion type", fontsize=9)
    right.legend(fontsize=8)
    fig.suptitle(
        f"Replay of {len(comparisons)} measured trace{'' if len(comparisons) == 1 else 's'}: the pendulum model against the heights"
    )
    fig.tight_layout()
    return fig
