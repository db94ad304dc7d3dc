"""Virtual tray tuning (22)-(23): the tray length L_T that makes the φ_1-dominated mode uncontrollable.

For each L_T the left eigenvectors w of A(L_T) (21) are computed; the targeted mode is the oscillatory one
whose unit left eigenvector has the largest φ̇_1 component. ‖w_sᵀb‖² of (23) touches zero without a sign
change, so the root finder works on the real, signed wᵀb instead: the eigenvector's complex phase is
fixed by making its φ̇_1 component real and positive (for the undamped model wᵀb is then real).

The root finder's wᵀb comes from the symmetric pencil of the undamped system instead of a general
eigen solve of A: with K_θθ φ = ω² M_θθ φ (θ = [φ, φ_1..φ_N'], the x_P row dropped as in (21)), the
left eigenvector of A for λ = iω is w = [0, iω v, 0, v] on [x_P, θ, ẋ_P, θ̇] with v = M_θθ φ (wᵀA = λwᵀ
row by row), so wᵀb = −φᵀ M_θx and ‖w‖² = (1 + ω²)‖v‖²: one batched Cholesky and symmetric eigen
solve, 10x cheaper, equal to the general route to round-off (tests).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshtray.control.tray_system import (
    SymmetricPencil,
    TraySystem,
    check_control_modes,
    check_tray,
    liquid_matrices,
    loaded_matrices,
    tray_system,
)
from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.roots import bracketed_root

_GRID_POINTS = 32  # sign-change scan of wᵀb over [0, L_max]
_ROOT_TOLERANCE = 1e-9  # |wᵀb| at a root, relative to the scan's largest |wᵀb|; larger = a jump


@dataclass(frozen=True)
class TrayTuning:
    """The tuned tray: L_T [m], all roots found, the mode made uncontrollable and the Hautus figures."""

    tray_length: float
    roots: tuple[float, ...]
    system: TraySystem
    mode_frequency: float  # [rad/s] of the uncontrollable mode
    hautus_residual: float  # σ_min([λ_s I − A, b]) / ‖[A, b]‖ at the root: ~0 means uncontrollable
    hautus_margin: (
        float  # smallest |w_jᵀ b| / ‖b‖ of the other oscillatory modes: > 0 = controllable
    )


def _phase_fixed_modes(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Oscillatory λ (..., m), unit left eigenvectors (..., 2n, m) with φ̇_1 components real ≥ 0,
    and the index (...) of the targeted mode: the largest |φ̇_1| component."""
    eigenvalues, vectors = np.linalg.eig(np.swapaxes(A, -1, -2))  # left eigenvectors of A
    order = np.argsort(-eigenvalues.imag, axis=-1)  # positive imaginary parts first
    count = (A.shape[-1] - 2) // 2  # oscillatory pairs: all but the x_P double integrator
    pick = order[..., :count]
    eigenvalues = np.take_along_axis(eigenvalues, pick, axis=-1)
    vectors = np.take_along_axis(vectors, pick[..., None, :], axis=-1)
    vectors = vectors / np.linalg.norm(vectors, axis=-2, keepdims=True)
    rate_1 = A.shape[-1] // 2 + 2  # index of φ̇_1 in x
    component = vectors[..., rate_1, :]
    vectors = vectors * (np.conj(component) / np.abs(component))[..., None, :]
    return eigenvalues, vectors, np.argmax(np.abs(component), axis=-1)


def _signed(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """The real, signed w_sᵀ b (...) of the φ_1-dominated mode (23) (w_s unit, φ̇_1 component > 0),
    from the tray-loaded mass and stiffness (..., n, n) by their symmetric pencil (module docstring)."""
    pencil = SymmetricPencil.solve(M[..., 1:, 1:], K[..., 1:, 1:])
    squared, v = pencil.squared, pencil.momenta  # v = M_θθ φ of each mode (columns)
    forcing = pencil.forcing(M[..., 1:, 0])  # −φᵀ M_θx of each mode
    norms = np.sqrt(1.0 + np.abs(squared)) * np.linalg.norm(v, axis=-2)  # ‖w‖ of each mode
    component = v[..., 1, :] / norms  # the unit w's φ̇_1 entry (θ̇ = [φ̇, φ̇_1, ...])
    target = np.argmax(np.abs(component), axis=-1)[..., None]
    signed = np.sign(component) * forcing / norms
    return np.take_along_axis(signed, target, axis=-1)[..., 0]


def _hautus(system: TraySystem) -> tuple[float, float, float]:
    """Mode frequency, scaled σ_min of [λ_s I − A, b] and the other modes' smallest |wᵀb|/‖b‖."""
    eigenvalues, vectors, target = _phase_fixed_modes(system.A)
    lam = eigenvalues[target]
    size = system.A.shape[0]
    pencil = np.column_stack([lam * np.eye(size) - system.A, system.b])
    scale = np.linalg.norm(np.column_stack([system.A, system.b]), 2)
    residual = np.linalg.svd(pencil, compute_uv=False)[-1] / scale
    others = np.delete(vectors, target, axis=1)
    margin = np.abs(others.T @ system.b).min() / np.linalg.norm(system.b) if others.size else np.inf
    return abs(lam.imag), float(residual), float(margin)


def _liquid_height(model: PendulumModel) -> float:
    """The fill height h [m] from the model's container record, else twice the centre-of-mass depth."""
    return float(model.container.get("fill_height", 2.0 * model.centre_of_mass_depth))


def tune_tray_length(
    model: PendulumModel, pivot_height: float, tray_mass: float, control_modes: int
) -> TrayTuning:
    """Find L_T ≥ 0 with w_sᵀ b = 0 (22)-(23) for fixed L_P [m] and m_T [kg]; the smallest root is used.

    Needs at least one pendulum in the controller. Raises InputError naming the paper's hints when
    no root exists in [0, L_max] (L_max = 20 (L_P + h_liquid)).
    """
    check_control_modes(model, control_modes)
    if control_modes < 1:
        raise InputError("The tuned tray needs at least one control mode (--control-modes ≥ 1).")
    check_tray(pivot_height, tray_mass)
    height = _liquid_height(model)
    span = 20.0 * (pivot_height + height)
    # Fine near the container, geometric beyond: the root sits near L_1 + l_1 for a heavy tray.
    grid = np.unique(
        np.concatenate(
            [np.linspace(0.0, 2 * height, 12), np.geomspace(2 * height, span, _GRID_POINTS - 12)]
        )
    )
    mass, stiffness = liquid_matrices(model, pivot_height, control_modes)

    def signed(lengths: np.ndarray) -> np.ndarray:
        return _signed(
            *loaded_matrices(mass, stiffness, tray_mass, pivot_height + lengths, model.g)
        )

    values = signed(grid)
    scale = np.abs(values).max()
    roots = []
    for k in np.flatnonzero(np.sign(values[1:]) * np.sign(values[:-1]) <= 0):
        if values[k] == 0.0:
            roots.append(float(grid[k]))
            continue
        ends = (float(values[k]), float(values[k + 1]))
        root = bracketed_root(signed, float(grid[k]), float(grid[k + 1]), ends)  # to 1e-15 m
        if abs(signed(np.asarray(root))) <= _ROOT_TOLERANCE * scale:  # a jump is no root
            roots.append(float(root))
    roots = sorted(set(roots))
    if not roots:
        hints = []
        if pivot_height <= 3 * height:
            hints.append(f"raise the pivot height above 3 h_liquid = {3 * height:.4g} m")
        if tray_mass <= model.total_mass:
            hints.append(f"raise the tray mass above m_liquid = {model.total_mass:.4g} kg")
        raise InputError(
            f"No tray length 0 ≤ L_T ≤ {span:.4g} m makes the first mode uncontrollable for tray "
            f"mass {tray_mass:g} kg and pivot height {pivot_height:g} m; "
            f"{' or '.join(hints) or 'raise the tray mass'}."
        )
    system = tray_system(model, pivot_height, tray_mass, roots[0], control_modes)
    frequency, residual, margin = _hautus(system)
    return TrayTuning(
        tray_length=roots[0],
        roots=tuple(roots),
        system=system,
        mode_frequency=frequency,
        hautus_residual=residual,
        hautus_margin=margin,
    )
