"""A task: where the container starts and ends, through which points or along which path, and how fast.

A TOML file (presets in ``assets/tasks/NAME.toml``, any path otherwise), or the same as options:

    start = [-0.225, 0.30, 0.25]   # container origin in the robot base frame [m]
    goal  = [0.225, 0.30, 0.25]
    yaw   = [0.0, 1.5708]          # optional: container yaw at start and goal [rad]
    via   = [[0.0, 0.4, 0.25]]     # optional: points the path passes through, in order
    path  = "path.csv"             # or: a sampled path (t,x,y,z; only the geometry is used)
    scale = 1.0                    # optional, with path: scale the path about its first point
    duration = 1.6                 # or: fastest = true
    tolerance = 0.005              # optional: container deviation allowed from the path [m]
    ramp = 0.25                    # optional: the cruise time law, speed ramps of this fraction
                                   # of the duration each (default: the polynomial (29) throughout)

With ``path``, the path starts at ``start`` if given (it is translated there) and ``goal`` is its end.
Every field is checked; a bad one stops with one sentence naming it (InputError).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sloshtray.control.task.path import (
    GeometricPath,
    check_polyline,
    fitted_to_samples,
    through_points,
)
from sloshtray.errors import InputError
from sloshtray.lengths import check_length
from sloshtray.resources import asset_path

DEFAULT_TOLERANCE = 0.005  # [m]
MAX_YAW = 2 * np.pi  # [rad] each yaw angle of a task lies within one turn of zero
_FIELDS = (
    "start",
    "goal",
    "yaw",
    "via",
    "path",
    "scale",
    "duration",
    "fastest",
    "tolerance",
    "ramp",
)


@dataclass(frozen=True)
class Task:
    """A validated task; ``path`` is the geometric curve, ``duration`` None when ``fastest``."""

    name: str
    start: np.ndarray  # (3,) [m]
    goal: np.ndarray  # (3,) [m]
    yaw: tuple[float, float] | None  # [rad] at start and goal
    via: np.ndarray  # (k, 3) [m]
    path: GeometricPath
    duration: float | None
    fastest: bool
    tolerance: float
    ramp: float | None = None  # cruise time law: fraction of the duration per speed ramp

    def __post_init__(self) -> None:
        """Refuse a sampled path whose smooth fit already leaves it by more than the tolerance."""
        if self.path.fit_deviation > self.tolerance:
            raise InputError(
                f"The task's tolerance {self.tolerance * 1e3:g} mm is below the smooth fit's own "
                f"distance from the sampled path, {self.path.fit_deviation * 1e3:.3g} mm (it cuts "
                "the tightest bend); give a larger 'tolerance' or a path with gentler bends."
            )

    @property
    def turn(self) -> float:
        """Yaw change [rad] (0 without yaw)."""
        return 0.0 if self.yaw is None else self.yaw[1] - self.yaw[0]


def _point(name: str, value: Any) -> np.ndarray:
    numbers = isinstance(value, list | tuple | np.ndarray) and not any(
        isinstance(v, bool) for v in value
    )  # TOML's true is no coordinate
    try:
        point = np.asarray(value, dtype=float) if numbers else np.zeros(0)
    except (TypeError, ValueError):
        point = np.zeros(0)
    if point.shape != (3,):
        raise InputError(f"The task field '{name}' must be 3 coordinates, not {value!r}.")
    check_length(f"The task field '{name}'", point)
    return point


def _positive(name: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(
            f"The task field '{name}' must be a positive number [{unit}], not {value!r}."
        )
    if value <= 0:
        raise InputError(f"The task field '{name}' must be positive, not {value!r} {unit}.")
    return float(value)


def check_ramp(name: str, value: Any) -> float:
    """The cruise law's ramp fraction, 0 < ramp ≤ 1/2 (the two ramps fill the duration at 1/2)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value <= 0.5:
        raise InputError(
            f"{name} must be a fraction of the duration above 0 and at most 0.5, not {value!r}."
        )
    return float(value)


def read_path_csv(path: Path) -> np.ndarray:
    """The (x, y, z) samples (n, 3) of a t,x,y,z CSV (a header line allowed), its time checked."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as error:
        raise InputError(f"The path file {str(path)!r} cannot be read: {error.strerror}.") from None
    except UnicodeDecodeError as error:
        raise InputError(f"The path file {str(path)!r} is not UTF-8 text ({error}).") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        cells = [c.strip() for c in line.split(",")]
        if not line.strip() or (number == 1 and cells[0].lower() in ("t", "time", "t [s]")):
            continue
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise InputError(
                f"Line {number} of the path file {str(path)!r} is not numbers: {line!r}."
            ) from None
        if len(values) != 4:
            raise InputError(
                f"Line {number} of the path file {str(path)!r} has {len(values)} columns; it needs 4 (t,x,y,z)."
            )
        if not all(math.isfinite(v) for v in values):
            raise InputError(
                f"Line {number} of the path file {str(path)!r} holds NaN or inf: {line!r}."
            )
        rows.append(values)
    table = np.array(rows).reshape(-1, 4)
    if table.shape[0] < 2:
        raise InputError(
            f"The path file {str(path)!r} has {table.shape[0]} point(s); a path needs at least two."
        )
    steps = np.diff(table[:, 0])
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise InputError(
            f"The time in the path file {str(path)!r} does not increase at sample {k + 2} "
            f"({table[k, 0]:g} s, then {table[k + 1, 0]:g} s)."
        )
    return table[:, 1:]


def task_from_mapping(
    fields: dict[str, Any], name: str = "task", folder: Path | None = None
) -> Task:
    """A Task from the fields of a task file (or the equivalent options); ``folder`` resolves ``path``."""
    unknown = sorted(set(fields) - set(_FIELDS))
    if unknown:
        raise InputError(
            f"The task has an unknown field '{unknown[0]}'; known: {', '.join(_FIELDS)}."
        )
    fastest = fields.get("fastest", False)
    if not isinstance(fastest, bool):
        raise InputError(f"The task field 'fastest' must be true or false, not {fastest!r}.")
    if fastest == ("duration" in fields):
        raise InputError("The task needs exactly one of 'duration' (seconds) or 'fastest = true'.")
    duration = None if fastest else _positive("duration", fields["duration"], "s")
    tolerance = _positive("tolerance", fields.get("tolerance", DEFAULT_TOLERANCE), "m")
    ramp = fields.get("ramp")
    ramp = None if ramp is None else check_ramp("The task field 'ramp'", ramp)
    yaw = fields.get("yaw")
    if yaw is not None:
        numbers = isinstance(yaw, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in yaw
        )
        values = np.asarray(yaw, dtype=float) if numbers else np.zeros(0)
        if values.shape != (2,) or not np.all(np.abs(values) <= MAX_YAW):
            raise InputError(
                f"The task field 'yaw' must be two angles within ±{MAX_YAW:.4f} rad (one turn), "
                f"not {yaw!r}."
            )
        yaw = (float(values[0]), float(values[1]))
    if "path" in fields:
        if "via" in fields:
            raise InputError("The task gives both 'path' and 'via'; a path already fixes the way.")
        if not isinstance(fields["path"], str | Path):
            raise InputError(f"The task field 'path' must be a file name, not {fields['path']!r}.")
        samples = read_path_csv((folder or Path.cwd()) / fields["path"])
        scale = _positive("scale", fields.get("scale", 1.0), "")
        samples = samples[0] + scale * (samples - samples[0])
        if "start" in fields:
            samples = samples - samples[0] + _point("start", fields["start"])
        check_length(
            f"The path {str(fields['path'])!r} (scale {scale:g})",
            samples,
            row=lambda i: f"sample {i + 1}",
        )
        geometric = fitted_to_samples(samples)
        start, goal = geometric.points[0], geometric.points[-1]
        if "goal" in fields and np.linalg.norm(_point("goal", fields["goal"]) - goal) > 1e-3:
            raise InputError(
                f"The task's goal {fields['goal']!r} is not the end of its path, {goal.round(4).tolist()}; "
                "leave 'goal' out with a path."
            )
        return Task(
            name, start, goal, yaw, np.zeros((0, 3)), geometric, duration, fastest, tolerance, ramp
        )
    if "scale" in fields:
        raise InputError("The task field 'scale' applies to a 'path' only.")
    for required in ("start", "goal"):
        if required not in fields:
            raise InputError(f"The task needs a '{required}' (3 coordinates [m]) or a 'path'.")
    start, goal = _point("start", fields["start"]), _point("goal", fields["goal"])
    via_list = fields.get("via", [])
    if not isinstance(via_list, list):
        raise InputError(f"The task field 'via' must be a list of points, not {via_list!r}.")
    via = np.array([_point(f"via[{k}]", v) for k, v in enumerate(via_list)]).reshape(-1, 3)
    points = np.vstack([start, via, goal])
    names = ["start"] + [f"via-point {k + 1}" for k in range(via.shape[0])] + ["goal"]
    if via.shape[0] or np.linalg.norm(goal - start) >= 1e-3 or yaw is None or yaw[0] == yaw[1]:
        check_polyline(points, names)  # a task that neither moves nor turns is refused here
    return Task(
        name, start, goal, yaw, via, through_points(points), duration, fastest, tolerance, ramp
    )


def task_file(spec: str) -> Path:
    """The file of a task: the preset ``assets/tasks/NAME.toml``, else the path ``spec``."""
    preset = asset_path("tasks", f"{spec}.toml")
    return preset if preset.is_file() else Path(spec)


def task_content(path: Path) -> bytes:
    """The bytes that make a task file's task: the TOML and the path CSV it names, if any (a sweep
    resumes only on the same content)."""
    text = path.read_bytes()
    fields = tomllib.loads(text.decode("utf-8"))
    return text + ((path.parent / str(fields["path"])).read_bytes() if "path" in fields else b"")


def load_task(spec: str) -> Task:
    """A task from a preset name (``assets/tasks/NAME.toml``) or a TOML file path."""
    path = task_file(spec)
    if not path.is_file():
        presets = sorted(p.stem for p in asset_path("tasks").glob("*.toml"))
        raise InputError(
            f"The task {spec!r} is neither a file nor a preset ({', '.join(presets)})."
        )
    try:
        fields = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise InputError(f"The task file {str(path)!r} is not valid TOML: {error}.") from None
    return task_from_mapping(fields, path.stem, path.parent)
