"""The AntiSloshing anchor: six paths driven on a real robot with their own timing, re-timed by the tray.

For each of the six shipped trajectories (assets/data/antisloshing/traces/*_trajectory.csv, 500 Hz,
1 s at rest, the motion, rest) the path's geometry (the tool point's positions) becomes a task
(``path``, fitted by the degree-9 B-spline) re-timed slosh-free by the virtual tray in the same
duration; both, theirs (the commanded poses as given, their tilt included) and ours, run through the
same ``cylinder49`` model (the measured cylinder: R = 49 mm, h = 78 mm) in the linear model of both
horizontal axes (:mod:`sloshtray.control.task.sampled_motion`), the residual over three first-mode
periods after the move and the peak during it, as wall elevation [mm]. ``--scale`` shrinks both
paths alike about their start (default 1: the real size).

    python tests/benchmarks/bench_antisloshing.py [--scale 1.0] [--stems STEM,...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from sloshtray.control.slosh_measures import first_mode_period, peak_and_residual
from sloshtray.control.task.path import fitted_to_samples
from sloshtray.control.task.sampled_motion import sampled_response
from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import Task
from sloshtray.defaults import RESIDUAL_PERIODS
from sloshtray.errors import InputError
from sloshtray.identification.model_source import load_model
from sloshtray.resources import asset_path

TRACES = asset_path("data", "antisloshing", "traces")
PLACE = np.array([0.30, 0.0, 0.25])  # [m] where the path starts (the model does not see it)
TOLERANCE = 0.2  # [m] the deviation is reported, not bounded here


def read_trajectory(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t (T,) [s], positions (T, 3) [m], rotations (T, 3, 3) of an upstream trajectory file."""
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    return table[:, 0], table[:, 1:4], Rotation.from_quat(table[:, 4:8]).as_matrix()


def motion_window(t: np.ndarray, positions: np.ndarray, rotations: np.ndarray) -> tuple[int, int]:
    """First and last sample of the motion (positions or orientation change beyond 1e-9)."""
    change = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    change += np.linalg.norm(np.diff(rotations, axis=0).reshape(len(t) - 1, -1), axis=1)
    moving = np.flatnonzero(change > 1e-9)
    return int(moving[0]), int(moving[-1]) + 1


def elevation_figures(model, t, positions, rotations, duration) -> tuple[float, float]:
    """Peak during the move and residual after it [mm] of the wall elevation, both axes."""
    angles, _, force = sampled_response(model, t, positions, rotations)
    eta = np.hypot(
        *(model.elevation.evaluate(angles[..., a], force[:, a], model.g) for a in range(2))
    ).max(axis=1)
    peak, residual = peak_and_residual(t, eta, duration, first_mode_period(model))
    return 1e3 * float(peak), 1e3 * float(residual)


def compare(model, stem: str, scale: float, ramp: float | None = None) -> dict[str, float]:
    """Theirs and ours of one path: duration, peak and residual [mm], our tilt and deviation; ours
    on the polynomial time law (29), or on the cruise law with speed ramps of ``ramp`` x T."""
    t, positions, rotations = read_trajectory(TRACES / f"{stem}_trajectory.csv")
    first, last = motion_window(t, positions, rotations)
    duration = float(t[last] - t[first])
    hold = RESIDUAL_PERIODS * first_mode_period(model) + 0.2
    dt = float(t[1] - t[0])
    rest = int(np.ceil(hold / dt))
    keep = slice(first, last + 1)
    theirs_t = np.arange(last - first + 1 + rest) * dt
    pad = np.arange(last - first + 1 + rest).clip(max=last - first)
    placed = PLACE + scale * (positions[keep] - positions[first])
    theirs = elevation_figures(model, theirs_t, placed[pad], rotations[keep][pad], duration)
    geometry = fitted_to_samples(placed)
    task = Task(
        stem,
        geometry.points[0],
        geometry.points[-1],
        None,
        np.zeros((0, 3)),
        geometry,
        duration,
        False,
        TOLERANCE,
        ramp,
    )
    plan = plan_task(model, task, sample_rate=1.0 / dt, hold=hold)
    tr = plan.trajectory
    ours = elevation_figures(model, tr.t, tr.container_origin(), tr.container_rotation(), duration)
    upright = plan_task(model, task, method="upright", sample_rate=1.0 / dt, hold=hold).trajectory
    law = elevation_figures(
        model, upright.t, upright.container_origin(), upright.container_rotation(), duration
    )
    return {
        "upright_residual": law[1],
        "duration": duration,
        "theirs_peak": theirs[0],
        "theirs_residual": theirs[1],
        "ours_peak": ours[0],
        "ours_residual": ours[1],
        "tilt": plan.summary["max_pitch"],
        "deviation_mm": plan.summary["max_deviation_mm"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--ramp", type=float, default=None, help="cruise time law ramp fraction")
    parser.add_argument("--stems", default=None, help="comma list (default: all six)")
    args = parser.parse_args()
    model = load_model("cylinder49")
    stems = (
        args.stems.split(",")
        if args.stems
        else sorted(p.name.removesuffix("_trajectory.csv") for p in TRACES.glob("*_trajectory.csv"))
    )
    print(
        "| path | T [s] | theirs: peak / residual [mm] | tray: peak / residual [mm] | tray/theirs: "
        "residual, peak | upright on our time law: residual [mm] | tray tilt [rad] | deviation [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for stem in stems:
        try:
            r = compare(model, stem, args.scale, args.ramp)
        except InputError as error:
            print(f"| `{stem}` | not re-timed: {error} |", flush=True)
            continue
        print(
            f"| `{stem}` | {r['duration']:.2f} | {r['theirs_peak']:.3g} / {r['theirs_residual']:.3g} | "
            f"{r['ours_peak']:.3g} / {r['ours_residual']:.3g} | "
            f"{r['ours_residual'] / r['theirs_residual']:.2g}, {r['ours_peak'] / r['theirs_peak']:.2g} | "
            f"{r['upright_residual']:.3g} | {r['tilt']:.3f} | {r['deviation_mm']:.3g} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
