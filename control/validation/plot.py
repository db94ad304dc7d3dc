"""Figures of the FE-versus-pendulum validation: Fig. 9's lower rows and Fig. 10's top row (Sect. 5.4)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from sloshtray.control.pendulum_reactions import PendulumReactions
from sloshtray.figures import mark_end_of_move, pyplot, save
from sloshtray.identification.fe.transient import FETransientResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_validation(
    path: str | os.PathLike[str],
    fe: FETransientResult,
    pendulum: PendulumReactions,
    duration: float,
    title: str = "",
) -> None:
    """The figure of :func:`validation_figure` written to ``path``."""
    save(validation_figure(fe, pendulum, duration, title), path)


def validation_figure(
    fe: FETransientResult, pendulum: PendulumReactions, duration: float, title: str = ""
) -> Figure:
    """Force, dynamic torque and wall elevations of both models over time (Fig. 9, lower rows)."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    rows = [
        (fe.force_x, pendulum.force_x, "force $F_x$ [N]"),
        (fe.torque_y, pendulum.torque_y, "torque $M_y$ (dynamic) [N m]"),
    ]
    for ax, (fe_signal, pendulum_signal, label) in zip(axes, rows, strict=False):
        ax.plot(fe.t, fe_signal, label="FE model")
        ax.plot(pendulum.t, pendulum_signal, "--", label="pendulum model")
        ax.set_ylabel(label)
    ax = axes[2]
    for k, (x, y) in enumerate(fe.points):
        line = ax.plot(
            fe.t, 1e3 * fe.elevation[:, k], label=f"FE at ({x * 1e3:.0f}, {y * 1e3:.0f}) mm"
        )
        if pendulum.elevation is not None and k < pendulum.elevation.shape[1]:
            ax.plot(
                pendulum.t,
                1e3 * pendulum.elevation[:, k],
                ":",
                color=line[0].get_color(),
                label=f"pendulum model at ({x * 1e3:.0f}, {y * 1e3:.0f}) mm",
            )
    ax.set_ylabel(r"elevation $\Delta\eta$ [mm]")
    ax.set_xlabel("time [s]")
    for ax in axes:
        mark_end_of_move(ax, duration)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
    fig.suptitle("FE model against the pendulum model" + (f": {title}" if title else ""))
    return fig


def plot_snapshots(path: str | os.PathLike[str], fe: FETransientResult, title: str = "") -> None:
    """The figure of :func:`snapshot_figure` written to ``path``."""
    save(snapshot_figure(fe, title), path)


def snapshot_figure(fe: FETransientResult, title: str = "") -> Figure:
    """Relative surface elevation Δη [mm] over the free surface at the snapshot instants."""
    plt = pyplot()
    from matplotlib.ticker import MaxNLocator
    from matplotlib.tri import Triangulation

    count = len(fe.snapshot_times)
    if count == 0:
        raise ValueError("the FE transient holds no snapshots")
    fig, axes = plt.subplots(
        1, count, figsize=(2.6 * count + 1, 3), squeeze=False, constrained_layout=True
    )
    values = 1e3 * fe.snapshots
    limit = max(float(np.abs(values).max()), 1e-9)
    triangulation = Triangulation(fe.snapshot_points[:, 0] * 1e3, fe.snapshot_points[:, 1] * 1e3)
    for ax, time, snapshot in zip(axes[0], fe.snapshot_times, values, strict=True):
        image = ax.tricontourf(
            triangulation, snapshot, levels=np.linspace(-limit, limit, 21), cmap="coolwarm"
        )
        ax.set_aspect("equal")
        ax.set_title(f"t = {time:.2f} s", fontsize=9)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
    fig.colorbar(image, ax=axes[0].tolist(), label=r"$\Delta\eta$ [mm]", ticks=MaxNLocator(7))
    fig.suptitle("Free-surface elevation of the FE model" + (f": {title}" if title else ""))
    return fig
