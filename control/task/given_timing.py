"""A container motion with its own timing, as a plan: the poses driven as given, not re-timed.

Someone else's trajectory (e.g. the AntiSloshing paths, driven on a real robot with their own time
law) becomes a :class:`~sloshtray.control.task.spatial_plan.SpatialPlan` of method ``given``, so that
the same episode (:func:`~sloshtray.sim.episode.run.run_episode`), metrics and recording run it as
they run a planned task. Its linear check is the linear model of both horizontal axes under the
sampled motion (:func:`~sloshtray.control.task.sampled_motion.sampled_response`, the tilt frame,
which does not yaw); derivatives of the poses are finite differences of the samples. The pose is
held for ``hold`` seconds after the last sample.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from sloshtray.control.maneuvers import Design
from sloshtray.control.planner import check_sample_rate
from sloshtray.control.slosh_measures import first_mode_period, peak_and_residual, residual_window
from sloshtray.control.task.sampled_motion import sampled_response, tilt_frames, wall_elevation
from sloshtray.control.task.spatial_plan import SpatialPlan, SpatialTrajectory, amplitude
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.lengths import check_length
from sloshtray.rotations import tilt_rotvecs

METHOD = "given"
UNIFORM_TOLERANCE = 1e-6  # relative spread of the sample steps allowed


def _jet(values: np.ndarray, step: float) -> np.ndarray:
    """values and their derivatives 1..3 (4, T, ...) by repeated central differences."""
    jet = [values]
    for _ in range(3):
        jet.append(np.gradient(jet[-1], step, axis=0))
    return np.stack(jet)


def moving_span(positions: np.ndarray, rotations: np.ndarray) -> tuple[int, int]:
    """First and last sample of the motion of sampled poses (T, 3), (T, 3, 3): rest is a sample
    equal to the one before (first == last: the poses stand still)."""
    change = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    change += np.linalg.norm(np.diff(rotations, axis=0).reshape(len(positions) - 1, -1), axis=1)
    moving = np.flatnonzero(change > 0)
    if moving.size == 0:
        return 0, 0
    return int(moving[0]), int(moving[-1]) + 1


def given_timing_plan(
    model: PendulumModel,
    t: npt.ArrayLike,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    *,
    name: str = METHOD,
    hold: float | None = None,
) -> SpatialPlan:
    """The plan of the container poses (uniform ``t`` (T,) [s] from 0, ``positions`` (T, 3) [m],
    ``rotations`` (T, 3, 3) container to world) as given: the move ends at the last sample, the
    pose is then held ``hold`` s (default: the residual window, three first-mode periods)."""
    t = np.asarray(t, dtype=float)
    positions, rotations = np.asarray(positions, float), np.asarray(rotations, float)
    if t.ndim != 1 or t.size < 2 or positions.shape != (t.size, 3):
        raise InputError(f"A timed motion needs T >= 2 times and (T, 3) positions, not {t.shape}.")
    if rotations.shape != (t.size, 3, 3):
        raise InputError(f"A timed motion needs (T, 3, 3) rotations, not {rotations.shape}.")
    finite = np.isfinite(t).all() and np.isfinite(positions).all() and np.isfinite(rotations).all()
    if not finite:
        raise InputError("The timed motion holds NaN or inf.")
    check_length("The timed motion's position", positions, row=lambda i: f"sample {i + 1}")
    steps = np.diff(t)
    step = float(steps.mean())
    if t[0] != 0 or not step > 0 or np.ptp(steps) > UNIFORM_TOLERANCE * step:
        raise InputError(
            f"A timed motion needs uniform samples from t = 0; its steps range over "
            f"{steps.min():g}..{steps.max():g} s from t = {t[0]:g} s."
        )
    check_sample_rate(model, 1.0 / step)
    hold = residual_window(model) if hold is None else hold
    if not math.isfinite(hold) or hold < 0:
        raise InputError(f"The hold time must be zero or positive, not {hold!r} s.")
    duration = float(t[-1])
    rest = round(hold / step)
    t = np.arange(t.size + rest) * step
    keep = np.minimum(np.arange(t.size), positions.shape[0] - 1)
    positions, rotations = positions[keep], rotations[keep]
    tilt_rotation, yaw = tilt_frames(rotations)
    rotvec = tilt_rotvecs(rotations[:, :, 2])
    tilt = np.stack(
        [rotvec[:, 1], -rotvec[:, 0]], axis=-1
    )  # towards (φ_x, φ_y): jets.tilt_rotation
    origin = _jet(positions, step)
    angles, rates, force = sampled_response(model, t, positions, rotations, tilt=tilt_rotation)
    trajectory = SpatialTrajectory(
        t=t,
        origin=origin,
        tilt=_jet(tilt, step),
        tilt_rotation=_jet(tilt_rotation, step),
        yaw=np.unwrap(yaw),
        pivot=origin,
        curve=positions,
        angles=angles,
        angle_rates=rates,
        specific_force=force,
        pivot_height=0.0,
        duration=duration,
        hold=hold,
        method=METHOD,
    )
    summary = _summary(model, name, trajectory)
    return SpatialPlan(trajectory, None, summary, Design(METHOD, 0, 0.0, None), 0.0, 1.0 / step)


def _summary(model: PendulumModel, name: str, trajectory: SpatialTrajectory) -> dict[str, Any]:
    """The keys of a planned task's summary: the linear check's peak and residual of both axes;
    the path is the motion itself (no deviation, no tray)."""
    t, duration, period = trajectory.t, trajectory.duration, first_mode_period(model)
    swing = amplitude(model, trajectory.angles, trajectory.angle_rates)
    peak, residual = peak_and_residual(t, swing, duration, period)
    positions = trajectory.origin[0]
    summary: dict[str, Any] = {
        "task": name,
        "method": METHOD,
        "tray_length": None,
        "duration": duration,
        "path_length": float(np.linalg.norm(np.diff(positions, axis=0), axis=1).sum()),
        "turn": float(trajectory.yaw[-1] - trajectory.yaw[0]),
        "max_pitch": float(np.hypot(*np.moveaxis(trajectory.tilt[0], -1, 0)).max()),
        "max_acceleration": float(np.linalg.norm(trajectory.origin[2], axis=1).max()),
        "max_vertical_acceleration": float(np.abs(trajectory.origin[2, :, 2]).max()),
        "peak_rad": peak.tolist(),
        "residual_rad": residual.tolist(),
        "residual_rad_constant_g": None,
        "max_deviation_mm": 0.0,
        "via_deviation_mm": [],
        "max_lift_mm": 0.0,
        "goal_miss_mm": 0.0,
        "tolerance_mm": None,
        "residual_elevation_mm": None,
        "peak_elevation_mm": None,
        "control_modes": 0,
        "pivot_height": 0.0,
    }
    if model.elevation is not None:
        eta = wall_elevation(model, trajectory.angles, trajectory.specific_force)
        peak_eta, residual_eta = peak_and_residual(t, eta, duration, period)
        summary["peak_elevation_mm"] = 1e3 * float(peak_eta)
        summary["residual_elevation_mm"] = 1e3 * float(residual_eta)
    return summary
