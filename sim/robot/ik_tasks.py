"""The mink tasks and limits of the IK: the tool pose task, a redundant arm's posture task, and the
speed limit that bounds a whole sample (all its iterations) rather than one solve step."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import numpy.typing as npt

from sloshtray.sim.robot.ik_model import TOOL_SITE, joint_names

SOLVER = "daqp"
# Cost of the posture task of a redundant arm, against 1 for the tool pose: it only acts in the null space
# in practice (the tool errors it causes stay far below the tracking tolerances).
POSTURE_COST = 1e-3


class SampleVelocityLimit(mink.VelocityLimit):
    """mink ``VelocityLimit`` that bounds the displacement from an anchor, not one solve step.

    Set ``anchor`` to the previous sample's joints; every IK iteration of the sample then keeps
    |q + Δq − anchor| ≤ v_max·dt, so the sample as a whole respects the speed limit.
    """

    def __init__(self, model: mujoco.MjModel, max_speed: npt.ArrayLike) -> None:
        super().__init__(
            model, dict(zip(joint_names(model), np.asarray(max_speed, float), strict=True))
        )
        self.anchor = np.zeros(model.nq)

    def compute_qp_inequalities(
        self, configuration: mink.Configuration, dt: float
    ) -> mink.Constraint:
        """G Δq ≤ h with the bounds of the step window [anchor − v_max dt, anchor + v_max dt]."""
        assert self.projection_matrix is not None
        offset = (configuration.q - self.anchor)[self.indices]
        window = dt * self.limit
        return mink.Constraint(
            G=np.vstack([self.projection_matrix, -self.projection_matrix]),
            h=np.hstack([window - offset, window + offset]),
        )


def tool_task(position: np.ndarray, rotation: np.ndarray) -> mink.FrameTask:
    """mink's pose task of the tool site at a target (world position [m], tool-to-world rotation)."""
    task = mink.FrameTask(
        TOOL_SITE, "site", position_cost=1.0, orientation_cost=1.0, lm_damping=1.0
    )
    task.set_target(se3(position, rotation))
    return task


def tool_tasks(
    ik_model: mujoco.MjModel, position: np.ndarray, rotation: np.ndarray, posture: np.ndarray
) -> list[mink.Task]:
    """The tool pose task (first), and for a redundant arm a posture task holding ``posture`` (the
    start configuration: a target elsewhere would drive the self-motion at the speed limits)."""
    task = tool_task(position, rotation)
    if ik_model.nv <= 6:
        return [task]
    hold = mink.PostureTask(ik_model, cost=POSTURE_COST)
    hold.set_target(posture)
    return [task, hold]


def se3(position: np.ndarray, rotation: np.ndarray) -> mink.SE3:
    """The pose (position [m], rotation matrix) as mink's SE3."""
    return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), position)
