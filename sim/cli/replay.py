"""``sloshtray replay``: the pendulum model against measured sloshing heights of a robot-carried glass.

    sloshtray replay TRAJECTORY_CSV [--height HEIGHT_CSV] --container cylinder49 [--json FILE]
                     [--plot FILE]
    sloshtray replay FOLDER --container cylinder49 [--json FILE] [--plot DIR] [--table FILE]

A FOLDER is read as pairs ``<stem>_trajectory.csv`` / ``<stem>_height.csv`` (the AntiSloshing format,
``assets/data/antisloshing/``). Every output is computed first and written whole, so bad input leaves
no file behind.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from sloshtray.errors import InputError
from sloshtray.files import (
    atomic_output,
    check_finite,
    check_outputs,
    check_plot_path,
    write_json,
)

if TYPE_CHECKING:  # the declarations stay light: the models load when the command runs
    from sloshtray.sim.replay.measured_trace import MeasuredTrace
    from sloshtray.sim.replay.trace_comparison import TraceComparison

NAME = "replay"
HELP = (
    "replay measured robot trajectories through the pendulum model and compare the sloshing height"
)
SCHEMA = "sloshtray.replay/2"  # 2: the heights in mm, named _mm


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The command's options."""
    parser.add_argument("trajectory", help="a *_trajectory.csv file, or a folder of pairs (batch)")
    parser.add_argument("--height", help="the measured *_height.csv of the trajectory")
    parser.add_argument("--container", default="cylinder49", help="container preset or file")
    parser.add_argument(
        "--model",
        choices=("auto", "identified", "analytic"),
        default="auto",
        help="identified by FE, the analytic cylinder model, or auto: identified when the FE "
        "identification is available, else analytic (default)",
    )
    parser.add_argument("--pendulums", type=int, default=3, help="number of pendulums N")
    parser.add_argument(
        "--damping",
        default="stokes",
        help="stokes (boundary-layer estimate, default), fitted (mode 1 from the measured decay, "
        "the others Stokes), none, or a comma-separated list of ζ_i",
    )
    parser.add_argument(
        "--tracked-point-height",
        type=float,
        default=0.0,
        help="height [m] of the trajectory's point above the undisturbed free surface (not in the "
        "data; default 0: the point is the free-surface centre)",
    )
    parser.add_argument("--json", help="write the per-trace records and the summary here")
    parser.add_argument("--plot", help="PNG file (one trace) or folder (batch) for the figures")
    parser.add_argument("--table", help="batch: write the Markdown summary table here")


def run(args: argparse.Namespace) -> int:
    """Replay one trace or a folder; print the figures; write JSON, plots and table if asked."""
    from sloshtray.sim.replay.measured_trace import find_pairs, load_trace
    from sloshtray.sim.replay.run import make_setup, replay_traces, resolve_model

    if args.pendulums < 1:
        raise InputError(f"--pendulums must be at least 1, not {args.pendulums}.")
    source = Path(args.trajectory)
    batch = source.is_dir()
    if batch and args.height:
        raise InputError("--height goes with one trajectory file, not with a folder.")
    if not batch and args.table:
        raise InputError("--table goes with a folder of traces (batch mode).")
    pairs = find_pairs(source) if batch else [(source, Path(args.height) if args.height else None)]
    _check_outputs(args, pairs)
    traces = [load_trace(t, h) for t, h in pairs]  # every file is checked before any work
    model, origin = resolve_model(args.container, args.pendulums, args.model)
    setup = make_setup(model, origin, args.damping, args.tracked_point_height)
    result = replay_traces(setup, traces)
    record = result.to_record()
    check_finite(record)  # before a line is printed
    misaligned = [_shift_warning(t.trace, t.comparison) for t in result.traces]
    for one in result.traces:
        print(line_of(one.comparison))
    if batch:
        print(result.table())
    if args.json:
        write_json(args.json, record, schema=SCHEMA)
    if args.plot:
        result.plot(args.plot)
    if args.table:
        with atomic_output(args.table) as handle:
            handle.write(result.table() + "\n")
    return MISALIGNED if any(misaligned) else 0


def _check_outputs(args: argparse.Namespace, pairs: list[tuple[Path, Path | None]]) -> None:
    """Every output of the command checked against the others and the inputs, before any work."""
    from sloshtray.sim.replay.measured_trace import stem_of
    from sloshtray.sim.replay.plot import plot_paths

    outputs: dict[str, str | Path | None] = {"--json": args.json, "--table": args.table}
    if args.plot and Path(args.trajectory).is_dir():
        stems = [stem_of(trajectory) for trajectory, _ in pairs]
        paths, summary = plot_paths(Path(args.plot), stems)
        outputs.update({f"--plot ({s})": p for s, p in zip(stems, paths, strict=True)})
        outputs["--plot (summary)"] = summary
    else:
        outputs["--plot"] = args.plot
        check_plot_path("--plot", args.plot)
    inputs: dict[str, str | Path | None] = {"--container": args.container}
    for trajectory, height in pairs:
        inputs[f"TRAJECTORY '{trajectory}'"] = trajectory
        inputs[f"--height '{height}'"] = height
    check_outputs(outputs, inputs)


MISALIGNED = 3
"""Exit status when a fitted time shift is longer than the recording: the comparison is void."""


def _shift_warning(trace: MeasuredTrace, comparison: TraceComparison) -> bool:
    """Warn (and say so) when the fitted shift exceeds the length of the measured recording."""
    if comparison.shift is None or not trace.has_height:
        return False
    length = float(trace.height_t[-1] - trace.height_t[0])
    if abs(comparison.shift) <= length:
        return False
    print(
        f"sloshtray replay: warning: {comparison.stem}: the fitted time shift "
        f"{comparison.shift:.3g} s is longer than the {length:.3g} s recording, so its comparison "
        "means nothing; exit status 3.",
        file=sys.stderr,
    )
    return True


def line_of(c: TraceComparison) -> str:
    """One printed line per trace (heights in mm)."""
    text = f"{c.stem}: peak predicted {c.peak_predicted * 1e3:.1f} mm"
    if c.peak_measured is None:
        return text + f", residual {c.residual_predicted * 1e3:.2f} mm"

    def number(value: float | None, digits: int) -> str:
        return "–" if value is None else f"{value:.{digits}f}"

    return (
        text + f", measured {c.peak_measured * 1e3:.1f} mm; NRMSE motion "
        f"{number(c.nrmse_motion, 2)}, decay {number(c.nrmse_decay, 2)}; f1 decay measured "
        f"{number(c.decay_frequency_measured_hz, 3)} Hz, model {c.model_frequency_hz:.3f} Hz; "
        f"shift {c.shift:.3f} s (r = {c.alignment_correlation:.2f})"
    )
