"""The lowest sloshing modes of a large FE model by sparse shift-invert Lanczos, with the exact static part.

For a model whose free surface has thousands of DOFs, the dense condensation (``condensation``) costs
(surface DOFs)³; the few lowest modes of K p = λ M_s p (λ = ω²/g, eq. 12 of DESIGN.md) cost one sparse
factorisation of K − σ M_s and a few hundred solves with it (ARPACK's shift-invert mode; M_s is only
semi-definite, which that mode allows). The modes p_n are M_s-orthonormal, so φ_n·f̃ of the
condensation is p_n·f here. The transfer is the static response plus the modal sum in
mode-acceleration form,

    cᵀ (K − μ M_s)⁻¹ f = cᵀ G f + Σ_n (p_n·c)(p_n·f) μ / (λ_n (λ_n − μ)),

exact at μ = 0 and truncated above the computed modes (the terms fall off as μ/λ_n²). G is K's inverse
on loads without a mean (K p = f with p's M_s-mean removed): K is singular (the constant pressure) in 3-D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_matrix
from scipy.sparse.linalg import LinearOperator, SuperLU, eigsh

from sloshtray.identification.fe.condensation import ZERO_EIGENVALUE, symmetric_lu

_SHIFT = 1e-2
"""σ = −_SHIFT / L with L the free surface's size √(∫ dΓ): below the lowest sloshing mode (λ_1 L ~ 1-3),
so K − σ M_s is positive definite; small, so the lowest modes are the best separated."""


@dataclass(frozen=True)
class SparseModalBasis:
    """The ``count`` lowest modes and the static solver of one FE model (interface of the condensation)."""

    surface: np.ndarray
    eigenvalues: np.ndarray  # λ_n = ω_n²/g [1/m], ascending, the zero mode included
    vectors: np.ndarray  # (DOFs, modes), M_s-orthonormal
    static_lu: SuperLU  # K with the pinned DOF removed
    pinned: int
    constant_mean: np.ndarray  # M_s 1 / (1ᵀ M_s 1): p's M_s-mean is constant_mean·p

    @classmethod
    def of(
        cls, K: csr_matrix, M_s: csr_matrix, surface: npt.ArrayLike, count: int
    ) -> SparseModalBasis:
        """The zero mode and the ``count`` lowest sloshing modes of K p = λ M_s p (``surface``: where
        M_s has entries)."""
        K, M_s = csr_matrix(K), csr_matrix(M_s)
        n = K.shape[0]
        weights = np.asarray(M_s.sum(axis=1)).ravel()
        sigma = -_SHIFT / np.sqrt(weights.sum())
        shifted = symmetric_lu(K - sigma * M_s, "MMD_AT_PLUS_A")
        inverse = LinearOperator((n, n), matvec=shifted.solve, dtype=float)
        start = np.cos(np.arange(n) * 0.7)  # deterministic ARPACK start vector
        eigenvalues, vectors = eigsh(
            K, k=min(count + 1, n - 2), M=M_s, sigma=sigma, OPinv=inverse, v0=start
        )
        order = np.argsort(eigenvalues)
        vectors = vectors[:, order]
        vectors /= np.sqrt(np.einsum("ik,ik->k", vectors, M_s @ vectors))
        pinned = n - 1
        keep = np.arange(n - 1)
        static_lu = symmetric_lu(K[keep][:, keep], "MMD_AT_PLUS_A")
        return cls(
            np.asarray(surface),
            eigenvalues[order],
            vectors,
            static_lu,
            pinned,
            weights / weights.sum(),
        )

    @property
    def zero_modes(self) -> np.ndarray:
        """Mask of the zero-frequency (constant-pressure) modes."""
        return self.eigenvalues < ZERO_EIGENVALUE * float(np.abs(self.eigenvalues).max())

    @property
    def modes(self) -> np.ndarray:
        """(surface DOFs, modes): the modes' free-surface values, M_SS-orthonormal."""
        return self.vectors[self.surface]

    @property
    def size(self) -> int:
        """Number of DOFs of the model."""
        return self.vectors.shape[0]

    def modal_loads(self, vectors: npt.ArrayLike) -> np.ndarray:
        """p_nᵀ f for the columns of ``vectors`` (DOFs, k) -> (modes, k)."""
        return self.vectors.T @ np.asarray(vectors, dtype=float).reshape(self.size, -1)

    def static(self, loads: np.ndarray) -> np.ndarray:
        """G f for mean-free loads (DOFs, k): K p = f with the pinned DOF at 0, then p's mean removed."""
        solution = np.zeros_like(loads)
        keep = np.arange(self.size) != self.pinned
        solution[keep] = self.static_lu.solve(np.ascontiguousarray(loads[keep]))
        return solution - self.constant_mean @ solution

    def transfer(
        self, functionals: npt.ArrayLike, loads: npt.ArrayLike, mu: npt.ArrayLike
    ) -> np.ndarray:
        """cᵀ (K − μ M_s)⁻¹ f for functionals (DOFs, l), loads (DOFs, k), μ (F,) -> (F, l, k).

        The loads must have no mean (sway and pitch loads have none); exact at μ = 0, truncated above
        the computed modes otherwise.
        """
        C = np.asarray(functionals, dtype=float).reshape(self.size, -1)
        F = np.asarray(loads, dtype=float).reshape(self.size, -1)
        mu = np.atleast_1d(np.asarray(mu, dtype=float))
        static = C.T @ self.static(F)
        nonzero = ~self.zero_modes
        lam = self.eigenvalues[nonzero]
        U = self.vectors[:, nonzero].T @ F
        V = self.vectors[:, nonzero].T @ C
        weights = mu[:, None] / (lam[None, :] * (lam[None, :] - mu[:, None]))
        return static[None] + np.einsum("nl,fn,nk->flk", V, weights, U)
