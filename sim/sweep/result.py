"""The result of a sweep: its CSV read back as arrays (``st.sweep`` returns it; ``sweep --plot`` draws
its heat maps through it).

The CSV is written row by row as points finish (:mod:`.store`, resumable), so the file is the
source: :meth:`SweepResult.read` takes it whole, ``to_csv()`` gives its text back byte for byte (the
store's own header and cell formats; a ``sloshtray.sweep/1`` file comes back with its tray length
converted to mm), ``to_record()`` its rows as the text dicts a CSV reader gives.
"""

from __future__ import annotations

import csv
import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sloshtray.files import header_lines, read_csv_text
from sloshtray.sim.sweep.grid import format_value
from sloshtray.sim.sweep.store import SCHEMA, TEXT_COLUMNS
from sloshtray.units import column_units


@dataclass(frozen=True)
class SweepResult:
    """The rows of a sweep file: ``header`` its '# key: value' lines (schema, sloshtray_version,
    units; empty for a file written before them), ``columns`` the column names, ``cells`` (rows,
    columns) the text of every cell as written."""

    header: dict[str, Any]
    columns: tuple[str, ...]
    cells: np.ndarray

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> SweepResult:
        """The sweep file at ``path``."""
        text = Path(path).read_text()
        if text and not text.endswith("\n"):  # torn by a crash: not a row (resume cuts it)
            text = text[: text.rfind("\n") + 1]
        header, rest, _ = read_csv_text(text)
        table = list(csv.reader(io.StringIO(rest)))
        columns = tuple(table[0]) if table else ()
        cells = np.array(table[1:], dtype=str).reshape(len(table) - 1 if table else 0, len(columns))
        return _upgraded(cls(header, columns, cells))

    def __len__(self) -> int:
        return self.cells.shape[0]

    def text(self, name: str) -> np.ndarray:
        """The cells of column ``name`` as written (str array)."""
        if name not in self.columns:
            raise KeyError(f"the sweep has no column {name!r}; it has {', '.join(self.columns)}")
        return self.cells[:, self.columns.index(name)]

    def column(self, name: str) -> np.ndarray:
        """Column ``name`` as floats (NaN where the cell is empty: not computed, or the point
        failed); its unit is the file's ``units`` entry."""
        return np.array([float(v) if v != "" else np.nan for v in self.text(name)])

    @property
    def units(self) -> dict[str, str]:
        """The file's ``units`` (pattern -> unit; :mod:`sloshtray.units`)."""
        return dict(self.header.get("units", {}))

    def unit(self, name: str) -> str | None:
        """The unit of column ``name`` as the file states it (None in a file without units)."""
        from sloshtray.units import unit_of

        return unit_of(name, self.units)

    @property
    def failed(self) -> np.ndarray:
        """Per row: the point has an error recorded."""
        return self.text("error") != ""

    def to_record(self) -> list[dict[str, str]]:
        """The rows as text dicts, as a CSV reader of the file gives them."""
        return [dict(zip(self.columns, row, strict=True)) for row in self.cells.tolist()]

    def to_csv(self) -> str:
        """The file's text: its header lines, the column names and the rows, as the sweep wrote them."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(self.cells.tolist())
        return header_lines(self.header) + buffer.getvalue()

    def plot(self, path: str | os.PathLike[str], title: str = "") -> None:
        """Heat maps over (tray mass, duration), failed or infeasible points marked (``sweep --plot``)."""
        from sloshtray.sim.sweep.plot import plot_sweep

        plot_sweep(self, path, title)


OLD_LENGTH_COLUMNS = {
    "tray_length": "tray_length_mm",
    "distance": "distance_mm",
    "pivot_height": "pivot_height_mm",
}
"""The length columns in m of a ``sloshtray.sweep/1`` file (or one without a schema line), and their
names in mm since ``sloshtray.sweep/2``."""


def _upgraded(result: SweepResult) -> SweepResult:
    """An older sweep file as the current schema: its length columns in m converted to mm."""
    old = [c for c in result.columns if c in OLD_LENGTH_COLUMNS]
    if not old:
        return result
    cells = result.cells.copy()
    for name in old:
        k = result.columns.index(name)
        cells[:, k] = [v if v == "" else format_value(float(v) * 1e3) for v in cells[:, k]]
    columns = tuple(OLD_LENGTH_COLUMNS.get(c, c) for c in result.columns)
    header = dict(result.header)
    if header:
        header["schema"] = SCHEMA
        header["units"] = column_units([c for c in columns if c not in TEXT_COLUMNS])
    return SweepResult(header, columns, cells)
