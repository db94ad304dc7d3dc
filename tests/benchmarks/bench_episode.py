"""Benchmark of the MuJoCo episode end to end, and its IK and model build against the old path.

Run: python tests/benchmarks/bench_episode.py [--cpu] [--repeats N]   (not collected by pytest)
--cpu times every stage in the process's CPU time (all its threads) instead of the wall clock: on a
shared machine under load the wall clock measures the scheduler; on an idle one the two agree, but
for the recording, whose writer threads run beside the main one.
Task: the user's main job, the Martini glass on the paper's maneuver (tray, 0.45 m in 1.6 s, then three
first-mode periods of hold), control at 500 Hz, physics at 1 kHz, warm identification cache, in
process. Stages: plan, build (glass part, scene and IK model; cached by content after the first
episode), IK (mink at knots and a checked spline), feed-forward (inverse dynamics at every control
sample), physics (settling + the rollout + the arm's contact check + body poses for the 3-D view), metrics (with the servo
reference's tool pose checked at every physics step), recording (rerun logging and writing the .rrd). Figures are the best of a few runs (least disturbed by the machine).
The old path (issue 15's baseline) is timed in the same run: mink at every sample
(``track_tool_trajectory``) and the models built afresh for every episode.
Goals (issue 15): end to end at least 20x real time without recording and 10x with; wall time at
most 5x the physics.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import tempfile
import time
from pathlib import Path

from sloshtray.control.planner import plan_maneuver
from sloshtray.defaults import PHYSICS_RATE
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.episode.metrics import surface_elevation
from sloshtray.sim.episode.run import EpisodeOptions, EpisodeSetup, container_targets, run_episode
from sloshtray.sim.episode.setup_cache import clear_setups
from sloshtray.sim.recording.write import write_recording
from sloshtray.sim.robot.description import load_robot
from sloshtray.sim.robot.ik_tracker import track_tool_trajectory
from sloshtray.sim.robot.spline_ik import track_with_spline
from sloshtray.sim.robot.workspace import default_placement

REPEATS = 3
STAGES = ("plan", "build", "ik", "feedforward", "physics", "metrics", "recording")


def one_episode(record: bool, folder: Path) -> dict[str, float]:
    """Timings [s] of one episode (plan included), with or without writing its recording."""
    model, container = load_model("martini"), load_container("martini")
    start = time.perf_counter()
    plan = plan_maneuver(model, method="tray")
    timings = {"plan": time.perf_counter() - start}
    result = run_episode(
        model,
        plan,
        container.rim_profile(),
        placement=default_placement(),
        options=EpisodeOptions(pose_rate=50.0 if record else 0.0),
    )
    timings.update(result.timings)
    timings["recording"] = 0.0
    if record:
        start = time.perf_counter()
        assert result.bodies is not None
        elevation = surface_elevation(model, result.traces)
        write_recording(
            folder / "bench.rrd",
            result.scene.physics.model.ptr,
            result.traces,
            elevation,
            list(load_robot().joints),
            result.bodies,
        )
        timings["recording"] = time.perf_counter() - start
    timings["sim"] = result.record["sim_seconds"]
    return timings


def old_path_stages() -> dict[str, float]:
    """Best times [s] of the old build (models afresh) and the old IK (mink at every sample)."""
    model, container = load_model("martini"), load_container("martini")
    plan = plan_maneuver(model, method="tray")
    dt = float(plan.trajectory.t[1] - plan.trajectory.t[0])
    builds, old_ik, new_ik = [], [], []
    for _ in range(REPEATS):
        clear_setups()
        start = time.perf_counter()
        models = EpisodeSetup.build(model, container.rim_profile(), PHYSICS_RATE)
        builds.append(time.perf_counter() - start)
        positions, rotations = container_targets(plan.trajectory, default_placement())
        start = time.perf_counter()
        track_tool_trajectory(models.ik_model, positions, rotations, dt, load_robot().home)
        old_ik.append(time.perf_counter() - start)
        start = time.perf_counter()
        track_with_spline(models.ik_model, positions, rotations, dt, load_robot().home)
        new_ik.append(time.perf_counter() - start)
    return {"build": min(builds), "ik": min(old_ik), "ik_new": min(new_ik)}


def main() -> None:
    global REPEATS
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", action="store_true", help="CPU time instead of the wall clock")
    parser.add_argument("--repeats", type=int, default=REPEATS, help="runs per figure (best of)")
    args = parser.parse_args()
    REPEATS = max(1, args.repeats)
    if args.cpu:  # every stage's clock, the episode's own timings included
        time.perf_counter = time.process_time
    with tempfile.TemporaryDirectory() as folder:
        one_episode(True, Path(folder))  # warm-up: imports, identification cache, model cache
        print(f"{'':14}" + "".join(f"{s:>12}" for s in STAGES) + f"{'total':>9}{'RTF':>8}")
        best_runs = {}
        for record in (False, True):
            runs = [one_episode(record, Path(folder)) for _ in range(REPEATS)]
            best = {s: min(r[s] for r in runs) for s in STAGES}
            best_runs[record] = best
            sim = runs[0]["sim"]
            total = sum(best.values())
            label = "with .rrd" if record else "no recording"
            print(
                f"{label:14}"
                + "".join(f"{best[s] * 1e3:10.1f}ms" for s in STAGES)
                + f"{total:8.3f}s{sim / total:7.1f}x"
            )
    old = old_path_stages()
    new = best_runs[False]
    total_new = sum(new.values())
    total_old = total_new - new["build"] - new["ik"] + old["build"] + old["ik"]
    print(
        f"episode {sim:.3f} s simulated; RTF = simulated time / every stage (plan, build, IK, "
        f"physics, metrics, recording)"
    )
    print(f"wall / physics (no recording): {total_new / new['physics']:.2f} (goal <= 5)")
    print(
        f"old path: build {old['build'] * 1e3:.0f} ms per episode, full-rate IK "
        f"{old['ik'] * 1e3:.0f} ms; spline IK {old['ik_new'] * 1e3:.0f} ms "
        f"(x{old['ik'] / old['ik_new']:.1f}); end to end {total_old:.3f} s -> {total_new:.3f} s "
        f"(x{total_old / total_new:.1f}, RTF {sim / total_old:.1f}x -> {sim / total_new:.1f}x)"
    )


if __name__ == "__main__":
    main()
