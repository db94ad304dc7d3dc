"""The identification pipeline: container -> FE -> modes -> harmonic data -> fit -> pendulum model.

Paper Sect. 3 and 5.2-5.3. The FE pitch load case rotates the container about the bottom point B
(L_P = −h), and the fitted model is compared at the same point. Results are cached by the container
file's content and the settings (``identification_cache``), so a second run is instant.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from sloshtray.errors import InputError
from sloshtray.identification.fe.model_kind import default_model_kind
from sloshtray.identification.fit.cache import IdentificationCache, cache_key
from sloshtray.identification.fit.frequency_grid import FrequencyGrid, automatic_grid, user_grid
from sloshtray.identification.fit.identifiability import Identifiability, analyse_identifiability
from sloshtray.identification.fit.transfer_data import TransferData, TransferScales
from sloshtray.identification.geometry.container import Container, load_container
from sloshtray.identification.pendulum_model import PendulumModel

if TYPE_CHECKING:  # the FE stack is imported only to identify (a cached model needs none of it)
    from sloshtray.identification.fe.harmonic_response import HarmonicResponse
    from sloshtray.identification.fe.model import FEModel
    from sloshtray.identification.fe.sloshing_modes import SloshingMode

PLOT_POINTS = 150  # the paper's 150 harmonic frequencies (Sect. 5.2), for the plots
PLOT_RANGE = 1.25  # plots reach this factor above the frequency of interest
FIRST_MODES_PER_PENDULUM = (
    10  # modes asked for first on a large free surface (doubled until N sway)
)
RECIPROCITY_TOLERANCE = 1e-6  # |H_xφ − H_φx| relative to max |H_xφ| before a warning


@dataclass(frozen=True)
class IdentificationSettings:
    """What the identification depends on besides the container file (all part of the cache key)."""

    n_pendulums: int = 3
    fmax_hz: float | None = None
    frequencies_hz: tuple[float, ...] | None = None
    fe_model: str = "axisymmetric"
    mesh_size: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record (also the cache key's settings)."""
        return {
            "n_pendulums": self.n_pendulums,
            "fmax_hz": self.fmax_hz,
            "frequencies_hz": None if self.frequencies_hz is None else list(self.frequencies_hz),
            "fe_model": self.fe_model,
            "mesh_size": self.mesh_size,
        }


@dataclass(frozen=True)
class FEData:
    """What the FE analysis hands the fit: modes, transfer functions and wall elevations."""

    mode_frequencies_hz: np.ndarray  # all modes found, ascending
    excitable: np.ndarray  # bool, per mode: excited by sway/pitch
    fit: TransferData  # on the fit grid, pitch point B
    plot: TransferData  # on PLOT_POINTS frequencies up to PLOT_RANGE · fmax
    points: np.ndarray  # (P, 2) elevation points [m]
    eta_sway: np.ndarray  # (K, P) relative elevation Δη for unit sway [m/m], on the fit grid
    eta_pitch: np.ndarray  # (K, P) relative elevation Δη for unit pitch about B [m/rad]
    reciprocity: float  # max |H_xφ − H_φx| / max |H_xφ| of the FE on the fit grid

    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays to cache."""
        return {
            "mode_frequencies_hz": self.mode_frequencies_hz,
            "excitable": self.excitable,
            "fit_omega": self.fit.omega,
            "fit_H": self.fit.stacked(),
            "plot_omega": self.plot.omega,
            "plot_H": self.plot.stacked(),
            "points": self.points,
            "eta_sway": self.eta_sway,
            "eta_pitch": self.eta_pitch,
            "reciprocity": np.array(self.reciprocity),
        }

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], pivot_height: float) -> FEData:
        """Inverse of ``arrays``."""
        return cls(
            mode_frequencies_hz=arrays["mode_frequencies_hz"],
            excitable=arrays["excitable"].astype(bool),
            fit=TransferData(arrays["fit_omega"], *arrays["fit_H"], pivot_height),
            plot=TransferData(arrays["plot_omega"], *arrays["plot_H"], pivot_height),
            points=arrays["points"],
            eta_sway=arrays["eta_sway"],
            eta_pitch=arrays["eta_pitch"],
            reciprocity=float(arrays["reciprocity"]),
        )

    @property
    def peaks_hz(self) -> np.ndarray:
        """Frequencies of the excitable modes [Hz]: the undamped peaks of the transfer functions."""
        return self.mode_frequencies_hz[self.excitable]


@dataclass(frozen=True)
class IdentificationResult:
    """The identified model and what the identification saw."""

    model: PendulumModel
    grid: FrequencyGrid
    scales: TransferScales
    fe: FEData
    identifiability: Identifiability
    from_cache: bool = False

    @property
    def pivot_height(self) -> float:
        """L_P of the pitch point B used for the FE data and the comparison [m]."""
        return self.fe.fit.pivot_height

    def to_record(self) -> dict[str, Any]:
        """The model JSON of ``sloshtray identify --out`` (the model and its identification record)."""
        from sloshtray.identification.model_json import model_to_dict

        return model_to_dict(self.model)

    def plot(self, path: str | os.PathLike[str]) -> None:
        """The figure of ``sloshtray identify --plot``: the FE's transfer functions (points) and the
        model's (lines), like the paper's Fig. 8."""
        from sloshtray.identification.fit.transfer_plot import plot_transfer_functions

        plot_transfer_functions(self, path)


def transfer_scales(container: Container) -> TransferScales:
    """s_k from the liquid mass and the free-surface half-width along the motion (x)."""
    length = 0.5 * container.free_surface_size[0]
    return TransferScales(container.liquid_mass, length, container.g)


def identify(
    container: str | Container,
    n_pendulums: int = 3,
    fmax_hz: float | None = None,
    frequencies_hz: npt.ArrayLike | None = None,
    fe_model: str | None = None,
    mesh_size: float | None = None,
    use_cache: bool = True,
) -> IdentificationResult:
    """Identify the N-pendulum model of a container (preset name, TOML path or Container).

    ``fe_model``: "axisymmetric" or "3d"; default axisymmetric where the container is, else 3d.
    ``frequencies_hz`` replaces the automatic grid, ``fmax_hz`` only moves its upper end.
    ``use_cache=False`` identifies again (and refreshes the cache entry).
    """
    if not isinstance(n_pendulums, int) or n_pendulums < 1:
        raise InputError(
            f"The number of pendulums must be a positive whole number, not {n_pendulums!r}."
        )
    if not isinstance(container, Container):
        container = load_container(container)
    settings = IdentificationSettings(
        n_pendulums=n_pendulums,
        fmax_hz=None if fmax_hz is None else float(fmax_hz),
        frequencies_hz=None
        if frequencies_hz is None
        else tuple(float(f) for f in np.ravel(frequencies_hz)),
        fe_model=fe_model or default_model_kind(container),
        mesh_size=mesh_size,
    )
    cache = IdentificationCache()
    key = cache_key(container.content_hash, settings.to_dict())
    scales = transfer_scales(container)
    pivot_height = -container.fill_height
    if use_cache and (entry := cache.load(key)) is not None:
        model, arrays = entry
        try:
            return _from_cache(model, FEData.from_arrays(arrays, pivot_height), scales)
        except (KeyError, TypeError, ValueError):
            pass  # an entry of another layout: identify again and overwrite it
    result = _identify(container, settings, scales, pivot_height)
    cache.store(key, result.model, result.fe.arrays())
    return result


def _identify(
    container: Container,
    settings: IdentificationSettings,
    scales: TransferScales,
    pivot_height: float,
) -> IdentificationResult:
    from sloshtray.identification.fe.model import build_fe_model
    from sloshtray.identification.fe.sloshing_modes import EXCITABLE_THRESHOLD
    from sloshtray.identification.fit.elevation_fit import fit_elevation_output
    from sloshtray.identification.fit.modal_estimate import modal_pendulums, modal_theta
    from sloshtray.identification.fit.pendulum_fit import fit_pendulum_model, pendulum_lengths

    n = settings.n_pendulums
    fe = build_fe_model(container, model=settings.fe_model, mesh_size=settings.mesh_size)
    modes, grid = _fe_modes(fe, settings)  # the `modes` command's definitions
    frequencies = np.array([mode.frequency_hz for mode in modes])
    excitable = np.array([mode.excitable for mode in modes])  # the transfer functions peak there
    sway_excited = np.array([mode.sway_participation > EXCITABLE_THRESHOLD for mode in modes])
    pendulum_frequencies = frequencies[sway_excited][:n]
    data = _fe_data(fe, grid, pivot_height, frequencies, excitable)
    lengths = pendulum_lengths(2 * np.pi * pendulum_frequencies, container.g)
    modal_masses, modal_hinges = modal_pendulums(modes)
    modal_start = modal_theta(
        modal_masses[sway_excited][:n],
        modal_hinges[sway_excited][:n],
        lengths,
        container.liquid_mass,
        container.centre_of_mass_depth,
    )
    fit = fit_pendulum_model(data.fit, lengths, scales, container.density, starts=[modal_start])
    elevation = fit_elevation_output(
        fit.model,
        grid.omega,
        pivot_height,
        data.points,
        data.eta_sway,
        data.eta_pitch,
        scales.length,
    )
    identifiability = analyse_identifiability(fit.model, grid.omega, pivot_height, scales)
    record = {
        "method": "SLSQP on eqs. (14)-(15), sensitivity SVD (16)-(19)",
        "settings": settings.to_dict(),
        "pivot_height": pivot_height,
        "fe": {
            "model": settings.fe_model,
            "dofs": int(fe.n_dofs),
            "mode_frequencies_hz": data.mode_frequencies_hz.tolist(),
            "excitable": data.excitable.tolist(),
            "reciprocity": data.reciprocity,
        },
        "scales": {
            "liquid_mass": scales.liquid_mass,
            "length": scales.length,
            "s": scales.s.tolist(),
        },
        "grid": grid.to_dict(),
        "objective": fit.objective,
        "slsqp": {
            "iterations": fit.iterations,
            "message": fit.message,
            "start": "modal estimate" if fit.start else "paper's initial guess",
        },
        "relative_errors": fit.relative_errors,
        "elevation_relative_errors": elevation.relative_errors,
        **identifiability.to_dict(),
        "centre_of_mass_depth": {
            "model": fit.model.centre_of_mass_depth,
            "liquid": container.centre_of_mass_depth,
        },
    }
    model = replace(
        fit.model,
        elevation=elevation.output,
        container=container.summary(),
        identification=record,
    )
    return IdentificationResult(model, grid, scales, data, identifiability)


def _fe_modes(
    fe: FEModel, settings: IdentificationSettings
) -> tuple[list[SloshingMode], FrequencyGrid]:
    """The FE modes the identification sees, and its frequency grid: every mode up to PLOT_RANGE x
    the grid's top and the first N sway-excited ones. The dense condensation holds them all at once;
    a sparse basis (large free surface) is widened until it reaches them (``sloshing_modes.modes_up_to``)."""
    from sloshtray.identification.fe.sloshing_modes import EXCITABLE_THRESHOLD, modes_up_to

    n, top_hz, found = settings.n_pendulums, 0.0, -1
    count = FIRST_MODES_PER_PENDULUM * n
    while True:
        modes = modes_up_to(fe, top_hz, count)
        frequencies = np.array([mode.frequency_hz for mode in modes])
        sway = frequencies[[mode.sway_participation > EXCITABLE_THRESHOLD for mode in modes]]
        if sway.size >= n:
            peaks = frequencies[[mode.excitable for mode in modes]]
            if settings.frequencies_hz is not None:
                grid = user_grid(settings.frequencies_hz, peaks)
            else:
                grid = automatic_grid(peaks, sway[n - 1], fmax_hz=settings.fmax_hz)
            reach_hz = PLOT_RANGE * grid.fmax_hz
            if max(top_hz, frequencies[-1]) >= reach_hz:
                return modes, grid
            top_hz = reach_hz  # the harmonic responses' reach too: one basis for both
        elif len(modes) in (0, found):  # twice the modes asked for found no more: there are none
            raise InputError(
                f"Sway excites only {sway.size} of the {len(modes)} FE modes computed, fewer than "
                f"the {n} pendulums asked for; ask for at most {sway.size}."
            )
        else:
            count = 2 * len(modes)
        found = len(modes)


def _fe_data(
    fe: FEModel,
    grid: FrequencyGrid,
    pivot_height: float,
    frequencies: np.ndarray,
    excitable: np.ndarray,
) -> FEData:
    """Harmonic FE data on the fit grid (with wall elevations) and on the plot grid; reciprocity."""
    from sloshtray.identification.fe.harmonic_response import harmonic_response

    plot_omega = 2 * np.pi * np.linspace(0, PLOT_RANGE * grid.fmax_hz, PLOT_POINTS + 1)[1:]
    in_range = frequencies <= PLOT_RANGE * grid.fmax_hz
    points = fe.wall_points
    fit = harmonic_response(fe, grid.omega, pivot_height, points=points)
    plot = harmonic_response(fe, plot_omega, pivot_height)
    reciprocity = float(np.abs(fit.H_xphi - fit.H_phix).max() / np.abs(fit.H_xphi).max())
    if reciprocity > RECIPROCITY_TOLERANCE:
        warnings.warn(
            f"The FE transfer functions break reciprocity: max |H_xφ − H_φx| is {reciprocity:.1e} "
            "of max |H_xφ|.",
            stacklevel=3,
        )
    return FEData(
        mode_frequencies_hz=frequencies[in_range],
        excitable=excitable[in_range],
        fit=_transfer_data(fit),
        plot=_transfer_data(plot),
        points=points,
        # Δη = p/(ρg) + xφ: the surface relative to the tilted container (φ = 1 in the pitch case)
        eta_sway=fit.eta_sway,
        eta_pitch=fit.eta_pitch + points[:, 0],
        reciprocity=reciprocity,
    )


def _transfer_data(response: HarmonicResponse) -> TransferData:
    return TransferData(
        omega=response.omega,
        H_xx=response.H_xx,
        H_xphi=response.H_xphi,
        H_phiphi=response.H_phiphi,
        pivot_height=response.pivot_height,
    )


def _from_cache(model: PendulumModel, data: FEData, scales: TransferScales) -> IdentificationResult:
    """A cached result; the identifiability is recomputed (cheap), so its warning shows again."""
    record = model.identification["grid"]
    grid = FrequencyGrid(
        frequencies_hz=np.asarray(record["frequencies_hz"], dtype=float),
        fmax_hz=float(record["fmax_hz"]),
        excluded_bands_hz=tuple((float(a), float(b)) for a, b in record["excluded_bands_hz"]),
        automatic=bool(record["automatic"]),
    )
    identifiability = analyse_identifiability(model, grid.omega, data.fit.pivot_height, scales)
    return IdentificationResult(model, grid, scales, data, identifiability, from_cache=True)
