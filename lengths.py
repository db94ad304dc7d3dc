"""The one check of a length against ±MAX_LENGTH, with one wording for every input that takes one.

An option, a file's field, a CSV's column, a task's point: each names itself, and a value beyond
±MAX_LENGTH (or NaN) is refused with the sentence "<name> must lie within ±1000 m, not <value> m",
followed by the row when the caller labels rows. Shared by every command, hence at the package root.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from sloshtray.defaults import MAX_LENGTH
from sloshtray.errors import InputError

_METRES = {"m": 1.0, "mm": 1e-3}
"""[m] One of each unit a length arrives in (a measured height is stored in mm)."""


def check_length(
    name: str,
    value: npt.ArrayLike,
    unit: str = "m",
    row: Callable[[int], str] | None = None,
) -> None:
    """Refuse ``value`` (a number or an array in ``unit``) unless every entry lies within
    ±MAX_LENGTH; the sentence names ``name``, the first entry beyond and, given ``row`` (the
    label of a first-axis index, e.g. ``lambda i: f"row {i + 1}"``), where it stands."""
    values = np.asarray(value, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        inside = np.abs(values) * _METRES[unit] <= MAX_LENGTH  # NaN is not inside
    if inside.all():
        return
    index = tuple(np.argwhere(~inside)[0])
    where = f" at {row(int(index[0]))}" if row is not None and index else ""
    raise InputError(
        f"{name} must lie within ±{MAX_LENGTH:g} m, not {values[index]:g} {unit}{where}."
    )
