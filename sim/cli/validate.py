"""``sloshtray validate MODEL``: the pendulum model against the FE model on the planned maneuver.

MODEL is a container (identified first, cached) or a pendulum-model JSON whose ``container.source``
names the container, since the FE model is needed. The maneuver is planned as ``sloshtray plan`` does
(default: the paper's 0.45 m in 1.6 s on the virtual tray), then both models are driven by it.
"""

from __future__ import annotations

import argparse
import sys

from sloshtray import defaults
from sloshtray.control.plan_options import add_plan_arguments, move_distance, plan_from_arguments
from sloshtray.defaults import HHT_ALPHA, MODEL_KINDS, STEPS_PER_PERIOD
from sloshtray.files import check_outputs, check_plot_path, write_json

NAME = "validate"
HELP = "check the pendulum model against an FE transient of the planned maneuver (paper Figs. 9-10)"

_REPORTED = (
    ("force_nrmse", "force NRMSE", ""),
    ("torque_nrmse", "torque NRMSE (dynamic)", ""),
    ("peak_elevation_mm", "FE peak elevation", "mm"),
    ("residual_elevation_mm", "FE residual elevation", "mm"),
    ("pendulum_peak_elevation_mm", "pendulum peak elevation", "mm"),
    ("pendulum_residual_elevation_mm", "pendulum residual elevation", "mm"),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL, the plan options of ``sloshtray plan``, the FE settings and the outputs."""
    parser.add_argument("model", metavar="MODEL", help="container preset/file or model JSON")
    add_plan_arguments(parser, sample_rate=defaults.VALIDATE_SAMPLE_RATE)
    parser.add_argument(
        "--fe",
        choices=MODEL_KINDS,
        default=None,
        help="FE model kind (default: axisymmetric for an axisymmetric container, else 3d)",
    )
    parser.add_argument("--mesh-size", type=float, default=None, help="FE mesh size [m]")
    parser.add_argument("--alpha", type=float, default=HHT_ALPHA, help="HHT-α in [-1/3, 0]")
    parser.add_argument(
        "--steps-per-period",
        type=int,
        default=STEPS_PER_PERIOD,
        help="time steps per period of the highest mode of interest",
    )
    parser.add_argument(
        "--route",
        choices=("condensed", "direct"),
        default="condensed",
        help="integrate the condensed surface modes (fast) or the sparse DAE (large meshes)",
    )
    parser.add_argument("--json", metavar="FILE", help="write the metrics as one flat JSON record")
    parser.add_argument("--plot", metavar="FILE", help="force, torque and elevation (Fig. 9)")
    parser.add_argument("--snapshots", metavar="FILE", help="surface elevation snapshots (Fig. 10)")


def run(args: argparse.Namespace) -> int:
    """Plan, run both models, print the figures of merit and write the requested files."""
    from sloshtray.control.validation.fe_check import validate_plan
    from sloshtray.control.validation.plot import plot_snapshots
    from sloshtray.identification.fe.model import build_fe_model
    from sloshtray.identification.fe.model_kind import default_model_kind
    from sloshtray.identification.model_source import resolve

    check_outputs(
        {"--json": args.json, "--plot": args.plot, "--snapshots": args.snapshots},
        {"MODEL": args.model},
    )
    check_plot_path("--plot", args.plot)
    check_plot_path("--snapshots", args.snapshots)
    model, container = resolve(args.model, "validate needs to build the FE model")
    plan = plan_from_arguments(model, args)
    kind = args.fe or default_model_kind(container)
    fe_model = build_fe_model(container, kind, mesh_size=args.mesh_size)
    result = validate_plan(
        model,
        fe_model,
        plan,
        alpha=args.alpha,
        steps_per_period=args.steps_per_period,
        route=args.route,
        progress=sys.stderr.isatty(),
    )
    record = {"model": args.model, "container": container.name, **result.to_record()}
    for key, label, unit in _REPORTED:
        value = record[key]
        text = "n/a (the model has no elevation output)" if value is None else f"{value:.4g} {unit}"
        print(f"{label:<30} {text}")
    title = f"{container.name}: {args.method}, {move_distance(args):g} m in {plan.duration:g} s"
    if args.json:
        write_json(args.json, record, schema="sloshtray.validation/1")
    if args.plot:
        result.plot(args.plot, title)
    if args.snapshots:
        plot_snapshots(args.snapshots, result.fe, title)
    return 0
