"""Pendulum parameters straight from the FE modes (DESIGN.md, "modal route"): a cross-check of the
SLSQP fit and a second starting point for it.

With M_s-orthonormal modes φ_n (λ_n = ω_n²/g) and the condensed sway load b (= force_x) and torque
t (= torque_y about the free-surface centre O), the FE transfer functions near the pole ω_n are

    H_xx ≈ ρ g ω² (φ_n·b)² / (ω_n² − ω²),      H_xφ(O) ≈ ρ g ω² (φ_n·b)(φ_n·t) / (ω_n² − ω²),

and the pendulum model's residues (9a)-(9b) at L_P = 0 are m_n ω_n⁴ and −m_n ω_n⁴ L_n, so

    m_n = ρ (φ_n·b)² / λ_n,      L_n = −(φ_n·t)/(φ_n·b)      (the hinge depth, not L_n + l_n).

The frozen mass takes the rest of the liquid at the depth that puts the model's centre of mass at
the liquid's; its inertia is left at zero.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sloshtray.identification.fe.sloshing_modes import SloshingMode


def modal_pendulums(modes: list[SloshingMode]) -> tuple[np.ndarray, np.ndarray]:
    """Masses m_n [kg] and hinge depths L_n [m] of FE modes (``sloshing_modes``: from the dense
    condensation or, on a large free surface, the sparse modes), in their order.

    A mode that sway does not excite has m_n at round-off and a meaningless L_n (NaN or huge).
    """
    masses = np.array([mode.effective_mass for mode in modes])
    return masses, np.array([mode.hinge_depth for mode in modes])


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
