"""The limits a plan is judged by, and the shortest plan within them (``plan --fastest``).

:class:`LimitUse` is how much of one limit a plan uses; :func:`slosh_uses` are the linear check's
limits (the peak pendulum angle, within the linear model's range, and the residual wall elevation:
a plan beyond them is not slosh-free); :class:`PlanCheck` is a further limit (the robot's, in
``sim``); :func:`fastest_plan` bisects on the duration and names the limit that bounds it (the one
the fastest plan uses most of).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from sloshtray.control.planner import Plan, fastest_duration, plan_maneuver
from sloshtray.control.slosh_measures import residual_window
from sloshtray.defaults import MAX_RESIDUAL
from sloshtray.identification.pendulum_model import PendulumModel


@dataclass(frozen=True)
class LimitUse:
    """How much of one limit a plan uses: its peak ``value`` against ``limit`` [``unit``]."""

    name: str
    value: float
    limit: float
    unit: str
    refusal: str | None = None  # why the next shorter duration tried was refused, when not a limit

    @property
    def ratio(self) -> float:
        """value / limit."""
        return self.value / self.limit

    def describe(self) -> str:
        """E.g. 'speed of shoulder_pan_joint 3.139 rad/s (0.999 of its limit 3.142)'; with a
        refusal, that sentence first (the limit is then the one used most, not a binding one)."""
        use = f"{self.name} {self.value:.4g} {self.unit} ({self.ratio:.3f} of its limit {self.limit:.4g})"
        if self.refusal is None:
            return use
        return f"the refusal of a shorter duration: {self.refusal} (most used: {use})"


def slosh_uses(
    peak_rad: Sequence[float],
    residual_elevation_mm: float | None,
    max_angle: float,
    max_residual: float,
) -> list[LimitUse]:
    """The linear check's limits: the peak pendulum angle [rad] against ``max_angle`` (the small
    angles of the linear model (8c)) and the residual wall elevation [mm] against ``max_residual``
    (none without an elevation output)."""
    uses = [LimitUse("pendulum angle", float(max(peak_rad)), max_angle, "rad")]
    if residual_elevation_mm is not None:
        uses.append(LimitUse("residual elevation", residual_elevation_mm, max_residual, "mm"))
    return uses


def warn_beyond_linear(peak_rad: Sequence[float], max_angle: float) -> None:
    """One warning when a pendulum's peak angle [rad] is beyond ``max_angle``: outside the linear
    model (8c), whose figures then do not hold (a plan of a duration the user asked for)."""
    mode = max(range(len(peak_rad)), key=lambda i: peak_rad[i])
    if peak_rad[mode] > max_angle:
        warnings.warn(
            f"pendulum {mode + 1} swings to {peak_rad[mode]:.3g} rad, beyond the linear model's "
            f"range (--max-pitch {max_angle:g} rad): its slosh figures do not hold; "
            "choose a longer duration.",
            stacklevel=2,
        )


def within(uses: Sequence[LimitUse]) -> bool:
    """Every limit met."""
    return all(use.value <= use.limit for use in uses)


class PlanCheck(Protocol):
    """A further limit for the fastest plan (the robot's, in ``sim``): feasible(plan) and its use."""

    sample_rate: float  # [Hz] the plans it judges are sampled at this rate

    def __call__(self, plan: Plan) -> bool: ...

    def limit_uses(self, plan: Plan) -> list[LimitUse]: ...


def fastest_plan(
    model: PendulumModel,
    method: str,
    *,
    distance: float,
    max_pitch: float,
    max_acceleration: float,
    sample_rate: float,
    check: PlanCheck | None = None,
    max_residual: float = MAX_RESIDUAL,
    **options: Any,
) -> tuple[float, LimitUse]:
    """The shortest duration [s] of ``method`` within ``max_pitch`` [rad] (also the peak pendulum
    angle's), ``max_acceleration`` [m/s^2], ``max_residual`` [mm] (the residual wall elevation)
    and ``check``, and the limit that bounds it; ``options`` are the other plan options."""
    rate = sample_rate if check is None else check.sample_rate

    def slosh(plan: Plan) -> list[LimitUse]:
        s = plan.summary
        return slosh_uses(s.peak_rad, s.residual_elevation_mm, max_pitch, max_residual)

    def feasible(plan: Plan) -> bool:
        return within(slosh(plan)) and (check is None or check(plan))

    duration = fastest_duration(
        model,
        distance,
        method=method,
        max_pitch=max_pitch,
        max_acceleration=max_acceleration,
        feasible=feasible,
        sample_rate=rate,
        hold=residual_window(model),
        **options,
    )
    fastest = plan_maneuver(
        model,
        method=method,
        distance=distance,
        duration=duration,
        sample_rate=rate,
        hold=residual_window(model),
        **options,
    )
    s = fastest.summary
    uses = [
        LimitUse("pitch", s.max_pitch, max_pitch, "rad"),
        LimitUse("acceleration", s.max_acceleration, max_acceleration, "m/s^2"),
        *slosh(fastest),
    ]
    if check is not None:
        uses += check.limit_uses(fastest)
    return duration, max(uses, key=lambda use: use.ratio)
