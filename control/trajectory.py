"""A planned container motion: pivot path, pitch and the pendulum response, with the exact container pose.

Kinematics handed to the robot (and used by the MuJoCo episode), the EXACT pose of the container
frame, with z up and the container origin O (free-surface centre) relative to its start:
- orientation R(φ), a rotation by the plan's pitch φ about e_z × direction;
- vertical motion z_O = L_P (1 − cos φ), the lift of the tray pendulum;
- horizontal motion x_O along ``direction``: for a tray plan it is chosen so that the lateral specific
  force in the container frame, ẍ_O cos φ − (z̈_O + g) sin φ, is exactly the linear design's
  ẍ_P − L_P φ̈ − g φ (see ``large_pitch``); it departs from the pendulum kinematics x_P − L_P sin φ
  by terms of order φ² (< 1 mm for the paper's move). Without a tray (L_P = 0) it is x_P itself.
The planner's x_P, φ (and derivatives) are the coordinates of the linearised design (21)-(29).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace

import numpy as np

from sloshtray.control.large_pitch import compensated_origin, lateral_specific_force, lift
from sloshtray.errors import InputError
from sloshtray.files import atomic_output, csv_header, read_csv_text
from sloshtray.identification.pendulum_model import DEFAULT_GRAVITY
from sloshtray.lengths import check_length
from sloshtray.rotations import rotations_about

CSV_COLUMNS = ("t", "x_P", "xd_P", "xdd_P", "phi", "phid", "phidd", "x_O", "z_O")
"""The columns ``read_csv`` needs (``write_csv`` writes them, with the pendulum angles phi_i)."""
CSV_SCHEMA = "sloshtray.trajectory/1"  # the first of the csv_header lines write_csv writes
_SAMPLED = (
    "t", "x_P", "xd_P", "xdd_P", "xddd_P", "phi", "phid", "phidd", "phiddd",
    "x_O", "xd_O", "xdd_O", "xddd_O", "angles", "angle_rates",
)  # fmt: skip
"""The fields of a :class:`Trajectory` with one row per sample."""
_UNIFORM_STEP = (
    1e-6  # relative deviation of a time step from the mean beyond which t is not uniform
)


@dataclass(frozen=True)
class Trajectory:
    """Samples of a planned move; lengths [m], angles [rad], times [s], derivatives in SI units."""

    t: np.ndarray  # (T,) from 0 to duration + hold
    x_P: np.ndarray  # (T,) pivot displacement along direction, and its derivatives
    xd_P: np.ndarray
    xdd_P: np.ndarray
    xddd_P: np.ndarray
    phi: np.ndarray  # (T,) container pitch about e_z × direction, and its derivatives
    phid: np.ndarray
    phidd: np.ndarray
    phiddd: np.ndarray
    x_O: np.ndarray  # (T,) horizontal container-origin displacement along direction, exact pose
    xd_O: np.ndarray
    xdd_O: np.ndarray
    xddd_O: np.ndarray
    angles: np.ndarray  # (T, N) pendulum angles of the plan's model (linear check, all N pendulums)
    angle_rates: np.ndarray  # (T, N)
    pivot_height: float  # L_P [m]; 0 for methods without a tray
    direction: np.ndarray  # (2,) unit horizontal vector of the move
    duration: float  # end of the move [s]
    hold: float  # settle time appended after the move [s]
    method: str

    def with_hold(self, hold: float) -> Trajectory:
        """The same plan with only ``hold`` [s] of its rest after the move (the samples up to the
        nearest one, at most the whole hold): e.g. for a simulation that ends sooner."""
        end = int(np.searchsorted(self.t, self.duration))  # the end sample: t[end] = duration
        step = float(self.t[1] - self.t[0])
        rows = min(self.t.size, end + 1 + round(hold / step))
        fields = {name: getattr(self, name)[:rows] for name in _SAMPLED}
        return replace(self, **fields, hold=float(fields["t"][-1] - self.duration))

    @property
    def _axis(self) -> np.ndarray:
        """Unit pitch axis e_z × direction (3,)."""
        return np.array([-self.direction[1], self.direction[0], 0.0])

    def _along(self, horizontal: np.ndarray, vertical: np.ndarray) -> np.ndarray:
        d = np.array([self.direction[0], self.direction[1], 0.0])
        return horizontal[:, None] * d + vertical[:, None] * np.array([0.0, 0.0, 1.0])

    def _lift(self) -> np.ndarray:
        return lift(np.vstack([self.phi, self.phid, self.phidd, self.phiddd]), self.pivot_height)

    def container_origin(self) -> np.ndarray:
        """Position (T, 3) [m] of the container origin relative to its start, world z up (exact)."""
        return self._along(self.x_O, self._lift()[0])

    def container_origin_velocity(self) -> np.ndarray:
        """Velocity (T, 3) [m/s] of the container origin (exact kinematics)."""
        return self._along(self.xd_O, self._lift()[1])

    def container_origin_acceleration(self) -> np.ndarray:
        """Acceleration (T, 3) [m/s^2] of the container origin (exact kinematics)."""
        return self._along(self.xdd_O, self._lift()[2])

    def lateral_specific_force(self, g: float) -> tuple[np.ndarray, np.ndarray]:
        """f_x' (T,) [m/s^2] and its rate: the specific force along the container's x axis (exact)."""
        origin = np.vstack([self.x_O, self.xd_O, self.xdd_O, self.xddd_O])
        pitch = np.vstack([self.phi, self.phid, self.phidd, self.phiddd])
        return lateral_specific_force(origin, pitch, self.pivot_height, g)

    def container_rotation(self) -> np.ndarray:
        """Orientation (T, 3, 3) of the container frame in the world: rotation by φ about the pitch axis."""
        return rotations_about(self._axis, self.phi)

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """The DESIGN.md trajectory CSV: t, x_P, xd_P, xdd_P, phi, phid, phidd, phi_1..phi_N, then the
        container origin's exact pose x_O (along the direction) and z_O (up) that the robot follows."""
        n = self.angles.shape[1]
        header = list(CSV_COLUMNS[:7]) + [f"phi_{i + 1}" for i in range(n)] + list(CSV_COLUMNS[7:])
        columns = [self.t, self.x_P, self.xd_P, self.xdd_P, self.phi, self.phid, self.phidd]
        table = np.column_stack([*columns, self.angles, self.x_O, self._lift()[0]])
        with atomic_output(path) as handle:
            handle.write(csv_header(CSV_SCHEMA, {}, header))
            np.savetxt(
                handle, table, delimiter=",", header=",".join(header), comments="", fmt="%.12g"
            )


def _csv_table(path: str | os.PathLike[str]) -> tuple[list[str], np.ndarray]:
    """Header names and the (rows, columns) table of a trajectory CSV; refuses a malformed cell."""
    try:
        with open(path, encoding="utf-8") as handle:
            _, table, _ = read_csv_text(handle.read())  # the csv_header's lines left out
        lines = [line for line in table.splitlines() if line.strip()]
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"The trajectory file {str(path)!r} cannot be read ({exc}).") from None
    if len(lines) < 3:
        raise InputError(
            f"The trajectory file {str(path)!r} needs a header row and two samples or more."
        )
    header = [name.strip() for name in lines[0].split(",")]
    missing = [name for name in CSV_COLUMNS if name not in header]
    if missing:
        raise InputError(f"The trajectory file {str(path)!r} has no column {missing[0]!r}.")
    table = np.empty((len(lines) - 1, len(header)))
    for row, line in enumerate(lines[1:], start=1):
        cells = line.split(",")
        if len(cells) != len(header):
            raise InputError(
                f"Row {row} of {str(path)!r} has {len(cells)} values; the header has {len(header)}."
            )
        for column, cell in enumerate(cells):
            try:
                table[row - 1, column] = float(cell)
            except ValueError:
                raise InputError(
                    f"The column {header[column]!r} at row {row} of {str(path)!r} is not a "
                    f"number: {cell.strip()!r}."
                ) from None
    return header, table


_POSITION_COLUMNS = ("x_P", "x_O", "z_O")
"""[m] The columns that hold positions (bounded like every length the project takes)."""


def _check_samples(path: str | os.PathLike[str], columns: dict[str, np.ndarray]) -> None:
    """Finite values, positions within ±MAX_LENGTH (naming the column and row) and uniform,
    increasing time."""
    for name, values in columns.items():
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise InputError(
                f"The column {name!r} at row {bad[0] + 1} of {str(path)!r} is {values[bad[0]]:g}."
            )
    for name in _POSITION_COLUMNS:
        check_length(
            f"The column {name!r} of {str(path)!r}", columns[name], row=lambda i: f"row {i + 1}"
        )
    steps = np.diff(columns["t"])
    mean = steps.mean()
    off = np.flatnonzero(~(np.abs(steps - mean) <= _UNIFORM_STEP * abs(mean)) | (steps <= 0))
    if off.size:
        k = off[0] + 2  # the row whose step from the previous one is off
        raise InputError(
            f"The column 't' of {str(path)!r} is not uniform: row {k} is {steps[off[0]]:.6g} s "
            f"after row {k - 1}, the mean step is {mean:.6g} s."
        )


def _end_of_move(columns: dict[str, np.ndarray]) -> int:
    """Index of the end of the move: the first sample of the tail in which the pose no longer changes."""
    pose = np.vstack([columns[k] for k in ("x_P", "xd_P", "phi", "phid", "x_O", "z_O")])
    changes = np.flatnonzero(np.any(pose != pose[:, -1:], axis=0))
    return int(changes[-1] + 1) if changes.size else 0


def read_csv(path: str | os.PathLike[str], g: float = DEFAULT_GRAVITY) -> Trajectory:
    """A trajectory from a ``write_csv`` file (or any CSV with the columns CSV_COLUMNS).

    The file omits what the exact pose adds to the linear design: the pivot height L_P comes from
    z_O = L_P (1 − cos φ), the jerks from the accelerations (second-order differences), and the
    container origin's derivatives from the pivot and pitch as the planner makes them (large_pitch,
    with gravity ``g``). The end of the move is the first sample after which the pose stays the same.
    The pendulum angles phi_1.. are those of the planner's model (none if the file has none).
    Refuses a missing column, a non-number, NaN or inf (naming the column and the row) and a
    non-uniform time column.
    """
    header, table = _csv_table(path)
    columns = {name: table[:, k] for k, name in enumerate(header)}
    _check_samples(path, columns)
    t = columns["t"]
    end = _end_of_move(columns)
    if end == 0:
        raise InputError(f"The trajectory in {str(path)!r} does not move.")
    if end < 2:  # the jerk's second-order differences need three samples of the move
        raise InputError(
            f"The move in {str(path)!r} ends at row {end + 1}; it needs three samples or more."
        )
    move = slice(0, end + 1)

    def jerk(acceleration: np.ndarray) -> np.ndarray:
        rate = np.zeros_like(acceleration)
        rate[move] = np.gradient(acceleration[move], t[move], edge_order=2)
        return rate

    phi, z = columns["phi"], columns["z_O"]
    tilt = 1.0 - np.cos(phi)
    pivot_height = float(z @ tilt / (tilt @ tilt)) if np.any(tilt > 0) else 0.0
    pivot = np.vstack([columns["x_P"], columns["xd_P"], columns["xdd_P"], jerk(columns["xdd_P"])])
    pitch = np.vstack([phi, columns["phid"], columns["phidd"], jerk(columns["phidd"])])
    if pivot_height == 0:
        origin = pivot
    else:
        origin = compensated_origin(t, pivot, pitch, pivot_height, g, end)
        origin[0] = columns["x_O"]
    angles = table[:, [k for k, name in enumerate(header) if name.startswith("phi_")]]
    names = ("x_P", "xd_P", "xdd_P", "xddd_P", "phi", "phid", "phidd", "phiddd")
    names += ("x_O", "xd_O", "xdd_O", "xddd_O")
    motion = dict(zip(names, np.vstack([pivot, pitch, origin]), strict=True))
    return Trajectory(
        t=t,
        **motion,
        angles=angles,
        angle_rates=np.gradient(angles, t, axis=0),
        pivot_height=pivot_height,
        direction=np.array([1.0, 0.0]),
        duration=float(t[end]),
        hold=float(t[-1] - t[end]),
        method="unknown",
    )
