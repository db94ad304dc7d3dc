"""The pose of a tray plan in 3-D: both axes' flat outputs to the container's exact pose, and its checks.

``tray_pose`` turns the flat outputs (y_fx, y_fy) = c_xy(s(t)) (+ a shift δ s(t) that puts the
container on the goal) into the container pose (:mod:`.spatial_plan`'s docstring: the tilt R(φ_x, φ_y),
the tray's lift, the horizontal acceleration solving Rᵀ(a_h, z̈_O + g) = (F_x, F_y, ·)); with the
design for the time-varying g (:mod:`.varying_gravity`) it iterates pose, f_z', the pivot
correction and the shift to their fixed point. Refusals: a tilt beyond the small-angle design, an
axial specific force changing by more than 90 % of g, a container leaving the path beyond the
task's tolerance.
"""

from __future__ import annotations

import math

import numpy as np

from sloshtray.control.large_pitch import hermite_integral
from sloshtray.control.maneuvers import Design, Motion, flat_motion
from sloshtray.control.task import jets
from sloshtray.control.task.path import polyline_distance
from sloshtray.control.task.task import Task
from sloshtray.control.task.varying_gravity import VaryingGravityDesign, specific_force
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel

_MAX_TILT = 1.0  # [rad]
_SHIFT_ITERATIONS = 40
_AXIAL_TOLERANCE = 1e-11  # change of f_z' between iterations, relative to g, at the fixed point
_MODAL_TOLERANCE = 1e-10  # final modal state relative to the modes' excursion, at the fixed point
_STOP_TOLERANCE = 1e-10  # end velocity still taken out by the pose, relative to path length / T
_MAX_AXIAL_CHANGE = 0.9  # |f_z'/g − 1| beyond which the linear design is not sought
UP = np.array([0.0, 0.0, 1.0])


def tilted_origin(
    t: np.ndarray,
    end: int,
    start: np.ndarray,
    motions: list[Motion],
    vertical: Motion,
    pivot_height: float,
    g: float,
    time_law_rates: np.ndarray,
    axial: np.ndarray | float,
    axial_rate: np.ndarray | float,
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """Origin (4, T, 3), tilt (4, T, 2), tilt rotation (4, T, 3, 3), pivot (4, T, 3) of a tray plan,
    and the end velocity (2,) [m/s] taken out along ṡ; ``time_law_rates`` are s(t) and its
    derivatives (≥ 3, T); ``axial`` the design's f_z' (g, or σ g of the time-varying design) and
    its rate."""
    lp = pivot_height
    tilt = np.stack([m.pitch for m in motions], axis=-1)
    pivot = np.stack([m.pivot for m in (*motions, vertical)], -1)
    pivot[0] += start
    rotation = jets.tilt_rotation(tilt[..., 0], tilt[..., 1])
    unit = np.zeros((4, t.size))
    unit[0] = 1.0
    # Vertically the container follows the map y_f -> x_P - L_P φ of the horizontal axes applied to
    # c_z(s(t)) (any smooth rest-to-rest height is allowed; this one keeps the container on a straight
    # path, to first order), plus the tray's lift L_P (1 - R_zz).
    height = vertical.pivot - lp * vertical.pitch
    z = height + lp * (unit - rotation[..., 2, 2])
    # The linear design's lateral specific force of each axis, ẍ_P − L_P φ̈ − f_z' φ, and its rate.
    force = np.stack([m.pivot[2] - lp * m.pitch[2] - axial * m.pitch[0] for m in motions], -1)
    force_rate = np.stack(
        [
            m.pivot[3] - lp * m.pitch[3] - axial * m.pitch[1] - axial_rate * m.pitch[0]
            for m in motions
        ],
        -1,
    )
    A, A_rate = (np.swapaxes(rotation[k, :, :2, :2], -1, -2) for k in (0, 1))  # A[i, j] = R[j, i]
    axial = (z[2] + g)[:, None]
    rhs = force - rotation[0, :, 2, :2] * axial
    acceleration = np.linalg.solve(A, rhs[..., None])[..., 0]
    rhs_rate = (
        force_rate
        - (A_rate @ acceleration[..., None])[..., 0]
        - rotation[1, :, 2, :2] * axial
        - rotation[0, :, 2, :2] * z[3][:, None]
    )
    jerk = np.linalg.solve(A, rhs_rate[..., None])[..., 0]
    origin = np.zeros((4, t.size, 3))
    move = slice(0, end + 1)
    stops = np.zeros(2)
    for a in range(2):
        # A climb makes the horizontal acceleration's extra term z̈ tan φ even about the middle of
        # the move, so the container would not stop: its end velocity is taken out along ṡ(t).
        stop = stops[a] = hermite_integral(t[move], acceleration[move, a], jerk[move, a])[-1]
        acceleration[:, a] -= stop * time_law_rates[1]
        jerk[:, a] -= stop * time_law_rates[2]
        velocity = hermite_integral(t[move], acceleration[move, a], jerk[move, a])
        position = hermite_integral(t[move], velocity, acceleration[move, a])
        origin[0, :, a] = start[a] + position[-1]
        origin[0, move, a] = start[a] + position
        origin[1, move, a] = velocity
        origin[2, move, a], origin[3, move, a] = acceleration[move, a], jerk[move, a]
    origin[:, :, 2] = z
    origin[0, :, 2] += start[2]
    return (origin, tilt, rotation, pivot), stops


def tray_pose(
    model: PendulumModel,
    plan_design: Design,
    task: Task,
    t: np.ndarray,
    end: int,
    s: np.ndarray,
    curve: np.ndarray,
    varying_g: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The tray plan's pose, with the shift δ s(t) that puts the container at the goal (at rest);
    ``varying_g``: the flat outputs corrected for the pose's own axial specific force, iterated
    with the shift to a fixed point (:mod:`.varying_gravity`)."""
    lp, g = plan_design.pivot_height, model.g
    relative = curve - curve[0, 0] * (np.arange(curve.shape[0]) == 0)[:, None, None]
    shift, jacobian, previous = np.zeros(2), np.eye(2), None
    vertical = flat_motion(plan_design.flat, relative[:, :, 2])
    scale = max(task.path.length, 1e-3)
    corrected = VaryingGravityDesign(plan_design, t, end, s) if varying_g else None
    axial: np.ndarray | float = g
    axial_rate: np.ndarray | float = 0.0
    taken_out = np.zeros(2)  # [m/s] the container's end velocity the corrected pivot takes out
    for _ in range(_SHIFT_ITERATIONS):
        flats = [relative[:, :, a] + shift[a] * s[: curve.shape[0]] for a in range(2)]
        if corrected is None:
            motions, modal_miss = [flat_motion(plan_design.flat, y) for y in flats], 0.0
        else:
            motions, modal_miss = corrected.motions(
                flats, np.divide(axial, g), np.divide(axial_rate, g), taken_out
            )
        tilt_peak = max(float(np.abs(m.pitch[0]).max()) for m in motions)
        if tilt_peak >= _MAX_TILT:
            raise InputError(
                f"The duration {t[end]:g} s is too short for this task on the virtual tray: it "
                f"would tilt the container by {tilt_peak:.2f} rad or more, beyond the small-angle "
                "design; choose a longer duration."
            )
        pose, stops = tilted_origin(
            t, end, task.start, motions, vertical, lp, g, s, axial, axial_rate
        )
        miss = task.goal[:2] - pose[0][0, end, :2]
        settled = modal_miss <= _MODAL_TOLERANCE
        if corrected is not None and previous is None:  # the constant-g pose: refuse early
            lift = lp * (1 - pose[2][0, :, 2, 2])
            check_tolerance(
                task, float(t[end]), float(path_deviation(task, pose[0], lift)[0].max())
            )
        if corrected is not None:
            force, rate = specific_force(pose[0], pose[2], g)
            settled &= bool(np.abs(force[:, 2] - axial).max() <= _AXIAL_TOLERANCE * g)
            settled &= bool(np.abs(stops).max() <= _STOP_TOLERANCE * scale / t[end])
            check_axial(force[:, 2] / g, float(t[end]))
            axial, axial_rate = force[:, 2], rate[:, 2]
            taken_out += stops
        if np.abs(miss).max() <= 1e-12 * scale and settled:
            return pose
        if previous is not None and np.abs(shift - previous[0]).max() > 1e-9 * scale:
            # Broyden's update of the end point's Jacobian in the shift (not on the steps of σ alone)
            step, change = shift - previous[0], previous[1] - miss
            jacobian += np.outer(change - jacobian @ step, step) / (step @ step)
        previous = (shift.copy(), miss)
        shift = shift + np.linalg.solve(jacobian, miss)
    raise InputError(
        "The container's end point did not converge onto the goal; choose a longer duration."
    )


def check_axial(scale: np.ndarray, duration: float) -> None:
    """Refuse an axial specific force f_z' = σ g that leaves 1 ± ``_MAX_AXIAL_CHANGE``."""
    change = float(np.abs(scale - 1).max())
    if change > _MAX_AXIAL_CHANGE:
        raise InputError(
            f"The duration {duration:g} s is too short for this task on the virtual tray: the "
            f"container's axial specific force would change by {change:.0%} of g, beyond the "
            "linear design; choose a longer duration."
        )


def path_deviation(
    task: Task, origin: np.ndarray, lift: np.ndarray
) -> tuple[np.ndarray, list[float]]:
    """Distance (T,) [m] of the container origin (without the tray's lift) from the path (the user's
    samples for a sampled path), and the closest approach [m] to each via-point."""
    points = origin[0] - lift[:, None] * UP
    distance = polyline_distance(points, task.path.reference)
    via = [float(np.linalg.norm(points - v, axis=1).min()) for v in task.via]
    return distance, via


def check_tolerance(task: Task, duration: float, deviation: float) -> None:
    """Refuse a container leaving the path by more than the task's tolerance (``deviation`` [m])."""
    if deviation > task.tolerance:
        # The deviation scales about as 1/T² (the flat output's correction terms); never below
        # the refused duration itself, and printed to enough digits to be above it.
        needed = max(duration * math.sqrt(deviation / task.tolerance), 1.01 * duration)
        raise InputError(
            f"The duration {duration:g} s is too short for the tolerance: the container would leave "
            f"the path by {deviation * 1e3:.3g} mm, more than {task.tolerance * 1e3:g} mm; "
            f"choose about {math.ceil(needed * 100) / 100:g} s or more, or a larger tolerance."
        )
