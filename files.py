"""Output files that appear whole or not at all, and the checks on output paths made before any work.

A regular file is written to a hidden temporary file beside it and moved into place only when the
writer's block succeeds; inside :func:`published_together` (the command line wraps every command in
it) the move waits until the whole command has succeeded, so a command that fails leaves none of its
outputs. A symlink is followed (its target is written); a special file (``/dev/null``, a FIFO, a
device) is written in place, since it cannot be replaced. A failure of any kind, an OSError such as a
full disk, or SIGTERM (which the command line turns into :class:`~sloshtray.errors.Terminated`)
removes the temporary file.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import os
import stat
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from sloshtray.errors import InputError, SloshtrayError

PathLike = str | os.PathLike[str]

_pending: list[list[tuple[str, Path]]] = []
"""Stack of open :func:`published_together` blocks: (temporary file, target) moves waiting."""


def _is_special(path: Path) -> bool:
    """Whether ``path`` exists and is not a regular file or folder (a device, FIFO or socket)."""
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


def check_output_path(path: PathLike | None) -> None:
    """Refuse, before any work, an output path that cannot become a file (InputError naming it)."""
    if path is None:
        return
    target = Path(os.path.realpath(path))
    if target.is_dir():
        raise InputError(f"The output '{path}' is a folder, not a file name.")
    if _is_special(target):
        return
    with contextlib.suppress(OSError):
        limit = os.pathconf(_existing_parent(target), "PC_NAME_MAX")
        if len(target.name.encode()) > limit:
            raise InputError(
                f"The output '{path}' has a file name longer than its folder allows ({limit} bytes)."
            )
    for parent in target.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InputError(f"The output '{path}' lies under '{parent}', which is a file.")
            if not os.access(parent, os.W_OK):
                raise InputError(f"The output '{path}' cannot be written: '{parent}' is read-only.")
            return


def _existing_parent(target: Path) -> Path:
    return next((p for p in target.parents if p.is_dir()), Path("/"))


def _same_file(a: PathLike, b: PathLike) -> bool:
    """Whether two paths name one file (after symlinks), existing or not."""
    real_a, real_b = os.path.realpath(a), os.path.realpath(b)
    if real_a == real_b:
        return True
    with contextlib.suppress(OSError):
        return os.path.samefile(real_a, real_b)
    return False


def check_outputs(
    outputs: Mapping[str, PathLike | None], inputs: Mapping[str, PathLike | None] | None = None
) -> None:
    """Refuse, before any work, outputs that cannot be written, that name one file twice, or that
    would overwrite an input. Keys are the option names the sentence uses ('--json', 'MODEL')."""
    given = {name: path for name, path in outputs.items() if path is not None}
    for path in given.values():
        check_output_path(path)
    names = list(given)
    for i, first in enumerate(names):
        for second in names[i + 1 :]:
            if _same_file(given[first], given[second]) and not _is_special(Path(given[first])):
                raise InputError(
                    f"{first} and {second} both name '{given[first]}'; give each output its own file."
                )
    for input_name, input_path in (inputs or {}).items():
        if input_path is None or not os.path.exists(input_path):
            continue
        for name, path in given.items():
            if _same_file(path, input_path) and not _is_special(Path(path)):
                raise InputError(
                    f"{name} '{path}' is the input {input_name}; writing it would destroy the input."
                )


@contextlib.contextmanager
def published_together() -> Iterator[None]:
    """Hold back every atomic output written inside the block until the block succeeds.

    On success all of them are moved into place; on any failure (or SIGTERM) none is, and their
    temporary files are removed.
    """
    moves: list[tuple[str, Path]] = []
    _pending.append(moves)
    try:
        yield
    except BaseException:
        for tmp_name, _ in moves:
            _remove(tmp_name)
        raise
    finally:
        _pending.remove(moves)
    for i, (tmp_name, target) in enumerate(moves):
        try:
            os.replace(tmp_name, target)
        except BaseException:
            for name, _ in moves[i:]:
                _remove(name)
            raise


def _remove(tmp_name: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(tmp_name)


def _publish(tmp_name: str, target: Path, now: bool) -> None:
    """Give the finished file the mode a plain open() would (mkstemp makes it owner-only), then move
    it into place, or queue the move in the innermost :func:`published_together` block."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp_name, 0o666 & ~umask)
    if _pending and not now:
        _pending[-1].append((tmp_name, target))
    else:
        os.replace(tmp_name, target)


def named_os_error(error: OSError, target: PathLike, tmp_name: str | None = None) -> OSError:
    """The OSError naming the output (a write error names no file, a failed move the temporary)."""
    if error.filename is None or error.filename == tmp_name:
        return type(error)(error.errno, error.strerror or str(error), str(target))
    return error


@contextlib.contextmanager
def _temporary(target: Path, suffix: str, now: bool) -> Iterator[str]:
    """A temporary file beside ``target``: published on success, removed on any failure."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{target.stem[:40]}.", suffix=suffix, dir=target.parent
        )
    except OSError as exc:  # it names the temporary file, which the user never heard of
        raise type(exc)(exc.errno, exc.strerror, str(target)) from exc
    os.close(fd)
    try:
        yield tmp_name
        _publish(tmp_name, target, now)
    except OSError as exc:
        _remove(tmp_name)
        raise named_os_error(exc, target, tmp_name) from exc
    except BaseException:
        _remove(tmp_name)
        raise


@contextlib.contextmanager
def atomic_output(path: PathLike, mode: str = "w", *, now: bool = False) -> Iterator[IO]:
    """Open ``path`` for writing so that it appears whole or not at all (see the module's text).

    ``now`` moves the file into place at the end of the block even inside
    :func:`published_together` (for a cache, whose entries are worth keeping anyway).
    """
    check_output_path(path)
    target = Path(os.path.realpath(path))
    if _is_special(target):
        try:
            with open(target, mode) as handle:
                yield handle
        except OSError as exc:
            raise named_os_error(exc, target) from exc
        return
    with _temporary(target, ".part", now) as tmp_name, open(tmp_name, mode) as handle:
        yield handle


@contextlib.contextmanager
def atomic_path(path: PathLike) -> Iterator[Path]:
    """A path for a writer that wants a file name (savefig, rerun); it keeps ``path``'s suffix.

    The file at the yielded path is moved onto ``path`` when the block succeeds; a special file is
    written in place.
    """
    check_output_path(path)
    target = Path(os.path.realpath(path))
    if _is_special(target):
        try:
            yield target
        except OSError as exc:
            raise named_os_error(exc, target) from exc
        return
    with _temporary(target, f".part{target.suffix}", now=False) as tmp_name:
        yield Path(tmp_name)


def _non_finite_field(value: Any, where: str = "") -> str | None:
    """The path of the first NaN or infinite number in a JSON-ready value, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return where or "(the value)"
    items = (
        value.items()
        if isinstance(value, dict)
        else enumerate(value)
        if isinstance(value, list | tuple)
        else ()
    )
    for key, item in items:
        found = _non_finite_field(
            item, f"{where}.{key}" if isinstance(key, str) else f"{where}[{key}]"
        )
        if found:
            return found
    return None


def check_finite(record: Any, consequence: str = "there is no result") -> None:
    """Refuse a JSON-ready result holding NaN or inf (SloshtrayError naming the field and saying
    ``consequence``): a command prints or writes such a result never, so it never exits 0 with one."""
    found = _non_finite_field(record)
    if found is not None:
        raise SloshtrayError(
            f"The result field '{found.lstrip('.')}' is not a finite number, so {consequence}; "
            "the inputs are outside what the model can compute."
        )


def versioned(record: Mapping[str, Any], schema: str) -> dict[str, Any]:
    """``record`` headed by its schema id (e.g. "sloshtray.plan/1"), the sloshtray version that
    wrote it, as every JSON document and CSV header of the command line is, and the units of its
    numbers (:func:`sloshtray.units.units_of`)."""
    from sloshtray import __version__
    from sloshtray.units import units_of

    body = {key: value for key, value in record.items() if key != "units"}
    units = record["units"] if "units" in record else units_of(body)
    return {"schema": schema, "sloshtray_version": __version__, "units": units, **body}


def csv_header(schema: str, fields: Mapping[str, Any], columns: Sequence[str]) -> str:
    """The head of every CSV the command line writes: '# key: value' lines (JSON values) giving
    the schema id, the version, the units of ``columns`` and of the numbers in ``fields``
    (:func:`versioned`), then ``fields``, before the column names. :func:`read_csv_header` reads them
    back; a file without them has none."""
    from sloshtray.units import column_units

    return header_lines(versioned({"units": column_units(list(columns), fields), **fields}, schema))


def header_lines(fields: Mapping[str, Any]) -> str:
    """'# key: value' lines (JSON values) of a CSV head, as :func:`csv_header` writes them."""
    return "".join(f"# {key}: {json.dumps(value)}\n" for key, value in fields.items())


def read_csv_header(lines: list[str]) -> dict[str, Any]:
    """The '# key: value' lines of a CSV head (:func:`csv_header`) as a dict ({} without them)."""
    header = {}
    for line in lines:
        if line.startswith("# ") and ": " in line:
            key, value = line[2:].split(": ", 1)
            try:
                header[key] = json.loads(value)
            except json.JSONDecodeError:
                header[key] = value
    return header


def read_csv_text(text: str) -> tuple[dict[str, Any], str, int]:
    """A CSV's text split after its head: the '# key: value' lines (:func:`csv_header`) as a dict
    ({} without them), the table that follows (the rest of the text exactly, its line ends kept)
    and the number of head lines. Line ends of any kind (\\n, \\r\\n) are taken whole."""
    lines = text.splitlines(keepends=True)
    head = list(itertools.takewhile(lambda line: line.startswith("#"), lines))
    header = read_csv_header([line.rstrip("\r\n") for line in head])
    return header, "".join(lines[len(head) :]), len(head)


def write_json(
    path: PathLike, record: Mapping[str, Any], *, schema: str, now: bool = False
) -> None:
    """Write a JSON document atomically, headed by ``schema`` and the version (:func:`versioned`;
    ``now``: see :func:`atomic_output`); a NaN or infinite number in it is a SloshtrayError naming
    the field, never a file claiming a result it lacks."""
    record = versioned(record, schema)
    check_finite(record, f"'{path}' was not written")
    with atomic_output(path, now=now) as handle:
        json.dump(record, handle, indent=2, allow_nan=False)
        handle.write("\n")


def plot_format(path: PathLike) -> str:
    """The figure format a plot path asks for: its suffix (png for a special file like /dev/null)."""
    suffix = Path(path).suffix.lstrip(".").lower()
    return suffix or ("png" if _is_special(Path(os.path.realpath(path))) else "")


def check_plot_path(option: str, path: PathLike | None) -> None:
    """Refuse, before any work, a plot file whose suffix matplotlib cannot write (one sentence that
    lists the formats it can)."""
    if path is None:
        return
    from matplotlib.backend_bases import FigureCanvasBase

    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    chosen = plot_format(path)
    if chosen not in formats:
        problem = f"'.{chosen}' is not one of" if chosen else "has no suffix naming one of"
        raise InputError(f"{option} '{path}' {problem} the plot formats {', '.join(formats)}.")


def save_figure(figure: Any, path: PathLike, dpi: int = 120) -> None:
    """Save a matplotlib figure atomically, in the format of ``path``'s suffix."""
    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=dpi, format=plot_format(path) or "png")
