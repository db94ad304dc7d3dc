"""``sloshtray robustness MODEL``: sensitivity curves of every method, as input shaping draws them.

Plans each method once on MODEL, then runs the same trajectory (the linear check) on models with the
first frequency off by ε (control.sensitivity) and, with ``--fill-error``, on models re-identified at
fill h + δ (control.fill_error; cached), each pendulum damped by every ratio of ``--damping``. Prints
the insensitivity band per method (residual below 5 % of upright's at the same error) and the fill
table; ``--json`` / ``--csv`` write the curves, ``--plot`` draws them. Outputs are checked first.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
from typing import Any

from sloshtray import defaults
from sloshtray.defaults import METHODS
from sloshtray.errors import InputError
from sloshtray.files import atomic_output, check_outputs, check_plot_path, csv_header, write_json

NAME = "robustness"
HELP = "sensitivity curves: residual slosh against frequency and fill error, per method"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL, the error grids, the methods, damping, the task and the outputs."""
    d = defaults
    parser.add_argument("model", metavar="MODEL", help="model JSON, or container preset/file")
    parser.add_argument(
        "--frequency-error",
        default="-0.2:0.2:81",
        metavar="LIST",
        help="relative errors of the first frequency (-0.2:0.2:81)",
    )
    parser.add_argument(
        "--fill-error", metavar="LIST", help="fill errors [mm], re-identified (e.g. -5:5:11)"
    )
    parser.add_argument("--method", default=",".join(METHODS), metavar="LIST", help="methods (all)")
    parser.add_argument("--damping", default="0,0.01", metavar="LIST", help="ratios (0,0.01)")
    parser.add_argument("--distance", type=float, default=d.DISTANCE, help="move length [m]")
    parser.add_argument("--duration", type=float, default=d.DURATION, help="move duration [s]")
    parser.add_argument("--tray-mass", type=float, default=d.TRAY_MASS, help="m_T [kg]")
    parser.add_argument("--pivot-height", type=float, default=d.PIVOT_HEIGHT, help="L_P [m]")
    parser.add_argument("--control-modes", type=int, default=d.CONTROL_MODES, help="N'")
    parser.add_argument("--json", metavar="FILE", help="write the curves and bands as JSON")
    parser.add_argument("--csv", metavar="FILE", help="write the curves as one CSV table")
    parser.add_argument("--plot", metavar="FILE", help="plot the sensitivity curves")


def _finite_list(text: str, option: str) -> list[float]:
    from sloshtray.sim.sweep.grid import parse_number_list

    values = parse_number_list(text, option)
    bad = [v for v in values if not math.isfinite(v)]
    if bad:
        raise InputError(f"The option {option} lists {bad[0]!r}; every value must be finite.")
    return values


def _fill_models(args: argparse.Namespace, model: Any, fill_errors_mm: list[float]) -> list[Any]:
    """The models re-identified at every fill error (all refused up front if one is impossible)."""
    if not fill_errors_mm:
        return []
    from tqdm import tqdm

    from sloshtray.control.fill_error import refilled, refilled_model
    from sloshtray.identification.geometry.container import load_container
    from sloshtray.identification.model_source import container_spec

    needed_for = "--fill-error needs to refill the container"
    container = load_container(container_spec(args.model, model.container, needed_for))
    for error in fill_errors_mm:
        refilled(container, 1e-3 * error)
    show = sys.stderr.isatty()
    return [
        refilled_model(container, 1e-3 * error, model.n_pendulums)
        for error in tqdm(fill_errors_mm, desc="identify", unit="fill", disable=not show)
    ]


def _record(args: argparse.Namespace) -> dict[str, Any]:
    """Plan, perturb, check: the whole result as a JSON-ready dict."""
    import numpy as np

    from sloshtray.control.planner import plan_maneuver
    from sloshtray.control.sensitivity import (
        insensitivity_band,
        residual_curve,
        with_frequency_error,
    )
    from sloshtray.identification.model_source import load_model
    from sloshtray.sim.sweep.grid import parse_method_list

    frequency_errors = _finite_list(args.frequency_error, "--frequency-error")
    fill_errors = [] if args.fill_error is None else _finite_list(args.fill_error, "--fill-error")
    methods = parse_method_list(args.method, METHODS)
    damping = _finite_list(args.damping, "--damping")
    if any(not 0 <= z < 1 for z in damping):
        raise InputError(f"The option --damping lists {damping}; each ratio must lie in [0, 1).")
    model = load_model(args.model)
    frequency_models = [with_frequency_error(model, e) for e in frequency_errors]
    fill_models = _fill_models(args, model, fill_errors)
    task = {
        "distance": args.distance,
        "duration": args.duration,
        "tray_mass": args.tray_mass,
        "pivot_height": args.pivot_height,
        "control_modes": args.control_modes,
    }
    plans = {
        m: plan_maneuver(model, method=m, **task) for m in dict.fromkeys(["upright", *methods])
    }
    curves: dict[str, Any] = {}
    for method, plan in plans.items():
        entry: dict[str, Any] = {"max_pitch": plan.summary.max_pitch, "frequency": {}, "fill": {}}
        for zeta in damping:
            key = f"{zeta:g}"
            entry["frequency"][key] = residual_curve(plan.trajectory, frequency_models, zeta)
            entry["fill"][key] = residual_curve(plan.trajectory, fill_models, zeta)
        curves[method] = entry
    for method in methods:
        bands = {}
        for key, values in curves[method]["frequency"].items():
            low, high, closed = insensitivity_band(
                frequency_errors, values, curves["upright"]["frequency"][key]
            )
            bands[key] = {"low": low, "high": high, "width": high - low, "closed": closed}
        curves[method]["insensitivity"] = bands
    result = [
        v
        for entry in curves.values()
        for kind in ("frequency", "fill")
        for v in entry[kind].values()
    ]
    if not all(np.all(np.isfinite(v)) for v in result):
        raise InputError("The sensitivity check gives non-finite residuals for this model.")
    first = model.natural_frequencies[0]
    return {
        "model": args.model,
        **task,
        "damping": damping,
        "frequency_errors": frequency_errors,
        "fill_errors_mm": fill_errors,
        "fill_frequency_shift": [float(m.natural_frequencies[0] / first - 1) for m in fill_models],
        "methods": {
            m: {
                k: (
                    {z: np.asarray(c).tolist() for z, c in v.items()}
                    if k in ("frequency", "fill")
                    else v
                )
                for k, v in curves[m].items()
            }
            for m in methods
        },
    }


def _print(record: dict[str, Any]) -> None:
    print(
        f"{'method':13} {'pitch [rad]':>11}  insensitivity band of the first frequency (5 % of upright)"
    )
    for method, entry in record["methods"].items():
        bands = "   ".join(
            f"ζ {z}: {100 * b['low']:+.2f}..{100 * b['high']:+.2f} %"
            + ("" if b["closed"] else " (grid end)")
            for z, b in entry["insensitivity"].items()
        )
        print(f"{method:13} {entry['max_pitch']:11.4f}  {bands}")
    if record["fill_errors_mm"]:
        zeta = next(iter(next(iter(record["methods"].values()))["fill"]))
        print(f"\nresidual wall elevation [mm] against the fill error [mm], ζ {zeta}")
        print(f"{'method':13} " + " ".join(f"{e:>+9.3g}" for e in record["fill_errors_mm"]))
        for method, entry in record["methods"].items():
            print(f"{method:13} " + " ".join(f"{v:9.2e}" for v in entry["fill"][zeta]))


def _csv_text(record: dict[str, Any]) -> str:
    """One row per (kind, error, method, damping)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    numeric = ["error", "damping", "residual_elevation_mm"]
    out.write(csv_header("sloshtray.robustness-table/1", {}, numeric))
    writer.writerow(["kind", "error", "method", "damping", "residual_elevation_mm"])
    for method, entry in record["methods"].items():
        for kind, errors in (
            ("frequency", record["frequency_errors"]),
            ("fill_mm", record["fill_errors_mm"]),
        ):
            for zeta, values in entry["frequency" if kind == "frequency" else "fill"].items():
                for error, value in zip(errors, values, strict=True):
                    writer.writerow([kind, repr(error), method, zeta, repr(value)])
    return out.getvalue()


def run(args: argparse.Namespace) -> int:
    """Compute everything, print, then write the requested files."""
    check_outputs(
        {"--json": args.json, "--csv": args.csv, "--plot": args.plot}, {"MODEL": args.model}
    )
    check_plot_path("--plot", args.plot)
    record = _record(args)
    _print(record)
    if args.plot:
        from sloshtray.control.sensitivity_plot import plot_sensitivity

        plot_sensitivity(record, args.plot)
    if args.csv:
        with atomic_output(args.csv) as handle:
            handle.write(_csv_text(record))
    if args.json:
        write_json(args.json, record, schema="sloshtray.robustness/1")
    return 0
