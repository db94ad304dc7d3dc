"""Plots of the transfer functions: FE points and model lines (like the paper's Fig. 8), and the
region study's sway force for the models of regions A, B, C (like Fig. 7).

Both axes are dimensionless (``transfer_data``): H_k / s_k against Ω = ω² ℓ / g; the natural
frequencies are dotted vertical lines (the excitable modes darker than the others).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from sloshtray.figures import legend, pyplot, save
from sloshtray.identification.fit.identify import IdentificationResult
from sloshtray.identification.fit.region_study import RegionResult
from sloshtray.identification.fit.transfer_data import TransferData, model_transfer_data
from sloshtray.identification.pendulum_model import PendulumModel

if TYPE_CHECKING:
    from matplotlib.figure import Figure

LABELS = (
    r"$H_{xx}/s_{xx}$",
    r"$H_{x\varphi}/s_{x\varphi}$",
    r"$H_{\varphi\varphi}/s_{\varphi\varphi}$",
)
LINE_POINTS = 3000
PEAK_MARGIN = 0.08  # FE points this close (relative) to a peak do not set the y-range


def _model_curve(model: PendulumModel, omega_max: float, pivot_height: float) -> TransferData:
    """The model's transfer functions on a fine grid, NaN next to the poles so lines break there."""
    omega = np.linspace(omega_max / LINE_POINTS, omega_max, LINE_POINTS)
    data = model_transfer_data(model, omega, pivot_height)
    near_pole = np.min(np.abs(omega[:, None] / model.natural_frequencies - 1), axis=1) < 2e-3
    stacked = data.stacked()
    stacked[:, near_pole] = np.nan
    return TransferData(omega, *stacked, pivot_height)


def _mark_modes(ax, result: IdentificationResult, omega_max: float) -> None:
    """The FE's natural frequencies as dotted lines, the excitable modes darker; each labelled (one
    legend entry per kind) and the excitable ones numbered at the bottom, as the fit counts them."""
    scales = result.scales
    number = 0
    for f, excitable in zip(result.fe.mode_frequencies_hz, result.fe.excitable, strict=True):
        number += bool(excitable)
        if 2 * np.pi * f <= omega_max:
            x = scales.frequency_parameter(2 * np.pi * f)
            ax.axvline(
                x,
                linestyle=":",
                color="0.2" if excitable else "0.75",
                linewidth=0.8,
                label="FE natural frequency, excited"
                if excitable
                else "FE natural frequency, not excited",
            )
            if excitable:
                ax.annotate(
                    f"mode {number}",
                    (x, 0.0),
                    xycoords=("data", "axes fraction"),
                    xytext=(2, 3),
                    textcoords="offset points",
                    fontsize=7,
                )


def _limits(result: IdentificationResult, k: int) -> tuple[float, float]:
    """y-range of transfer function k (scaled): the FE plot points away from every peak, padded."""
    fe = result.fe
    f = fe.plot.omega / (2 * np.pi)
    away = np.ones(f.size, dtype=bool)
    for peak in fe.mode_frequencies_hz[fe.excitable]:
        away &= np.abs(f / peak - 1) > PEAK_MARGIN
    values = np.concatenate([fe.plot.stacked()[k][away], fe.fit.stacked()[k]]) / result.scales.s[k]
    low, high = float(values.min()), float(values.max())
    pad = 0.1 * (high - low)
    return low - pad, high + pad


def plot_transfer_functions(result: IdentificationResult, path: str | os.PathLike[str]) -> None:
    """The figure of :func:`transfer_figure` written to ``path``."""
    save(transfer_figure(result), path, dpi=130)


def transfer_figure(result: IdentificationResult) -> Figure:
    """H_xx, H_xφ, H_φφ of the FE (points; filled where fitted) and the model (lines), like Fig. 8."""
    plt = pyplot()
    scales, fe = result.scales, result.fe
    omega_max = float(fe.plot.omega.max())
    curve = _model_curve(result.model, omega_max, result.pivot_height)
    s = scales.s[:, None]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 9.0), sharex=True)
    for k, ax in enumerate(axes):
        fit_values = fe.fit.stacked()[k] / s[k]
        ax.plot(
            scales.frequency_parameter(curve.omega),
            curve.stacked()[k] / s[k],
            "C0-",
            lw=1.2,
            label="pendulum model",
        )
        ax.plot(
            scales.frequency_parameter(fe.plot.omega),
            fe.plot.stacked()[k] / s[k],
            "o",
            mfc="none",
            mec="C1",
            ms=3.5,
            label="FE",
        )
        ax.plot(
            scales.frequency_parameter(fe.fit.omega),
            fit_values,
            "o",
            color="C1",
            ms=3.5,
            label="FE, fitted",
        )
        _mark_modes(ax, result, omega_max)
        ax.set_ylim(*_limits(result, k))
        ax.set_ylabel(LABELS[k])
        ax.grid(alpha=0.3)
        legend(ax, loc="upper left", fontsize=7)
    fig.suptitle(
        f"Transfer functions of {result.model.container.get('name', 'the container')}: FE and "
        f"{result.model.n_pendulums}-pendulum model"
    )
    axes[-1].set_xlabel(r"$\Omega = \omega^2 \ell / g$" + f"  (ℓ = {scales.length * 1e3:.1f} mm)")
    fig.tight_layout()
    return fig


def plot_region_study(
    result: IdentificationResult, rows: list[RegionResult], path: str | os.PathLike[str]
) -> None:
    """The figure of :func:`region_figure` written to ``path``."""
    save(region_figure(result, rows), path, dpi=130)


def region_figure(result: IdentificationResult, rows: list[RegionResult]) -> Figure:
    """H_xx/s_xx of the models identified from regions A, B, C and A,B,C against the FE, like Fig. 7."""
    plt = pyplot()
    scales, fe = result.scales, result.fe
    omega_max = float(fe.plot.omega.max())
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for i, row in enumerate(rows):
        curve = _model_curve(row.fit.model, omega_max, result.pivot_height)
        ax.plot(
            scales.frequency_parameter(curve.omega),
            curve.H_xx / scales.s[0],
            color=f"C{i}",
            lw=1.2,
            label=f"model from {row.name}",
        )
        if row.name != "A,B,C":
            omega = 2 * np.pi * row.frequencies_hz
            ax.axvspan(
                *scales.frequency_parameter([omega.min(), omega.max()]), color=f"C{i}", alpha=0.08
            )
    ax.plot(
        scales.frequency_parameter(fe.plot.omega),
        fe.plot.H_xx / scales.s[0],
        "ko",
        mfc="none",
        ms=3,
        label="FE",
    )
    ax.plot(
        scales.frequency_parameter(fe.fit.omega),
        fe.fit.H_xx / scales.s[0],
        "ko",
        ms=3,
        label="FE, fit data",
    )
    _mark_modes(ax, result, omega_max)
    ax.set_ylim(*_limits(result, 0))
    ax.set_xlabel(r"$\Omega = \omega^2 \ell / g$")
    ax.set_ylabel(LABELS[0])
    ax.grid(alpha=0.3)
    legend(ax, fontsize=7)
    ax.set_title(
        f"Region study of {result.model.container.get('name', 'the container')}: the models "
        "identified from each frequency region (shaded)",
        fontsize=9,
    )
    fig.tight_layout()
    return fig
