"""The AntiSloshing anchor: six paths driven on a real robot with their own timing, re-timed by the tray.

For each of the six shipped trajectories (assets/data/antisloshing/traces/*_trajectory.csv, 500 Hz,
1 s at rest, the motion, rest) the path's geometry (the tool point's positions) becomes a task
(``path``, fitted by the penalised degree-9 B-spline) re-timed slosh-free by the virtual tray in the
same duration, on the path time law (:mod:`sloshtray.control.task.path_time_law`: slow in the bends,
mode 3, which the tray does not control, left at rest; ``--ramp F``: the cruise law instead); both, theirs (the commanded poses with their own timing, their tilt included) and ours, run
through the same ``cylinder49`` model (the measured cylinder: R = 49 mm, h = 78 mm):

- linear: the linear model of both horizontal axes under each sampled motion
  (:mod:`sloshtray.control.task.sampled_motion`);
- MuJoCo: an episode on the UR3e of each (``run_episode``: theirs as a plan of the given timing,
  :mod:`sloshtray.control.task.given_timing`; ours the planned task), at 1 kHz.

Residual over three first-mode periods after the move and peak during it, as wall elevation [mm].
``--scale`` shrinks both paths alike about their start (default 0.35: at 0.5 the UR3e cannot drive
the upstream timing of ``RD_2D`` within its joint speed limits wherever the circle is placed, at 0.4
that of ``Tilt_TRD``); both are placed with their bounding box's centre at ``CENTRE`` (the glass
bottom stays above the table). The upstream yaw (the tool turns with the
path, up to 900 degrees) is left out of both: the liquid of the axisymmetric cylinder does not follow
it (the linear model holds in the frame that does not yaw, so its figures are unchanged), and 900
degrees is beyond the UR3e's wrist range.

    python tests/benchmarks/bench_antisloshing.py [--scale 0.35] [--ramp F] [--stems STEM,...] [--linear] [--physics-rate 1000] [--constant-g]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from sloshtray.control.slosh_measures import first_mode_period, peak_and_residual, residual_window
from sloshtray.control.task.given_timing import given_timing_plan, moving_span
from sloshtray.control.task.path import fitted_to_samples
from sloshtray.control.task.sampled_motion import sampled_response, tilt_frames, wall_elevation
from sloshtray.control.task.spatial_plan import SpatialPlan, plan_task
from sloshtray.control.task.task import Task
from sloshtray.defaults import PHYSICS_RATE
from sloshtray.errors import InputError
from sloshtray.identification.model_source import container_of, load_model
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.resources import asset_path
from sloshtray.sim.replay.measured_trace import read_trajectory

TRACES = asset_path("data", "antisloshing", "traces")
CENTRE = np.array([0.30, 0.05, 0.14])  # [m] the paths' bounding-box centre, UR3e base frame
SCALE = 0.35  # the paths shrunk about their start into the UR3e's reach and speed limits
TOLERANCE = 0.2  # [m] the deviation is reported, not bounded here
BARS = (1 / 20, 1 / 5)  # ours against theirs: residual, peak
MODEL = "cylinder49"


def read_poses(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t (T,) [s], positions (T, 3) [m], rotations (T, 3, 3) of an upstream trajectory file."""
    t, positions, quaternions = read_trajectory(path)
    return t, positions, Rotation.from_quat(quaternions).as_matrix()


def elevation_figures(model, t, positions, rotations, duration) -> tuple[float, float]:
    """Peak during the move and residual after it [mm] of the wall elevation, both axes."""
    angles, _, force = sampled_response(model, t, positions, rotations)
    eta = wall_elevation(model, angles, force)
    peak, residual = peak_and_residual(t, eta, duration, first_mode_period(model))
    return 1e3 * float(peak), 1e3 * float(residual)


def upstream(
    model: PendulumModel, stem: str, scale: float, ramp: float | None = None
) -> tuple[SpatialPlan, Task]:
    """Theirs (the upstream timing, as given) of one path scaled by ``scale`` and centred on CENTRE,
    and the task of its geometry in the same duration (on the path time law, or the cruise law of
    ``ramp`` x T ramps)."""
    t, positions, rotations = read_poses(TRACES / f"{stem}_trajectory.csv")
    first, last = moving_span(positions, rotations)
    dt = float(t[1] - t[0])
    keep = slice(first, last + 1)
    scaled = scale * (positions[keep] - positions[first])
    placed = scaled + CENTRE - 0.5 * (scaled.min(axis=0) + scaled.max(axis=0))
    tilt, _ = tilt_frames(rotations[keep])  # the yaw left out (module docstring)
    theirs = given_timing_plan(
        model, np.arange(last - first + 1) * dt, placed, tilt, name=stem, hold=hold_time(model)
    )
    geometry = fitted_to_samples(placed)
    task = Task(
        stem,
        geometry.points[0],
        geometry.points[-1],
        None,
        np.zeros((0, 3)),
        geometry,
        theirs.duration,
        False,
        TOLERANCE,
        ramp,
    )
    return theirs, task


def hold_time(model: PendulumModel) -> float:
    """[s] after the move: the residual window and a margin."""
    return residual_window(model) + 0.2


def retimed(
    model: PendulumModel, task: Task, sample_rate: float, varying_g: bool = True
) -> tuple[SpatialPlan, SpatialPlan]:
    """Ours (the tray's re-timing of the task, designed for the time-varying g by default or,
    ``varying_g=False``, for constant g) and upright on our time law."""
    hold = hold_time(model)
    ours = plan_task(model, task, sample_rate=sample_rate, hold=hold, varying_g=varying_g)
    upright = plan_task(model, task, method="upright", sample_rate=sample_rate, hold=hold)
    return ours, upright


def linear_figures(model: PendulumModel, plan: SpatialPlan) -> tuple[float, float]:
    """Peak and residual [mm] of the plan's container motion, sampled, in the linear model."""
    tr = plan.trajectory
    return elevation_figures(
        model, tr.t, tr.container_origin(), tr.container_rotation(), tr.duration
    )


def compare(model, stem: str, scale: float, ramp: float | None = None) -> dict[str, float]:
    """Theirs and ours of one path, linear: duration, peak and residual [mm], our tilt and deviation."""
    theirs, task = upstream(model, stem, scale, ramp)
    ours, upright = retimed(model, task, theirs.sample_rate)
    theirs_figures, ours_figures = linear_figures(model, theirs), linear_figures(model, ours)
    return {
        "upright_residual": linear_figures(model, upright)[1],
        "duration": theirs.duration,
        "theirs_peak": theirs_figures[0],
        "theirs_residual": theirs_figures[1],
        "ours_peak": ours_figures[0],
        "ours_residual": ours_figures[1],
        "tilt": ours.summary["max_pitch"],
        "deviation_mm": ours.summary["max_deviation_mm"],
    }


def episode_figures(
    model: PendulumModel, plan: SpatialPlan, profile, physics_rate: float = PHYSICS_RATE
) -> tuple[float, float] | str:
    """Peak and residual [mm] of the plan's UR3e episode in MuJoCo, or the sentence of its refusal
    (or of the check it failed: saturated torques, a contact, tracking beyond 1 mm)."""
    from sloshtray.sim.episode.run import EpisodeOptions, run_episode

    try:
        options = EpisodeOptions(physics_rate=physics_rate, pose_rate=0.0)
        result = run_episode(model, plan, profile, options=options)
    except InputError as error:
        return str(error)
    record = result.record
    if record["max_torque_ratio"] >= 1:
        return "the joint torques saturate: the servos cannot follow the plan (exit 3)"
    if record["arm_contact_seconds"] > 0:
        return f"the arm touches itself or the table ({record['arm_contact_seconds']:.3g} s)"
    if record["max_tracking_error_mm"] > 1.0:
        return f"tracking error {record['max_tracking_error_mm']:.3g} mm"
    return record["peak_elevation_mm"], record["residual_elevation_mm"]


def _pair(figures: tuple[float, float] | str) -> str:
    return figures if isinstance(figures, str) else f"{figures[0]:.3g} / {figures[1]:.3g}"


def _ratios(ours: tuple[float, float] | str, theirs: tuple[float, float] | str) -> str:
    """residual and peak ratios, ours / theirs, and whether both bars hold."""
    if isinstance(ours, str) or isinstance(theirs, str):
        return "-"
    residual, peak = ours[1] / theirs[1], ours[0] / theirs[0]
    met = "met" if residual <= BARS[0] and peak <= BARS[1] else "missed"
    return f"{_fraction(residual)}, {_fraction(peak)} ({met})"


def _fraction(ratio: float) -> str:
    """1/n below one, else the ratio itself."""
    return f"1/{1 / ratio:.3g}" if ratio < 1 else f"{ratio:.3g}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=SCALE)
    parser.add_argument(
        "--ramp", type=float, default=None, help="the cruise time law's ramp fraction"
    )
    parser.add_argument("--stems", default=None, help="comma list (default: all six)")
    parser.add_argument("--linear", action="store_true", help="the linear model only (no MuJoCo)")
    parser.add_argument("--physics-rate", type=float, default=PHYSICS_RATE, help="MuJoCo [Hz]")
    parser.add_argument(
        "--constant-g", action="store_true", help="our tray designed for constant g (as before)"
    )
    args = parser.parse_args()
    model = load_model(MODEL)
    profile = container_of(model, MODEL, "the episode needs for the glass").rim_profile()
    stems = (
        args.stems.split(",")
        if args.stems
        else sorted(p.name.removesuffix("_trajectory.csv") for p in TRACES.glob("*_trajectory.csv"))
    )
    print(
        "| path | T [s] | linear: theirs, peak / residual [mm] | tray | tray/theirs: residual, peak "
        "| MuJoCo: theirs | tray | tray/theirs | upright on our time law, linear residual [mm] "
        "| tray tilt [rad] | deviation [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for stem in stems:
        theirs, task = upstream(model, stem, args.scale, args.ramp)
        theirs_linear = linear_figures(model, theirs)
        theirs_sim = (
            "-" if args.linear else episode_figures(model, theirs, profile, args.physics_rate)
        )
        try:
            ours, upright = retimed(model, task, theirs.sample_rate, not args.constant_g)
        except InputError as error:
            print(
                f"| `{stem}` | {theirs.duration:.2f} | {_pair(theirs_linear)} | not re-timed: "
                f"{error} | - | {_pair(theirs_sim)} | - | - | - | - | - |",
                flush=True,
            )
            continue
        ours_linear = linear_figures(model, ours)
        ours_sim = "-" if args.linear else episode_figures(model, ours, profile, args.physics_rate)
        print(
            f"| `{stem}` | {theirs.duration:.2f} | {_pair(theirs_linear)} | {_pair(ours_linear)} | "
            f"{_ratios(ours_linear, theirs_linear)} | {_pair(theirs_sim)} | {_pair(ours_sim)} | "
            f"{_ratios(ours_sim, theirs_sim)} | {linear_figures(model, upright)[1]:.3g} | "
            f"{ours.summary['max_pitch']:.3f} | {ours.summary['max_deviation_mm']:.3g} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
