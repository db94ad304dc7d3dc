"""The container suspended by the virtual tray pendulum: the state space (21) from (20), (8b), (8c).

The tray is a point mass m_T a depth L_T below the free surface on the container axis, hinged at the
pivot P a height L_P above it (lever L̄_T = L_P + L_T). Its equation (20) has the liquid's moment M_y on
the right; M_y is minus the left side of (8b), so the tray row is LHS(20) + LHS(8b) = 0: the tray adds
to the mass and stiffness matrices of (8a)-(8c) exactly like a frozen mass without inertia. The pivot
x_P is driven kinematically (input ẍ_P), so (8a) only gives the reaction force and is dropped.

The controller may keep only the first N' of the model's N pendulums: the others are held at φ_i = 0
(their masses stay, rigidly, in the container), which restricts the model's matrices to the kept rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshtray.errors import InputError
from sloshtray.identification.model_schema import MASS_LIMIT
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.lengths import check_length


@dataclass(frozen=True)
class TraySystem:
    """ẋ = A x + b ẍ_P (21), x = [x_P, φ, φ_1..φ_N', ẋ_P, φ̇, φ̇_1..φ̇_N'], and its mechanical matrices."""

    A: np.ndarray  # (2n, 2n), n = N' + 2
    b: np.ndarray  # (2n,)
    mass: np.ndarray  # (n, n) symmetric, q = [x_P, φ, φ_1..φ_N'], tray included
    stiffness: np.ndarray  # (n, n)
    pivot_height: float
    tray_mass: float
    tray_length: float
    control_modes: int

    @property
    def n_coordinates(self) -> int:
        """n = N' + 2 generalised coordinates."""
        return self.control_modes + 2


def check_control_modes(model: PendulumModel, control_modes: int) -> None:
    """N' must be a whole number from 0 to the model's N."""
    if isinstance(control_modes, bool) or not isinstance(control_modes, int | np.integer):
        raise InputError(
            f"The number of control modes must be a whole number, not {control_modes!r}."
        )
    if not 0 <= control_modes <= model.n_pendulums:
        raise InputError(
            f"The number of control modes is {control_modes}; the model has "
            f"{model.n_pendulums} pendulums, so it must lie between 0 and {model.n_pendulums}."
        )


def check_tray(pivot_height: float, tray_mass: float) -> None:
    """L_P [m] and m_T [kg] must be positive and at most MAX_LENGTH and the models' MASS_LIMIT (1e308
    overflowed the mass matrix into a traceback)."""
    if not pivot_height > 0:
        raise InputError(f"The pivot height must be positive, not {pivot_height!r} m.")
    check_length("The pivot height", pivot_height)
    if not 0 < tray_mass <= MASS_LIMIT:
        raise InputError(
            f"The tray mass must be positive and at most {MASS_LIMIT:g} kg, not {tray_mass!r} kg."
        )


def liquid_matrices(
    model: PendulumModel, pivot_height: float, control_modes: int
) -> tuple[np.ndarray, np.ndarray]:
    """Mass and stiffness (n, n) of (8a)-(8c) about the pivot, restricted to the first N' pendulums."""
    check_control_modes(model, control_modes)
    keep = np.arange(control_modes + 2)
    mass = model.mass_matrix(pivot_height)[np.ix_(keep, keep)]
    return mass, model.stiffness_matrix(pivot_height)[np.ix_(keep, keep)]


def loaded_matrices(
    mass: np.ndarray, stiffness: np.ndarray, tray_mass: float, levers: np.ndarray, g: float
) -> tuple[np.ndarray, np.ndarray]:
    """Mass and stiffness (..., n, n) with the tray m_T [kg] at levers L̄_T (...,) [m] (20): a frozen
    mass without inertia at depth L̄_T below the pivot."""
    levers = np.asarray(levers, dtype=float)
    n = mass.shape[0]
    M = np.broadcast_to(mass, (*levers.shape, n, n)).copy()
    K = np.broadcast_to(stiffness, (*levers.shape, n, n)).copy()
    M[..., 0, 0] += tray_mass
    M[..., 0, 1] -= tray_mass * levers
    M[..., 1, 0] -= tray_mass * levers
    M[..., 1, 1] += tray_mass * levers**2
    K[..., 1, 1] += tray_mass * g * levers
    return M, K


def state_space(
    mass: np.ndarray,
    stiffness: np.ndarray,
    tray_mass: float,
    levers: np.ndarray,
    g: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A (..., 2n, 2n), b (..., 2n) and the tray-loaded mass, stiffness for tray levers L̄_T (...,) [m].

    The tray adds m_T at lever L̄_T = L_P + L_T to the liquid's matrices like a frozen mass without
    inertia. Rows 1.. of M q̈ + K q = 0 with q̈_0 = ẍ_P given: M_θθ θ̈ = −K_θθ θ − M_θx ẍ_P (K_θx = 0).
    """
    M, K = loaded_matrices(mass, stiffness, tray_mass, levers, g)
    n = mass.shape[0]
    rhs = np.concatenate([K[..., 1:, 1:], M[..., 1:, :1]], axis=-1)
    # Symmetric diagonal scaling first: the pendulum entries m_i l_i² span many decades.
    d = 1.0 / np.sqrt(np.diagonal(M[..., 1:, 1:], axis1=-2, axis2=-1))
    scaled = d[..., :, None] * M[..., 1:, 1:] * d[..., None, :]
    solve = d[..., :, None] * np.linalg.solve(scaled, d[..., :, None] * rhs)
    A = np.zeros((*levers.shape, 2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n + 1 :, 1:n] = -solve[..., :-1]
    b = np.zeros((*levers.shape, 2 * n))
    b[..., n] = 1.0
    b[..., n + 1 :] = -solve[..., -1]
    return A, b, M, K


def tray_system(
    model: PendulumModel,
    pivot_height: float,
    tray_mass: float,
    tray_length: float,
    control_modes: int,
) -> TraySystem:
    """Assemble (21) for the tray (m_T [kg] at depth L_T [m]) and the first N' pendulums of ``model``."""
    mass, stiffness = liquid_matrices(model, pivot_height, control_modes)
    A, b, M, K = state_space(
        mass, stiffness, tray_mass, np.asarray(pivot_height + tray_length), model.g
    )
    return TraySystem(
        A=A,
        b=b,
        mass=M,
        stiffness=K,
        pivot_height=float(pivot_height),
        tray_mass=float(tray_mass),
        tray_length=float(tray_length),
        control_modes=int(control_modes),
    )


@dataclass(frozen=True)
class SymmetricPencil:
    """K φ = ω² M φ of symmetric M (positive definite) and K (..., n, n), solved symmetrically: a
    diagonal scaling d = diag(M)^(-1/2) first (the pendulum entries m_i l_i² span many decades),
    then M_s = L Lᵀ and C = L⁻¹ K_s L⁻ᵀ = Y diag(ω²) Yᵀ, so φ = d L⁻ᵀ y and M φ = L y / d."""

    scale: np.ndarray  # d (..., n)
    lower: np.ndarray  # L (..., n, n)
    squared: np.ndarray  # ω² (..., n) [1/s²], ascending
    vectors: np.ndarray  # Y (..., n, n), orthonormal columns

    @classmethod
    def solve(cls, mass: np.ndarray, stiffness: np.ndarray) -> SymmetricPencil:
        """The pencil of ``mass`` and ``stiffness`` (..., n, n)."""
        d = 1.0 / np.sqrt(np.diagonal(mass, axis1=-2, axis2=-1))
        lower = np.linalg.cholesky(d[..., :, None] * mass * d[..., None, :])
        half = np.linalg.solve(lower, d[..., :, None] * stiffness * d[..., None, :])
        squared, y = np.linalg.eigh(np.linalg.solve(lower, np.swapaxes(half, -1, -2)))
        return cls(d, lower, squared, y)

    @property
    def shapes(self) -> np.ndarray:
        """The modes φ (..., n, m) as columns, M-orthonormal (φᵀ M φ = I)."""
        solved = np.linalg.solve(np.swapaxes(self.lower, -1, -2), self.vectors)
        return self.scale[..., :, None] * solved

    @property
    def momenta(self) -> np.ndarray:
        """M φ (..., n, m) of each mode (columns): the rows of φ⁻¹ = φᵀ M."""
        return (self.lower @ self.vectors) / self.scale[..., :, None]

    def forcing(self, coupling: np.ndarray) -> np.ndarray:
        """−φᵀ c (..., m) of each mode for a coupling vector c (..., n) (e.g. M_θx)."""
        scaled = np.linalg.solve(self.lower, (self.scale * coupling)[..., None])[..., 0]
        return -np.einsum("...im,...i->...m", self.vectors, scaled)
