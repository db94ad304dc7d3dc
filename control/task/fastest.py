"""The shortest duration of a task within the limits (``plan --task ... --fastest``).

The same search as the straight line (:func:`~sloshtray.control.duration_search.shortest_duration`): peak
tilt and container acceleration, the linear check's peak pendulum angle and residual wall elevation
(:func:`~sloshtray.control.plan_limits.slosh_uses`: slosh-free and within the linear model), the
task's deviation tolerance (a plan beyond it is refused), and a further check (the robot's: IK
along the whole 3-D path, joint speeds and torques). The bisection plans with the constant-g tray
design (its tilt, acceleration and path differ from the time-varying design's by O(f_z'/g − 1), and
it costs a fifth); the duration found is then planned with the time-varying design and lengthened,
by doubling steps of the tolerance and a bisection
(:func:`~sloshtray.control.duration_search.first_ok_duration`,
:func:`~sloshtray.control.duration_search.bisect_duration`), until that plan meets the limits too, or, when
it meets them already, shortened the same way while it does (the time-varying design leaves less
residual slosh than the constant-g one); the limits are then read off the search's own plan of that
duration. The bound named is the limit the
plan uses most, or, when the next shorter duration tried was refused (its plan did not converge,
say) rather than beyond a limit, that refusal.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

from sloshtray.control.duration_search import bisect_duration, first_ok_duration, shortest_duration
from sloshtray.control.plan_limits import LimitUse, slosh_uses, within
from sloshtray.control.slosh_measures import residual_window
from sloshtray.control.task.spatial_plan import SpatialPlan, plan_task
from sloshtray.control.task.task import Task
from sloshtray.defaults import MAX_RESIDUAL
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel


def fastest_task(
    model: PendulumModel,
    task: Task,
    *,
    method: str,
    max_pitch: float,
    max_acceleration: float,
    max_residual: float = MAX_RESIDUAL,
    check: Callable[[SpatialPlan], bool] | None = None,
    limit_uses: Callable[[SpatialPlan], list[LimitUse]] | None = None,
    tolerance: float = 1e-3,
    **options: Any,
) -> tuple[float, LimitUse]:
    """The shortest duration [s] of ``task`` and the limit that bounds it (the one used most, or
    the refusal of the next shorter duration tried); ``max_pitch`` [rad] bounds the tilt and the
    peak pendulum angle, ``max_residual`` [mm] the residual wall elevation."""
    last_ok: dict[float, SpatialPlan] = {}  # the time-varying design's last plan within the limits
    refused: dict[float, str | None] = {}  # every duration tried and not ok: its refusal, if any

    def uses(plan: SpatialPlan) -> list[LimitUse]:
        s = plan.summary
        return [
            LimitUse("pitch", s["max_pitch"], max_pitch, "rad"),
            LimitUse("acceleration", s["max_acceleration"], max_acceleration, "m/s^2"),
            LimitUse("deviation", s["max_deviation_mm"], s["tolerance_mm"], "mm"),
            *slosh_uses(s["peak_rad"], s["residual_elevation_mm"], max_pitch, max_residual),
        ]

    def ok(duration: float, varying_g: bool) -> bool:
        try:
            plan = plan_task(
                model,
                task,
                method=method,
                duration=duration,
                hold=residual_window(model),
                varying_g=varying_g,
                **options,
            )
        except InputError as refusal:  # too short for the tilt or the tolerance, not converged
            refused[duration] = str(refusal)
            return False
        if not (within(uses(plan)) and (check is None or bool(check(plan)))):
            refused[duration] = None
            return False
        if varying_g:
            last_ok.clear()
            last_ok[duration] = plan
        return True

    what = f"the task {task.name!r}"
    duration = shortest_duration(lambda d: ok(d, False), tolerance, what)
    low, duration = first_ok_duration(lambda d: ok(d, True), duration, tolerance, what)
    if low is None:  # ok already: the time-varying design may allow a shorter one (less residual)
        step = -tolerance  # down by doubling steps to the first duration not ok (≤ 0 is refused)
        ok_above, low = first_ok_duration(lambda d: not ok(d, True), duration + step, step, what)
        duration = duration if ok_above is None else ok_above
    duration = bisect_duration(lambda d: ok(d, True), low, duration, tolerance)
    plan = last_ok[duration]  # the search's last plan within the limits is the shortest's
    used = uses(plan) + ([] if limit_uses is None else limit_uses(plan))
    bound = max(used, key=lambda use: use.ratio)
    shorter = [d for d in refused if d < duration]
    refusal = refused[max(shorter)] if shorter else None
    return duration, bound if refusal is None else replace(bound, refusal=refusal)
