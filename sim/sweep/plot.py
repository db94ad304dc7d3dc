"""Heat maps of a sweep over (tray mass, duration), failed or infeasible points marked."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from sloshtray.figures import pyplot, save

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from sloshtray.sim.sweep.result import SweepResult

PANELS: tuple[tuple[str, str, bool], ...] = (
    ("sim_residual_elevation_mm", "residual elevation, MuJoCo [mm]", True),
    ("residual_elevation_mm", "residual elevation, linear check [mm]", True),
    ("tray_length_mm", "tray length L_T [mm]", False),
    ("max_pitch", "peak pitch [rad]", False),
    ("sim_max_joint_speed_ratio", "peak joint speed / limit", False),
)
"""(column, colour-bar label, logarithmic colours) of each heat map, when the column has values."""


def _grid(
    masses: np.ndarray, durations: np.ndarray, values: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rows' values on the (duration, tray mass) grid, NaN where a point has none."""
    mass_axis, duration_axis = np.unique(masses), np.unique(durations)
    grid = np.full((duration_axis.size, mass_axis.size), np.nan)
    grid[np.searchsorted(duration_axis, durations), np.searchsorted(mass_axis, masses)] = values
    return mass_axis, duration_axis, grid


def sweep_figure(result: SweepResult, title: str = "") -> Figure:
    """One titled heat map per quantity the rows hold; red crosses mark failed or infeasible points.

    With several methods, distances or pivot heights in the file, the first combination is drawn.
    """
    plt = pyplot()
    from matplotlib.colors import LogNorm

    first = {k: result.text(k)[0] for k in ("method", "distance_mm", "pivot_height_mm")}
    keep = np.logical_and.reduce([result.text(k) == v for k, v in first.items()])
    masses, durations = result.column("tray_mass")[keep], result.column("duration")[keep]
    panels = [p for p in PANELS if p[0] in result.columns and np.any(result.text(p[0])[keep] != "")]
    if panels and panels[0][0] == "sim_residual_elevation_mm":  # MuJoCo's residual replaces the
        panels = [panels[0], *panels[2:]]  # linear check's
    fig, axes = plt.subplots(1, max(len(panels), 1), figsize=(4.2 * max(len(panels), 1), 3.8))
    axes = np.atleast_1d(axes)
    marked = result.failed[keep]
    if "sim_feasible" in result.columns:
        marked |= result.text("sim_feasible")[keep] == "False"
    for ax, (column, label, log) in zip(axes, panels, strict=False):
        mass_axis, duration_axis, values = _grid(masses, durations, result.column(column)[keep])
        positive = values[np.isfinite(values) & (values > 0)]
        norm = LogNorm(positive.min(), positive.max()) if log and positive.size else None
        mesh = ax.pcolormesh(mass_axis, duration_axis, values, shading="nearest", norm=norm)
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_title(label.rsplit(" [", 1)[0], fontsize=9)
        if marked.any():
            ax.plot(
                masses[marked], durations[marked], "x", color="red", label="infeasible / failed"
            )
            ax.legend(loc="upper right", fontsize=7)
        ax.set_xlabel("tray mass m_T [kg]")
        ax.set_ylabel("duration [s]")
    fig.suptitle(
        title
        or f"Sweep: method {first['method']}, distance {float(first['distance_mm']):g} mm, "
        f"L_P {float(first['pivot_height_mm']):g} mm"
    )
    fig.tight_layout()
    return fig


def plot_sweep(result: SweepResult, path: str | os.PathLike[str], title: str = "") -> None:
    """The heat maps of :func:`sweep_figure` written to ``path``."""
    save(sweep_figure(result, title), path)
