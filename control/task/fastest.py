"""The shortest duration of a task within the limits (``plan --task ... --fastest``).

The same search as the straight line (:func:`~sloshtray.control.planner.shortest_duration`): peak
tilt and container acceleration, the task's deviation tolerance (a plan beyond it is refused), and a
further check (the robot's: IK along the whole 3-D path, joint speeds and torques); the limit that
bounds the duration is named as for the straight line. The bisection plans with the constant-g tray
design (its tilt, acceleration and path differ from the time-varying design's by O(f_z'/g − 1), and
it costs a fifth); the duration found is then planned with the time-varying design and lengthened,
by doubling steps of the tolerance and a bisection (the planner's
:func:`~sloshtray.control.planner.first_ok_duration` and
:func:`~sloshtray.control.planner.bisect_duration`), until that plan meets the limits too; the
limits are then read off the search's own plan of that duration.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sloshtray.control.plan_limits import LimitUse
from sloshtray.control.planner import bisect_duration, first_ok_duration, shortest_duration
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
    last_ok: dict[float, SpatialPlan] = {}  # the time-varying design's last plan within the limits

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
        within = (
            s["max_pitch"] <= max_pitch
            and s["max_acceleration"] <= max_acceleration
            and (check is None or bool(check(plan)))
        )
        if within and varying_g:
            last_ok.clear()
            last_ok[duration] = plan
        return within

    what = f"the task {task.name!r}"
    duration = shortest_duration(lambda d: ok(d, False), tolerance, what)
    low, duration = first_ok_duration(lambda d: ok(d, True), duration, tolerance, what)
    if low is not None:
        duration = bisect_duration(lambda d: ok(d, True), low, duration, tolerance)
    plan = last_ok[duration]  # the search's last plan within the limits is the shortest's
    s = plan.summary
    uses = [
        LimitUse("pitch", s["max_pitch"], max_pitch, "rad"),
        LimitUse("acceleration", s["max_acceleration"], max_acceleration, "m/s^2"),
        LimitUse("deviation", s["max_deviation_mm"], s["tolerance_mm"], "mm"),
    ]
    if limit_uses is not None:
        uses += limit_uses(plan)
    return duration, max(uses, key=lambda use: use.ratio)
