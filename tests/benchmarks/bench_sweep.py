"""Benchmark: sweep points per second, plan-only and with MuJoCo episodes, on 1 and 2 workers.

Run: python tests/benchmarks/bench_sweep.py   (not collected by pytest)
Goal (issue 7): plan-only ≥ 50 points/s per core; --sim limited by the episode's real-time factor,
with parallel efficiency above 80 %. Goal (issue 15): --sim ≥ 8 points/s per worker, a 100-point
--sim sweep on 2 workers well under a minute. In process, a --sim point's time is split into its
stages (plan, the episode's stages, and what the sweep adds around them: the row, the model record),
and the points are also timed, for the ratios in one run, on the path before the sweep's own savings
(``before``: every episode simulates the whole residual window with all its checks, every point
designs its tray).
"""

import os
import tempfile
import time
from pathlib import Path

from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import model_to_dict
from sloshtray.sim.episode.run import EpisodeOptions
from sloshtray.sim.sweep import point as sweep_point
from sloshtray.sim.sweep.grid import sweep_points
from sloshtray.sim.sweep.point import SweepOptions, evaluate_point, open_sweep_store
from sloshtray.sim.sweep.runner import run_sweep
from sloshtray.threads import one_blas_thread

STAGES = ("plan", "build", "ik", "feedforward", "physics", "metrics")


def _record() -> dict:
    model = cylinder_model(0.04, 0.05, 3)
    model.container["source"] = "cylinder"
    return model_to_dict(model)


def points_per_second(
    options: SweepOptions, masses: list[float], durations: list[float], workers: int
) -> float:
    points = sweep_points(masses, durations, [0.45], [0.234], ["tray"])
    with tempfile.TemporaryDirectory() as folder:
        record = _record()
        store = open_sweep_store(Path(folder) / "s.csv", record, options)
        start = time.perf_counter()
        run_sweep(record, points, store, options, workers=workers, progress=False)
        return len(points) / (time.perf_counter() - start)


def _whole_episode(**options) -> EpisodeOptions:
    """The episode options of a sweep before its savings: the whole hold simulated, all checks."""
    return EpisodeOptions(**{**options, "simulated_hold": None, "checks": True})


def sim_points_in_process(path: str) -> tuple[float, dict[str, float]]:
    """--sim points per second in this process on ``path`` (``new`` or ``before``: see the
    module docstring), and the mean seconds per point of each stage (``other``: the sweep's own work
    around plan and episode)."""
    record = _record()
    points = sweep_points([0.3, 0.6, 1.0, 2.0], [1.6, 2.0], [0.45], [0.234], ["tray"])
    options = SweepOptions(sim=True)
    evaluate_point(record, points[0], options)  # warm-up: the setup of this glass
    stages = dict.fromkeys(STAGES, 0.0)
    planner, episode, episode_options = (
        sweep_point.plan_maneuver,
        sweep_point.run_episode,
        sweep_point.EpisodeOptions,
    )

    def timed_plan(*args, **kwargs):
        start = time.perf_counter()
        plan = planner(*args, **kwargs)
        stages["plan"] += time.perf_counter() - start
        return plan

    def timed_episode(*args, **kwargs):
        result = episode(*args, **kwargs)
        for stage, seconds in result.timings.items():
            stages[stage] += seconds
        return result

    sweep_point.plan_maneuver, sweep_point.run_episode = timed_plan, timed_episode
    if path != "new":
        sweep_point.EpisodeOptions = _whole_episode
    try:
        start = time.perf_counter()
        for point in points:
            if path != "new":
                sweep_point._design.cache_clear()
            evaluate_point(record, point, options)
        wall = time.perf_counter() - start
    finally:
        sweep_point.plan_maneuver, sweep_point.run_episode = planner, episode
        sweep_point.EpisodeOptions = episode_options
    per_point = {stage: seconds / len(points) for stage, seconds in stages.items()}
    per_point["other"] = wall / len(points) - sum(per_point.values())
    return len(points) / wall, per_point


def main() -> None:
    print(f"load average at start: {os.getloadavg()[0]:.1f} (2 cores)")
    # Enough points that the workers' start-up (a fresh interpreter each, ~1-2 s) is amortised.
    plan_masses = [0.1 + 0.05 * k for k in range(40)]
    plan_durations = [1.2 + 0.04 * k for k in range(25)]
    sim_masses = [0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0, 3.0]
    sim_durations = [1.6 + 0.07 * k for k in range(10)]  # 100 points
    for label, options, masses, durations in (
        ("plan-only", SweepOptions(), plan_masses, plan_durations),
        ("--sim", SweepOptions(sim=True), sim_masses, sim_durations),
    ):
        one = points_per_second(options, masses, durations, 1)
        two = points_per_second(options, masses, durations, 2)
        count = len(masses) * len(durations)
        print(
            f"{label:>9}: {one:8.2f} points/s on 1 worker, {two:8.2f} on 2 "
            f"(speed-up {two / one:.2f}, parallel efficiency {two / one / 2:.0%}; "
            f"{count} points: {count / two:.1f} s on 2 workers)"
        )
    with one_blas_thread():
        runs = {path: sim_points_in_process(path) for path in ("new", "before")}
    (new, _), (before, _) = runs.values()
    print(
        f"    --sim in process: {new:.2f} points/s, before the sweep's savings {before:.2f} "
        f"(x{new / before:.2f})"
    )
    for label, (_, stages) in runs.items():
        print(
            f"    ms per point, {label}: "
            + ", ".join(f"{stage} {seconds * 1e3:.1f}" for stage, seconds in stages.items())
        )
    print(f"load average at end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
