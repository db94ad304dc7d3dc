"""`sloshtray sweep`: plan (and optionally simulate) a grid of tray masses and durations.

``--task FILE|PRESET`` sweeps a task in 3-D instead of the straight line: its path (the ``distance_mm``
column holds the path's length), the grid's durations, tray masses, pivot heights and methods (tray,
tray-untuned, upright), plan only or with ``--sim``; rows as they finish, resumable on the same task.
"""

from __future__ import annotations

import argparse
import os
import sys

from sloshtray.defaults import DISTANCE, METHODS
from sloshtray.errors import InputError
from sloshtray.files import check_outputs, check_plot_path
from sloshtray.sim.robot.robot_options import add_robot_arguments, robot_from_arguments

NAME = "sweep"
HELP = "sweep tray mass and duration (and distance, pivot height, method) into a resumable CSV"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The sweep's options (LIST = comma-separated values or start:stop:count)."""
    parser.add_argument(
        "model", metavar="MODEL", help="pendulum-model JSON or container preset/path"
    )
    parser.add_argument("--tray-mass", required=True, metavar="LIST", help="tray masses m_T [kg]")
    parser.add_argument("--duration", required=True, metavar="LIST", help="move durations [s]")
    parser.add_argument(
        "--distance", default=None, metavar="LIST", help="distances [m] (0.45; not with --task)"
    )
    parser.add_argument(
        "--task",
        metavar="FILE",
        help="sweep a task in 3-D (preset or TOML file) instead of the line",
    )
    parser.add_argument(
        "--pivot-height", default="0.234", metavar="LIST", help="pivot heights L_P [m]"
    )
    parser.add_argument("--method", default="tray", metavar="LIST", help=f"of {', '.join(METHODS)}")
    parser.add_argument("--control-modes", type=int, default=2, help="modes N' in the controller")
    parser.add_argument("--pendulums", type=int, default=3, help="N when MODEL is a container")
    parser.add_argument("--sim", action="store_true", help="also run each MuJoCo episode")
    add_robot_arguments(parser)
    parser.add_argument("--fe", action="store_true", help="also run each FE time integration")
    parser.add_argument("--out", default="sweep.csv", help="CSV file, appended and resumed")
    parser.add_argument("--plot", metavar="FILE", help="heat maps over (tray mass, duration)")
    parser.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="local processes (default: cores)"
    )
    parser.add_argument("--dask", metavar="ADDRESS", help="dask.distributed scheduler address")
    parser.add_argument("--progress", action="store_true", help="progress bar even when piped")


def _task_sweep(args: argparse.Namespace) -> tuple[str, list[float]]:
    """The task's file (absolute: workers load it) and its path length as the distance column."""
    if args.distance is not None:
        raise InputError("--distance is for the straight line; the task --task gives its path.")
    if args.fe:
        raise InputError("--fe checks the straight line only; it cannot be swept with --task.")
    from sloshtray.control.task.task import load_task, task_file

    task = load_task(args.task)
    return str(task_file(args.task).resolve()), [round(task.path.length, 12)]


def run(args: argparse.Namespace) -> int:
    """Run the sweep, write rows as they finish, then the optional plot."""
    from sloshtray.control.tray_system import check_tray
    from sloshtray.identification.model_json import model_to_dict
    from sloshtray.identification.model_source import container_spec, load_model
    from sloshtray.sim.sweep.grid import parse_method_list, parse_number_list, sweep_points
    from sloshtray.sim.sweep.point import SweepOptions, open_sweep_store
    from sloshtray.sim.sweep.result import SweepResult
    from sloshtray.sim.sweep.runner import run_sweep

    check_outputs({"--out": args.out, "--plot": args.plot}, {"MODEL": args.model})
    check_plot_path("--plot", args.plot)
    if args.workers < 1:
        raise InputError(f"The option --workers must be at least 1, not {args.workers}.")
    task_path, methods = None, METHODS
    distances = (
        [DISTANCE] if args.distance is None else parse_number_list(args.distance, "--distance")
    )
    if args.task is not None:
        from sloshtray.control.task.spatial_plan import SPATIAL_METHODS

        task_path, distances = _task_sweep(args)
        methods = SPATIAL_METHODS
    points = sweep_points(
        parse_number_list(args.tray_mass, "--tray-mass", positive=True),
        parse_number_list(args.duration, "--duration", positive=True),
        distances,
        parse_number_list(args.pivot_height, "--pivot-height", positive=True),
        parse_method_list(args.method, methods),
    )
    # a tray beyond the planner's bounds fails every point: refused first, once per tray
    for pivot_height, tray_mass in dict.fromkeys((p.pivot_height, p.tray_mass) for p in points):
        check_tray(pivot_height, tray_mass)
    model = load_model(args.model, n_pendulums=args.pendulums)
    if args.sim or args.fe:  # every point would fail on it: refused before any point runs
        container_spec(args.model, model.container, "--sim and --fe need")
    robot = robot_from_arguments(args)  # checked before any work
    options = SweepOptions(
        sim=args.sim,
        fe=args.fe,
        control_modes=args.control_modes,
        robot=robot.spec,
        flange_site=args.flange_site,
        task=task_path,
    )
    record = model_to_dict(model)
    with open_sweep_store(args.out, record, options) as store:
        computed, skipped = run_sweep(
            record,
            points,
            store,
            options,
            workers=args.workers,
            dask_address=args.dask,
            progress=True if args.progress else None,
        )
    result = SweepResult.read(args.out)
    failed = int(result.failed.sum())
    print(
        f"{len(points)} points: {computed} computed, {skipped} already in {args.out}; "
        f"{failed} with an error recorded",
        file=sys.stderr,
    )
    if args.plot:
        result.plot(args.plot)
    if failed:
        print(
            f"sloshtray sweep: {failed} of {len(result)} points failed (their rows hold the error); "
            "exit status 1",
            file=sys.stderr,
        )
        return 1
    return 0
