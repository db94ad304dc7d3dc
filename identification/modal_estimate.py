"""Pendulum parameters straight from the FE modes (DESIGN.md, "modal route"): a cross-check of the
SLSQP fit and a second starting point for it.

With M_s-orthonormal modes φ_n (λ_n = ω_n²/g) and the condensed sway load b (= force_x) and torque
t (= torque_y about the free-surface centre O), the FE transfer functions have the poles

    H_xx ≈ ρ ω⁴ (φ_n·b)² / (g λ_n (ω_n² − ω²)) ...,  H_xφ(O)/H_xx → (φ_n·t)/(φ_n·b)  at ω → ω_n,

and the pendulum model's residues (9a)-(9b) at L_P = 0 are m_n ω_n⁴ and −m_n ω_n⁴ L_n, so

    m_n = ρ (φ_n·b)² / λ_n,      L_n = −(φ_n·t)/(φ_n·b)      (the hinge depth, not L_n + l_n).

The frozen mass takes the rest of the liquid at the depth that puts the model's centre of mass at
the liquid's; its inertia is left at zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fe_model import FEModel


@dataclass(frozen=True)
class ModalPendulums:
    """Per non-zero FE mode (ascending): frequency, modal mass, hinge depth, modal pitch inertia.

    A mode that sway does not excite has its mass at round-off and a meaningless hinge depth (NaN
    or huge); ``pitch_inertias`` = ρ(φ_n·t)²/λ_n [kg m²] tells whether pitch excites it.
    """

    frequencies_hz: np.ndarray
    masses: np.ndarray  # [kg]
    hinge_depths: np.ndarray  # [m]
    pitch_inertias: np.ndarray  # [kg m²], about the free-surface centre


def modal_pendulums(fe: FEModel) -> ModalPendulums:
    """The modal route for every non-zero mode of an FE model."""
    condensation = fe.condensation
    keep = ~condensation.zero_modes
    eigenvalues = condensation.eigenvalues[keep]
    loads = np.column_stack([fe.force_x, fe.torque_y(0.0)])
    participation = condensation.modal_loads(loads)[keep]
    force, torque = participation[:, 0], participation[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        hinge_depths = -torque / force
    return ModalPendulums(
        frequencies_hz=np.sqrt(fe.g * eigenvalues) / (2 * np.pi),
        masses=fe.density * force**2 / eigenvalues,
        hinge_depths=hinge_depths,
        pitch_inertias=fe.density * torque**2 / eigenvalues,
    )


def modal_theta(
    masses: np.ndarray,
    hinge_depths: np.ndarray,
    lengths: np.ndarray,
    liquid_mass: float,
    centre_of_mass_depth: float,
) -> np.ndarray:
    """θ = [m0, L0, I0, m_i, L_i] from modal pendulums; m0 and L0 from mass and centre of mass."""
    m0 = liquid_mass - masses.sum()
    L0 = (liquid_mass * centre_of_mass_depth - masses @ (hinge_depths + lengths)) / m0
    return np.concatenate([[m0, L0, 0.0], masses, hinge_depths])
