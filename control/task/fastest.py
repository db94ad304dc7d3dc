"""The shortest duration of a task within the limits (``plan --task ... --fastest``).

The same bisection as the straight line (:func:`~sloshtray.control.planner.shortest_duration`): peak
tilt and container acceleration, the task's deviation tolerance (a plan beyond it is refused), and a
further check (the robot's: IK along the whole 3-D path, joint speeds and torques); the limit that
bounds the duration is named as for the straight line. The bisection plans with the constant-g tray
design (its tilt, acceleration and path differ from the time-varying design's by O(f_z'/g − 1), and
it costs a fifth); the duration found is then planned with the time-varying design and lengthened,
by doubling steps of the tolerance and a bisection, until that plan meets the limits too.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sloshtray.control.plan_limits import LimitUse
from sloshtray.control.planner import shortest_duration
from sloshtray.control.task.spatial_plan import SpatialPlan, plan_task
from sloshtray.control.task.task import Task
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel


def fastest_task(
    model: PendulumModel,
    task: Task,
    *,
    method: str,
    max_pitch: float,
    max_acceleration: float,
    check: Callable[[SpatialPlan], bool] | None = None,
    limit_uses: Callable[[SpatialPlan], list[LimitUse]] | None = None,
    tolerance: float = 1e-3,
    **options: Any,
) -> tuple[float, LimitUse]:
    """The shortest duration [s] of ``task`` and the limit that bounds it (the one used most)."""

    def ok(duration: float, varying_g: bool) -> bool:
        try:
            plan = plan_task(
                model,
                task,
                method=method,
                duration=duration,
                hold=0.0,
                varying_g=varying_g,
                **options,
            )
        except InputError:  # too short for the tilt or the tolerance
            return False
        s = plan.summary
        return (
            s["max_pitch"] <= max_pitch
            and s["max_acceleration"] <= max_acceleration
            and (check is None or bool(check(plan)))
        )

    duration = shortest_duration(lambda d: ok(d, False), tolerance, f"the task {task.name!r}")
    low, step = duration, tolerance
    while not ok(duration, True):
        low, duration, step = duration, duration + step, 2 * step
        if step > duration:
            raise InputError(f"No duration meets the limits for the task {task.name!r}.")
    while duration - low > tolerance and low != duration:
        middle = 0.5 * (low + duration)
        low, duration = (low, middle) if ok(middle, True) else (middle, duration)
    plan = plan_task(model, task, method=method, duration=duration, hold=0.0, **options)
    s = plan.summary
    uses = [
        LimitUse("pitch", s["max_pitch"], max_pitch, "rad"),
        LimitUse("acceleration", s["max_acceleration"], max_acceleration, "m/s^2"),
        LimitUse("deviation", s["max_deviation_mm"], s["tolerance_mm"], "mm"),
    ]
    if limit_uses is not None:
        uses += limit_uses(plan)
    return duration, max(uses, key=lambda use: use.ratio)
