"""What the FE work on a mesh size will need in memory, estimated before meshing and refused above
the limit (``sizes.check_memory``, ``--max-memory``) in one sentence.

The estimate counts the work the solve will actually do: the mesh, the assembly and one sparse
factorisation per element, and on the free surface the route ``surface_route.dense_surface`` takes,
the dense condensation's (surface DOFs)² arrays or the sparse modes' vectors, which are far smaller
(``tests/benchmarks/bench_identify.py --3d`` compares it with the measured peak). The kept modes of
``modes --count`` are estimated here too.
"""

from __future__ import annotations

import math

import numpy as np

from sloshtray.identification.fe.surface_route import dense_surface
from sloshtray.identification.geometry.container import Container
from sloshtray.identification.geometry.mesh_size import (
    GRADING,
    characteristic_length,
    default_mesh_size,
    grading_slope,
    largest_growth,
)
from sloshtray.sizes import check_memory

MESH_KIND = {"axisymmetric": "meridian", "3d": "volume"}
ELEMENTS_PER_CELL = {"meridian": 2.0, "volume": 6.0}
"""Triangles per square, tetrahedra per cube of side mesh_size (a structured estimate)."""
BYTES_PER_ELEMENT = {"meridian": 3e3, "volume": 3e4}
"""Memory per quadratic element through assembly and the sparse factorisation (its fill-in in 3-D)."""
SURFACE_NODES_PER_CELL = 5.0
"""P2 nodes per square of side mesh_size on the free surface (measured: 2186 on the R 40 mm half disc
at 2.4 mm, 4.95 per cell)."""
DENSE_SURFACE_COPIES = 10
"""Dense (surface DOFs)² arrays alive at once in the free-surface condensation and its eigensolve."""
# Kept per mode: its surface shape and record; measured with tracemalloc on the Martini glass at the
# default axisymmetric mesh (120 modes: 19 kB each, with the FE model of the last order).
MODE_BYTES = 2e4


def check_fe_memory(
    container: Container,
    model: str,
    mesh_size: float | None,
    half: bool = True,
    modes: int = 0,
) -> None:
    """Refuse (InputError) an FE model of ``container`` at ``mesh_size`` whose mesh, assembly and
    surface solve (``modes`` of its modes asked for) would not fit in the memory limit. A size that is
    not a positive length is left to the mesher's own sentence."""
    if (size := _size(container, MESH_KIND[model], mesh_size)) is None:
        return
    elements, nbytes = fe_memory(container, model, size, half, modes)
    check_memory(
        f"A {MESH_KIND[model]} mesh of {container.name!r} with mesh_size {size:g} m "
        f"(~{elements:.2g} elements)",
        nbytes,
    )


def fe_memory(
    container: Container, model: str, size: float, half: bool = True, modes: int = 0
) -> tuple[float, float]:
    """(elements, bytes) estimated for the FE model at element size ``size`` [m] on the route its
    free surface takes."""
    kind = MESH_KIND[model]
    if kind == "meridian":
        elements = ELEMENTS_PER_CELL[kind] * (characteristic_length(container) / size) ** 2
        return elements, elements * BYTES_PER_ELEMENT[kind]
    share = 0.5 if half else 1.0
    elements = share * estimated_volume_elements(container, size, GRADING)
    surface_dofs = share * estimated_surface_nodes(container, size)
    nbytes = elements * BYTES_PER_ELEMENT[kind]
    if dense_surface(surface_dofs, modes):
        nbytes += dense_surface_bytes(surface_dofs)
    return elements, nbytes


def dense_surface_bytes(surface_dofs: float) -> float:
    """Memory [B] of the dense free-surface condensation of ``surface_dofs`` DOFs at its peak."""
    return DENSE_SURFACE_COPIES * 8 * surface_dofs**2


def estimated_surface_nodes(container: Container, size: float) -> float:
    """P2 nodes of the whole free surface at element size ``size`` [m]: SURFACE_NODES_PER_CELL x
    its area (a disc's, or the rectangle of its extents) / size²."""
    lx, ly = container.free_surface_size
    area = np.pi / 4 * lx * ly if container.kind == "axisymmetric" else lx * ly
    return SURFACE_NODES_PER_CELL * area / size**2


def estimated_volume_elements(container: Container, size: float, grading: float) -> float:
    """Tetrahedra of a graded whole-body mesh: ELEMENTS_PER_CELL x ∫ A dz / h(z)³ over the depth, A
    the area of the body's widest horizontal section (a disc, or the rectangle of its extents)."""
    area = _section_area(container)
    depth = container.fill_height
    slope = grading_slope(container, size, grading)
    if slope <= 0:
        return ELEMENTS_PER_CELL["volume"] * area * depth / size**3
    cap = size * largest_growth(container, size, slope)  # h(z) = size + slope z up to the cap
    graded_depth = (cap - size) / slope
    graded = (size**-2 - cap**-2) / (2 * slope) + (depth - graded_depth) / cap**3
    return ELEMENTS_PER_CELL["volume"] * area * graded


def _section_area(container: Container) -> float:
    """Area [m²] of the whole liquid body's widest horizontal section, or of the rectangle of its
    extents (it may bulge below the free surface)."""
    if container.kind == "axisymmetric":
        return np.pi * float(container.wall_profile()[:, 0].max()) ** 2
    if container.kind == "mesh":
        assert container.surface is not None
        lx, ly = np.ptp(container.surface.points[:, :2], axis=0)
        return float(lx * ly)
    lx, ly = container.free_surface_size
    return lx * ly


def check_mode_count(container: Container, count: int, model: str, mesh_size: float | None) -> None:
    """Refuse (InputError) a mode count whose modes would not fit in the memory limit: the shapes
    grow with the surface nodes, (default size / mesh size) per axis of the free surface."""
    kind = MESH_KIND[model]
    if (size := _size(container, kind, mesh_size)) is None:
        return
    per_mode = MODE_BYTES * (default_mesh_size(container, kind) / size) ** (
        1 if model == "axisymmetric" else 2
    )
    check_memory(f"{count} modes of {container.name!r} at mesh size {size:g} m", count * per_mode)


def _size(container: Container, kind: str, mesh_size: float | None) -> float | None:
    """The element size [m] the mesher will use, None if it will refuse it (with its own sentence)."""
    size = default_mesh_size(container, kind) if mesh_size is None else mesh_size
    if not (isinstance(size, int | float) and math.isfinite(size) and size > 0):
        return None
    return float(size)
