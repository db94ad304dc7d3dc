"""Every number in a file the command line writes has its unit declared in that file, from the fixed
vocabulary: a JSON document in its ``units`` object, a CSV in its ``# units:`` line (pattern ->
unit; a pattern names the number's field or its dotted path, ``*`` any part, ``a, b`` either)."""

from __future__ import annotations

import json
from fnmatch import fnmatchcase
from pathlib import Path

from sloshtray.files import read_csv_header
from sloshtray.units import VOCABULARY

HEAD = ("schema", "sloshtray_version", "units")


def _numbers(value, name="", path=""):
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _numbers(item, key, f"{path}.{key}" if path else key)
    elif isinstance(value, list):
        for item in value:
            yield from _numbers(item, name, path)
    elif isinstance(value, int | float) and not isinstance(value, bool):
        yield name, path


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read(path: Path) -> tuple[dict, list[tuple[str, str]]]:
    """The file's units and the (field, path) of each of its numbers."""
    if path.suffix == ".json":
        document = json.loads(path.read_text())
        body = {k: v for k, v in document.items() if k not in HEAD}
        return document.get("units"), list(_numbers(body))
    lines = path.read_text().splitlines()
    header = read_csv_header(lines)
    rows = [line.split(",") for line in lines if not line.startswith("#")]
    columns = [
        name
        for k, name in enumerate(rows[0])
        if any(row[k] for row in rows[1:]) and all(_is_number(row[k]) for row in rows[1:] if row[k])
    ]
    body = {k: v for k, v in header.items() if k not in HEAD}
    return header.get("units"), [*_numbers(body), *((c, c) for c in columns)]


def assert_units_declared(path: str | Path) -> dict[str, object]:
    """Check the file; returns field -> declared unit (a text, a list per element, or a mapping by
    the row's kind)."""
    path = Path(path)
    units, numbers = _read(path)
    assert isinstance(units, dict) and units, f"{path.name} states no units"
    found = {}
    for name, where in numbers:
        pattern = next(
            (
                p
                for p in units
                if any(
                    fnmatchcase(name, a.strip()) or fnmatchcase(where, a.strip())
                    for a in p.split(",")
                )
            ),
            None,
        )
        assert pattern is not None, f"{path.name}: the number at '{where}' has no declared unit"
        unit = units[pattern]
        values = (
            unit.values() if isinstance(unit, dict) else unit if isinstance(unit, list) else [unit]
        )
        assert set(values) <= VOCABULARY, (
            f"{path.name}: '{where}' in {unit!r}, not in the vocabulary"
        )
        found[name] = unit
    return found
