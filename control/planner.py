"""Plan a rest-to-rest move of the container by any method, and measure its slosh by the linear check.

``plan_maneuver`` returns a :class:`Plan`: the :class:`Trajectory`, the tray length, the task (tray
mass, distance, sample rate) and the :class:`PlanSummary` computed by the linear check (:func:`pendulum_response`) on the FULL model, all N pendulums, whatever
the number N' of modes the controller knows, driven by the exact container pose the robot gets (its
container-frame lateral specific force and pitch). ``fastest_duration`` bisects on the duration.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sloshtray.control.duration_search import shortest_duration
from sloshtray.control.large_pitch import compensated_origin, lateral_specific_force
from sloshtray.control.maneuvers import Design, Motion, design, motion
from sloshtray.control.pendulum_response import pendulum_response
from sloshtray.control.plan_summary import PlanSummary, slosh_figures
from sloshtray.control.slosh_measures import residual_window
from sloshtray.control.trajectory import Trajectory
from sloshtray.defaults import (
    CONTROL_MODES,
    DISTANCE,
    DURATION,
    METHOD,
    PIVOT_HEIGHT,
    SAMPLE_RATE,
    TRAY_MASS,
)
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.lengths import check_length
from sloshtray.sizes import check_memory

_RESCALE_ITERATIONS = 20  # secant steps on the distance (3 at 0.2 rad pitch, 9 at 0.7 rad)
_MAX_PITCH = 1.0  # [rad] beyond which the compensated pose is not sought (cos φ → 0)


class TimedPlan:
    """What every plan of a ``trajectory`` tells the same way: its method and its duration."""

    @property
    def method(self) -> str:
        """The planning method (see maneuvers.METHODS)."""
        return self.trajectory.method

    @property
    def duration(self) -> float:
        """Duration of the move [s] (the hold after it not included)."""
        return self.trajectory.duration


@dataclass(frozen=True)
class Plan(TimedPlan):
    """A planned move: everything an episode, a validation or a plot needs.

    ``trajectory`` (the samples), ``tray_length`` L_T [m] (None without a tuned/untuned tray),
    ``summary`` (the linear check's figures, ``summary.to_record()`` is the JSON of ``plan --json``),
    the ``design`` it came from, and the task: ``tray_mass`` m_T [kg], ``sample_rate`` [Hz].
    """

    trajectory: Trajectory
    tray_length: float | None
    summary: PlanSummary
    design: Design
    tray_mass: float
    sample_rate: float

    @property
    def distance(self) -> float:
        """Length of the move of the container origin [m]."""
        return self.summary.distance

    @property
    def direction(self) -> np.ndarray:
        """Unit horizontal direction (2,) of the move."""
        return self.trajectory.direction

    def to_record(self) -> dict:
        """The JSON record of ``sloshtray plan --json``."""
        return self.summary.to_record()

    def plot(self, path: str, model: PendulumModel, compare: Sequence[Plan] = ()) -> None:
        """The figure of ``sloshtray plan --plot``; with ``compare``, all plans side by side."""
        from sloshtray.control.plan_plot import plot_comparison, plot_plan

        if compare:
            plot_comparison(model, [self, *compare], path)
        else:
            plot_plan(model, self, path)


BYTES_PER_SAMPLE = 400
"""Memory of one plan sample at peak: the trajectory's columns, the linear check's states and
their temporaries (tracemalloc: 370 B per sample for a three-pendulum cylinder model)."""


def _positive(name: str, value: float, unit: str) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
        raise InputError(f"The {name} must be a positive number, not {value!r} {unit}.")
    return float(value)


SAMPLES_PER_PERIOD = (
    20  # of the model's highest pendulum: fewer and the sampled measures miss the move
)


def check_sample_rate(model: PendulumModel, sample_rate: float) -> None:
    """The sample rate must resolve the fastest pendulum, or every sampled measure is wrong."""
    _positive("sample rate", sample_rate, "Hz")
    needed = SAMPLES_PER_PERIOD * float(model.natural_frequencies.max()) / (2 * math.pi)
    if sample_rate < needed:
        raise InputError(
            f"The sample rate {sample_rate:g} Hz is too low for this model: its fastest pendulum "
            f"needs at least {needed:.4g} Hz ({SAMPLES_PER_PERIOD} samples a period)."
        )


def _unit_direction(direction: npt.ArrayLike) -> np.ndarray:
    d = np.asarray(direction, dtype=float).reshape(-1)
    if d.size != 2 or not np.all(np.isfinite(d)) or np.linalg.norm(d) == 0:
        raise InputError(
            f"The direction must be a non-zero horizontal 2-vector, not {direction!r}."
        )
    return d / np.linalg.norm(d)


def linear_check(
    model: PendulumModel,
    t: np.ndarray,
    end: int,
    force: np.ndarray,
    force_rate: np.ndarray,
    pitch: np.ndarray,
    damping_ratios: npt.ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """All N pendulums under the container-frame lateral specific force f_x' and the pitch (4, T).

    (8c) is driven by f_x' and φ̈, handed to pendulum_response with their rates (Hermite hold).
    The check is split at the end of the move (the jerk jumps there); after it
    the container rests and the pendulums swing freely from their end state. ``damping_ratios`` ζ_i
    (N,), default zero.
    """
    move = slice(0, end + 1)
    angles, rates = pendulum_response(
        model,
        t[move],
        force[move],
        pitch[2, move],
        damping_ratios,
        input_rates=(force_rate[move], pitch[3, move]),
    )
    if t.size > end + 1:
        rest = np.zeros(t.size - end)
        after = pendulum_response(
            model,
            t[end:],
            rest,
            rest,
            damping_ratios,
            initial=np.column_stack([angles[-1], rates[-1]]),
            input_rates=(rest, rest),  # the move's (cached) Hermite steps
        )
        angles = np.vstack([angles, after[0][1:]])
        rates = np.vstack([rates, after[1][1:]])
    return angles, rates


def sample_times(duration: float, sample_rate: float, hold: float) -> tuple[np.ndarray, int]:
    """The plan's time grid [s] and the index of the end of the move.

    The grid step is adjusted (by < 1/(2 duration sample_rate), relative) so that the end of the
    move is a sample: the jerk jumps there, and the linear check is split at it. A grid beyond the
    memory limit is refused first (every plan, the line's and a task's, is sampled here).
    """
    samples = (duration + hold) * sample_rate
    check_memory(
        f"A plan of {duration:g} s and a {hold:g} s hold at {sample_rate:g} Hz ({samples:.3g} samples)",
        samples * BYTES_PER_SAMPLE,
    )
    step = duration / max(1, round(duration * sample_rate))
    end = round(duration / step)
    t = np.arange(end + round(hold / step) + 1) * step
    t[end] = duration  # exactly, so that the polynomial sees τ = 1 at the end sample
    return t, end


def _compensated_path(
    model: PendulumModel,
    plan_design: Design,
    t: np.ndarray,
    end: int,
    distance: float,
    duration: float,
) -> tuple[Motion, np.ndarray]:
    """The tray plan and the container's horizontal path (large_pitch), ending at ``distance``.

    The flat algebra is linear in the distance, the container's end point x_O(T) = d + O(d³) is not:
    secant steps on the flat output's distance d until x_O(T) = ``distance`` (to 1e-12, relative).
    """
    unit = motion(model, plan_design, t, 1.0, duration)

    def path(scale: float) -> tuple[Motion, np.ndarray]:
        move = Motion(scale * unit.pivot, scale * unit.pitch)
        lp = plan_design.pivot_height
        return move, compensated_origin(t, move.pivot, move.pitch, lp, model.g, end)

    previous, pivot_distance = None, distance
    move, origin = path(pivot_distance)
    for _ in range(_RESCALE_ITERATIONS):
        miss = distance - origin[0, end]
        if abs(miss) <= 1e-12 * distance:
            return move, origin
        if previous is None:  # x_O(T) ≈ d + c d³: slope 1 + 3 c d²
            slope = 1.0 + 3.0 * (origin[0, end] - pivot_distance) / pivot_distance
        else:
            slope = (origin[0, end] - previous[1]) / (pivot_distance - previous[0])
        previous = (pivot_distance, origin[0, end])
        pivot_distance += miss / slope
        move, origin = path(pivot_distance)
        if np.abs(move.pitch[0]).max() >= _MAX_PITCH:
            break
    raise InputError(
        f"The duration {duration:g} s is too short for a {distance:g} m move on the virtual tray: "
        f"it would pitch the container by {np.abs(move.pitch[0]).max():.2f} rad or more, beyond "
        "the small-angle design; choose a longer duration."
    )


def _plan_from_design(
    model: PendulumModel,
    plan_design: Design,
    distance: float,
    duration: float,
    direction: np.ndarray,
    sample_rate: float,
    hold: float,
    tray_mass: float,
) -> Plan:
    t, end = sample_times(duration, sample_rate, hold)
    pivot_height = plan_design.pivot_height
    if pivot_height == 0:  # no tray: the container origin is the planned point itself
        move = motion(model, plan_design, t, distance, duration)
        origin = move.pivot
    else:
        move, origin = _compensated_path(model, plan_design, t, end, distance, duration)
    force, force_rate = lateral_specific_force(origin, move.pitch, pivot_height, model.g)
    angles, rates = linear_check(model, t, end, force, force_rate, move.pitch)
    trajectory = Trajectory(
        t=t,
        x_P=move.pivot[0],
        xd_P=move.pivot[1],
        xdd_P=move.pivot[2],
        xddd_P=move.pivot[3],
        phi=move.pitch[0],
        phid=move.pitch[1],
        phidd=move.pitch[2],
        phiddd=move.pitch[3],
        x_O=origin[0],
        xd_O=origin[1],
        xdd_O=origin[2],
        xddd_O=origin[3],
        angles=angles,
        angle_rates=rates,
        pivot_height=pivot_height,
        direction=direction,
        duration=duration,
        hold=hold,
        method=plan_design.method,
    )
    acceleration = np.linalg.norm(trajectory.container_origin_acceleration(), axis=1)
    tuning, flat = plan_design.tuning, plan_design.flat
    summary = PlanSummary(
        method=plan_design.method,
        tray_length=plan_design.tray_length,
        duration=duration,
        distance=distance,
        pivot_distance=float(trajectory.x_P[-1]),
        max_pitch=float(np.abs(trajectory.phi).max()),
        max_acceleration=float(acceleration.max()),
        **slosh_figures(model, trajectory),
        control_modes=(plan_design.zero_derivatives - 2) // 2,
        pivot_height=pivot_height,
        tray_length_roots=None if tuning is None else tuple(tuning.roots),
        hautus_residual=None if tuning is None else tuning.hautus_residual,
        hautus_margin=None if tuning is None else tuning.hautus_margin,
        flat_output_coefficients=None if flat is None else flat.position_coefficients.copy(),
    )
    return Plan(trajectory, plan_design.tray_length, summary, plan_design, tray_mass, sample_rate)


def plan_maneuver(
    model: PendulumModel,
    *,
    method: str = METHOD,
    distance: float = DISTANCE,
    duration: float = DURATION,
    tray_mass: float = TRAY_MASS,
    pivot_height: float = PIVOT_HEIGHT,
    control_modes: int = CONTROL_MODES,
    direction: npt.ArrayLike = (1.0, 0.0),
    sample_rate: float = SAMPLE_RATE,
    hold: float | None = None,
    plan_design: Design | None = None,
) -> Plan:
    """Plan a rest-to-rest move of ``distance`` [m] in ``duration`` [s] by ``method`` (see maneuvers).

    ``tray_mass`` m_T [kg] and ``pivot_height`` L_P [m] define the virtual tray; ``control_modes`` N'
    is the number of pendulums the controller knows (and sets the polynomial order 4N' + 5 for every
    method); ``sample_rate`` [Hz] of the samples (the episode's control rate); ``hold`` [s] of
    rest appended after the move, default the residual window (three first-mode periods).
    ``plan_design``: :func:`design` of this model, method, tray and modes made before (a sweep
    reuses it across durations), default made here.
    """
    _positive("distance", distance, "m")
    check_length("The distance", distance)  # 1e308 m overflowed into 'a pitch of nan rad'
    _positive("duration", duration, "s")
    check_sample_rate(model, sample_rate)
    hold = residual_window(model) if hold is None else hold
    if not math.isfinite(hold) or hold < 0:
        raise InputError(f"The hold time must be zero or positive, not {hold!r} s.")
    if plan_design is None:
        plan_design = design(model, method, tray_mass, pivot_height, control_modes)
    unit = _unit_direction(direction)
    return _plan_from_design(
        model, plan_design, distance, duration, unit, sample_rate, hold, tray_mass
    )


def fastest_duration(
    model: PendulumModel,
    distance: float,
    *,
    method: str = METHOD,
    max_pitch: float | None = None,
    max_acceleration: float | None = None,
    feasible: Callable[[Plan], bool] | None = None,
    tolerance: float = 1e-3,
    tray_mass: float = TRAY_MASS,
    pivot_height: float = PIVOT_HEIGHT,
    control_modes: int = CONTROL_MODES,
    direction: npt.ArrayLike = (1.0, 0.0),
    sample_rate: float = SAMPLE_RATE,
    hold: float = 0.0,
) -> float:
    """The shortest duration [s] (within ``tolerance``) whose plan respects the limits, by bisection.

    Limits: peak pitch |φ| ≤ ``max_pitch`` [rad], peak container-origin acceleration ≤
    ``max_acceleration`` [m/s^2], and ``feasible(plan)`` (e.g. the robot's joint limits, the
    residual slosh: the plans are held ``hold`` [s] after the move).
    """
    if max_pitch is None and max_acceleration is None and feasible is None:
        raise InputError(
            "The fastest duration needs a limit: max_pitch, max_acceleration or feasible."
        )
    _positive("distance", distance, "m")
    _positive("tolerance", tolerance, "s")
    check_sample_rate(model, sample_rate)
    for name, value in (("max_pitch", max_pitch), ("max_acceleration", max_acceleration)):
        if value is not None:
            _positive(name, value, "rad" if name == "max_pitch" else "m/s^2")
    plan_design = design(model, method, tray_mass, pivot_height, control_modes)
    unit = _unit_direction(direction)

    def ok(duration: float) -> bool:
        try:
            plan = _plan_from_design(
                model, plan_design, distance, duration, unit, sample_rate, hold, tray_mass
            )
        except InputError:  # e.g. shorter than the ZV/ZVD shaper
            return False
        s = plan.summary
        return (
            (max_pitch is None or s.max_pitch <= max_pitch)
            and (max_acceleration is None or s.max_acceleration <= max_acceleration)
            and (feasible is None or bool(feasible(plan)))
        )

    return shortest_duration(ok, tolerance, f"a {distance:g} m move")
