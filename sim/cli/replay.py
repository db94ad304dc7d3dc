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
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sloshtray.errors import InputError
from sloshtray.files import atomic_output, check_outputs, check_plot_path, write_json

if TYPE_CHECKING:  # the declarations stay light: numpy and the models load when the command runs
    import numpy as np

    from sloshtray.identification.pendulum_model import PendulumModel
    from sloshtray.sim.replay.drive import Replay
    from sloshtray.sim.replay.measured_trace import MeasuredTrace
    from sloshtray.sim.replay.trace_comparison import TraceComparison

NAME = "replay"
HELP = (
    "replay measured robot trajectories through the pendulum model and compare the sloshing height"
)
SCHEMA = "sloshtray.replay/1"
ABOVE_SURFACE = 0.08  # [m] the alternative tracked point above the free surface (sensitivity)


@dataclass(frozen=True)
class Setup:
    """What every trace is replayed with: the model, its source and the assumptions."""

    model: PendulumModel
    source: str
    damping: str
    tracked_point_height: float
    stokes: np.ndarray | None  # None unless the container is an upright cylinder
    analytic: PendulumModel | None  # the closed-form model when ``model`` is an identified cylinder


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


def analytic_model(spec: str, n: int) -> PendulumModel:
    """The closed-form model of the upright cylinder that container ``spec`` is."""
    import numpy as np

    from sloshtray.identification.analytic import cylinder_model
    from sloshtray.identification.geometry.container import load_container

    container = load_container(spec)
    radius, depth = container.free_surface_radius, container.fill_height
    if abs(container.volume - np.pi * radius**2 * depth) > 1e-6 * container.volume:
        raise InputError(
            f"The container '{spec}' is not an upright cylinder, so it has no analytic model; "
            "use --model identified."
        )
    return cylinder_model(radius, depth, n, density=container.density, g=container.g)


def resolve_model(spec: str, n: int, source: str) -> tuple[PendulumModel, str]:
    """The model and a word on where it came from."""
    from sloshtray.identification.model_source import is_model_file, load_model

    if source == "analytic":
        return analytic_model(spec, n), "analytic"
    try:
        return load_model(spec, n), "identified"
    except InputError as exc:
        if source == "identified" or is_model_file(spec):
            raise
        print(f"sloshtray replay: note: {exc} Using the analytic cylinder model.", file=sys.stderr)
        return analytic_model(spec, n), "analytic"


def damping_ratios(setup: Setup, fitted: float | None) -> np.ndarray:
    """ζ_i for the pendulums from the ``--damping`` choice (``fitted``: mode 1 from the decay)."""
    import numpy as np

    n = setup.model.n_pendulums
    if setup.damping == "stokes":
        if setup.stokes is None:
            raise InputError(
                f"The Stokes estimate is for an upright cylinder and "
                f"'{setup.model.container.get('name')}' is not one; give --damping none or ratios."
            )
        return setup.stokes
    if setup.damping == "none":
        return np.zeros(n)
    if setup.damping == "fitted":
        zeta = np.zeros(n) if setup.stokes is None else setup.stokes.copy()
        if fitted is not None:
            zeta[0] = fitted
        return zeta
    try:
        values = np.array([float(v) for v in setup.damping.split(",")])
    except ValueError:
        raise InputError(
            f"--damping '{setup.damping}' is not stokes, fitted, none or numbers."
        ) from None
    if values.size != n or not np.all((values >= 0) & (values < 1)) or "_" in setup.damping:
        raise InputError(
            f"--damping '{setup.damping}' must hold {n} ratios in [0, 1), one per pendulum."
        )
    return values


def run_trace(setup: Setup, trace: MeasuredTrace) -> tuple[Replay, TraceComparison, dict[str, Any]]:
    """Replay one trace with the chosen assumptions, compare, and redo it under the alternatives."""
    from sloshtray.sim.replay.drive import container_size, replay
    from sloshtray.sim.replay.trace_comparison import compare

    def once(
        model: PendulumModel, height: float, zeta: np.ndarray, exact_tilt: bool = True
    ) -> tuple[Replay, TraceComparison]:
        prediction = replay(model, trace, height, zeta, exact_tilt=exact_tilt)
        return prediction, compare(trace, prediction, float(model.natural_frequencies[0]))

    first_zeta = damping_ratios(setup, None)
    prediction, comparison = once(setup.model, setup.tracked_point_height, first_zeta)
    if setup.damping == "fitted":
        zeta = damping_ratios(setup, comparison.decay_damping_measured)
        prediction, comparison = once(setup.model, setup.tracked_point_height, zeta)
    else:
        zeta = first_zeta
    _, depth, _ = container_size(setup.model)
    variants = {
        "tracked point at the bottom": (setup.model, -depth, zeta, True),
        f"tracked point {ABOVE_SURFACE * 1e3:g} mm above": (setup.model, ABOVE_SURFACE, zeta, True),
    }
    variants["linearised tilt term R·φ"] = (setup.model, setup.tracked_point_height, zeta, False)
    variants["undamped"] = (setup.model, setup.tracked_point_height, 0 * zeta, True)
    if comparison.decay_damping_measured is not None and setup.damping != "fitted":
        fitted = zeta.copy()
        fitted[0] = comparison.decay_damping_measured
        variants["fitted damping"] = (setup.model, setup.tracked_point_height, fitted, True)
    if setup.analytic is not None:
        variants["analytic model"] = (setup.analytic, setup.tracked_point_height, zeta, True)
    sensitivity = {}
    for label, (model, height, z, exact) in variants.items():
        _, alternative = once(model, height, z, exact)
        sensitivity[label] = {
            key: getattr(alternative, key)
            for key in ("peak_predicted", "nrmse_motion", "nrmse_decay", "shift")
        }
    return prediction, comparison, sensitivity


def model_record(setup: Setup) -> dict[str, Any]:
    """What the JSON says about the model and the assumptions."""
    import numpy as np

    from sloshtray.sim.replay.drive import container_size
    from sloshtray.sim.replay.stokes_damping import mikishev_dorozhkin_damping

    radius, depth, cylinder = container_size(setup.model)
    return {
        "container": setup.model.container.get("name"),
        "source": setup.source,
        "pendulums": setup.model.n_pendulums,
        "frequencies_hz": (setup.model.natural_frequencies / (2 * np.pi)).tolist(),
        "radius": radius,
        "fill_height": depth,
        "damping": setup.damping,
        "stokes_damping": None if setup.stokes is None else setup.stokes.tolist(),
        "mikishev_dorozhkin_damping": (
            mikishev_dorozhkin_damping(radius, depth, g=setup.model.g) if cylinder else None
        ),
        "tracked_point_height": setup.tracked_point_height,
        "assumptions": [
            "linear potential theory: the vertical acceleration is neglected (it would modulate g)",
            "the liquid does not follow a twist about the container axis (inviscid, axisymmetric)",
            "height = max over the wall of cos θ·Δη_x + sin θ·Δη_y, tilt term R tan φ exact",
            "tracked point height above the free surface as given (not in the data)",
        ],
    }


def run(args: argparse.Namespace) -> int:
    """Replay one trace or a folder; print the figures; write JSON, plots and table if asked."""
    from sloshtray.identification.analytic import cylinder_model
    from sloshtray.sim.replay.drive import container_size
    from sloshtray.sim.replay.measured_trace import find_pairs, load_trace
    from sloshtray.sim.replay.plot import plot_summary, plot_trace
    from sloshtray.sim.replay.stokes_damping import stokes_damping
    from sloshtray.sim.replay.summary import markdown_table, summary_rows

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
    radius, depth, cylinder = container_size(model)
    setup = Setup(
        model=model,
        source=origin,
        damping=args.damping,
        tracked_point_height=args.tracked_point_height,
        stokes=stokes_damping(radius, depth, model.n_pendulums, g=model.g) if cylinder else None,
        analytic=None,
    )
    damping_ratios(setup, None)  # reject a bad --damping before the work
    if args.damping == "fitted" and not all(t.has_height for t in traces):
        raise InputError("--damping fitted needs a measured height for every trace.")
    if origin == "identified" and cylinder:
        setup = replace(setup, analytic=cylinder_model(radius, depth, model.n_pendulums))
    results = [run_trace(setup, trace) for trace in traces]
    comparisons = [c for _, c, _ in results]
    misaligned = [_shift_warning(t, c) for t, c in zip(traces, comparisons, strict=True)]
    rows = summary_rows(comparisons)
    table = markdown_table(rows)
    for comparison in comparisons:
        print(line_of(comparison))
    if batch:
        print(table)
    document = {
        "model": model_record(setup),
        "traces": [c.record() | {"sensitivity": s} for _, c, s in results],
        "summary": rows,
    }
    if args.json:
        write_json(args.json, document, schema=SCHEMA)
    if args.plot:
        if batch:
            folder = Path(args.plot)
            for trace, (prediction, comparison, _) in zip(traces, results, strict=True):
                plot_trace(folder / f"{trace.stem}.png", trace, prediction, comparison)
            plot_summary(folder / "summary.png", comparisons, rows)
        else:
            prediction, comparison, _ = results[0]
            plot_trace(args.plot, traces[0], prediction, comparison)
    if args.table:
        with atomic_output(args.table) as handle:
            handle.write(table + "\n")
    return MISALIGNED if any(misaligned) else 0


def _check_outputs(args: argparse.Namespace, pairs: list[tuple[Path, Path | None]]) -> None:
    """Every output of the command checked against the others and the inputs, before any work."""
    from sloshtray.sim.replay.measured_trace import stem_of

    outputs: dict[str, str | Path | None] = {"--json": args.json, "--table": args.table}
    if args.plot and Path(args.trajectory).is_dir():
        folder = Path(args.plot)
        for trajectory, _ in pairs:
            stem = stem_of(trajectory)
            outputs[f"--plot ({stem})"] = folder / f"{stem}.png"
        outputs["--plot (summary)"] = folder / "summary.png"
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
