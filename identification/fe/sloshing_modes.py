"""Eigen analysis of the liquid: the n lowest sloshing modes, K p = (ω²/g) M_s p (DESIGN.md, Sect. 5.2).

Each mode carries its frequency, azimuthal order (axisymmetric model), the pendulum length g/ω² of
eq. (12), its participation in sway and pitch, and its free-surface shape. The participation factors are
effective-mass fractions of the modal expansion H = ρω² Σ (φ_n·b)² / (λ_n − ω²/g) + static:
sway m_n/m_liq with m_n = ρ (φ_n·b_x)²/λ_n (the modal route of DESIGN.md), pitch the same share of the
liquid's low-frequency pitch inertia about the free-surface centre.

The axisymmetric model runs the orders m = 0, 1, 2, ... until the lowest mode of the next order lies
above the n-th frequency found; each (m, n) counts once, as in a symmetric half model.
"""

from __future__ import annotations

import itertools
import sys
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from sloshtray.errors import InputError
from sloshtray.identification.fe.condensation import SurfaceCondensation
from sloshtray.identification.fe.memory_estimate import check_fe_memory, check_mode_count
from sloshtray.identification.fe.model import (
    FEModel,
    axisymmetric_orders,
    build_fe_model,
    check_model_kind,
)
from sloshtray.identification.fe.sparse_modes import SparseModalBasis
from sloshtray.identification.geometry.container import Container

# Participation (effective-mass share) above which sway/pitch excite a mode. The 3-D mesh's small
# asymmetry leaks ~1e-5 into modes of other azimuthal orders; the excited ones are far above.
EXCITABLE_THRESHOLD = 1e-4


@dataclass(frozen=True)
class SloshingMode:
    """One sloshing mode (SI units); the free-surface shape is the elevation, max |value| = 1."""

    omega: float  # [rad/s]
    azimuthal_order: int | None  # None for the 3-D model
    sway_participation: float  # m_n / m_liq
    pitch_participation: float  # share of the low-frequency pitch inertia about the origin
    effective_mass: float  # m_n = ρ (φ_n·b_x)² / λ_n [kg]
    hinge_depth: float  # L_n = −(φ_n·t)/(φ_n·b_x) [m], t the torque about O (modal route; NaN or
    # huge for a mode that sway does not excite)
    g: float
    surface_points: (
        np.ndarray
    )  # (S, 2) free-surface (x, y) [m]; axisymmetric: (r, 0), shape × cos mθ
    surface_shape: np.ndarray  # (S,) elevation shape, max |value| = 1

    @property
    def frequency_hz(self) -> float:
        """ω / 2π [Hz]."""
        return self.omega / (2 * np.pi)

    @property
    def pendulum_length(self) -> float:
        """l = g / ω² [m], eq. (12)."""
        return self.g / self.omega**2

    @property
    def participation(self) -> float:
        """The larger of the sway and pitch participation factors."""
        return max(self.sway_participation, self.pitch_participation)

    @property
    def excitable(self) -> bool:
        """Whether sway or pitch excites the mode (participation above ``EXCITABLE_THRESHOLD``)."""
        return self.participation > EXCITABLE_THRESHOLD


def model_modes(fe_model: FEModel, count: int) -> list[SloshingMode]:
    """The ``count`` lowest nonzero-frequency modes of one FE model, ascending."""
    basis = fe_model.modal_basis(count)
    return _modes_of(fe_model, basis, np.flatnonzero(~basis.zero_modes)[:count])


def modes_up_to(fe_model: FEModel, frequency_hz: float, count: int = 0) -> list[SloshingMode]:
    """Every nonzero-frequency mode of one FE model up to ``frequency_hz`` (and at least the ``count``
    lowest), ascending, and the modes above them that its basis holds (``FEModel.modal_basis`` for
    the reach ω²/g: the condensation's are all of them, a sparse basis's up to 1/SERIES_REACH times that eigenvalue)."""
    basis = fe_model.modal_basis(count, reach=(2 * np.pi * frequency_hz) ** 2 / fe_model.g)
    return _modes_of(fe_model, basis, np.flatnonzero(~basis.zero_modes))


def _modes_of(
    fe_model: FEModel, basis: SurfaceCondensation | SparseModalBasis, keep: np.ndarray
) -> list[SloshingMode]:
    """The modes ``keep`` (positions in the basis) with their participations and shapes."""
    rho, g = fe_model.density, fe_model.g
    eigenvalues = basis.eigenvalues[keep]
    walls = np.column_stack([fe_model.force_x, fe_model.torque_y(0.0)])
    participation = basis.modal_loads(walls)[keep]  # (modes, 2)
    pitch_inertia = rho * basis.transfer(walls[:, 1], walls[:, 1], [0.0])[0, 0, 0]
    effective = rho * participation**2 / eigenvalues[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        hinge_depths = -participation[:, 1] / participation[:, 0]
    shapes = basis.modes[:, keep]
    modes = []
    for n, eigenvalue in enumerate(eigenvalues):
        shape = shapes[:, n] / shapes[np.argmax(np.abs(shapes[:, n])), n]
        modes.append(
            SloshingMode(
                omega=float(np.sqrt(g * eigenvalue)),
                azimuthal_order=fe_model.azimuthal_order,
                sway_participation=float(effective[n, 0] / fe_model.liquid_mass),
                pitch_participation=float(effective[n, 1] / pitch_inertia)
                if pitch_inertia
                else 0.0,
                effective_mass=float(effective[n, 0]),
                hinge_depth=float(hinge_depths[n]),
                g=g,
                surface_points=fe_model.surface_points,
                surface_shape=shape,
            )
        )
    return modes


def compute_modes(
    container: Container,
    count: int = 30,
    model: str = "axisymmetric",
    mesh_size: float | None = None,
    progress: bool = False,
) -> list[SloshingMode]:
    """The ``count`` lowest sloshing modes of the container's liquid, ascending in frequency.

    ``progress`` shows a tqdm bar (one step per azimuthal order) on stderr.
    """
    check_model_kind(model)
    if isinstance(count, bool) or int(count) != count or count <= 0:
        raise InputError(f"count must be a whole number ≥ 1, got {count!r}.")
    count = int(count)
    check_mode_count(container, count, model, mesh_size)
    check_fe_memory(container, model, mesh_size, modes=count)
    if model == "3d":
        return model_modes(build_fe_model(container, "3d", mesh_size, half=True), count)
    of_order = axisymmetric_orders(container, mesh_size)
    found: list[SloshingMode] = []
    with tqdm(desc="azimuthal orders", unit="order", disable=not progress, file=sys.stderr) as bar:
        for order in itertools.count():
            modes = model_modes(of_order(order), count)
            bar.update()
            if not modes or (len(found) >= count and modes[0].omega > found[count - 1].omega):
                break
            found = sorted(found + modes, key=lambda mode: mode.omega)
    return found[:count]
