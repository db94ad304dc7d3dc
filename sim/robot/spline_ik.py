"""Joint trajectories by mink IK at a few knots and a quintic spline between them, with a checked bound.

The motion is the span of samples between the targets' rests (a plan starts and ends at rest; the
hold after it stands still). mink solves the tool pose to convergence at every ``stride``-th sample
of it (the knots; each warm-started from the previous three, extrapolated quadratically); a quintic
spline through the knots, at rest at both ends (zero speed and acceleration), gives the joints at
every sample, and the joints stand still outside the motion. The forward kinematics of the spline is
then checked at every sample against its target: position and orientation errors within
:class:`SplineBound`, joints inside their ranges. When a bound is exceeded the stride shrinks by 2/3; below
``min_stride``, or when a knot does not converge (out of reach), the full-rate tracker
:func:`~sloshtray.sim.robot.ik_tracker.track_tool_trajectory` takes over, with its refusals naming
the joint and the time. The spline's error is O(h⁶ q⁽⁶⁾) for knot spacing h: 2e-9 m and 2e-8 rad
at the default 16 samples (32 ms) on the Martini maneuver, against 1.4e-11 m and 1.8e-10 rad for
the full-rate tracker. Joint speeds are the central differences of the joints, as there.
The bound is checked at every control sample (the samples of the targets); between them the episode's
servo reference is linear in the joints, and the episode checks its tool pose at every physics step
(:func:`sloshtray.sim.episode.run.reference_errors`).

A redundant arm's knot first converges with its posture task beside the tool task, then on the tool
alone: its self-motion is then a smooth function of the target. With the tool task alone the
self-motion would be the extrapolated guess's, a random walk the spline cannot follow (Panda, Martini
move: 8e-5 m at 16 samples, not converging with finer knots; with the posture 2.2e-9 m, 2.3e-8 rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import mink
import mujoco
import numpy as np
import numpy.typing as npt
from scipy.interpolate import make_interp_spline

from sloshtray.rotations import wxyz_from_matrix
from sloshtray.sim.robot.ik_model import TOOL_SITE
from sloshtray.sim.robot.ik_start import solve_start_configuration
from sloshtray.sim.robot.ik_tasks import tool_tasks
from sloshtray.sim.robot.ik_tracker import track_tool_trajectory
from sloshtray.sim.robot.joint_trajectory import (
    JointTrajectory,
    check_tool_targets,
    joint_trajectory_from_samples,
)

# Gauss-Newton iterations (mink, pseudo-time step 1) per knot before it counts as not converged.
_KNOT_MAX_ITERATIONS = 20
SPLINE_DEGREE = 5  # quintic: rest (zero speed and acceleration) at both ends of the motion
_KNOT_TOLERANCE = 1e-9  # [m, rad] convergence of a knot (the full-rate tracker reaches ~2e-10)
_KNOT_DAMPING = 1e-12  # mink's default Levenberg-Marquardt damping of build_ik / solve_ik


@dataclass(frozen=True)
class SplineBound:
    """Largest accepted difference between the spline's tool pose and its target at any sample."""

    position: float = 1e-8  # [m] (the episode's tracking error is ~3e-5 m)
    orientation: float = 1e-7  # [rad]
    stride: int = 16  # first knot spacing, in samples
    min_stride: int = 2  # below this the full-rate tracker takes over


def track_with_spline(
    ik_model: mujoco.MjModel,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    dt: float,
    q_start: npt.ArrayLike,
    bound: SplineBound | None = None,
    q_first: np.ndarray | None = None,
) -> JointTrajectory:
    """Joint trajectory through the target tool poses (see the module docstring); same contract as
    :func:`track_tool_trajectory`, with the pose errors within ``bound`` at every sample.

    ``q_first``: the start configuration at the first target, solved from ``q_start`` already (an
    episode setup keeps it: ``EpisodeSetup.start_configuration``); default: solved here."""
    bound = bound or SplineBound()
    target_positions, target_rotations = check_tool_targets(positions, rotations, dt)
    if q_first is None:
        q_first = solve_start_configuration(
            ik_model, target_positions[0], target_rotations[0], q_start
        )
    first, last = _moving_interval(target_positions, target_rotations)
    if first == last:  # the targets stand still
        q = np.tile(q_first, (target_positions.shape[0], 1))
        return _checked_trajectory(ik_model, dt, q, target_positions, target_rotations)
    stride = bound.stride
    while stride >= bound.min_stride:
        knots = np.unique(np.append(np.arange(first, last, stride), last))
        q_knots = _solve_knots(ik_model, target_positions[knots], target_rotations[knots], q_first)
        if q_knots is None:
            break
        trajectory = _spline_trajectory(
            ik_model, dt, knots, q_knots, target_positions, target_rotations
        )
        if (
            trajectory is not None
            and trajectory.max_position_error <= bound.position
            and trajectory.max_orientation_error <= bound.orientation
        ):
            return trajectory
        stride = stride * 2 // 3
    # mink at every sample, from the start already solved (its static solve returns it as it is)
    return track_tool_trajectory(ik_model, target_positions, target_rotations, dt, q_first)


def _moving_interval(positions: np.ndarray, rotations: np.ndarray) -> tuple[int, int]:
    """First and last sample of the motion: the targets before and after stand still."""
    steps = np.any(positions[1:] != positions[:-1], axis=1) | np.any(
        rotations[1:] != rotations[:-1], axis=(1, 2)
    )
    moving = np.flatnonzero(steps)
    if moving.size == 0:
        return 0, 0
    return int(moving[0]), int(moving[-1]) + 1


def _solve_knots(
    ik_model: mujoco.MjModel,
    positions: np.ndarray,
    rotations: np.ndarray,
    q_first: np.ndarray,
) -> np.ndarray | None:
    """Converged joints (K, nq) at the knot poses, or None when a knot does not converge."""
    q = np.empty((positions.shape[0], ik_model.nq))
    q[0] = q_first
    configuration = mink.Configuration(ik_model, q_first)
    task, *posture = tool_tasks(ik_model, positions[0], rotations[0], q_first)
    site = ik_model.site(TOOL_SITE).id
    data = configuration.data
    targets = np.hstack([wxyz_from_matrix(rotations), positions])  # mink's SE3 layout, all knots
    flat_rotations = rotations.reshape(-1, 9)
    # ||R_a − R_b||_F = 2√2 sin(θ/2) ≈ √2 θ for the angle θ between the orientations.
    position_bound, rotation_bound = _KNOT_TOLERANCE**2, 2.0 * _KNOT_TOLERANCE**2  # squared
    for k in range(1, positions.shape[0]):
        guess = q[k - 1] if k < 3 else 3.0 * (q[k - 1] - q[k - 2]) + q[k - 3]
        configuration.update(guess)
        task.set_target(mink.SE3(wxyz_xyz=targets[k]))
        if posture:
            _settle_self_motion(configuration, [task, *posture])
        for _ in range(_KNOT_MAX_ITERATIONS):
            position_error = data.site_xpos[site] - positions[k]
            rotation_error = data.site_xmat[site] - flat_rotations[k]
            if (
                position_error @ position_error < position_bound
                and rotation_error @ rotation_error < rotation_bound
            ):
                break
            configuration.integrate_inplace(_knot_step(configuration, [task]), 1.0)
        else:
            return None
        q[k] = configuration.q
    return q


def _settle_self_motion(configuration: mink.Configuration, tasks: list[mink.Task]) -> None:
    """Converge a redundant arm on the tool task with its posture task: the self-motion of each knot
    then follows from its target alone (smooth along the move), not from the extrapolated guess,
    whose self-motion the tool-only steps would keep and the extrapolation would amplify."""
    for _ in range(_KNOT_MAX_ITERATIONS):
        velocity = _knot_step(configuration, tasks)
        configuration.integrate_inplace(velocity, 1.0)
        if np.linalg.norm(velocity) < _KNOT_TOLERANCE:
            return


def _knot_step(configuration: mink.Configuration, tasks: list[mink.Task]) -> np.ndarray:
    """One Gauss-Newton step of mink's IK problem at pseudo-time step 1: the sum of its tasks'
    objectives (H, c) (``compute_qp_objective``: errors, Jacobians, costs and Levenberg-Marquardt
    damping, summed as ``build_ik`` sums them, with its global damping). Without limits the QP is
    unconstrained, so its solution is -H⁻¹c: the same step as ``solve_ik`` with a QP solver at a
    third of the cost, and without assembling ``build_ik``'s (empty) constraints."""
    hessian, gradient = tasks[0].compute_qp_objective(configuration)
    for task in tasks[1:]:
        more = task.compute_qp_objective(configuration)
        hessian, gradient = hessian + more.H, gradient + more.c
    # mink's global damping on the diagonal (a redundant arm's JᵀJ alone is singular): H stays
    # symmetric positive definite, so a Cholesky solve (MuJoCo's, in place) gives -H⁻¹c.
    damped = hessian + _KNOT_DAMPING * np.eye(hessian.shape[0])
    mujoco.mju_cholFactor(damped, mujoco.mjMINVAL)
    step = np.empty(damped.shape[0])
    mujoco.mju_cholSolve(step, damped, -gradient)
    return step


def _spline_trajectory(
    ik_model: mujoco.MjModel,
    dt: float,
    knots: np.ndarray,
    q_knots: np.ndarray,
    target_positions: np.ndarray,
    target_rotations: np.ndarray,
) -> JointTrajectory | None:
    """The spline through the knots at every sample with its achieved tool poses; None outside the
    joint ranges."""
    t = dt * np.arange(target_positions.shape[0])
    # Rest at both ends of the motion: zero speed and acceleration there (the check catches a plan
    # that starts or ends moving); the targets outside the motion stand still, and so do the joints.
    rest = [(1, np.zeros(ik_model.nq)), (2, np.zeros(ik_model.nq))]
    spline = make_interp_spline(t[knots], q_knots, k=SPLINE_DEGREE, bc_type=(rest, rest))
    q = spline(np.clip(t, t[knots[0]], t[knots[-1]]))
    if np.any(q < ik_model.jnt_range[:, 0]) or np.any(q > ik_model.jnt_range[:, 1]):
        return None
    return _checked_trajectory(ik_model, dt, q, target_positions, target_rotations)


def _checked_trajectory(
    ik_model: mujoco.MjModel,
    dt: float,
    q: np.ndarray,
    target_positions: np.ndarray,
    target_rotations: np.ndarray,
) -> JointTrajectory:
    """The joint trajectory q with its achieved tool poses and their errors against the targets."""
    t = dt * np.arange(q.shape[0])
    qd = np.gradient(q, dt, axis=0)
    return joint_trajectory_from_samples(ik_model, t, q, qd, target_positions, target_rotations)
