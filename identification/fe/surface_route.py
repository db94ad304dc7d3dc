"""Which solver a free surface gets: the dense condensation (``condensation``) or, on a large free
surface, sparse shift-invert Lanczos (``sparse_modes``). One decision, for the solve and for the
memory estimate made before meshing (``memory_estimate``)."""

from __future__ import annotations

DENSE_SURFACE_LIMIT = 2500
"""Surface DOFs up to which the lowest modes come from the dense condensation (cubic in them)."""
SPARSE_SHARE = 0.25
"""Largest share of the surface DOFs that the sparse route computes as modes (beyond: the condensation)."""


def dense_surface(surface_dofs: float, modes: int = 0) -> bool:
    """Whether a free surface of ``surface_dofs`` DOFs, ``modes`` of its modes asked for, is condensed
    densely: when it is small, or when most of its modes are wanted anyway."""
    return surface_dofs <= DENSE_SURFACE_LIMIT or modes > SPARSE_SHARE * surface_dofs
