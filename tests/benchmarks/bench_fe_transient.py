"""Benchmark: FE transient of the paper's maneuver (Martini, tray, 0.45 m in 1.6 s) plus 2 s of settling.

Wall times of the axisymmetric and the 3-D FE model, split into model build (mesh + assembly), the
mode analysis that fixes the time step (it builds the condensation), and the HHT-α integration by the
default condensed route; then the direct (sparse DAE) route for comparison, with the largest force
difference between the two; then the convergence of the tray's FE residual elevation in the step (the
default, half of it, and issue 15's old default of 128 steps a period; goal: halving the default step
changes it by less than 1 %). Goal: under 5 s axisymmetric. Run: ``python tests/benchmarks/bench_fe_transient.py [--mesh-size M] [--mesh-size-3d M]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sloshtray.control.planner import plan_maneuver
from sloshtray.control.validation.fe_check import validate_plan
from sloshtray.defaults import STEPS_PER_PERIOD
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.fe.model_kind import default_model_kind
from sloshtray.identification.fe.transient import highest_mode_of_interest, simulate_fe_transient
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model

SETTLING = 2.0  # [s] after the move


def bench(kind: str, mesh_size: float | None) -> dict[str, float]:
    """Timings [s] and sizes of one FE transient of the maneuver."""
    model = load_model("martini")
    trajectory = plan_maneuver(model, method="tray").trajectory
    start = time.perf_counter()
    fe_model = build_fe_model(load_container("martini"), kind, mesh_size=mesh_size)
    built = time.perf_counter()
    omega = highest_mode_of_interest(fe_model)
    analysed = time.perf_counter()
    motion = (
        trajectory.t,
        trajectory.xdd_P,
        trajectory.phi,
        trajectory.phidd,
        trajectory.pivot_height,
    )
    settings = {"end_time": trajectory.duration + SETTLING, "highest_mode": omega}
    result = simulate_fe_transient(fe_model, *motion, **settings)
    done = time.perf_counter()
    direct = simulate_fe_transient(fe_model, *motion, **settings, route="direct")
    direct_done = time.perf_counter()
    difference = np.abs(direct.force_x - result.force_x).max() / np.abs(result.force_x).max()
    return {
        "dofs": fe_model.n_dofs,
        "surface_dofs": len(fe_model.surface_dofs),
        "steps": len(result.t) - 1,
        "time_step_ms": 1e3 * result.time_step,
        "build_s": built - start,
        "modes_s": analysed - built,
        "integrate_s": done - analysed,
        "total_s": done - start,
        "direct_integrate_s": direct_done - done,
        "direct_vs_condensed": float(difference),
        "peak_elevation_mm": 1e3 * float(np.abs(result.elevation).max()),
    }


def residual_convergence() -> None:
    """The tray's FE residual elevation at the old, the default and half the default step."""
    model = load_model("martini")
    container = load_container("martini")
    fe_model = build_fe_model(container, default_model_kind(container))
    plan = plan_maneuver(model, method="tray")
    residual = {}
    for steps in (128, STEPS_PER_PERIOD, 2 * STEPS_PER_PERIOD):
        start = time.perf_counter()
        metrics = validate_plan(model, fe_model, plan, steps_per_period=steps).metrics
        residual[steps] = metrics.residual_elevation_mm
        print(
            f"{fe_model.kind} FE residual at {steps:5d} steps/period: {residual[steps]:.6f} mm "
            f"({time.perf_counter() - start:.2f} s)"
        )
    default, finer = residual[STEPS_PER_PERIOD], residual[2 * STEPS_PER_PERIOD]
    change = abs(default / finer - 1)
    print(
        f"halving the default step changes the residual by {100 * change:.2f} % "
        f"(goal < 1 %: {'met' if change < 0.01 else 'MISSED'}); 128 steps: "
        f"{100 * (residual[128] / finer - 1):+.2f} %"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh-size", type=float, default=None, help="axisymmetric mesh size [m]")
    parser.add_argument("--mesh-size-3d", type=float, default=None, help="3-D mesh size [m]")
    args = parser.parse_args()
    rows = []
    for kind, mesh_size in (("axisymmetric", args.mesh_size), ("3d", args.mesh_size_3d)):
        try:
            rows.append((kind, bench(kind, mesh_size)))
        except Exception as exc:  # report and go on: a benchmark prints what it can measure
            print(f"{kind}: failed: {type(exc).__name__}: {exc}")
    for kind, row in rows:
        cells = ", ".join(
            f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()
        )
        print(f"{kind:>12}: {cells}")
    if rows and rows[0][0] == "axisymmetric":
        total = rows[0][1]["total_s"]
        print(f"axisymmetric goal < 5 s: {'met' if total < 5 else 'MISSED'} ({total:.2f} s)")
        if len(rows) > 1:
            print(f"3-D / axisymmetric wall time: {rows[1][1]['total_s'] / total:.1f}x")
    residual_convergence()


if __name__ == "__main__":
    main()
