"""Prescribed-motion replay: the container follows a commanded trajectory through the pendulum model.

The linear pendulum model (paper Sect. 2.2, eq. 8c) is driven in both horizontal directions of the
container (2-D pendulums: each pendulum swings in x and in y with the same parameters, which is exact
for an axisymmetric container), by :func:`sloshtray.control.pendulum_response.pendulum_response`.

Kinematics, from the trajectory's tracked point P and orientation q:

- the container's origin O (free-surface centre) lies ``tracked_point_height`` L_P below P along the
  container axis e = q·ẑ: O = P − L_P e. The data do not give L_P (data README); it is an assumption
  whose effect the command reports. Only tilting motions feel it.
- the orientation is split into a twist about the container axis and a swing (tilt) of the axis. An
  inviscid liquid in an axisymmetric container does not feel the twist (the wall slides in itself), so
  the liquid is followed in the swung, untwisted frame with axes x_L, y_L. The swing's rotation vector
  (r_x, r_y, 0) gives the pitch φ = r_y about y (drives x) and, for y, the pitch-like angle −r_x (a roll
  ψ about +x raises the +y wall, as a pitch −ψ does the +x wall).
- ẍ_O and ÿ_O are the accelerations of O projected on x_L and y_L (central second differences).
  The vertical acceleration is neglected by linear theory (it modulates gravity, a parametric effect);
  the replay reports its size, max |z̈|/g.

The predicted height is the maximum wall elevation over the perimeter relative to the container, as the
cameras on the container measure it: for the m = 1 field Δη(θ) = cos θ·Δη_x + sin θ·Δη_y it is
√(Δη_x² + Δη_y²). Each of Δη_x, Δη_y is the sloshing relative to the level surface, the model's
:class:`ElevationOutput` at its +x wall point evaluated with the absolute pendulum angles φ_i + φ,
plus the tilt term R tan φ: the level surface seen from the tilted container (data README, caveat 4).
For the closed-form cylinder this is the output's own Δη = Cφ_i + D(ẍ_O − gφ)/g with its linear tilt
share R φ made exact; for an identified model it also keeps the geometric term exact when the fitted
output's static gain −(ΣC + D) differs from R.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from sloshtray.control.pendulum_response import pendulum_response
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.rotations import E_Z, tilt_rotvecs
from sloshtray.sim.replay.measured_trace import MeasuredTrace

DEFAULT_HOLD = 30.0  # [s] the final pose is held this long after the trajectory ends


@dataclass(frozen=True)
class Replay:
    """The model's response to a trace's commanded motion, on the trajectory clock (extended by a hold).

    ``elevation`` (T, 2) [m]: Δη_x, Δη_y at the +x and +y walls; ``height`` (T,) [m] their maximum
    over the perimeter; ``tilt`` (T, 2) [rad]: pitch-like angles driving x and y; ``angles`` (T, N, 2)
    [rad] the pendulum angles in x and y relative to the container axis.
    """

    t: np.ndarray
    elevation: np.ndarray
    height: np.ndarray
    tilt: np.ndarray
    angles: np.ndarray
    motion_window: tuple[float, float]
    tracked_point_height: float
    damping_ratios: np.ndarray
    max_vertical_acceleration_ratio: float


def wall_point(model: PendulumModel) -> tuple[int, float]:
    """Index of the model's elevation point on the +x wall and its radius R [m]."""
    if model.elevation is None:
        raise InputError(
            "The pendulum model has no surface-elevation output, so no height to predict."
        )
    points = model.elevation.points
    index = int(np.argmax(points[:, 0]))
    if points[index, 0] <= 0 or abs(points[index, 1]) > 1e-9 * points[index, 0]:
        raise InputError(f"The model's elevation points {points.tolist()} hold no +x wall point.")
    return index, float(points[index, 0])


def container_size(model: PendulumModel) -> tuple[float, float, bool]:
    """Radius (the +x wall point) and fill height [m] of the model's container, and whether it is an
    upright cylinder (its volume is πR²h)."""
    depth = model.container.get("fill_height")
    if depth is None:
        raise InputError("The pendulum model's container has no 'fill_height'.")
    radius = wall_point(model)[1]
    volume = model.container.get("volume")
    cylinder = volume is not None and abs(volume - np.pi * radius**2 * depth) <= 1e-3 * volume
    return radius, float(depth), cylinder


def second_derivative(values: np.ndarray, dt: float) -> np.ndarray:
    """Central second difference along axis 0 [unit/s²]; zero at both ends (the motion starts and ends
    at rest)."""
    out = np.zeros_like(values)
    out[1:-1] = (values[2:] - 2 * values[1:-1] + values[:-2]) / dt**2
    return out


def held(trace: MeasuredTrace, hold: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t, position, quaternion with the final pose held for ``hold`` seconds more."""
    dt = float(np.median(np.diff(trace.t)))
    extra = round(hold / dt)
    t = np.concatenate([trace.t, trace.t[-1] + dt * np.arange(1, extra + 1)])
    position = np.concatenate([trace.position, np.repeat(trace.position[-1:], extra, axis=0)])
    quaternion = np.concatenate([trace.quaternion, np.repeat(trace.quaternion[-1:], extra, axis=0)])
    return t, position, quaternion


def swing_frame(quaternion: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation vector (T, 3) of the swing (tilt of the axis, no twist) and its matrices (T, 3, 3)."""
    axis = Rotation.from_quat(quaternion).apply(E_Z)  # scalar-last, as in the files
    rotvec = tilt_rotvecs(axis)
    return rotvec, Rotation.from_rotvec(rotvec).as_matrix()


def replay(
    model: PendulumModel,
    trace: MeasuredTrace,
    tracked_point_height: float = 0.0,
    damping_ratios: npt.ArrayLike | None = None,
    hold: float = DEFAULT_HOLD,
    exact_tilt: bool = True,
) -> Replay:
    """Drive ``model`` with the commanded motion of ``trace`` and predict the measured height.

    ``tracked_point_height`` L_P [m] is the height of the trajectory's point above the undisturbed free
    surface on the axis; ``damping_ratios`` ζ_i per pendulum (default undamped); ``hold`` [s] of rest
    appended after the motion so that the decay can be compared; ``exact_tilt`` False takes the
    linearised tilt term R φ instead of R tan φ.
    """
    index, radius = wall_point(model)
    t, position, quaternion = held(trace, hold)
    dt = float(t[1] - t[0])
    rotvec, swing = swing_frame(quaternion)
    origin = position - tracked_point_height * swing[:, :, 2]
    acceleration = second_derivative(origin, dt)
    along = np.einsum("ti,tij->tj", acceleration, swing)  # projections on x_L, y_L, z_L
    tilt = np.stack([rotvec[:, 1], -rotvec[:, 0]], axis=1)
    tilt_acceleration = second_derivative(tilt, dt)
    zeta = np.zeros(model.n_pendulums) if damping_ratios is None else np.asarray(damping_ratios)
    angles = np.empty((t.size, model.n_pendulums, 2))
    elevation = np.empty((t.size, 2))
    for axis in range(2):
        force = along[:, axis] - model.g * tilt[:, axis]  # linearised in the tilt
        angles[:, :, axis], _ = pendulum_response(model, t, force, tilt_acceleration[:, axis], zeta)
        # Sloshing relative to the level surface: the output with the pendulums' absolute angles
        # φ_i + φ and the acceleration alone (no g φ); then the level surface seen from the tilted
        # container.
        level = model.elevation.evaluate(
            angles[:, :, axis] + tilt[:, axis, None], along[:, axis], model.g
        )
        seen = np.tan(tilt[:, axis]) if exact_tilt else tilt[:, axis]
        elevation[:, axis] = level[:, index] + radius * seen
    return Replay(
        t=t,
        elevation=elevation,
        height=np.hypot(elevation[:, 0], elevation[:, 1]),
        tilt=tilt,
        angles=angles,
        motion_window=trace.motion_window,
        tracked_point_height=tracked_point_height,
        damping_ratios=zeta,
        max_vertical_acceleration_ratio=float(np.max(np.abs(acceleration[:, 2])) / model.g),
    )
