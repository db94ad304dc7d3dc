"""Plan a task in 3-D on the virtual tray: two flat outputs on one path, one time law, the exact pose.

For an axisymmetric container the linear model (21) decouples in x and y: each horizontal axis has its
own copy of the tray system and its flat output y_f = x_P + αφ + Σ α_i φ_i (25)-(26), with the same
coefficients. The task's path c(u) is the flat-output curve and u = s(t) the rest-to-rest polynomial
(29) (a sampled path: :mod:`.path_time_law`), so (y_fx, y_fy) = c_xy(s(t)) and every state of both axes follows by (27)-(28). The virtual tray
becomes a spherical pendulum: the container tilts by |φ| about e_z × (φ_x, φ_y, 0), the horizontal
axis perpendicular to the pivot's acceleration (to first order). The pivot moves vertically with c_z.

The container pose handed to the robot generalises ``large_pitch``: tilt R(φ_x, φ_y), the tray's lift
L_P (1 − R_zz) on top of c_z, and the horizontal acceleration a_h solving R^T (a_h, z̈_O + g) = (F_x,
F_y, ·), F the linear design's lateral specific force of each axis, so that the liquid is forced in
the tilted frame exactly as designed. A constant shift δ s(t) of the flat outputs puts the container
at the goal. Yaw ψ = ψ_0 + Δψ s(t) turns the container about its own axis, which the inviscid liquid
of an axisymmetric glass does not follow. The container leaves the curve by the flat output's
correction terms (−αφ − Σ α_i φ_i − L_P sin φ horizontally): ``max_deviation_mm``, held within the
task's tolerance. The linear check has the vertical term (:mod:`.vertical_check`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshtray.control.maneuvers import Design, design
from sloshtray.control.planner import TimedPlan, check_sample_rate, linear_check, sample_times
from sloshtray.control.slosh_measures import amplitude as slosh_amplitude
from sloshtray.control.slosh_measures import first_mode_period, residual_window, slosh_windows
from sloshtray.control.task import jets
from sloshtray.control.task.path_time_law import path_time_law
from sloshtray.control.task.sampled_motion import wall_elevation
from sloshtray.control.task.task import Task
from sloshtray.control.task.time_law import compose, time_law
from sloshtray.control.task.tray_pose import check_tolerance, path_deviation, tray_pose
from sloshtray.control.task.varying_gravity import specific_force
from sloshtray.control.task.vertical_check import linear_check_with_vertical
from sloshtray.defaults import (
    CONTROL_MODES,
    PIVOT_HEIGHT,
    SAMPLE_RATE,
    TRAY_MASS,
)
from sloshtray.errors import InputError
from sloshtray.files import atomic_output, csv_header
from sloshtray.identification.pendulum_model import PendulumModel

SPATIAL_METHODS = ("tray", "tray-untuned", "upright")
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class SpatialTrajectory:
    """Samples of a planned task; world frame (robot base), lengths [m], angles [rad], SI derivatives."""

    t: np.ndarray  # (T,)
    origin: np.ndarray  # (4, T, 3) container origin and its derivatives 1..3 (exact pose)
    tilt: np.ndarray  # (4, T, 2) φ_x, φ_y of the design and their derivatives
    tilt_rotation: np.ndarray  # (4, T, 3, 3) R(φ_x, φ_y) and its derivatives
    yaw: np.ndarray  # (T,) ψ [rad] about the container axis
    pivot: np.ndarray  # (4, T, 3) the virtual pivot
    curve: np.ndarray  # (T, 3) the flat-output curve c(s(t))
    angles: np.ndarray  # (T, N, 2) pendulum angles of the linear check about the tilted y, −x axes
    angle_rates: np.ndarray  # (T, N, 2)
    specific_force: np.ndarray  # (T, 3) f' = R^T (a_O + g e_z), tilted frame
    pivot_height: float
    duration: float
    hold: float
    method: str

    def container_origin(self) -> np.ndarray:
        """Container origin (T, 3) [m], world."""
        return self.origin[0]

    def container_rotation(self) -> np.ndarray:
        """Container frame (T, 3, 3) in the world: the tilt, then the yaw about the container axis."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        yaw = np.zeros((self.yaw.size, 3, 3))
        yaw[:, 0, 0], yaw[:, 0, 1], yaw[:, 1, 0], yaw[:, 1, 1] = c, -s, s, c
        yaw[:, 2, 2] = 1.0
        return self.tilt_rotation[0] @ yaw

    def hinge_angles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The linear check's angles in the (yawed) container frame, as MuJoCo's hinges see them:
        about y and about x, angles and rates, (T, N) each."""
        c, s = np.cos(self.yaw)[:, None], np.sin(self.yaw)[:, None]

        def rotate(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            along_x = c * v[..., 0] + s * v[..., 1]  # tilt-frame (x, y) → container frame
            along_y = -s * v[..., 0] + c * v[..., 1]
            return along_x, -along_y  # hinge about +x is minus the angle about −x

        (ay, ax), (ry, rx) = rotate(self.angles), rotate(self.angle_rates)
        return ay, ax, ry, rx

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """t, the container origin x, y, z [m], tilt φ_x, φ_y and yaw ψ [rad], then the linear
        check's pendulum angles phi_i_x, phi_i_y [rad] (tilted frame)."""
        n = self.angles.shape[1]
        header = ["t", "x_O", "y_O", "z_O", "phi_x", "phi_y", "yaw"]
        header += [f"phi_{i + 1}_{axis}" for i in range(n) for axis in "xy"]
        table = np.column_stack(
            [self.t, self.origin[0], self.tilt[0], self.yaw, self.angles.reshape(self.t.size, -1)]
        )
        with atomic_output(path) as handle:
            handle.write(csv_header("sloshtray.task-trajectory/1", {}, header))
            np.savetxt(
                handle, table, delimiter=",", header=",".join(header), comments="", fmt="%.12g"
            )


@dataclass(frozen=True)
class SpatialPlan(TimedPlan):
    """A planned task: trajectory, tray length L_T [m] (None without a tray), summary, design."""

    trajectory: SpatialTrajectory
    tray_length: float | None
    summary: dict[str, Any]
    design: Design
    tray_mass: float
    sample_rate: float

    def to_record(self) -> dict[str, Any]:
        """The JSON record of ``sloshtray plan --task ... --json``."""
        return dict(self.summary)


def _check_container(model: PendulumModel, task: Task) -> None:
    """Yaw and motion along y need an axisymmetric container (the model describes x only)."""
    kind = model.container.get("kind", "axisymmetric")
    if kind == "axisymmetric":
        return
    if task.yaw is not None and task.turn != 0:
        raise InputError(
            f"The task turns the container by {task.turn:g} rad, but a {kind} container is not "
            "axisymmetric and its liquid would follow the turn; leave 'yaw' out."
        )
    sideways = np.ptp(task.path.dense()[:, 1])
    if sideways > 1e-9:
        raise InputError(
            f"The task moves a {kind} container {sideways:.3g} m along y, but its model describes "
            "sloshing along x only; keep the path in an xz plane."
        )


def plan_task(
    model: PendulumModel,
    task: Task,
    *,
    method: str = "tray",
    duration: float | None = None,
    tray_mass: float = TRAY_MASS,
    pivot_height: float = PIVOT_HEIGHT,
    control_modes: int = CONTROL_MODES,
    sample_rate: float = SAMPLE_RATE,
    hold: float | None = None,
    varying_g: bool = True,
) -> SpatialPlan:
    """Plan ``task`` by ``method`` (tray, tray-untuned or upright) in ``duration`` [s] (the task's own
    by default) and check it (linear check with the vertical term, both axes, all N pendulums).
    ``varying_g`` (default): the tray's flat outputs corrected so that its modes rest under the
    pose's time-varying axial specific force (:mod:`.varying_gravity`); False: the constant-g design."""
    if method not in SPATIAL_METHODS:
        raise InputError(f"A task is planned by {', '.join(SPATIAL_METHODS)}, not {method!r}.")
    duration = task.duration if duration is None else duration
    if duration is None or not math.isfinite(duration) or duration <= 0:
        raise InputError(f"The duration must be a positive number, not {duration!r} s.")
    check_sample_rate(model, sample_rate)
    _check_container(model, task)
    hold = residual_window(model) if hold is None else hold
    if not math.isfinite(hold) or hold < 0:
        raise InputError(f"The hold time must be zero or positive, not {hold!r} s.")
    plan_design = design(model, method, tray_mass, pivot_height, control_modes)
    t, end = sample_times(duration, sample_rate, hold)
    r = plan_design.zero_derivatives
    orders = plan_design.flat.order + 2 if plan_design.flat is not None else 4
    if (
        task.path.sampled and task.ramp is None
    ):  # a re-timed path: slow in bends, modes > N' at rest
        omega = model.natural_frequencies
        s = path_time_law(task.path, t, duration, orders, r, omega[control_modes:], omega.max())
    else:
        s = time_law(t, duration, r, orders, task.ramp)
    curve = compose(task.path.derivatives(s[0], orders), s)
    if plan_design.flat is None:
        origin, pivot = curve[:4].copy(), curve[:4].copy()
        tilt = np.zeros((4, t.size, 2))
        rotation = jets.tilt_rotation(tilt[..., 0], tilt[..., 1])
    else:
        origin, tilt, rotation, pivot = tray_pose(
            model, plan_design, task, t, end, s, curve, varying_g
        )
    yaw = np.zeros(t.size) if task.yaw is None else task.yaw[0] + task.turn * s[0]
    angles, rates, force, constant_g = _linear_check(model, t, end, origin, tilt, rotation)
    trajectory = SpatialTrajectory(
        t=t,
        origin=origin,
        tilt=tilt,
        tilt_rotation=rotation,
        yaw=yaw,
        pivot=pivot,
        curve=curve[0],
        angles=angles,
        angle_rates=rates,
        specific_force=force,
        pivot_height=plan_design.pivot_height,
        duration=duration,
        hold=hold,
        method=method,
    )
    summary = _summary(model, plan_design, task, trajectory, constant_g)
    return SpatialPlan(
        trajectory, plan_design.tray_length, summary, plan_design, tray_mass, sample_rate
    )


def _linear_check(
    model: PendulumModel,
    t: np.ndarray,
    end: int,
    origin: np.ndarray,
    tilt: np.ndarray,
    rotation: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Both axes, all N pendulums, with the vertical term: angles and rates (T, N, 2), the specific
    force f' (T, 3) in the tilted frame, and the amplitudes (T, N) without the vertical term.

    f' = R^T (a_O + g e_z) is recomputed from the pose itself (not taken from the design's F).
    """
    force, force_rate = specific_force(origin, rotation, model.g)
    shape = (t.size, model.n_pendulums, 2)
    angles, rates, constant_g = np.zeros(shape), np.zeros(shape), np.zeros((2, *shape))
    for a in range(2):
        args = (model, t, end, force[:, a], force_rate[:, a], tilt[..., a])
        angles[..., a], rates[..., a] = linear_check_with_vertical(
            *args, force[:, 2], force_rate[:, 2]
        )
        constant_g[..., a] = linear_check(*args)
    return angles, rates, force, amplitude(model, *constant_g)


def amplitude(model: PendulumModel, angles: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """The pendulum amplitude of both axes, √(Σ_axes φ_i² + (φ̇_i/ω_i)²) (T, N) [rad], of angles
    and rates (T, N, 2): the amplitude of the spherical pendulum."""
    omega = model.natural_frequencies
    return np.hypot(*(slosh_amplitude(angles[..., a], rates[..., a], omega) for a in range(2)))


def _summary(
    model: PendulumModel,
    plan_design: Design,
    task: Task,
    trajectory: SpatialTrajectory,
    constant_g: np.ndarray,
) -> dict[str, Any]:
    """Peak and residual slosh over both axes, the deviation from the path, the vertical term's share."""
    t, duration = trajectory.t, trajectory.duration
    during, after = slosh_windows(t, duration, first_mode_period(model))
    swing = amplitude(model, trajectory.angles, trajectory.angle_rates)
    lift = trajectory.pivot_height * (1 - trajectory.tilt_rotation[0, :, 2, 2])
    deviation, via = path_deviation(task, trajectory.origin, lift)
    acceleration = np.linalg.norm(trajectory.origin[2], axis=1)
    tilt = np.hypot(trajectory.tilt[0, :, 0], trajectory.tilt[0, :, 1])
    summary: dict[str, Any] = {
        "task": task.name,
        "method": plan_design.method,
        "tray_length": plan_design.tray_length,
        "duration": duration,
        "path_length": task.path.length,
        "turn": task.turn,
        "max_pitch": float(tilt.max()),
        "max_acceleration": float(acceleration.max()),
        "max_vertical_acceleration": float(np.abs(trajectory.origin[2, :, 2]).max()),
        "peak_rad": swing[during].max(axis=0).tolist(),
        "residual_rad": swing[after].max(axis=0).tolist() if after.any() else None,
        "residual_rad_constant_g": None,
        "max_deviation_mm": float(deviation.max() * 1e3),
        "via_deviation_mm": [v * 1e3 for v in via],
        "max_lift_mm": float(lift.max() * 1e3),
        "goal_miss_mm": float(np.linalg.norm(trajectory.origin[0, -1] - task.goal) * 1e3),
        "tolerance_mm": task.tolerance * 1e3,
        "residual_elevation_mm": None,
        "peak_elevation_mm": None,
        "control_modes": (plan_design.zero_derivatives - 2) // 2,
        "pivot_height": trajectory.pivot_height,
    }
    if after.any():
        summary["residual_rad_constant_g"] = constant_g[after].max(axis=0).tolist()
    if model.elevation is not None:
        eta = wall_elevation(model, trajectory.angles, trajectory.specific_force)
        summary["peak_elevation_mm"] = float(eta[during].max() * 1e3)
        if after.any():
            summary["residual_elevation_mm"] = float(eta[after].max() * 1e3)
    check_tolerance(task, duration, float(deviation.max()))
    return summary
