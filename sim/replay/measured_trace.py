"""A measured sloshing trace: the commanded container trajectory and, optionally, the measured height.

The format is the one of the AntiSloshing data (``assets/data/antisloshing/README.md``):

- ``<stem>_trajectory.csv``: header ``t_s,x_m,y_m,z_m,qx,qy,qz,qw``; the container reference point's
  displacement from its start position [m] and its orientation relative to the start (unit
  quaternion, scalar last), on a uniform clock [s].
- ``<stem>_height.csv``: header ``t_s,height_mm``; the measured peak wall elevation along the container
  axis relative to the first frame [mm], on the video's own clock [s] (no shared clock with the
  trajectory: see :mod:`sloshtray.sim.replay.time_alignment`).

A malformed file raises :class:`InputError` with one sentence naming the file and the line.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sloshtray.errors import InputError
from sloshtray.lengths import check_length

TRAJECTORY_HEADER = ("t_s", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw")
HEIGHT_HEADER = ("t_s", "height_mm")
TRAJECTORY_SUFFIX = "_trajectory.csv"
HEIGHT_SUFFIX = "_height.csv"
_QUATERNION_TOLERANCE = 1e-6  # |‖q‖ − 1| accepted as a unit quaternion
_UNIFORM_TOLERANCE = 1e-6  # relative spread of the trajectory's time steps


@dataclass(frozen=True)
class MeasuredTrace:
    """One trajectory/height pair; the height is None when only the trajectory is given.

    ``t`` (T,) [s], ``position`` (T, 3) [m], ``quaternion`` (T, 4) (qx, qy, qz, qw) on the trajectory
    clock; ``height_t`` (H,) [s] and ``height`` (H,) [m] on the measurement's clock.
    """

    stem: str
    t: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray
    height_t: np.ndarray | None = None
    height: np.ndarray | None = None

    @property
    def has_height(self) -> bool:
        """True when a measured height is attached."""
        return self.height is not None

    @property
    def motion_window(self) -> tuple[float, float]:
        """First and last instant [s] at which the commanded pose differs from its neighbours."""
        pose = np.hstack([self.position, self.quaternion])
        moving = np.flatnonzero(np.any(np.diff(pose, axis=0) != 0.0, axis=1))
        if moving.size == 0:
            return float(self.t[0]), float(self.t[0])
        return float(self.t[moving[0]]), float(self.t[moving[-1] + 1])


def _read_table(path: Path, header: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Rows of a comma-separated numeric table with the exact header, and each row's line number.

    Any defect raises InputError naming the file and the line.
    """
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise InputError(f"The trace file '{path}' does not exist.") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"The trace file '{path}' cannot be read as text ({exc}).") from None
    if not lines or tuple(c.strip() for c in lines[0].split(",")) != header:
        found = lines[0].strip() if lines else "nothing"
        raise InputError(
            f"{path}, line 1: the header must be '{','.join(header)}', not '{found[:80]}'."
        )
    rows, numbers = [], []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        if len(cells) != len(header):
            raise InputError(
                f"{path}, line {number}: expected {len(header)} comma-separated numbers, "
                f"found {len(cells)}."
            )
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise InputError(
                f"{path}, line {number}: '{line.strip()[:80]}' is not all numbers."
            ) from None
        if not all(np.isfinite(values)):
            raise InputError(
                f"{path}, line {number}: '{line.strip()[:80]}' holds a non-finite value."
            )
        rows.append(values)
        numbers.append(number)
    if len(rows) < 2:
        raise InputError(f"{path}, line {len(lines) + 1}: the file needs at least two data rows.")
    table, line_numbers = np.array(rows), np.array(numbers)
    steps = np.diff(table[:, 0])
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 1
        raise InputError(
            f"{path}, line {line_numbers[bad]}: time {table[bad, 0]:g} s does not increase past "
            f"the previous {table[bad - 1, 0]:g} s."
        )
    return table, line_numbers


def read_trajectory(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t (T,) [s], position (T, 3) [m] and quaternion (T, 4) of a ``*_trajectory.csv`` file."""
    path = Path(path)
    table, line_numbers = _read_table(path, TRAJECTORY_HEADER)
    norm = np.linalg.norm(table[:, 4:8], axis=1)
    off = np.abs(norm - 1.0) > _QUATERNION_TOLERANCE
    if np.any(off):
        row = int(np.argmax(off))
        raise InputError(
            f"{path}, line {line_numbers[row]}: the quaternion has norm {norm[row]:.6g}, not 1."
        )
    check_length(f"{path}: the position", table[:, 1:4], row=lambda i: f"line {line_numbers[i]}")
    steps = np.diff(table[:, 0])
    if np.ptp(steps) > _UNIFORM_TOLERANCE * steps.mean():
        row = int(np.argmax(np.abs(steps - np.median(steps)))) + 1
        raise InputError(
            f"{path}, line {line_numbers[row]}: the time step {steps[row - 1]:g} s breaks "
            f"the uniform sampling of {np.median(steps):g} s."
        )
    return table[:, 0], table[:, 1:4], table[:, 4:8]


def read_height(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """t (H,) [s] and the measured height (H,) [m] of a ``*_height.csv`` file (stored in mm)."""
    table, line_numbers = _read_table(Path(path), HEIGHT_HEADER)
    check_length(f"{path}: the height", table[:, 1], "mm", lambda i: f"line {line_numbers[i]}")
    return table[:, 0], table[:, 1] * 1e-3


def stem_of(path: str | Path) -> str:
    """The pair's stem: the file name without ``_trajectory.csv`` / ``_height.csv``."""
    name = Path(path).name
    for suffix in (TRAJECTORY_SUFFIX, HEIGHT_SUFFIX):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return Path(path).stem


def load_trace(trajectory_path: str | Path, height_path: str | Path | None = None) -> MeasuredTrace:
    """Read a trajectory and, if given, its measured height into a :class:`MeasuredTrace`."""
    t, position, quaternion = read_trajectory(trajectory_path)
    height_t = height = None
    if height_path is not None:
        height_t, height = read_height(height_path)
    return MeasuredTrace(stem_of(trajectory_path), t, position, quaternion, height_t, height)


def find_pairs(folder: str | Path) -> list[tuple[Path, Path | None]]:
    """(trajectory, height or None) for every ``*_trajectory.csv`` in ``folder``, sorted by stem."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"The trace folder '{folder}' does not exist.")
    pairs = []
    for trajectory in sorted(folder.glob(f"*{TRAJECTORY_SUFFIX}")):
        height = trajectory.with_name(stem_of(trajectory) + HEIGHT_SUFFIX)
        pairs.append((trajectory, height if height.exists() else None))
    if not pairs:
        raise InputError(f"The trace folder '{folder}' holds no '*{TRAJECTORY_SUFFIX}' file.")
    return pairs
