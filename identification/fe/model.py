"""The FE model of the liquid: one interface over the axisymmetric and the 3-D discretisations.

Semi-discrete equations (paper eq. 4 with the signs of DESIGN.md), p the dynamic pressure [Pa]:

    K p + (1/g) M_s p̈ = f,      f = ρ ẍ_P · sway_load + ρ φ̈ · pitch_load(L_P)

for a rigid container motion: sway x_P along x, pitch φ about +y through the point on the axis at the
height L_P above the free surface (−h: the bottom point B). The liquid's force and moment on the container
(eq. 5) are F_x = force_x · p and M_y = torque_y(L_P) · p about the same point, and the free-surface
elevation is η = E p / (ρ g) with E = elevation_operator(points). The wall kernels are shared,
sway_load = −force_x and pitch_load = −torque_y, which is the reciprocity H_xφ = H_φx.

All matrices and vectors are the whole body's (axisymmetric: integrated over θ; half model: doubled),
so the two discretisations are interchangeable.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_matrix

from sloshtray.defaults import MODEL_KINDS
from sloshtray.errors import InputError
from sloshtray.identification.fe.axisymmetric import MeridianForms, check_azimuthal_order
from sloshtray.identification.fe.condensation import SurfaceCondensation
from sloshtray.identification.fe.memory_estimate import check_fe_memory, dense_surface_bytes
from sloshtray.identification.fe.sparse_modes import SERIES_REACH, SparseModalBasis
from sloshtray.identification.fe.surface_route import dense_surface
from sloshtray.identification.fe.volume import VolumeDiscretisation
from sloshtray.identification.geometry.container import Container
from sloshtray.identification.geometry.meshing import meridian_mesh, volume_mesh
from sloshtray.identification.pendulum_model import DEFAULT_DENSITY, DEFAULT_GRAVITY
from sloshtray.sizes import check_memory


class Discretisation(Protocol):
    """What ``AxisymmetricDiscretisation`` and ``VolumeDiscretisation`` provide."""

    K: csr_matrix
    M_s: csr_matrix
    force_x: np.ndarray
    moment_y: np.ndarray
    volume: float

    @property
    def surface_dofs(self) -> np.ndarray: ...

    @property
    def surface_points(self) -> np.ndarray: ...

    def probe(self, points: npt.ArrayLike) -> csr_matrix: ...


@dataclass(frozen=True)
class FEModel:
    """Matrices, load vectors and reaction functionals of one liquid FE model (SI units)."""

    discretisation: Discretisation = field(repr=False)
    kind: str  # "axisymmetric" | "3d"
    density: float = DEFAULT_DENSITY
    g: float = DEFAULT_GRAVITY
    container: Any = field(default=None, repr=False)
    azimuthal_order: int | None = None  # axisymmetric only
    half: bool = False  # 3-D only
    _sparse_cache: list[SparseModalBasis] = field(  # the largest sparse basis computed, if any
        default_factory=list, init=False, repr=False, compare=False
    )

    @property
    def K(self) -> csr_matrix:
        """Stiffness ∫ ∇q·∇p dΩ [m]."""
        return self.discretisation.K

    @property
    def M_s(self) -> csr_matrix:
        """Free-surface mass ∫_Γf q p dΓ [m²]."""
        return self.discretisation.M_s

    @property
    def n_dofs(self) -> int:
        """Length of the pressure vector p."""
        return self.K.shape[0]

    @property
    def volume(self) -> float:
        """Liquid volume [m³]."""
        return float(self.discretisation.volume)

    @property
    def liquid_mass(self) -> float:
        """ρ V [kg]."""
        return self.density * self.volume

    @property
    def force_x(self) -> np.ndarray:
        """F_x = force_x · p [N]: ∫_Γw q n_x dΓ [m²]."""
        return self.discretisation.force_x

    @property
    def sway_load(self) -> np.ndarray:
        """f = ρ ẍ_P sway_load: ∂p/∂n = −ρ ẍ_P n_x on the wall, so sway_load = −force_x [m²]."""
        return -self.discretisation.force_x

    def torque_y(self, pivot_height: float) -> np.ndarray:
        """M_y = torque_y · p [N m] about the axis point L_P above the surface: ∫ q ((z − L_P) n_x − x n_z)."""
        return self.discretisation.moment_y - pivot_height * self.discretisation.force_x

    def pitch_load(self, pivot_height: float) -> np.ndarray:
        """f = ρ φ̈ pitch_load for a rotation about +y through the axis point L_P: −torque_y [m³]."""
        return -self.torque_y(pivot_height)

    @property
    def surface_dofs(self) -> np.ndarray:
        """Positions in p of the free-surface DOFs (where M_s acts)."""
        return self.discretisation.surface_dofs

    @property
    def surface_points(self) -> np.ndarray:
        """(x, y) [m] of the free-surface DOFs (axisymmetric: (r, 0), the ray where cos mθ = 1)."""
        return self.discretisation.surface_points

    def elevation_operator(self, points: npt.ArrayLike) -> csr_matrix:
        """E with η = E p / (ρ g) [m] at free-surface points (P, 2) of (x, y) [m]."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        if points.ndim != 2 or points.shape[1] != 2:
            raise InputError(
                f"free-surface points must be an array of (x, y) rows, got {points.shape}."
            )
        return self.discretisation.probe(points)

    @cached_property
    def wall_points(self) -> np.ndarray:
        """The default elevation points: the wall on the motion axis, (+x, 0) and (−x, 0) [m].

        Taken from the free-surface nodes on y = 0 (all of them if the mesh has none there).
        """
        points = self.surface_points
        on_axis = np.abs(points[:, 1]) < 1e-9 * float(np.ptp(points[:, 0]))
        x = points[on_axis, 0] if on_axis.any() else points[:, 0]
        right = float(x.max())
        left = -right if self.kind == "axisymmetric" else float(x.min())
        return np.array([[right, 0.0], [left, 0.0]])

    @cached_property
    def condensation(self) -> SurfaceCondensation:
        """The exact free-surface condensation (modes and static parts), computed once; its dense
        arrays checked against the memory limit first (the estimate before meshing expects the
        sparse route on a large surface, and a request for many modes can still lead here)."""
        n = self.surface_dofs.size
        check_memory(
            f"The dense condensation of the free surface's {n} DOFs",
            dense_surface_bytes(n),
        )
        return SurfaceCondensation.of(self.K, self.M_s, self.surface_dofs)

    def modal_basis(self, count: int, reach: float = 0.0) -> SurfaceCondensation | SparseModalBasis:
        """At least the ``count`` lowest modes, and a transfer exact for μ = ω²/g up to ``reach``
        [1/m]: the condensation when it exists, or when ``surface_route.dense_surface`` chooses it,
        else the lowest modes by sparse shift-invert Lanczos (as many as that reach needs, Weyl's
        count for a first guess; the largest basis is kept for later calls)."""
        surface = self.surface_dofs.size
        if "condensation" in self.__dict__ or dense_surface(surface):
            return self.condensation
        count = max(count, _weyl_count(float(self.M_s.sum()), reach / SERIES_REACH, self.half))
        basis = self._sparse_cache[0] if self._sparse_cache else None
        while basis is None or basis.eigenvalues.size <= count or basis.reach < reach:
            if basis is not None and basis.eigenvalues.size > count:  # too few for the reach
                count *= 2
            if dense_surface(surface, count):
                return self.condensation
            if basis is None:
                basis = SparseModalBasis.of(self.K, self.M_s, self.surface_dofs, count)
            else:
                basis = basis.with_count(self.K, count)
            self._sparse_cache[:] = [basis]
        return basis


def _weyl_count(area: float, eigenvalue: float, half: bool) -> int:
    """Sloshing modes below λ [1/m] on a free surface of ``area`` [m²] (a deep liquid's Weyl law,
    λ ~ the wave number: N ≈ area λ² / 4π, half of them symmetric), with a margin of 20 % + 10."""
    whole = area * eigenvalue**2 / (4 * np.pi)
    return int(1.2 * (whole / 2 if half else whole)) + 10


def check_model_kind(model: str) -> str:
    """``model`` if it is a known FE model kind, else InputError."""
    if model not in MODEL_KINDS:
        raise InputError(f"model must be one of {', '.join(MODEL_KINDS)}, got {model!r}.")
    return model


def axisymmetric_orders(
    container: Container, mesh_size: float | None = None
) -> Callable[[int], FEModel]:
    """Mesh and assemble the meridian section once; the result builds the FE model of any order m ≥ 0."""
    if container.kind != "axisymmetric":
        raise InputError(
            f"container {container.name!r} is of kind {container.kind!r}, which has no axisymmetric "
            "FE model: use the 3-D model (model='3d', on the command line --model 3d)."
        )
    check_fe_memory(container, "axisymmetric", mesh_size)
    forms = MeridianForms.of_mesh(meridian_mesh(container, mesh_size))

    def of_order(azimuthal_order: int) -> FEModel:
        return FEModel(
            forms.for_order(azimuthal_order),
            kind="axisymmetric",
            density=container.density,
            g=container.g,
            container=container,
            azimuthal_order=int(azimuthal_order),
        )

    return of_order


def build_fe_model(
    container: Container,
    model: str = "axisymmetric",
    mesh_size: float | None = None,
    azimuthal_order: int = 1,
    half: bool = True,
) -> FEModel:
    """Mesh the liquid of ``container`` and assemble its FE model (P2, isoparametric).

    ``model``: "axisymmetric" (meridian section, one azimuthal order m; m = 1 is what sway and pitch
    excite) or "3d" (tetrahedra; ``half`` uses the xz-symmetric half where the container has that
    symmetry: a surface-mesh body that is not symmetric about y = 0 is modelled whole, see
    ``FEModel.half``). ``mesh_size`` [m] defaults to the meshing module's size for the model.
    """
    check_model_kind(model)
    if model == "axisymmetric":
        order = check_azimuthal_order(azimuthal_order)
        return axisymmetric_orders(container, mesh_size)(order)
    half = bool(half)
    check_fe_memory(container, model, mesh_size, half)
    try:
        mesh = volume_mesh(container, mesh_size, half)
    except InputError:
        if not (half and container.kind == "mesh"):
            raise
        half = False  # the body has no xz symmetry
        mesh = volume_mesh(container, mesh_size, half)
    discretisation = VolumeDiscretisation.of_mesh(mesh, half)
    return FEModel(
        discretisation,
        kind=model,
        density=container.density,
        g=container.g,
        container=container,
        half=half,
    )
