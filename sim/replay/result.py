"""The result of a replay: per trace the prediction, the comparison with the measurement and the
sensitivity to the assumptions; the model's record and the batch summary (``st.replay`` returns it,
``sloshtray replay`` writes its JSON, table and figures through it)."""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from sloshtray.sim.replay.drive import Replay
from sloshtray.sim.replay.measured_trace import MeasuredTrace
from sloshtray.sim.replay.trace_comparison import TraceComparison


@dataclass(frozen=True)
class TraceReplay:
    """One trace: the measurement, the model's prediction (arrays), the figures comparing them, and
    ``sensitivity``: the main figures again under each alternative assumption (label -> figures)."""

    trace: MeasuredTrace
    prediction: Replay
    comparison: TraceComparison
    sensitivity: dict[str, dict[str, float | None]]

    def to_record(self) -> dict[str, Any]:
        """The trace's entry of the JSON: the comparison's figures and the sensitivity."""
        return self.comparison.record() | {"sensitivity": self.sensitivity}


@dataclass(frozen=True)
class ReplayResult:
    """All traces of one replay, with the record of the model and assumptions they share."""

    model: dict[str, Any]
    traces: tuple[TraceReplay, ...]

    @property
    def comparison(self) -> TraceComparison:
        """The first (for one trace: the) trace's comparison."""
        return self.traces[0].comparison

    @property
    def prediction(self) -> Replay:
        """The first (for one trace: the) trace's prediction."""
        return self.traces[0].prediction

    @cached_property
    def summary(self) -> list[dict[str, Any]]:
        """One row per motion type: counts and mean figures (:func:`.summary.summary_rows`)."""
        from sloshtray.sim.replay.summary import summary_rows

        return summary_rows([t.comparison for t in self.traces])

    def table(self) -> str:
        """The summary as a Markdown table (heights in mm), as ``replay --table`` writes it."""
        from sloshtray.sim.replay.summary import markdown_table

        return markdown_table(self.summary)

    def to_record(self) -> dict[str, Any]:
        """The JSON of ``sloshtray replay --json``: model, traces, summary."""
        return {
            "model": self.model,
            "traces": [t.to_record() for t in self.traces],
            "summary": self.summary,
        }

    def plot(self, path: str | os.PathLike[str]) -> None:
        """Measured against predicted height: for one trace the figure at ``path``; for several, one
        figure per trace and the summary in the folder ``path`` (:func:`.plot.plot_paths`)."""
        from sloshtray.figures import save
        from sloshtray.sim.replay.plot import plot_paths, summary_figure, trace_figure

        if len(self.traces) == 1:
            one = self.traces[0]
            save(trace_figure(one.trace, one.prediction, one.comparison), path, dpi=110)
            return
        paths, summary_path = plot_paths(Path(path), [t.trace.stem for t in self.traces])
        for one, figure_path in zip(self.traces, paths, strict=True):
            figure = trace_figure(one.trace, one.prediction, one.comparison)
            save(figure, figure_path, dpi=110)
        comparisons = [t.comparison for t in self.traces]
        save(summary_figure(comparisons, self.summary), summary_path, dpi=110)
