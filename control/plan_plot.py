"""Plots of planned moves: one plan like the paper's Fig. 9 (top rows), all methods side by side, or
a trajectory checked on another model (``evaluate --plot``)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sloshtray.control.plan_summary import wall_elevation
from sloshtray.control.planner import Plan
from sloshtray.figures import mark_end_of_move, pyplot, save
from sloshtray.identification.pendulum_model import PendulumModel

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from sloshtray.control.trajectory import Trajectory


def _wall_elevation_mm(model: PendulumModel, plan: Plan) -> np.ndarray | None:
    """Δη (T, P) [mm] at the model's elevation points, None without an elevation output."""
    return None if model.elevation is None else 1e3 * wall_elevation(model, plan.trajectory)


def plot_plan(model: PendulumModel, plan: Plan, path: str | os.PathLike[str]) -> None:
    """The figure of one plan (:func:`plan_figure`) as a PNG at ``path``."""
    save(plan_figure(model, plan), path)


def plot_comparison(
    model: PendulumModel, plans: Sequence[Plan], path: str | os.PathLike[str]
) -> None:
    """The figure of several plans (:func:`comparison_figure`) as a PNG at ``path``."""
    save(comparison_figure(model, plans), path)


def plan_figure(model: PendulumModel, plan: Plan) -> Figure:
    """Pivot and container-origin path, pitch, each pendulum angle and the wall elevation Δη over
    time (Fig. 9, top rows; Δη with an elevation output)."""
    plt = pyplot()

    trajectory = plan.trajectory
    n = trajectory.angles.shape[1]
    eta = _wall_elevation_mm(model, plan)
    rows = 2 + n + (eta is not None)
    fig, axes = plt.subplots(rows, 1, figsize=(7, 1.8 * rows), sharex=True)
    t = trajectory.t
    origin = trajectory.container_origin() @ np.array([*trajectory.direction, 0.0])
    axes[0].plot(t, trajectory.x_P, label="pivot $x_P$")
    axes[0].plot(t, origin, "--", label="container origin")
    axes[0].set_ylabel("position [m]")
    axes[1].plot(t, trajectory.phi, label=r"tray pitch $\varphi$")
    axes[1].set_ylabel(r"pitch $\varphi$ [rad]")
    for i in range(n):
        axes[2 + i].plot(t, trajectory.angles[:, i], label=f"pendulum {i + 1} (mode {i + 1})")
        axes[2 + i].set_ylabel(rf"$\varphi_{i + 1}$ [rad]")
    if eta is not None:
        for k in _shown_points(model.elevation.points):
            x, y = 1e3 * model.elevation.points[k]
            axes[-1].plot(t, eta[:, k], label=f"at ({x:.1f}, {y:.1f}) mm")
        axes[-1].set_ylabel(r"wall $\Delta\eta$ [mm]")
    for ax in axes:
        mark_end_of_move(ax, trajectory.duration)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=7)
    axes[-1].set_xlabel("time [s]")
    length = "" if plan.tray_length is None else f", $L_T$ = {plan.tray_length * 1e3:.2f} mm"
    fig.suptitle(f"Planned move: {plan.method}{length}")
    fig.tight_layout()
    return fig


def _shown_points(points: np.ndarray) -> list[int]:
    """The elevation points a figure draws: all of up to four, else the two ends along x."""
    if len(points) <= 4:
        return list(range(len(points)))
    return [int(np.argmin(points[:, 0])), int(np.argmax(points[:, 0]))]


def comparison_figure(model: PendulumModel, plans: Sequence[Plan]) -> Figure:
    """All methods overlaid: origin path, pitch, φ_1, wall elevation, and the residual amplitudes
    (bars, each naming its largest mode)."""
    plt = pyplot()

    fig, axes = plt.subplots(5, 1, figsize=(8, 12))
    for plan in plans:
        trajectory, label = plan.trajectory, plan.method
        t = trajectory.t
        origin = trajectory.container_origin() @ np.array([*trajectory.direction, 0.0])
        axes[0].plot(t, origin, label=label)
        axes[1].plot(t, trajectory.phi, label=label)
        axes[2].plot(t, trajectory.angles[:, 0], label=label)
        eta = _wall_elevation_mm(model, plan)
        if eta is not None:
            axes[3].semilogy(t, np.maximum(np.abs(eta).max(axis=1), 1e-8), label=label)
    axes[0].set_ylabel("origin [m]")
    axes[1].set_ylabel(r"pitch $\varphi$ [rad]")
    axes[2].set_ylabel(r"$\varphi_1$ (mode 1) [rad]")
    axes[3].set_ylabel(r"wall max $|\Delta\eta|$ [mm]")
    axes[3].set_xlabel("time [s]")
    names, residual = [], []
    for plan in plans:
        amplitudes = plan.summary.residual_rad
        mode = None if amplitudes is None else int(np.argmax(amplitudes))
        names.append(plan.method if mode is None else f"{plan.method}\n(mode {mode + 1})")
        residual.append(np.nan if mode is None else amplitudes[mode])
    axes[4].bar(names, residual)
    axes[4].set_yscale("log")
    axes[4].set_ylabel("largest residual amplitude [rad]")
    axes[4].set_title("Residual after the move: the largest mode of each method", fontsize=9)
    fig.suptitle(f"Methods compared, {plans[0].trajectory.duration:g} s move")
    for ax in axes[:4]:
        mark_end_of_move(ax, plans[0].trajectory.duration)
        ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_evaluation(
    model: PendulumModel, trajectory: Trajectory, path: str | os.PathLike[str], title: str
) -> None:
    """The figure of :func:`evaluation_figure` written to ``path`` (``evaluate --plot``)."""
    save(evaluation_figure(model, trajectory, title), path)


def evaluation_figure(model: PendulumModel, trajectory: Trajectory, title: str) -> Figure:
    """A trajectory checked on a model: the wall elevation Δη at its points and each mode's
    amplitude over time (log), the end of the move marked."""
    from sloshtray.control.slosh_measures import amplitude as mode_amplitude

    plt = pyplot()
    t = trajectory.t
    amplitude = mode_amplitude(trajectory.angles, trajectory.angle_rates, model.natural_frequencies)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    if model.elevation is not None:
        eta = 1e3 * wall_elevation(model, trajectory)
        for k in _shown_points(model.elevation.points):
            x, y = 1e3 * model.elevation.points[k]
            axes[0].plot(t, eta[:, k], label=f"at ({x:.1f}, {y:.1f}) mm")
    axes[0].set_ylabel(r"wall elevation $\Delta\eta$ [mm]")
    for i in range(amplitude.shape[1]):
        axes[1].semilogy(t, np.maximum(amplitude[:, i], 1e-14), label=f"mode {i + 1}")
    axes[1].set_ylabel("amplitude [rad]")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        mark_end_of_move(ax, trajectory.duration)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Linear check: {title}", fontsize=10)
    fig.tight_layout()
    return fig
