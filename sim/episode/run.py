"""One headless MuJoCo episode: the robot carries the glass along a planned container trajectory.

Lifecycle: build (glass part + the robot's scene) → IK (the plan's container poses become tool targets,
mink tracks them; a plan beyond the robot's limits is refused with a sentence naming joint and time) →
reset (the robot at the start configuration, settled under the payload with the pendulums at rest)
→ per physics step: the servo reference interpolated linearly from the IK samples, with velocity and
model-based torque feed-forward → collect traces → metrics (with that reference's tool pose checked
against the target at every physics step: :func:`reference_errors`). The container pose handed to the robot is the planner's exact pose
(``Trajectory.container_origin``/``container_rotation``: pitch, tray lift, and at large pitch the
horizontal path that keeps the linear design's forcing), placed on the task line.
"""

from __future__ import annotations

import math
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.control.planner import Plan
from sloshtray.control.task.spatial_plan import SpatialPlan, SpatialTrajectory
from sloshtray.control.trajectory import Trajectory
from sloshtray.defaults import PHYSICS_RATE
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.rotations import rotation_angles
from sloshtray.sim.episode.feedforward import payload_feedforward
from sloshtray.sim.episode.glass_part import (
    GlassOptions,
    GlassPart,
    build_glass_part,
)
from sloshtray.sim.episode.metrics import (
    BodySamples,
    EpisodeMetrics,
    EpisodeTraces,
    episode_record,
    run_figures,
)
from sloshtray.sim.episode.rollout import settle, simulate
from sloshtray.sim.episode.scene import Scene, build_scene
from sloshtray.sim.episode.setup_cache import cached_setup, kept, setup_key
from sloshtray.sim.episode.task_metrics import TaskMetrics, task_record
from sloshtray.sim.robot.description import RobotDescription, load_robot
from sloshtray.sim.robot.ik_model import build_ik_model
from sloshtray.sim.robot.ik_start import solve_start_configuration
from sloshtray.sim.robot.joint_trajectory import (
    JointTrajectory,
    joint_trajectory_from_samples,
    tool_poses,
)
from sloshtray.sim.robot.seeds import task_seed
from sloshtray.sim.robot.spline_ik import track_with_spline
from sloshtray.sim.robot.workspace import TaskPlacement
from sloshtray.sizes import check_memory

START_SOLUTIONS = 16  # start configurations kept per setup (the least recently used goes first)
BYTES_PER_PHYSICS_STEP = 1200
"""Memory of one physics step at peak: the rollout's states and sensors, the servo references and
the traces, the contact check (tracemalloc: 1110 B per step for the three-pendulum Martini episode)."""


TASK_INTEGRATOR = "RK4"
"""MuJoCo's integrator for the episode of a task (a :class:`SpatialPlan`). The robots' own,
``implicitfast`` (semi-implicit Euler), evaluates the Coriolis and centripetal forces at the step's
start velocity, v(t − h/2): an O(h) error in the liquid's forcing, exactly opposite to the fully
implicit step's. A task's bends and turns make those forces large and fast (the L path's 79 mm bend:
0.046 of its 0.068 mm residual at 1 kHz); RK4 is 4th order at 2.7x the physics' CPU time (L path: 59
against 22 ms) and wants 1 kHz (the arm's fastest servo pole, 890 /s). The straight line keeps
``implicitfast`` for speed (its error, 0.006 mm, is 1/8 of the 0.05 mm bar)."""


@dataclass(frozen=True)
class EpisodeOptions:
    """Physics rate [Hz], per-mode damping ratios, glass geometry, recording rate of the 3-D poses,
    MuJoCo integrator (None: :data:`TASK_INTEGRATOR` for a task, the robot's own otherwise).

    ``simulated_hold`` [s] (a line plan's): MuJoCo stops that long after the move, once the arm has
    settled, and the rest of the residual window is the pendulums' free swing from MuJoCo's state
    there (:func:`~sloshtray.sim.episode.metrics.free_swing`); None simulates the plan's whole hold.
    ``checks`` False leaves out what a sweep does not report: the servo reference's pose error and
    the line's embedding in the linear model (those figures None). The arm's contact check always
    runs: a sweep row says how long the arm touched itself or the table.
    """

    physics_rate: float = PHYSICS_RATE
    damping_ratios: tuple[float, ...] | None = None
    glass: GlassOptions = field(default_factory=GlassOptions)
    pose_rate: float = 50.0  # [Hz] body poses kept for the 3-D recording (0: none)
    torque_feedforward: bool = True  # model-based servo feed-forward (see payload_feedforward)
    integrator: str | None = None  # "RK4", "implicitfast", "implicit", "Euler" (MJCF names)
    simulated_hold: float | None = None  # [s] after the move (None: the plan's whole hold)
    checks: bool = True

    def integrator_of(self, plan: Plan | SpatialPlan) -> int | None:
        """The ``mujoco.mjtIntegrator`` the episode of ``plan`` steps with (None: the robot's own)."""
        name = self.integrator or (TASK_INTEGRATOR if isinstance(plan, SpatialPlan) else None)
        if name is None:
            return None
        member = mujoco.mjtIntegrator.__members__.get("mjINT_" + name.upper())
        if member is None or name.upper() == "DISCRETE":
            raise InputError(
                f"The integrator must be RK4, implicitfast, implicit or Euler, not {name!r}."
            )
        return int(member)


@dataclass(frozen=True)
class EpisodeResult:
    """What an episode produced: the metrics, the traces and the timings [s] of its stages."""

    metrics: EpisodeMetrics | TaskMetrics
    traces: EpisodeTraces
    joint_trajectory: JointTrajectory
    scene: Scene
    bodies: BodySamples | None
    timings: dict[str, float]

    @property
    def record(self) -> dict[str, Any]:
        """The flat JSON record of the metrics (``sloshtray episode --json`` adds model, container)."""
        return self.metrics.to_record()

    def to_record(self) -> dict[str, Any]:
        """The flat JSON record of the metrics."""
        return self.metrics.to_record()


@dataclass(frozen=True)
class EpisodeSetup:
    """What an episode composes once: the glass part, the MuJoCo scene and the mink IK model."""

    part: GlassPart
    scene: Scene
    ik_model: mujoco.MjModel
    starts: OrderedDict[bytes, np.ndarray] = field(default_factory=OrderedDict, compare=False)

    @classmethod
    def build(
        cls,
        model: PendulumModel,
        inner_profile: npt.ArrayLike,
        physics_rate: float,
        glass: GlassOptions | None = None,
        damping_ratios: np.ndarray | None = None,
        robot: RobotDescription | None = None,
    ) -> EpisodeSetup:
        """The glass of ``inner_profile`` holding ``model``'s liquid, on ``robot`` (default: the default
        robot) at ``physics_rate``.

        Built once per content (:mod:`setup_cache`); each episode resets the scene's state.
        """
        glass = glass or GlassOptions()
        arm = robot or load_robot()

        def compose() -> EpisodeSetup:
            part = build_glass_part(model, inner_profile, glass, damping_ratios)
            scene = build_scene(part, physics_rate, arm)
            return cls(part, scene, build_ik_model(part.tool_position, part.tool_rotation, arm))

        key = setup_key(model, inner_profile, physics_rate, glass, damping_ratios, arm)
        return cached_setup(key, compose)

    def track(
        self,
        trajectory: Trajectory | SpatialTrajectory,
        placement: TaskPlacement | None,
        samples: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, JointTrajectory, float]:
        """IK of the plan's container poses on the task line (a task's: in the world): targets,
        joints, peak speed ratio. A task starts from home turned towards its start (task_seed).

        With ``samples`` (t, q, qd: e.g. an exported file read back), those joints instead of the IK.

        InputError naming joint and time for an unreachable pose or a speed beyond the robot's limit.
        """
        robot = self.scene.robot
        positions, rotations = container_targets(trajectory, placement)
        dt = float(trajectory.t[1] - trajectory.t[0])
        if samples is None:
            seed = robot.home if placement is not None else task_seed(robot.home, positions[0])
            q_first = self.start_configuration(positions[0], rotations[0], seed)
            joints = track_with_spline(
                self.ik_model, positions, rotations, dt, seed, q_first=q_first
            )
        else:
            joints = joint_trajectory_from_samples(self.ik_model, *samples, positions, rotations)
        speed_ratio = check_joint_speeds(joints, robot)
        return positions, rotations, joints, speed_ratio

    def start_configuration(
        self, position: np.ndarray, rotation: np.ndarray, seed: np.ndarray
    ) -> np.ndarray:
        """:func:`solve_start_configuration` of the pose from the seed, kept with the setup: the
        episodes of a sweep or of ``plan --fastest`` start at one pose from one seed, and the static
        solve is a deterministic function of them. A refused pose is not kept (it raises again)."""
        key = position.tobytes() + rotation.tobytes() + np.asarray(seed, float).tobytes()
        solve = partial(solve_start_configuration, self.ik_model, position, rotation, seed)
        return kept(self.starts, key, solve, START_SOLUTIONS).copy()


def plan_placement(
    plan: Plan | SpatialPlan, robot: RobotDescription | None = None
) -> TaskPlacement | None:
    """The robot's default task line (its description's start) along the plan's direction and
    distance; None for a task, whose poses are in the world already."""
    if isinstance(plan, SpatialPlan):
        return None
    return TaskPlacement.from_options(
        None, np.append(plan.direction, 0.0), plan.distance, robot=robot
    )


def container_targets(
    trajectory: Trajectory | SpatialTrajectory, placement: TaskPlacement | None
) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, 3) and rotations (T, 3, 3) of the container frame along the plan
    (a task's poses are in the world already: no placement)."""
    if isinstance(trajectory, SpatialTrajectory):
        return trajectory.container_origin(), trajectory.container_rotation()
    assert placement is not None
    direction = np.append(trajectory.direction, 0.0)
    if not np.allclose(direction, placement.direction, atol=1e-9):
        raise InputError(
            f"The plan's direction {trajectory.direction.tolist()} differs from the task line's "
            f"{placement.direction[:2].tolist()}."
        )
    positions = placement.start + trajectory.container_origin()
    return positions, trajectory.container_rotation() @ placement.rotation


# The planner rounds its sample period so that the move's end is a sample (duration/round(duration
# · rate)); a physics rate within this fraction of a whole multiple is taken as that multiple.
RATE_TOLERANCE = 0.01


def steps_per_sample(sample_period: float, physics_rate: float) -> int:
    """Physics steps per control sample; InputError unless the control period is a whole multiple.

    The physics step is then sample_period / steps exactly (the requested rate up to RATE_TOLERANCE).
    """
    if not (math.isfinite(physics_rate) and physics_rate > 0):
        raise InputError(f"--physics-rate must be a positive rate in Hz, got {physics_rate!r}")
    ratio = sample_period * physics_rate
    steps = round(ratio)
    if steps < 1 or abs(ratio - steps) > RATE_TOLERANCE * steps:
        raise InputError(
            f"--physics-rate {physics_rate:g} Hz is not a whole multiple of the plan's sample rate "
            f"{1 / sample_period:g} Hz."
        )
    return steps


def check_joint_speeds(joints: JointTrajectory, robot: RobotDescription) -> float:
    """The peak joint speed as a fraction of the robot's limit; InputError naming joint and time beyond 1."""
    ratio = np.abs(joints.qd) / robot.max_speed
    k, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    if ratio[k, joint] > 1.0:
        raise InputError(
            f"The plan needs {robot.joints[joint]} at {abs(joints.qd[k, joint]):.3f} rad/s at "
            f"t = {joints.t[k]:.3f} s, {ratio[k, joint]:.2f} times the {robot.label}'s speed limit."
        )
    return float(ratio[k, joint])


def run_episode(
    model: PendulumModel,
    plan: Plan | SpatialPlan,
    inner_profile: npt.ArrayLike,
    *,
    placement: TaskPlacement | None = None,
    options: EpisodeOptions | None = None,
    robot: RobotDescription | None = None,
    joints: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> EpisodeResult:
    """Run ``plan`` on ``robot`` (default: the default robot) in MuJoCo with the glass of
    ``inner_profile`` and measure it (module docstring).

    ``placement`` is the task line in that robot's base frame (default: :func:`plan_placement`); the
    plan's samples are the IK/control samples, its tray mass, distance and method go into the record.
    ``joints`` (t, q, qd at the plan's samples) replaces the IK: the episode of a given joint
    trajectory (an exported file read back).
    """
    options = options or EpisodeOptions()
    integrator = options.integrator_of(plan)
    trajectory = plan.trajectory
    swing_on = options.simulated_hold is not None and options.simulated_hold < trajectory.hold
    if swing_on:
        if isinstance(trajectory, SpatialTrajectory):
            raise ValueError("simulated_hold shortens a line plan's episode, not a task's")
        trajectory = trajectory.with_hold(options.simulated_hold)
    placement = placement or plan_placement(plan, robot)
    wall_start = time.perf_counter()
    damping = None if options.damping_ratios is None else np.asarray(options.damping_ratios)
    dt = float(trajectory.t[1] - trajectory.t[0])
    substeps = steps_per_sample(dt, options.physics_rate)
    steps = (trajectory.t.size - 1) * substeps
    check_memory(
        f"An episode of {trajectory.t[-1]:g} s at {substeps / dt:g} Hz ({steps:.3g} physics steps)",
        steps * BYTES_PER_PHYSICS_STEP,
    )
    setup = EpisodeSetup.build(model, inner_profile, substeps / dt, options.glass, damping, robot)
    scene = setup.scene

    build_seconds = time.perf_counter() - wall_start
    ik_start = time.perf_counter()
    positions, rotations, joints, speed_ratio = setup.track(trajectory, placement, joints)
    ik_seconds = time.perf_counter() - ik_start

    feedforward_start = time.perf_counter()
    if options.torque_feedforward:
        torques = payload_feedforward(scene, joints, trajectory)
    else:
        torques = np.zeros_like(joints.q)
    feedforward_seconds = time.perf_counter() - feedforward_start

    physics_start = time.perf_counter()
    settle(scene, joints.q[0], torques[0])
    traces, bodies, torque_ratio = simulate(
        scene,
        joints,
        torques,
        positions,
        rotations,
        substeps,
        np.array([1.0, 0.0, 0.0]) if placement is None else placement.direction,
        options.pose_rate,
        integrator,
    )
    physics_seconds = time.perf_counter() - physics_start

    metrics_start = time.perf_counter()
    figures = run_figures(
        traces,
        reference_errors=reference_errors(
            setup.ik_model, traces.joint_commands, traces.target_position, traces.target_rotation
        )
        if options.checks
        else None,
        joint_speed_ratio=speed_ratio,
        torque_ratio=torque_ratio,
        physics_rate=substeps / dt,
        physics_seconds=physics_seconds,
        wall_seconds=time.perf_counter() - wall_start,
    )
    if isinstance(plan, SpatialPlan):
        metrics = task_record(
            model,
            traces,
            summary=plan.summary,
            tray_mass=plan.tray_mass,
            figures=figures,
            damping_ratios=damping,
        )
    else:
        metrics = episode_record(
            model,
            traces,
            move_duration=trajectory.duration,
            distance=plan.distance,
            tray_mass=plan.tray_mass,
            method=plan.method,
            figures=figures,
            damping_ratios=damping,
            swing_on=swing_on,
            embedding=options.checks,
        )
    metrics_seconds = time.perf_counter() - metrics_start
    timings = {
        "build": build_seconds,
        "ik": ik_seconds,
        "feedforward": feedforward_seconds,
        "physics": physics_seconds,
        "metrics": metrics_seconds,
    }
    return EpisodeResult(metrics, traces, joints, scene, bodies, timings)


def reference_errors(
    ik_model: mujoco.MjModel,
    joint_commands: np.ndarray,
    target_positions: np.ndarray,
    target_rotations: np.ndarray,
) -> tuple[float, float]:
    """Largest position [m] and orientation [rad] error of the servo reference's tool pose against the
    target, over every physics step (rows of the arguments).

    The spline IK's bound (:class:`~sloshtray.sim.robot.spline_ik.SplineBound`) holds at the control
    samples. Between them the servo reference is linear in the joints and the target linear in the
    pose (``EpisodeTraces.target_*``): two chords of one path, O(h²) apart for the control period h
    (to leading order s(h − s)/2 · J̇q̇ at s into the period: the joint chord's sag J q̈ against the
    pose chord's p̈ = J q̈ + J̇q̇). The reference's tool pose (forward kinematics of the IK model, all
    steps at once) is measured against the target at every physics step.
    """
    positions, rotations = tool_poses(ik_model, joint_commands)
    position = np.linalg.norm(positions - target_positions, axis=1).max()
    return float(position), float(rotation_angles(target_rotations, rotations).max())
