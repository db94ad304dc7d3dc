"""Benchmark of the MuJoCo episode end to end, and its IK and model build against the old path.

Run: python tests/benchmarks/bench_episode.py [--cpu] [--repeats N]   (not collected by pytest)
Task: the user's main job, the Martini glass on the paper's maneuver (tray, 0.45 m in 1.6 s, then three
first-mode periods of hold), control at 500 Hz, physics at 1 kHz, warm identification cache, in
process. Stages: plan, build (glass part, scene and IK model; cached by content after the first
episode), IK (mink at knots and a checked spline), feed-forward (inverse dynamics at every control
sample), physics (settling + the rollout + the arm's contact check + body poses for the 3-D view),
metrics (with the servo reference's tool pose checked at every physics step), recording (rerun
logging and writing the .rrd).
Every run is timed end to end in both clocks at once: the wall clock (what the user waits) and the
process's CPU time (all its threads: on a shared machine the difference is the time the scheduler gave
to other processes; the involuntary context switches of the run count those preemptions). The table
gives the median and the worst of N runs of each, the stages as medians (wall clock; with --cpu
in CPU time, the episode's own timings included). Before them,
WARM_UP episodes warm the process: the imports, the identification cache, the setup cache and the
first calls (the first episode of a process takes ~3.5x the CPU time of later ones, with the setup;
the second still ~1.2x: Python's adaptive interpreter specialises code after it has run a few
times); their end-to-end times are printed too.
The old path (issue 15's baseline) is timed in the same run: mink at every sample
(``track_tool_trajectory``) and the models built afresh for every episode.
Goals (issue 15): end to end at least 20x real time without recording and 10x with; wall time at
most 5x the rollout (the physics stage).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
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
from sloshtray.threads import one_blas_thread

WALL_CLOCK = time.perf_counter  # kept: --cpu turns time.perf_counter into the CPU clock
REPEATS = 10
WARM_UP = 4  # episodes before the timed ones, alternately with and without the recording
STAGES = ("plan", "build", "ik", "feedforward", "physics", "metrics", "recording")


def one_episode(record: bool, folder: Path) -> dict[str, float]:
    """Timings [s] of one episode (plan included), with or without writing its recording: the
    stages, the whole run in wall-clock and CPU time, its involuntary context switches."""
    model, container = load_model("martini"), load_container("martini")
    switches = resource.getrusage(resource.RUSAGE_SELF).ru_nivcsw
    wall, cpu, start = WALL_CLOCK(), time.process_time(), time.perf_counter()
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
    timings["wall"] = WALL_CLOCK() - wall
    timings["cpu"] = time.process_time() - cpu
    timings["preempted"] = resource.getrusage(resource.RUSAGE_SELF).ru_nivcsw - switches
    timings["sim"] = result.record["sim_seconds"]
    return timings


def old_path_stages(repeats: int) -> dict[str, float]:
    """Median times [s] of the old build (models afresh) and the old IK (mink at every sample)."""
    model, container = load_model("martini"), load_container("martini")
    plan = plan_maneuver(model, method="tray")
    dt = float(plan.trajectory.t[1] - plan.trajectory.t[0])
    builds, old_ik, new_ik = [], [], []
    for _ in range(repeats):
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
    return {
        "build": statistics.median(builds),
        "ik": statistics.median(old_ik),
        "ik_new": statistics.median(new_ik),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", action="store_true", help="the stages in CPU time")
    parser.add_argument("--repeats", type=int, default=REPEATS, help="runs per figure")
    args = parser.parse_args()
    repeats = max(1, args.repeats)
    if args.cpu:  # every stage's clock, the episode's own timings included
        time.perf_counter = time.process_time
    print(f"load average at start: {os.getloadavg()[0]:.1f} (2 cores); {repeats} runs each")
    # As the command line runs it (sloshtray.sim.cli): one BLAS thread for the small dense algebra.
    with one_blas_thread(), tempfile.TemporaryDirectory() as folder:
        warm = [one_episode(k % 2 == 0, Path(folder))["wall"] for k in range(WARM_UP)]
        print("warm-up episodes (wall, ms): " + ", ".join(f"{w * 1e3:.0f}" for w in warm))
        print(
            f"{'median [ms]':14}"
            + "".join(f"{s:>12}" for s in STAGES)
            + "   wall median/worst    CPU median/worst   preempted"
        )
        medians = {}
        for record in (False, True):
            runs = [one_episode(record, Path(folder)) for _ in range(repeats)]
            median = {key: statistics.median(r[key] for r in runs) for key in runs[0]}
            medians[record] = median
            sim = median["sim"]
            wall, cpu = [r["wall"] for r in runs], [r["cpu"] for r in runs]
            label = "with .rrd" if record else "no recording"
            print(
                f"{label:14}"
                + "".join(f"{median[s] * 1e3:12.1f}" for s in STAGES)
                + f"  {median['wall'] * 1e3:6.1f}/{max(wall) * 1e3:6.1f} ms"
                + f"  {median['cpu'] * 1e3:6.1f}/{max(cpu) * 1e3:6.1f} ms"
                + f"  {median['preempted']:6.0f}"
            )
            print(
                f"{'':14}real time x: wall {sim / median['wall']:.1f} (worst {sim / max(wall):.1f}), "
                f"CPU {sim / median['cpu']:.1f} (worst {sim / max(cpu):.1f})"
            )
    old = old_path_stages(min(repeats, 5))
    new = medians[False]
    total = new["cpu"] if args.cpu else new["wall"]  # end to end, in the stages' clock
    total_old = total - new["build"] - new["ik"] + old["build"] + old["ik"]
    print(f"episode {sim:.3f} s simulated; real time x = simulated time / the run end to end")
    print(f"end to end / physics (no recording, medians): {total / new['physics']:.2f} (goal <= 5)")
    print(
        f"old path: build {old['build'] * 1e3:.0f} ms per episode, full-rate IK "
        f"{old['ik'] * 1e3:.0f} ms; spline IK {old['ik_new'] * 1e3:.0f} ms "
        f"(x{old['ik'] / old['ik_new']:.1f}); end to end {total_old:.3f} s -> {total:.3f} s "
        f"(x{total_old / total:.1f}, real time {sim / total_old:.1f}x -> {sim / total:.1f}x)"
    )


if __name__ == "__main__":
    main()
