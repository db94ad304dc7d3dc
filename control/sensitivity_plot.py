"""The sensitivity plot: residual slosh against the frequency error and against the fill error."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshtray.control.sensitivity import INSENSITIVITY_FRACTION
from sloshtray.figures import pyplot, save

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_sensitivity(record: dict[str, Any], path: str | os.PathLike[str]) -> None:
    """The figure of :func:`sensitivity_figure` written to ``path`` (``robustness --plot``)."""
    save(sensitivity_figure(record), path)


def sensitivity_figure(record: dict[str, Any]) -> Figure:
    """One panel per error kind (frequency, fill if present); a line per method, dashed when damped,
    and the 5 % of upright's residual that bounds the insensitivity band."""
    plt = pyplot()
    kinds = [("frequency", "relative error of the first frequency [%]", 100.0)]
    if record["fill_errors_mm"]:
        kinds.append(("fill", "fill error [mm]", 1.0))
    fig, axes = plt.subplots(1, len(kinds), figsize=(6.5 * len(kinds), 4.8), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (kind, label, scale) in zip(axes[0], kinds, strict=True):
        x = scale * np.asarray(record[f"{kind}_errors" + ("_mm" if kind == "fill" else "")])
        for k, (method, curves) in enumerate(record["methods"].items()):
            for j, (zeta, values) in enumerate(curves[kind].items()):
                ax.semilogy(
                    x,
                    np.maximum(values, 1e-12),
                    color=colours[k % len(colours)],
                    ls="-" if j == 0 else "--",
                    label=f"{method}" + ("" if j == 0 else f", ζ {zeta}"),
                )
        upright = record["methods"].get("upright")
        if upright is not None:
            first = next(iter(upright[kind].values()))
            ax.semilogy(
                x,
                INSENSITIVITY_FRACTION * np.asarray(first),
                color="0.5",
                lw=0.8,
                ls=":",
                label="5 % of upright",
            )
        ax.set_xlabel(label)
        ax.set_ylabel("residual wall elevation [mm]")
        ax.set_title(f"Residual against the {kind} error", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle(
        f"Robustness of {record['model']}: {record['distance']:g} m in {record['duration']:g} s, "
        f"damping {', '.join(str(z) for z in record['damping'])}"
    )
    fig.tight_layout()
    return fig
