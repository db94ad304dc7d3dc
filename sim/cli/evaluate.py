"""``sloshtray evaluate TRAJECTORY MODEL``: the linear check of an existing trajectory on any model.

Reads a ``plan --out`` CSV, runs every pendulum of MODEL under its container motion (the planner's own
check, :func:`~sloshtray.control.trajectory_check.evaluate_trajectory`) and prints the residual and peak
per mode and of the wall elevation, as ``plan`` does for its own model. ``--json`` writes the figures,
``--plot`` the elevation and the mode amplitudes over time. Outputs are checked before any work.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from sloshtray.errors import InputError
from sloshtray.files import check_outputs, check_plot_path, write_json

NAME = "evaluate"
HELP = "run an existing trajectory CSV (plan --out) on any model: residual and peak slosh"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """TRAJECTORY, MODEL, --damping, --json, --plot."""
    parser.add_argument("trajectory", metavar="TRAJECTORY", help="trajectory CSV (plan --out)")
    parser.add_argument("model", metavar="MODEL", help="model JSON, or container preset/file")
    parser.add_argument(
        "--damping", type=float, default=0.0, help="damping ratio of every pendulum (0)"
    )
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    parser.add_argument("--plot", metavar="FILE", help="plot elevation and mode amplitudes")


def _format(values: Any) -> str:
    return "-" if values is None else " ".join(f"{v:9.2e}" for v in values)


def run(args: argparse.Namespace) -> int:
    """Read, check, print, then write the requested files."""
    import numpy as np

    from sloshtray.control.trajectory import read_csv
    from sloshtray.control.trajectory_check import evaluate_trajectory, rechecked
    from sloshtray.identification.model_source import load_model

    check_outputs(
        {"--json": args.json, "--plot": args.plot},
        {"TRAJECTORY": args.trajectory, "MODEL": args.model},
    )
    check_plot_path("--plot", args.plot)
    if not math.isfinite(args.damping) or not 0 <= args.damping < 1:
        raise InputError(f"The damping ratio must lie in [0, 1), not {args.damping!r}.")
    model = load_model(args.model)
    trajectory = read_csv(args.trajectory, model.g)
    damping = np.full(model.n_pendulums, args.damping)
    figures = evaluate_trajectory(model, trajectory, damping)
    if figures["residual_rad"] is None:
        raise InputError(
            f"The trajectory in {args.trajectory!r} ends with its move: it has no rest after it "
            "to measure a residual in (plan with a hold)."
        )
    numbers = [*figures["residual_rad"], *figures["peak_rad"]]
    if not np.all(np.isfinite(numbers)):
        raise InputError(f"The check of {args.trajectory!r} on this model gives non-finite slosh.")
    print(
        f"trajectory        {args.trajectory}: {trajectory.duration:.4g} s move, "
        f"{trajectory.hold:.4g} s after it, L_P {1e3 * trajectory.pivot_height:.4g} mm"
    )
    print(
        f"model             {args.model}: {model.n_pendulums} pendulums, "
        f"f1 {model.natural_frequencies[0] / (2 * math.pi):.5g} Hz, damping {args.damping:g}"
    )
    print(f"peak [rad]        {_format(figures['peak_rad'])}")
    print(f"residual [rad]    {_format(figures['residual_rad'])}")
    if figures["residual_elevation_mm"] is not None:
        print(
            f"elevation [mm]    peak {figures['peak_elevation_mm']:.3g}, "
            f"residual {figures['residual_elevation_mm']:.3g}"
        )
    if args.plot:
        from sloshtray.control.plan_plot import plot_evaluation

        title = f"{args.trajectory} on {model.container.get('name', args.model)}"
        plot_evaluation(model, rechecked(model, trajectory, damping), args.plot, title)
    if args.json:
        record = {
            "trajectory": args.trajectory,
            "model": args.model,
            "damping": args.damping,
            "duration": trajectory.duration,
            "pivot_height": trajectory.pivot_height,
            **{k: np.asarray(v).tolist() if v is not None else None for k, v in figures.items()},
        }
        write_json(args.json, record, schema="sloshtray.evaluation/1")
    return 0
