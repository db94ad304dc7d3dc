"""The L path (and the Martini task) in MuJoCo at 1 / 2 / 4 kHz, with RK4 and with ``implicitfast``.

Run: python tests/benchmarks/bench_l_path.py [--tasks l-path,martini] [--rates 1000,2000,4000]
(not collected by pytest). Prints per task, integrator and physics rate: the residual and peak wall
elevation [mm], the residual swing of each pendulum [rad], the largest tracking error [mm] and the
physics' CPU time [ms]; then the pendulum angles' error against RK4 at the highest rate, for
``implicitfast`` and ``implicit`` at the lowest rate: the two semi-implicit steps differ only in the
Coriolis and centripetal forces (at the step's start velocity, or its end's), and their errors are
opposite (correlation -1), so that error is those forces' O(h), not the arm's tracking or the plan.
RK4 is the task episode's integrator (sim/episode/run.py ``TASK_INTEGRATOR``).
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import time

import numpy as np

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.sim.episode.run import EpisodeOptions, run_episode
from sloshtray.sim.episode.task_metrics import axis_states

INTEGRATORS = ("RK4", "implicitfast")


def episode(model, plan, profile, integrator: str, rate: float):
    """The episode's record, its pendulum angles (T, N, 2) at every physics step, physics time [s]
    (CPU time: the episode's clock is the process's)."""
    options = EpisodeOptions(physics_rate=rate, pose_rate=0.0, integrator=integrator)
    result = run_episode(model, plan, profile, options=options)
    return result.record, axis_states(result.traces)[0], result.timings["physics"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="l-path,martini")
    parser.add_argument("--rates", default="1000,2000,4000")
    args = parser.parse_args()
    time.perf_counter = time.process_time  # the episode's stage clocks in CPU time (load)
    rates = [float(r) for r in args.rates.split(",")]
    model, profile = load_model("martini"), load_container("martini").rim_profile()
    for name in args.tasks.split(","):
        plan = plan_task(model, load_task(name))
        upright = plan_task(model, load_task(name), method="upright").summary
        print(f"{name}: upright (linear) residual {upright['residual_elevation_mm']:.3f} mm")
        print(
            f"{'integrator':>13}{'rate':>7}{'residual':>10}{'peak':>8}  residual swing [rad]"
            f"{'':>14}{'track':>8}{'physics':>9}"
        )
        angles = {}
        for integrator in INTEGRATORS:
            for rate in rates:
                record, angles[integrator, rate], physics = episode(
                    model, plan, profile, integrator, rate
                )
                swing = " ".join(f"{v:.2e}" for v in record["residual_rad"])
                ratio = upright["residual_elevation_mm"] / record["residual_elevation_mm"]
                print(
                    f"{integrator:>13}{rate:>7.0f}{record['residual_elevation_mm']:>10.4f}"
                    f"{record['peak_elevation_mm']:>8.3f}  {swing}  {record['max_tracking_error_mm']:>8.4f}"
                    f"{1e3 * physics:>7.0f}ms  (1/{ratio:.0f} of upright)"
                )
        low, high = min(rates), max(rates)
        _, angles["implicit", low], _ = episode(model, plan, profile, "implicit", low)
        every = round(high / low)
        reference = angles["RK4", high][::every]
        errors = {}
        for integrator in ("implicitfast", "implicit"):
            n = min(reference.shape[0], angles[integrator, low].shape[0])
            errors[integrator] = (angles[integrator, low][:n] - reference[:n]).reshape(n, -1)
        fast, full = errors["implicitfast"], errors["implicit"]
        correlation = (fast * full).sum() / np.sqrt((fast**2).sum() * (full**2).sum())
        print(
            f"error against RK4 at {high:.0f} Hz, at {low:.0f} Hz: RMS implicitfast "
            f"{np.sqrt((fast**2).mean()):.2e} rad, implicit {np.sqrt((full**2).mean()):.2e} rad, "
            f"correlation {correlation:+.4f}\n"
        )


if __name__ == "__main__":
    main()
