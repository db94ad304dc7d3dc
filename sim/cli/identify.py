"""``sloshtray identify CONTAINER``: identify the equivalent pendulum model of a container.

Prints the parameter table, the fit residual per transfer function, the smallest normalised
singular value and its direction; writes the model JSON (``--out``), the transfer-function plot
(``--plot``, like Fig. 8) and, with ``--study``, the region study (Table 1; plotted like Fig. 7
beside ``--plot``).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

from sloshtray.arguments import list_of, positive_float, positive_int
from sloshtray.defaults import MODEL_KINDS
from sloshtray.errors import InputError
from sloshtray.files import check_outputs, check_plot_path

if TYPE_CHECKING:  # the declarations stay light: the FE stack is imported when the command runs
    from sloshtray.identification.fit.identify import IdentificationResult

NAME = "identify"
HELP = "identify the equivalent pendulum model of a container from its FE model"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The command's options."""
    parser.add_argument("container", metavar="CONTAINER", help="preset name or container TOML")
    parser.add_argument(
        "--pendulums", type=positive_int, default=3, help="number of pendulums N (3)"
    )
    parser.add_argument(
        "--fmax",
        type=positive_float,
        metavar="HZ",
        help="frequency of interest (default: a little above the N-th mode)",
    )
    parser.add_argument(
        "--frequencies",
        type=list_of(positive_float),
        metavar="HZ,HZ,...",
        help="fit frequencies instead of the automatic grid",
    )
    parser.add_argument(
        "--model",
        choices=MODEL_KINDS,
        help="FE discretisation (axisymmetric for an axisymmetric container, else 3d)",
    )
    parser.add_argument("--mesh-size", type=positive_float, metavar="M", help="FE mesh size [m]")
    parser.add_argument("--out", metavar="FILE", help="write the model JSON here")
    parser.add_argument("--plot", metavar="FILE", help="plot the transfer functions (PNG)")
    parser.add_argument(
        "--study",
        action="store_true",
        help="region study A, B, C (paper Table 1); plotted beside --plot",
    )
    parser.add_argument("--no-cache", action="store_true", help="identify again, ignore the cache")


def run(args: argparse.Namespace) -> int:
    """Identify, print, write."""
    from sloshtray.identification.fit.identify import identify
    from sloshtray.identification.model_json import write_model

    check_outputs(
        {"--out": args.out, "--plot": args.plot, "--plot (region study)": _study_plot(args)},
        {"CONTAINER": args.container},
    )
    check_plot_path("--plot", args.plot)
    if args.frequencies is not None and args.fmax is not None:
        raise InputError("Give either --fmax or --frequencies, not both.")
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)  # ours: identifiability, reciprocity
        result = identify(
            args.container,
            n_pendulums=args.pendulums,
            fmax_hz=args.fmax,
            frequencies_hz=args.frequencies,
            fe_model=args.model,
            mesh_size=args.mesh_size,
            use_cache=not args.no_cache,
        )
    elapsed = time.perf_counter() - start
    print(format_result(result, elapsed))
    for warning in caught:
        print(f"sloshtray identify: warning: {warning.message}", file=sys.stderr)
    rows = None
    if args.study:
        from sloshtray.identification.fit.region_study import format_region_table, region_study

        rows = region_study(result)
        print()
        print("Region study (paper Table 1): smallest normalised singular value per data set")
        print(format_region_table(rows))
    if args.out:
        write_model(result.model, args.out)
        print(f"model written to {args.out}")
    if args.plot:
        from sloshtray.identification.fit.transfer_plot import plot_region_study

        result.plot(args.plot)
        print(f"transfer functions plotted to {args.plot}")
        if rows is not None:
            study_path = _study_plot(args)
            plot_region_study(result, rows, study_path)
            print(f"region study plotted to {study_path}")
    return 0


def _study_plot(args: argparse.Namespace) -> Path | None:
    """Where --study's region plot goes: beside --plot."""
    if not (args.study and args.plot):
        return None
    plot = Path(args.plot)
    return plot.with_name(f"{plot.stem}-regions{plot.suffix}")


def format_result(result: IdentificationResult, elapsed: float) -> str:
    """The parameter table, residuals, identifiability and checks, as printed by the command."""
    model, record = result.model, result.model.identification
    container = model.container
    lines = [
        f"{container.get('name', '?')}: liquid mass {container['liquid_mass'] * 1e3:.3f} g, "
        f"{model.n_pendulums} pendulums, FE {record['fe']['model']} ({record['fe']['dofs']} DOFs), "
        f"{len(result.grid.frequencies_hz)} fit frequencies up to {result.grid.fmax_hz:.3f} Hz "
        f"({'cached' if result.from_cache else 'computed'} in {elapsed:.2f} s)",
        "",
        f"{'':<8}{'f [Hz]':>9}{'m [g]':>11}{'L [mm]':>10}{'l [mm]':>10}{'L+l [mm]':>10}{'I [kg m²]':>12}",
        f"{'frozen':<8}{'':>9}{model.frozen.m * 1e3:>11.4f}{model.frozen.L * 1e3:>10.3f}"
        f"{'':>10}{'':>10}{model.frozen.I:>12.4e}",
    ]
    for i, (p, w) in enumerate(zip(model.pendulums, model.natural_frequencies, strict=True), 1):
        lines.append(
            f"{'pend ' + str(i):<8}{w / 6.283185307179586:>9.4f}{p.m * 1e3:>11.4f}{p.L * 1e3:>10.3f}"
            f"{p.l * 1e3:>10.3f}{p.mass_depth * 1e3:>10.3f}"
        )
    errors = record["relative_errors"]
    elevation = record["elevation_relative_errors"]
    com = record["centre_of_mass_depth"]
    weakest = ", ".join(f"{n} {w:+.3f}" for n, w in result.identifiability.weakest_parameters())
    lines += [
        "",
        "fit residual, max |H_model − H_FE| / max |H_FE| over the fit frequencies: "
        + ", ".join(f"H_{k} {v * 100:.3f} %" for k, v in errors.items()),
        f"surface elevation at the wall, same measure: sway {max(elevation['sway']) * 100:.2f} %, "
        f"pitch {max(elevation['pitch']) * 100:.2f} %",
        f"smallest normalised singular value {result.identifiability.smallest:.3e}, "
        f"direction {weakest}",
        f"total mass {model.total_mass * 1e3:.6f} g (ρV {container['liquid_mass'] * 1e3:.6f} g); "
        f"centre of mass {com['model'] * 1e3:.3f} mm below the surface "
        f"(liquid {com['liquid'] * 1e3:.3f} mm)",
    ]
    return "\n".join(lines)
