"""Where the maneuver happens: the straight horizontal line of the container and the tool mount.

World frame = the robot's base frame (z up, the table top is z = 0). The default task is the paper's
maneuver, 0.45 m along a straight horizontal line, placed where the robot description puts it (for the
UR3e: sideways along +x, 0.30 m in front of the base, well inside its 0.5 m reach), with the flange
pointing down and the container origin (on the glass axis at the free surface) 0.12 m below the
flange. The glass axis is vertical at the start; the container frame's x axis is the motion direction and its y
axis the pitch axis (DESIGN.md), so a container pose is start + x·direction (+ a lift along z) with
the orientation ``rotation @ Ry(φ)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.lengths import check_length
from sloshtray.rotations import R_FLANGE_CONTAINER
from sloshtray.sim.robot.description import RobotDescription, load_robot
from sloshtray.sim.robot.ik_model import build_ik_model, robot_label
from sloshtray.sim.robot.ik_start import solve_start_configuration

# The container origin in the flange frame, 0.12 m along the flange normal, and the container frame
# in the flange frame, R_flange_container = Rx(π) (see sloshtray.rotations).
DEFAULT_TOOL_POSITION = np.array([0.0, 0.0, 0.12])
DEFAULT_TOOL_ROTATION = R_FLANGE_CONTAINER
DEFAULT_DISTANCE = 0.45
# Points along the line at which the reachability check solves the IK.
_REACH_SAMPLES = 19


@dataclass(frozen=True)
class TaskPlacement:
    """A straight horizontal container line in the world.

    Attributes:
        start: Container origin at the start, (3,) [m].
        direction: Unit horizontal motion direction (the container's x axis), (3,).
        distance: Length of the line [m].
    """

    start: np.ndarray
    direction: np.ndarray
    distance: float

    @classmethod
    def from_options(
        cls,
        start: npt.ArrayLike | None = None,
        direction: npt.ArrayLike | None = None,
        distance: float = DEFAULT_DISTANCE,
        robot: RobotDescription | None = None,
    ) -> TaskPlacement:
        """Validated placement; ``None`` takes the robot's default start or direction."""
        if start is None or direction is None:
            robot = robot or load_robot()
        start_point = np.asarray(robot.task_start if start is None else start, dtype=float)
        if start_point.shape != (3,):
            raise InputError(f"start must be 3 coordinates, got {start!r}.")
        check_length("start", start_point)
        heading = np.asarray(robot.task_direction if direction is None else direction, dtype=float)
        if heading.shape == (2,):
            heading = np.append(heading, 0.0)
        if heading.shape != (3,) or not np.all(np.isfinite(heading)):
            raise InputError(f"direction must be 2 or 3 finite numbers, got {direction!r}.")
        if np.any(heading):  # scaled first: the norm of (1e308, 0) overflowed to a zero direction
            heading = heading / np.abs(heading).max()
        horizontal = np.linalg.norm(heading[:2])
        if horizontal < 1e-9 or abs(heading[2]) > 1e-9 * horizontal:
            raise InputError(f"direction must be horizontal and nonzero, got {direction!r}.")
        if not (np.isfinite(distance) and distance > 0.0):
            raise InputError(f"distance must be a positive length in metres, got {distance!r}.")
        return cls(start_point, heading / horizontal, float(distance))

    @property
    def end(self) -> np.ndarray:
        """Container origin at the end of the line, (3,) [m]."""
        return self.start + self.distance * self.direction

    @property
    def rotation(self) -> np.ndarray:
        """Container orientation at rest (container-to-world): x along the line, z up, (3, 3)."""
        up = np.array([0.0, 0.0, 1.0])
        return np.column_stack([self.direction, np.cross(up, self.direction), up])

    def poses(
        self, along: npt.ArrayLike, pitch: npt.ArrayLike, lift: npt.ArrayLike = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Container poses from the displacement along the line [m], the pitch about the container's
        y axis [rad] and a vertical lift [m] (arrays of T samples): positions (T, 3), rotations
        (T, 3, 3)."""
        along, pitch, lift = np.broadcast_arrays(
            np.asarray(along, float), np.asarray(pitch, float), np.asarray(lift, float)
        )
        positions = (
            self.start + along[:, None] * self.direction + lift[:, None] * np.array([0.0, 0.0, 1.0])
        )
        cos, sin = np.cos(pitch), np.sin(pitch)
        pitch_rotations = np.zeros((along.size, 3, 3))
        pitch_rotations[:, 0, 0] = cos
        pitch_rotations[:, 0, 2] = sin
        pitch_rotations[:, 1, 1] = 1.0
        pitch_rotations[:, 2, 0] = -sin
        pitch_rotations[:, 2, 2] = cos
        return positions, self.rotation @ pitch_rotations


def default_placement(robot: RobotDescription | None = None) -> TaskPlacement:
    """The default task: 0.45 m along the robot's default line (UR3e: along +x, 0.30 m in front of the
    base, 0.25 m above the table)."""
    return TaskPlacement.from_options(robot=robot)


def check_reachable(
    placement: TaskPlacement,
    tool_position: npt.ArrayLike = DEFAULT_TOOL_POSITION,
    tool_rotation: npt.ArrayLike = DEFAULT_TOOL_ROTATION,
    q_seed: npt.ArrayLike | None = None,
    robot: RobotDescription | None = None,
) -> np.ndarray:
    """Check that the robot holds the container upright everywhere on the line, from ``q_seed``'s arm
    configuration (default: home); returns the joint angles at the start (n,) [rad].

    Static check only (joint speeds are checked when the trajectory is tracked). Raises
    :class:`InputError` naming the first point of the line that is out of reach.
    """
    robot = robot or load_robot()
    ik_model = build_ik_model(tool_position, tool_rotation, robot)
    rotation = placement.rotation
    q = np.asarray(robot.home if q_seed is None else q_seed, dtype=float)
    q_start = q
    for index, fraction in enumerate(np.linspace(0.0, 1.0, _REACH_SAMPLES)):
        point = placement.start + fraction * placement.distance * placement.direction
        try:
            q = solve_start_configuration(ik_model, point, rotation, q, tolerance=1e-6)
        except InputError:
            raise InputError(
                f"The container line leaves the {robot_label(ik_model)}'s reach {fraction * placement.distance:.3f} m "
                f"after its start, at ({point[0]:.3f}, {point[1]:.3f}, {point[2]:.3f}) m; move the "
                f"start closer to the base or shorten the distance."
            ) from None
        if index == 0:
            q_start = q
    return q_start
