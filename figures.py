"""What every figure of the command line shares: matplotlib's pyplot on the Agg backend (no display
needed, imported only when a figure is drawn) and saving a built figure atomically, then closing it.

Each figure module builds its figure in a ``*_figure`` function (so tests check titles and labels on
the Figure object) and saves it with :func:`save`.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from sloshtray.files import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def pyplot() -> Any:
    """``matplotlib.pyplot`` with the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Figure, path: str | os.PathLike[str], dpi: int = 120) -> None:
    """Write ``fig`` to ``path`` (atomically, the format of its suffix) and close it."""
    try:
        save_figure(fig, path, dpi=dpi)
    finally:
        pyplot().close(fig)


def mark_end_of_move(ax: Any, duration: float) -> None:
    """The end of the move [s] as a labelled grey vertical line."""
    ax.axvline(duration, color="0.6", lw=0.8, label="end of the move")


def legend(ax: Any, **options: Any) -> None:
    """The axes' legend with one entry per label (lines drawn in groups share one label)."""
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))
    ax.legend(list(unique.values()), list(unique), **options)
