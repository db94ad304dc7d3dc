"""The lowest sloshing modes of a large FE model by sparse shift-invert Lanczos, with the exact remainder.

For a model whose free surface has thousands of DOFs, the dense condensation (``condensation``) costs
(surface DOFs)³; the few lowest modes of K p = λ M_s p (λ = ω²/g, eq. 12 of DESIGN.md) cost one sparse
factorisation of A = K − σ M_s and a few hundred solves with it (ARPACK's shift-invert mode; M_s is only
semi-definite, which that mode allows). The modes p_n are M_s-orthonormal, so φ_n·f̃ of the
condensation is p_n·f here. The same factorisation gives the transfer exactly (to round-off): with
(K − μ M_s)⁻¹ = Σ_n p_n p_nᵀ / (λ_n − μ) + R (R independent of μ, R M_s = 0) and P the M_s-projector
that removes the computed modes,

    cᵀ (K − μ M_s)⁻¹ f = Σ_computed (p_n·c)(p_n·f) / (λ_n − μ) + Σ_j (μ − σ)^j cᵀ y_j,
    y_0 = P A⁻¹ f,   y_j = P A⁻¹ M_s y_(j−1),

a series in (μ − σ)/(λ_(c+1) − σ) over the modes above the computed ones (c of them), one solve a
term for all frequencies at once. It converges for μ below the next mode; ``transfer`` asks for μ up to
``SERIES_REACH`` of the highest computed eigenvalue (the series then gains a factor 1/0.7 a term or
more).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_matrix
from scipy.sparse.linalg import LinearOperator, SuperLU, eigsh

from sloshtray.errors import SloshtrayError
from sloshtray.identification.fe.condensation import symmetric_lu, zero_mode_mask

_SHIFT = 1e-2
"""σ = −_SHIFT / L with L the free surface's size √(∫ dΓ): below the lowest sloshing mode (λ_1 L ~ 1-3),
so K − σ M_s is positive definite; small, so the lowest modes are the best separated."""
SERIES_REACH = 0.7
"""Largest μ of ``transfer`` over the highest computed eigenvalue. Nearer 1 fewer modes reach a given
μ (their count grows about as the square of the highest eigenvalue) and the series takes more terms
(97 at 0.7), but it loses accuracy: on the 8 mm cylinder within 3e-13 of a direct solve at 0.5 and
0.6, 2e-12 at 0.7, 5e-10 at 0.8. 0.7 takes a quarter off `identify --model 3d` of the 2 mm cylinder
(34 s of CPU at load ~8 instead of 46 at 0.5)."""
_SERIES_TOLERANCE = 1e-15
"""The series stops when its next term's vector, (μ − σ)^j y_j at the largest μ, is this fraction of
y_0 (per load; y_0 holds the quasi-static interior response, the outputs are functionals of these)."""
_SERIES_TERMS = 200
_RESIDUAL_TOLERANCE = 1e-8
"""Largest relative residual |K p − λ M_s p| / (|K p| + (|λ| + |σ|) |M_s p|) of a returned mode."""


@dataclass(frozen=True)
class SparseModalBasis:
    """The lowest modes and the shifted factorisation of one FE model (interface of the condensation)."""

    surface: np.ndarray
    eigenvalues: np.ndarray  # λ_n = ω_n²/g [1/m], ascending, the zero mode included
    vectors: np.ndarray  # (DOFs, modes), M_s-orthonormal
    M_s: csr_matrix
    shifted_lu: SuperLU  # K − σ M_s
    shift: float  # σ [1/m]

    @classmethod
    def of(
        cls, K: csr_matrix, M_s: csr_matrix, surface: npt.ArrayLike, count: int
    ) -> SparseModalBasis:
        """The zero mode and the ``count`` lowest sloshing modes of K p = λ M_s p (``surface``: where
        M_s has entries)."""
        K, M_s = csr_matrix(K), csr_matrix(M_s)
        sigma = -_SHIFT / np.sqrt(M_s.sum())
        shifted = symmetric_lu(K - sigma * M_s, "MMD_AT_PLUS_A")
        return cls._solve(K, M_s, np.asarray(surface), shifted, sigma, count)

    @classmethod
    def _solve(
        cls,
        K: csr_matrix,
        M_s: csr_matrix,
        surface: np.ndarray,
        shifted: SuperLU,
        sigma: float,
        count: int,
    ) -> SparseModalBasis:
        n, m = K.shape[0], surface.size
        M_SS = M_s[surface][:, surface].tocsr()

        def extension(values: np.ndarray) -> np.ndarray:
            """A⁻¹ applied to surface loads (m, k) -> (n, k)."""
            loads = np.zeros((n, values.shape[1]))
            loads[surface] = values
            return shifted.solve(loads)

        inverse = LinearOperator((m, m), matvec=lambda v: extension(v.reshape(m, 1))[surface, 0])
        start = np.cos(np.arange(m) * 0.7)  # deterministic ARPACK start vector
        eigenvalues, shapes = eigsh(
            LinearOperator((m, m), matvec=M_SS.dot),  # not called: mode 3 uses OPinv and M only
            k=min(count + 1, m - 2),
            M=M_SS,
            sigma=sigma,
            OPinv=inverse,
            v0=start,
        )
        order = np.argsort(eigenvalues)
        eigenvalues = eigenvalues[order]
        vectors = extension(M_SS @ shapes[:, order]) * (eigenvalues - sigma)
        vectors /= np.sqrt(np.einsum("ik,ik->k", vectors, M_s @ vectors))
        residual = np.linalg.norm(K @ vectors - (M_s @ vectors) * eigenvalues, axis=0)
        scale = np.linalg.norm(K @ vectors, axis=0) + (
            np.abs(eigenvalues) - sigma
        ) * np.linalg.norm(M_s @ vectors, axis=0)
        if np.any(residual > _RESIDUAL_TOLERANCE * scale):
            raise SloshtrayError(
                f"the sparse eigen solve did not converge: relative residual {np.max(residual / scale):.1e}"
            )
        return cls(surface, eigenvalues, vectors, M_s, shifted, float(sigma))

    def with_count(self, K: csr_matrix, count: int) -> SparseModalBasis:
        """The same model's ``count`` lowest modes, from the same factorisation."""
        return self._solve(
            csr_matrix(K), self.M_s, self.surface, self.shifted_lu, self.shift, count
        )

    @property
    def zero_modes(self) -> np.ndarray:
        """Mask of the zero-frequency (constant-pressure) modes."""
        return zero_mode_mask(self.eigenvalues)

    @property
    def modes(self) -> np.ndarray:
        """(surface DOFs, modes): the modes' free-surface values, M_SS-orthonormal."""
        return self.vectors[self.surface]

    @property
    def size(self) -> int:
        """Number of DOFs of the model."""
        return self.vectors.shape[0]

    @property
    def reach(self) -> float:
        """Largest μ [1/m] that ``transfer`` accepts: SERIES_REACH x the highest computed eigenvalue."""
        return SERIES_REACH * float(self.eigenvalues[-1])

    def modal_loads(self, vectors: npt.ArrayLike) -> np.ndarray:
        """p_nᵀ f for the columns of ``vectors`` (DOFs, k) -> (modes, k)."""
        return self.vectors.T @ np.asarray(vectors, dtype=float).reshape(self.size, -1)

    def _remainder_solve(self, vectors: np.ndarray) -> np.ndarray:
        """P A⁻¹ v: the shifted solve with the computed modes removed."""
        solution = self.shifted_lu.solve(np.ascontiguousarray(vectors))
        return solution - self.vectors @ (self.vectors.T @ (self.M_s @ solution))

    def transfer(
        self, functionals: npt.ArrayLike, loads: npt.ArrayLike, mu: npt.ArrayLike
    ) -> np.ndarray:
        """cᵀ (K − μ M_s)⁻¹ f for functionals (DOFs, l), loads (DOFs, k), μ (F,) -> (F, l, k).

        The loads must have no mean (sway and pitch loads have none), and μ must lie within ``reach``.
        """
        C = np.asarray(functionals, dtype=float).reshape(self.size, -1)
        F = np.asarray(loads, dtype=float).reshape(self.size, -1)
        mu = np.atleast_1d(np.asarray(mu, dtype=float))
        if mu.size and float(mu.max()) > self.reach:
            raise SloshtrayError(
                f"μ = {mu.max():.6g} 1/m lies beyond the computed modes' reach {self.reach:.6g} 1/m"
            )
        nonzero = ~self.zero_modes
        lam = self.eigenvalues[nonzero]
        with np.errstate(divide="ignore"):
            weights = 1.0 / (lam[None, :] - mu[:, None])
        U = self.vectors[:, nonzero].T @ F
        V = self.vectors[:, nonzero].T @ C
        response = np.einsum("nl,fn,nk->flk", V, weights, U)
        remainder = self._remainder_solve(F)
        size = np.linalg.norm(remainder, axis=0)
        power = np.ones((mu.size, 1, 1))
        for _ in range(_SERIES_TERMS):
            response = response + power * (C.T @ remainder)[None]
            remainder = self._remainder_solve(self.M_s @ remainder)
            power = power * (mu - self.shift)[:, None, None]
            bound = float(np.abs(power).max(initial=0.0)) * np.linalg.norm(remainder, axis=0)
            if np.all(bound <= _SERIES_TOLERANCE * size):
                return response
        raise SloshtrayError(
            f"the modal remainder series did not converge in {_SERIES_TERMS} terms"
        )
