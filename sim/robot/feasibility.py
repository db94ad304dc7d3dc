"""Can the robot carry the glass along a plan? Its joint speed and torque limits, for ``plan --fastest``.

:class:`RobotFeasibility` builds once what an episode builds (the IK model and the composed scene of
arm, glass and liquid) and judges each plan the way :func:`~sloshtray.sim.episode.run.run_episode` would
run it, on the default task line:

- speeds: the container poses are tracked by mink IK (:func:`track_with_spline`; its full-rate
  fallback refuses an unreachable target, naming the time) and the joint speeds are checked against
  the robot's limits (:func:`check_joint_speeds`, naming the joint and the time);
- torques: the joint torques of that joint trajectory by inverse dynamics of the composed scene, the
  pendulums on the plan's predicted angles (:func:`inverse_dynamics`): the whole torque each joint
  delivers, link weights and payload included, against the robot's torque limits (UR3E.md: at short
  durations the UR3e's wrist torques approach their 9 N m).

Called with a plan it answers True or False (for ``fastest_duration(feasible=...)``) and keeps the
sentence of the last refusal in ``reason``; :meth:`RobotFeasibility.limit_uses` tells how much of each
limit a feasible plan uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.control.plan_limits import LimitUse
from sloshtray.control.planner import Plan
from sloshtray.control.task.spatial_plan import SpatialPlan
from sloshtray.defaults import SAMPLE_RATE
from sloshtray.errors import InputError
from sloshtray.identification.model_source import container_of, require_axisymmetric
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.episode.feedforward import inverse_dynamics
from sloshtray.sim.episode.glass_part import GlassOptions
from sloshtray.sim.episode.run import EpisodeSetup, plan_placement
from sloshtray.sim.robot.description import RobotDescription
from sloshtray.sim.robot.joint_trajectory import JointTrajectory
from sloshtray.sim.robot.workspace import TaskPlacement

# The episode's control rate (``sloshtray episode --sample-rate``): plans are judged sampled at it.
CONTROL_RATE = SAMPLE_RATE  # [Hz]


@dataclass(frozen=True)
class RobotLoad:
    """What a plan asks of the robot: the IK joint trajectory and its peak joint torques."""

    joints: JointTrajectory
    torques: np.ndarray  # (T, n) [N m] whole joint torques along the samples
    speed_limits: np.ndarray  # (n,) [rad/s]
    torque_limits: np.ndarray  # (n,) [N m]


class RobotFeasibility:
    """``feasible(plan) -> bool`` for the robot carrying ``model``'s glass on a task line (a plan of
    the straight line), or along a task's own world poses (``placement`` None, a task's plan)."""

    def __init__(
        self,
        model: PendulumModel,
        inner_profile: npt.ArrayLike,
        placement: TaskPlacement | None = None,
        glass: GlassOptions | None = None,
        control_rate: float = CONTROL_RATE,
        robot: RobotDescription | None = None,
    ) -> None:
        self.setup = EpisodeSetup.build(model, inner_profile, 2 * control_rate, glass, robot=robot)
        self.scene = self.setup.scene
        self.robot = self.scene.robot
        self.placement = placement
        self.sample_rate = control_rate  # [Hz] plans are judged sampled at this rate
        self.reason: str | None = None  # the sentence of the last refusal

    @classmethod
    def for_model(
        cls,
        spec: str,
        model: PendulumModel,
        robot: RobotDescription | None = None,
        control_rate: float = CONTROL_RATE,
    ) -> RobotFeasibility:
        """The check with the glass ``model`` was identified from (MODEL ``spec``: a container, or
        a model JSON naming one; axisymmetric only) on ``robot`` (default: the UR3e), plans judged
        sampled at ``control_rate`` [Hz]."""
        container = container_of(
            model, spec, "--fastest needs for the robot's limits (or pass --no-robot-limits)"
        )
        require_axisymmetric(container, "The robot limits (else pass --no-robot-limits) need")
        return cls(model, container.rim_profile(), control_rate=control_rate, robot=robot)

    def load(self, plan: Plan | SpatialPlan) -> RobotLoad:
        """IK and inverse dynamics of the plan; InputError naming joint and time beyond a limit."""
        trajectory = plan.trajectory
        placement = self.placement or plan_placement(plan, self.robot)
        _, _, joints, _ = self.setup.track(trajectory, placement)
        robot = self.robot
        torques, _ = inverse_dynamics(self.scene, joints, trajectory)
        ratio = np.abs(torques) / robot.max_torque
        k, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        if ratio[k, joint] > 1.0:
            raise InputError(
                f"The plan needs {abs(torques[k, joint]):.2f} N m at {robot.joints[joint]} at "
                f"t = {joints.t[k]:.3f} s, {ratio[k, joint]:.2f} times the {robot.label}'s torque "
                f"limit ({robot.max_torque[joint]:g} N m)."
            )
        return RobotLoad(joints, torques, robot.max_speed, robot.max_torque)

    def __call__(self, plan: Plan | SpatialPlan) -> bool:
        """True when the robot can follow the plan within its limits; else False and ``reason``."""
        try:
            self.load(plan)
        except InputError as exc:
            self.reason = str(exc)
            return False
        return True

    def limit_uses(self, plan: Plan | SpatialPlan) -> list[LimitUse]:
        """The peak speed and the peak torque of every joint against its limit (plan within limits)."""
        load = self.load(plan)
        speeds = np.abs(load.joints.qd).max(axis=0)
        torques = np.abs(load.torques).max(axis=0)
        uses = [
            LimitUse(f"speed of {name}", float(v), float(limit), "rad/s")
            for name, v, limit in zip(self.robot.joints, speeds, load.speed_limits, strict=True)
        ]
        uses += [
            LimitUse(f"torque of {name}", float(v), float(limit), "N m")
            for name, v, limit in zip(self.robot.joints, torques, load.torque_limits, strict=True)
        ]
        return uses
