"""The schema of the pendulum-model JSON (DESIGN.md), checked whole, once, when a model is read.

:func:`schema_problems` returns one sentence per field that is missing, of the wrong type, not a
finite number, outside its physical range, or of a size that disagrees with the number of pendulums;
the reader refuses the document with all of them, so nothing downstream ever sees a NaN, a zero
total mass, a non-positive g or a silently reshaped elevation output.
"""

from __future__ import annotations

import math
from typing import Any

from sloshtray.defaults import MAX_LENGTH

MASS_LIMIT = 1e4  # [kg] far above any glass of liquid a UR3e can carry, far below overflow
LENGTH_LIMIT = MAX_LENGTH  # [m] the one bound of every length the project takes
INERTIA_LIMIT = 1e6  # [kg m^2]
DENSITY_LIMIT = 1e5  # [kg/m^3]
GRAVITY_MIN = (
    1e-2  # [m/s^2] far below any moon's (Ceres 0.28); 1e-300 made the FE matrices singular
)
GRAVITY_LIMIT = 1e3  # [m/s^2]

_CONTAINER_TEXT = ("name", "kind", "source", "content_hash")
_CONTAINER_POSITIVE = ("volume", "liquid_mass", "fill_height", "free_surface_radius")


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


class _Checker:
    """Collects the problems of one document, one sentence each."""

    def __init__(self) -> None:
        self.problems: list[str] = []

    def fail(self, field: str, must: str, value: Any) -> None:
        self.problems.append(f"field '{field}' must be {must}, not {_describe(value)}")

    def section(self, record: dict[str, Any], key: str, kind: type, must: str) -> Any:
        if key not in record:
            self.problems.append(f"field '{key}' is missing")
            return None
        if not isinstance(record[key], kind):
            self.fail(key, must, record[key])
            return None
        return record[key]

    def number(
        self,
        record: dict[str, Any],
        key: str,
        where: str,
        low: float,
        high: float,
        *,
        open_low: bool,
    ) -> float | None:
        field = f"{where}.{key}" if where else key
        if key not in record:
            self.problems.append(f"field '{field}' is missing")
            return None
        value = record[key]
        is_number = isinstance(value, int | float) and not isinstance(value, bool)
        if not is_number or not math.isfinite(value):
            self.fail(field, "a finite number", value)
            return None
        if (value <= low if open_low else value < low) or value > high:
            bracket = "(" if open_low else "["
            self.fail(field, f"in {bracket}{low:g}, {high:g}]", value)
            return None
        return float(value)

    def matrix(self, value: Any, field: str, rows: int | None, columns: int | None) -> int | None:
        """Check a list of ``rows`` lists of ``columns`` finite numbers (None = any); its row count."""
        if not isinstance(value, list) or not value:
            self.fail(field, "a non-empty list", value)
            return None
        if rows is not None and len(value) != rows:
            self.fail(field, f"a list of {rows} rows (one per point)", f"{len(value)} rows")
            return None
        for i, row in enumerate(value):
            cells = row if columns is not None else [row]
            if columns is not None and (not isinstance(row, list) or len(row) != columns):
                self.fail(f"{field}[{i}]", f"a list of {columns} numbers", row)
                return None
            for cell in cells:
                if (
                    not isinstance(cell, int | float)
                    or isinstance(cell, bool)
                    or not math.isfinite(cell)
                ):
                    self.fail(f"{field}[{i}]", "finite numbers", row)
                    return None
        return len(value)


def schema_problems(record: Any, schema: str) -> list[str]:
    """Every problem of a model JSON document, one sentence fragment each ([] = valid)."""
    check = _Checker()
    if not isinstance(record, dict):
        return ["the top level must be an object"]
    if record.get("schema") != schema:
        check.fail("schema", repr(schema), record.get("schema"))
    container = check.section(record, "container", dict, "an object")
    if container is not None:
        check.number(container, "density", "container", 0, DENSITY_LIMIT, open_low=True)
        check.number(container, "g", "container", GRAVITY_MIN, GRAVITY_LIMIT, open_low=False)
        for key in _CONTAINER_TEXT:
            if key in container and not isinstance(container[key], str):
                check.fail(f"container.{key}", "a text", container[key])
        for key in _CONTAINER_POSITIVE:
            if key in container:
                check.number(container, key, "container", 0, LENGTH_LIMIT, open_low=True)
    frozen = check.section(record, "frozen_mass", dict, "an object")
    if frozen is not None:
        check.number(frozen, "m", "frozen_mass", 0, MASS_LIMIT, open_low=False)
        check.number(frozen, "L", "frozen_mass", -LENGTH_LIMIT, LENGTH_LIMIT, open_low=False)
        check.number(frozen, "I", "frozen_mass", 0, INERTIA_LIMIT, open_low=False)
    pendulums = check.section(record, "pendulums", list, "a list of objects {m, L, l}")
    if pendulums is not None and not pendulums:
        check.fail("pendulums", "a non-empty list", pendulums)
    for i, pendulum in enumerate(pendulums or []):
        where = f"pendulums[{i}]"
        if not isinstance(pendulum, dict):
            check.fail(where, "an object {m, L, l}", pendulum)
            continue
        check.number(pendulum, "m", where, 0, MASS_LIMIT, open_low=True)
        check.number(pendulum, "L", where, -LENGTH_LIMIT, LENGTH_LIMIT, open_low=False)
        check.number(pendulum, "l", where, 0, LENGTH_LIMIT, open_low=True)
    if "identification" in record and not isinstance(record["identification"], dict):
        check.fail("identification", "an object", record["identification"])
    if "elevation_output" in record:
        _elevation_problems(check, record["elevation_output"], len(pendulums or []))
    return check.problems


def _elevation_problems(check: _Checker, output: Any, n_pendulums: int) -> None:
    """points (P, 2), C (P, N), D (P,): sizes agreeing with each other and with N."""
    if not isinstance(output, dict):
        check.fail("elevation_output", "an object {points, C, D}", output)
        return
    missing = [key for key in ("points", "C", "D") if key not in output]
    for key in missing:
        check.problems.append(f"field 'elevation_output.{key}' is missing")
    if missing:
        return
    points = check.matrix(output["points"], "elevation_output.points", None, 2)
    if points is None:
        return
    if n_pendulums:
        check.matrix(output["C"], "elevation_output.C", points, n_pendulums)
    check.matrix(output["D"], "elevation_output.D", points, None)
