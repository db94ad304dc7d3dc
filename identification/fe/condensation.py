"""Exact condensation of the sloshing problem onto the free-surface DOFs.

M_s acts on the free-surface DOFs S only, so eliminating the others (I) from (K − μ M_s) p = f,
μ = ω²/g, leaves the dense surface problem (S − μ M_SS) p_S = f_S − K_SI K_II⁻¹ f_I with the
Schur complement S = K_SS − K_SI K_II⁻¹ K_IS (a discrete Dirichlet-to-Neumann map). Its generalised
eigenpairs S φ = λ M_SS φ, M_SS-orthonormal, are the sloshing modes (ω² = g λ, eq. 12 of DESIGN.md), and

    cᵀ (K − μ M_s)⁻¹ f = c_Iᵀ K_II⁻¹ f_I + Σ_n (φ_n·c̃)(φ_n·f̃) / (λ_n − μ)

holds exactly (c̃, f̃ condensed like f above): a static part plus a complete modal sum. Each frequency then
costs a few dot products, whatever the mesh size.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.linalg
from scipy.sparse import csc_matrix, csr_matrix
from scipy.sparse.linalg import SuperLU, splu

from sloshtray.threads import one_blas_thread

ZERO_EIGENVALUE = (
    1e-9  # relative to the largest: the constant-pressure mode of an unconstrained model
)


def zero_mode_mask(eigenvalues: np.ndarray) -> np.ndarray:
    """Mask of the zero-frequency (constant-pressure) modes among ``eigenvalues``: below
    :data:`ZERO_EIGENVALUE` of the largest, present when no DOF is constrained."""
    return eigenvalues < ZERO_EIGENVALUE * float(np.abs(eigenvalues).max())


@dataclass(frozen=True)
class SurfaceCondensation:
    """Surface eigenpairs and the interior factorisation of one FE model; see the module docstring."""

    interior: np.ndarray
    surface: np.ndarray
    K_SI: csr_matrix
    K_II_lu: object  # scipy.sparse.linalg.SuperLU
    eigenvalues: np.ndarray  # λ_n = ω_n²/g [1/m], ascending
    modes: np.ndarray  # (surface DOFs, modes), M_SS-orthonormal

    @classmethod
    def of(cls, K: csr_matrix, M_s: csr_matrix, surface: npt.ArrayLike) -> SurfaceCondensation:
        """Condense K, M_s onto the DOF positions ``surface`` (those where M_s has entries)."""
        surface = np.asarray(surface)
        interior = np.setdiff1d(np.arange(K.shape[0]), surface)
        K = csr_matrix(K)
        # The dense blocks are small: extra BLAS threads only contend (4x slower on a busy 2-core machine).
        with one_blas_thread():
            K_II_lu = symmetric_lu(K[interior][:, interior], "MMD_AT_PLUS_A")
            K_SI = K[surface][:, interior].tocsr()
            schur = _schur_complement(K, interior, surface, K_II_lu)
            M_SS = csr_matrix(M_s)[surface][:, surface].toarray()
            eigenvalues, modes = scipy.linalg.eigh(0.5 * (schur + schur.T), 0.5 * (M_SS + M_SS.T))
        return cls(interior, surface, K_SI, K_II_lu, eigenvalues, modes)

    @property
    def zero_modes(self) -> np.ndarray:
        """Mask of the zero-frequency (constant-pressure) modes, present when no DOF is constrained."""
        return zero_mode_mask(self.eigenvalues)

    def _split(self, vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K_II⁻¹ v_I, v_S − K_SI K_II⁻¹ v_I) for the columns of ``vectors`` (DOFs, k)."""
        interior_solution = self.K_II_lu.solve(np.ascontiguousarray(vectors[self.interior]))
        return interior_solution, vectors[self.surface] - self.K_SI @ interior_solution

    def modal_loads(self, vectors: npt.ArrayLike) -> np.ndarray:
        """φ_nᵀ f̃ for the columns of ``vectors`` (DOFs, k) -> (modes, k): modal participations."""
        _, condensed = self._split(np.asarray(vectors, dtype=float).reshape(self.size, -1))
        return self.modes.T @ condensed

    @property
    def size(self) -> int:
        """Number of DOFs of the uncondensed model."""
        return self.interior.size + self.surface.size

    def transfer(
        self, functionals: npt.ArrayLike, loads: npt.ArrayLike, mu: npt.ArrayLike
    ) -> np.ndarray:
        """cᵀ (K − μ M_s)⁻¹ f for functionals (DOFs, l), loads (DOFs, k), μ (F,) -> (F, l, k).

        At μ = 0 the constant-pressure mode (if any) is left out: the loads of interest vanish there.
        """
        C = np.asarray(functionals, dtype=float).reshape(self.size, -1)
        F = np.asarray(loads, dtype=float).reshape(self.size, -1)
        mu = np.atleast_1d(np.asarray(mu, dtype=float))
        load_interior, load_surface = self._split(F)
        _, functional_surface = self._split(C)
        static = C[self.interior].T @ load_interior
        U = self.modes.T @ load_surface
        V = self.modes.T @ functional_surface
        with np.errstate(divide="ignore"):
            weights = 1.0 / (self.eigenvalues[None, :] - mu[:, None])
        weights[np.ix_(mu == 0, self.zero_modes)] = 0.0
        return static[None] + np.einsum("nl,fn,nk->flk", V, weights, U)


def symmetric_lu(A: csr_matrix, ordering: str) -> SuperLU:
    """SuperLU of a symmetric positive (semi-)definite matrix with diagonal pivots only."""
    return splu(
        csc_matrix(A),
        permc_spec=ordering,
        options={"SymmetricMode": True, "DiagPivotThresh": 0.0},
    )


def _schur_complement(
    K: csr_matrix, interior: np.ndarray, surface: np.ndarray, K_II_lu: SuperLU
) -> np.ndarray:
    """K_SS − K_SI K_II⁻¹ K_IS (dense) as the trailing block of one sparse LU with S ordered last.

    The interior comes first in ``K_II_lu``'s fill-reducing order; the factorisation of
    [[K_II, K_IS], [K_SI, K_SS + cI]] leaves L_SS U_SS = S + cI in its trailing block (the shift c keeps
    that block definite when K is singular: the constant pressure). One factorisation replaces |S|
    solves with K_II. Should SuperLU move a surface DOF out of the trailing block, the solves are done.
    """
    order = np.concatenate([interior[np.argsort(K_II_lu.perm_c)], surface])
    n, s = order.size, surface.size
    bordered = K[order][:, order].tocsc()
    shift = float(np.abs(bordered.diagonal()[n - s :]).max())
    bordered = bordered + csc_matrix(
        (np.full(s, shift), (np.arange(n - s, n), np.arange(n - s, n))), shape=(n, n)
    )
    lu = symmetric_lu(bordered, "NATURAL")
    position = lu.perm_c[n - s :] - (n - s)  # trailing-block position of each surface DOF
    if not (
        np.array_equal(lu.perm_r, lu.perm_c) and np.array_equal(np.sort(position), np.arange(s))
    ):
        K_SI = K[surface][:, interior]
        coupling = K_II_lu.solve(K_SI.T.toarray())
        return K[surface][:, surface].toarray() - K_SI @ coupling
    trailing = lu.L[n - s :, n - s :].toarray() @ lu.U[n - s :, n - s :].toarray()
    schur = trailing[np.ix_(position, position)]
    schur[np.diag_indices(s)] -= shift
    return schur
