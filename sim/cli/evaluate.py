"""``sloshtray evaluate TRAJECTORY MODEL``: the linear check of an existing trajectory on any model.

Reads a ``plan --out`` CSV, runs every pendulum of MODEL under its container motion (the planner's own
check, :func:`~sloshtray.control.trajectory_check.evaluate_trajectory`) and prints the residual and peak
per mode and of the wall elevation, as ``plan`` does for its own model. ``--json`` writes the figures,
``--plot`` the elevation and the mode amplitudes over time. Outputs are checked before any work.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from sloshtray.errors import InputError
from sloshtray.files import check_outputs, check_plot_path, save_figure, write_json

if TYPE_CHECKING:  # the declarations stay light: numpy and the model load when the command runs
    from sloshtray.identification.pendulum_model import PendulumModel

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


def _plot(model: PendulumModel, trajectory: Any, path: str) -> None:
    """Wall elevation and the pendulum amplitudes over time (log), the end of the move marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from sloshtray.control.plan_summary import wall_elevation
    from sloshtray.control.slosh_measures import amplitude as mode_amplitude

    t = trajectory.t
    amplitude = mode_amplitude(trajectory.angles, trajectory.angle_rates, model.natural_frequencies)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    if model.elevation is not None:
        axes[0].plot(t, 1e3 * wall_elevation(model, trajectory))
    axes[0].set_ylabel(r"wall elevation $\Delta\eta$ [mm]")
    for i in range(amplitude.shape[1]):
        axes[1].semilogy(t, np.maximum(amplitude[:, i], 1e-14), label=f"mode {i + 1}")
    axes[1].set_ylabel("amplitude [rad]")
    axes[1].set_xlabel("time [s]")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.axvline(trajectory.duration, color="0.6", lw=0.8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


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
        _plot(model, rechecked(model, trajectory, damping), args.plot)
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
