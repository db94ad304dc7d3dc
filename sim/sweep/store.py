"""The sweep's CSV file: one flat row per finished point, appended at once, resumable after a crash.

Every row is written with one `write` and flushed to disk before the next point is taken, so a crash
or Ctrl-C loses at most the points still running. A re-run with the same file reads the keys of the
rows already there and skips those points; a torn last line (a crash during the write) is cut off.
The file starts with the '# schema: ...' / '# sloshtray_version: ...' lines of every CSV the command
line writes (:func:`sloshtray.files.csv_header`); a file of another schema (an older one too) is
refused, a file written before these lines existed is still resumed when its columns are this sweep's.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import os
from pathlib import Path
from typing import IO, Any

from sloshtray.errors import InputError
from sloshtray.files import csv_header, named_os_error, read_csv_text
from sloshtray.sim.sweep.grid import INPUT_COLUMNS, SweepPoint, format_value

SCHEMA = "sloshtray.sweep/2"
"""Version 2 gives its lengths in mm (``distance_mm``, ``pivot_height_mm``, ``tray_length_mm``, like
every length of a table); version 1 gave them in m (``distance``, ``pivot_height``, ``tray_length``):
:class:`~sloshtray.sim.sweep.result.SweepResult` still reads it."""
TEXT_COLUMNS = frozenset({"method", "model", "robot", "task", "sim_feasible", "error"})
"""The columns that hold text, not numbers (the others' units head the file)."""


class SweepStore:
    """Append-only CSV of sweep rows with a fixed header.

    ``fixed`` holds what every row of one sweep shares (the model's hash, the controller's modes): it
    is written into each row, and a file holding rows of other fixed values is refused, so a resume
    never takes another model's results for this one's.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        columns: list[str],
        fixed: dict[str, Any] | None = None,
    ) -> None:
        self.path = Path(path)
        self.fixed = {k: _cell(v) for k, v in (fixed or {}).items()}
        self.columns = [*columns[: len(INPUT_COLUMNS)], *self.fixed, *columns[len(INPUT_COLUMNS) :]]
        self._done: set[str] = set()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._created = not self.path.exists()
        self._lock = self._locked()
        try:
            self._header_due = self.path.stat().st_size == 0
            if not self._header_due:
                self._read_existing()
        except BaseException:
            self.close()
            raise

    def _locked(self) -> IO[str]:
        """The file, open and exclusively locked (flock): a second sweep on it is refused, so two
        never write the same points twice. The lock goes with the process, even on SIGKILL."""
        handle = self.path.open("a")
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            raise InputError(
                f"Another sweep is writing '{self.path}' (the file is locked); wait for it to "
                "finish, or give another --out."
            ) from None
        return handle

    def close(self) -> None:
        """Release the lock; a file this store created but never wrote a row to is removed."""
        if self._created and self._header_due:
            with contextlib.suppress(OSError):
                self.path.unlink()
        self._lock.close()

    def __enter__(self) -> SweepStore:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def _read_existing(self) -> None:
        data = self.path.read_bytes()
        # A crash during a write may have left a torn last line, even one cut inside a character:
        # it is left out before decoding (and cut from the file below), its point computed again.
        torn = not data.endswith(b"\n")
        whole = data[: data.rfind(b"\n") + 1] if torn else data
        try:
            text = io.StringIO(whole.decode("utf-8"), newline=None).read()  # \r\n read as \n
        except UnicodeDecodeError:
            raise InputError(
                f"The sweep file '{self.path}' is not UTF-8 text, so not a sweep to resume; give "
                "another --out or remove it."
            ) from None
        header, table, head_lines = read_csv_text(text)
        schema = header.get("schema", SCHEMA)
        if schema != SCHEMA:
            raise InputError(
                f"The sweep file '{self.path}' has schema {schema!r}, not {SCHEMA!r}, and cannot "
                "be resumed (it can still be read and plotted); give another --out or remove it."
            )
        rows = list(csv.reader(io.StringIO(table)))
        if not rows or rows[0] != self.columns:
            raise InputError(
                f"The sweep file '{self.path}' has other columns than this sweep writes; "
                "give another --out or remove it."
            )
        if torn:  # cut in place: rewriting the file would put every row at risk of the next crash
            os.truncate(self.path, len(whole))
        for line, row in enumerate(rows[1:], start=2 + head_lines):
            if len(row) != len(self.columns):
                raise InputError(
                    f"The sweep file '{self.path}', line {line}, has {len(row)} cells; "
                    f"its header has {len(self.columns)}."
                )
            record = dict(zip(self.columns, row, strict=True))
            for name, value in self.fixed.items():
                if record[name] != value:
                    raise InputError(
                        f"The sweep file '{self.path}', line {line}, was written with {name} = "
                        f"{record[name]}, this sweep has {value}; give another --out or remove it."
                    )
            self._done.add("|".join(record[c] for c in INPUT_COLUMNS))

    def is_done(self, point: SweepPoint) -> bool:
        """Whether the file already holds this point's row."""
        return point.key() in self._done

    def append(self, row: dict[str, Any]) -> None:
        """Write one finished point's row and flush it to disk."""
        row = {**row, **self.fixed}
        unknown = set(row) - set(self.columns)
        if unknown:
            raise ValueError(f"row has columns the header does not: {sorted(unknown)}")
        if self._header_due:  # written with the first row, so a failed start leaves no file
            names = self._format_row(dict(zip(self.columns, self.columns, strict=True)))
            numeric = [c for c in self.columns if c not in TEXT_COLUMNS]
            self._write_text(csv_header(SCHEMA, {}, numeric) + names, "w")
            self._header_due = False
        self._write_text(self._format_row(row), "a")
        self._done.add("|".join(format_value(row[c]) for c in INPUT_COLUMNS))

    def _format_row(self, row: dict[str, Any]) -> str:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow([_cell(row.get(c, "")) for c in self.columns])
        return buffer.getvalue()

    def _write_text(self, text: str, mode: str) -> None:
        try:
            with self.path.open(mode, encoding="utf-8") as handle:
                handle.write(text)
                handle.flush()
                os.fsync(handle.fileno())
        except OSError as exc:  # a full disk names no file; the sentence names the sweep's
            raise named_os_error(exc, self.path) from exc


def _cell(value: Any) -> str:
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return format_value(value)
    return "" if value is None else str(value)


def read_rows(path: str | os.PathLike[str]) -> list[dict[str, str]]:
    """All rows of a sweep file as dicts of text, after its header lines."""
    from sloshtray.sim.sweep.result import SweepResult

    return SweepResult.read(path).to_record()
