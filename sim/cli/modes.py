"""``sloshtray modes CONTAINER``: the lowest sloshing modes of a container's liquid (Sect. 5.2).

Prints one row per mode (index, frequency, azimuthal order, whether sway/pitch excite it, pendulum
length g/ω² of eq. 12) and writes them as JSON with ``--json``.
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING, Any

from sloshtray.arguments import positive_float, positive_int
from sloshtray.defaults import MODEL_KINDS
from sloshtray.files import check_outputs, write_json

if TYPE_CHECKING:  # the declarations stay light: the FE stack is imported when the command runs
    from sloshtray.identification.fe.sloshing_modes import SloshingMode

NAME = "modes"
HELP = "compute the lowest sloshing modes of a container's liquid (FE eigen analysis)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The command's options."""
    parser.add_argument("container", metavar="CONTAINER", help="preset name or container TOML")
    parser.add_argument("--count", type=positive_int, default=30, help="number of modes (30)")
    parser.add_argument(
        "--model",
        choices=MODEL_KINDS,
        default=None,
        help="FE discretisation (default: axisymmetric where the container is, else 3d)",
    )
    parser.add_argument(
        "--mesh-size",
        type=positive_float,
        metavar="M",
        help="FE element size [m] (default: converged)",
    )
    parser.add_argument("--json", metavar="FILE", help="write the modes as JSON here")


def mode_record(mode: SloshingMode) -> dict[str, Any]:
    """The JSON record of one mode."""
    return {
        "frequency_hz": mode.frequency_hz,
        "azimuthal_order": mode.azimuthal_order,
        "excitable": mode.excitable,
        "pendulum_length": mode.pendulum_length,
        "sway_participation": mode.sway_participation,
        "pitch_participation": mode.pitch_participation,
    }


def format_table(modes: list[SloshingMode]) -> str:
    """The printed table, one row per mode."""
    lines = ["   #  frequency [Hz]  order  excitable (participation)  pendulum length [mm]"]
    for index, mode in enumerate(modes, start=1):
        order = "-" if mode.azimuthal_order is None else str(mode.azimuthal_order)
        excited = f"{'yes' if mode.excitable else 'no':>3} ({mode.participation:8.2e})"
        lines.append(
            f"{index:4d}  {mode.frequency_hz:14.6f}  {order:>5}  {excited:>25}"
            f"  {mode.pendulum_length * 1e3:20.4f}"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Compute, print, write."""
    from sloshtray.identification.fe.memory_estimate import MESH_KIND
    from sloshtray.identification.fe.model_kind import default_model_kind
    from sloshtray.identification.fe.sloshing_modes import compute_modes
    from sloshtray.identification.geometry.container import load_container
    from sloshtray.identification.geometry.mesh_size import default_mesh_size

    check_outputs({"--json": args.json}, {"CONTAINER": args.container})
    container = load_container(args.container)
    kind = args.model or default_model_kind(container)
    modes = compute_modes(
        container,
        count=args.count,
        model=kind,
        mesh_size=args.mesh_size,
        progress=sys.stderr.isatty(),
    )
    print(container.describe())
    print(f"{len(modes)} sloshing modes ({kind} FE model)")
    print(format_table(modes))
    if args.json:
        document = {
            "container": container.summary(),
            "model": kind,
            "mesh_size": args.mesh_size or default_mesh_size(container, MESH_KIND[kind]),
            "modes": [mode_record(mode) for mode in modes],
        }
        write_json(args.json, document, schema="sloshtray.modes/1")
    return 0
