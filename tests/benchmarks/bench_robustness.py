"""Benchmark of the robust tray against the issue's goals, on the Martini glass (not collected by pytest).

Run: python tests/benchmarks/bench_robustness.py [--mujoco] [--fastest]
Task: 0.45 m in 1.6 s, m_T = 0.3 kg, L_P = 0.234 m, N = 3, N' = 2, plans at the default 500 Hz. Every
method is planned on the nominal model and run unchanged on models re-identified at fill h + δ
(cached in $SLOSHTRAY_CACHE_DIR). Prints the residual table (linear check), the goal checks, the
frequency insensitivity bands, and the planning time of tray-robust relative to tray (one run, so the
ratio holds on a loaded machine). ``--mujoco`` runs the MuJoCo episode of tray, tray-robust and zvd
on the ±2 mm models (the plan's glass, the liquid of the other fill); ``--fastest`` the robot-bound
fastest durations (``plan --fastest --max-pitch 1.5 --max-acceleration 100``).
"""

from __future__ import annotations

import argparse

import numpy as np
from bench_plan import best_of

from sloshtray.control.fill_error import refilled, refilled_model
from sloshtray.control.planner import plan_maneuver
from sloshtray.control.sensitivity import insensitivity_band, residual_curve, with_frequency_error
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_source import load_model
from sloshtray.threads import one_blas_thread

FILLS_MM = (-5, -2, -1, 0, 1, 2, 5)
METHODS = ("tray", "tray-robust", "zv", "zvd", "upright")


def _goals(table: dict[str, np.ndarray], plans: dict) -> None:
    two = [FILLS_MM.index(-2), FILLS_MM.index(2)]
    robust, tray, zvd = table["tray-robust"], table["tray"], table["zvd"]
    pitch = plans["tray-robust"].summary.max_pitch / plans["tray"].summary.max_pitch
    checks = [
        ("nominal residual <= 1e-3 mm", robust[FILLS_MM.index(0)] <= 1e-3),
        ("+-2 mm: at most ZVD's", all(robust[k] <= zvd[k] for k in two)),
        ("+-2 mm: >= 10x below tray", all(robust[k] * 10 <= tray[k] for k in two)),
        (f"max pitch <= 1.1 x tray's (ratio {pitch:.3f})", pitch <= 1.1),
    ]
    for text, ok in checks:
        print(f"  {'PASS' if ok else 'FAIL'}  {text}")


def _mujoco(model, container, plans) -> None:
    from sloshtray.sim.episode.run import run_episode

    print("\nMuJoCo UR3e, nominal plan on the liquid of another fill: residual elevation [mm]")
    print(f"{'method':12} " + " ".join(f"{d:>+9d}" for d in (-2, 0, 2)))
    for method in ("tray", "tray-robust", "zvd"):
        row = []
        for fill in (-2, 0, 2):
            liquid = refilled_model(container, 1e-3 * fill, model.n_pendulums)
            glass = refilled(container, 1e-3 * fill).rim_profile()
            result = run_episode(liquid, plans[method], glass)
            row.append(result.record["residual_elevation_mm"])
        print(f"{method:12} " + " ".join(f"{v:9.2e}" for v in row))


def _fastest(model) -> None:
    from sloshtray.control.plan_limits import fastest_plan
    from sloshtray.sim.robot.feasibility import RobotFeasibility

    check = RobotFeasibility(model, load_container("martini").rim_profile())
    print("\nfastest on the UR3e (robot limits only)")
    durations = {}
    for method in ("tray", "tray-robust"):
        durations[method], bound = fastest_plan(
            model,
            method,
            distance=0.45,
            max_pitch=1.5,
            max_acceleration=100.0,
            sample_rate=check.sample_rate,
            check=check,
        )
        print(f"  {method:12} {durations[method]:.3f} s, bounded by {bound.describe()}")
    print(f"  ratio {durations['tray-robust'] / durations['tray']:.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mujoco", action="store_true")
    parser.add_argument("--fastest", action="store_true")
    args = parser.parse_args()
    container = load_container("martini")
    model = load_model("martini")
    fills = [refilled_model(container, 1e-3 * d, model.n_pendulums) for d in FILLS_MM]
    plans = {m: plan_maneuver(model, method=m) for m in METHODS}
    print("residual wall elevation [mm], linear check, nominal plan on the model of fill h + δ")
    print(f"{'δ [mm]':12} " + " ".join(f"{d:>+9d}" for d in FILLS_MM))
    tables = {}
    for zeta in (0.0, 0.01):
        table = {m: residual_curve(plans[m].trajectory, fills, zeta) for m in METHODS}
        tables[zeta] = table
        print(f"damping {zeta:g}")
        for method in METHODS:
            print(f"{method:12} " + " ".join(f"{v:9.2e}" for v in table[method]))
    print("goals (damping 0):")
    _goals(tables[0.0], plans)
    errors = np.linspace(-0.2, 0.2, 81)
    frequency_models = [with_frequency_error(model, e) for e in errors]
    upright = residual_curve(plans["upright"].trajectory, frequency_models)
    print("insensitivity band of the first frequency (5 % of upright), damping 0:")
    for method in METHODS[:-1]:
        curve = residual_curve(plans[method].trajectory, frequency_models)
        low, high, _ = insensitivity_band(errors, curve, upright)
        print(
            f"  {method:12} {100 * low:+6.2f} .. {100 * high:+6.2f} %  width {100 * (high - low):.2f} %"
        )
    tray = best_of(lambda: plan_maneuver(model, method="tray"), 20)
    robust = best_of(lambda: plan_maneuver(model, method="tray-robust"), 20)
    print(
        f"planning time (with the linear check): tray {1e3 * tray:.1f} ms, tray-robust "
        f"{1e3 * robust:.1f} ms, ratio {robust / tray:.2f}"
    )
    if args.mujoco:
        _mujoco(model, container, plans)
    if args.fastest:
        _fastest(model)


if __name__ == "__main__":
    with one_blas_thread():
        main()
