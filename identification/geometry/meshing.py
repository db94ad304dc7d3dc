"""Meshing the liquid body with gmsh: second-order (isoparametric P2) scikit-fem meshes.

``meridian_mesh`` meshes the meridian section (x = r, y = z) of an axisymmetric container;
``volume_mesh`` the 3-D body of any kind (profile revolved, box, closed surface), whole or the y ≥ 0 half,
graded towards the free surface (a gmsh size field growing linearly with depth).
Both are in the container frame (z = 0 at the free surface) and carry named boundaries (facet index
arrays in ``mesh.boundaries``): ``free_surface``, ``wall``, and ``axis`` (meridian) or ``symmetry``
(half model). The curved walls are gmsh's exact geometry (the container's Bézier pieces), and the
order-2 nodes lie on it, so curved walls stay curved.

gmsh runs through ``gmsh_session.gmsh_model`` (serialised, fixed single-threaded options), so the same
container and size give the same mesh.
"""

from __future__ import annotations

import math
from contextlib import AbstractContextManager

import gmsh
from skfem import MeshTet2, MeshTri2

from sloshtray.errors import InputError
from sloshtray.identification.geometry.container import Container
from sloshtray.identification.geometry.gmsh_conversion import generate_mesh
from sloshtray.identification.geometry.gmsh_geometry import add_discrete_body, add_meridian_surface
from sloshtray.identification.geometry.gmsh_session import gmsh_model
from sloshtray.identification.geometry.mesh_size import (
    GRADING,
    checked_mesh_size,
    grading_slope,
    largest_growth,
)
from sloshtray.identification.geometry.surface_cut import half_body


def meridian_mesh(container: Container, mesh_size: float | None = None) -> MeshTri2:
    """P2 triangles on the meridian section (x = r ≥ 0, y = z ≤ 0) of an axisymmetric container."""
    if container.kind != "axisymmetric":
        raise InputError(
            f"a meridian mesh needs an axisymmetric container, not kind {container.kind!r}"
        )
    size = checked_mesh_size(mesh_size, container, "meridian")
    with _gmsh_model(size):
        add_meridian_surface(container, plane="xy", size=size)
        gmsh.model.occ.synchronize()
        return generate_mesh(dim=2, half=False, size=size)


def volume_mesh(
    container: Container,
    mesh_size: float | None = None,
    half: bool = False,
    grading: float = GRADING,
) -> MeshTet2:
    """P2 tetrahedra of the liquid body; with ``half`` only y ≥ 0, its y = 0 face named 'symmetry'.

    ``mesh_size`` is the element size on the free surface; at depth d it is mesh_size x
    (1 + ``grading`` d / D), D the free surface's extent, up to ``MAX_GROWTH`` times (0: uniform).
    """
    if not (math.isfinite(grading) and grading >= 0):
        raise InputError(f"grading must be a finite number ≥ 0, not {grading!r}")
    size = checked_mesh_size(mesh_size, container, "volume")
    slope = grading_slope(container, size, grading)
    body = container.surface
    if body is not None and half:
        body = half_body(body, container.name)
    with _gmsh_model(size * largest_growth(container, size, slope), graded=slope > 0):
        _grade_with_depth(size, slope)
        occ = gmsh.model.occ
        if container.kind == "axisymmetric":
            surface = add_meridian_surface(container, plane="xz", size=size)
            occ.revolve([(2, surface)], 0, 0, 0, 0, 0, 1, math.pi if half else 2 * math.pi)
            if not half:  # a full turn leaves the meridian face as a stray seam face: drop it
                occ.remove([(2, surface)], recursive=True)
            occ.synchronize()
        elif container.kind == "box":
            lx, ly = container.free_surface_size
            h = container.fill_height
            if half:
                occ.addBox(-lx / 2, 0.0, -h, lx, ly / 2, h)
            else:
                occ.addBox(-lx / 2, -ly / 2, -h, lx, ly, h)
            occ.synchronize()
        else:
            assert body is not None
            add_discrete_body(body)
        return generate_mesh(dim=3, half=half, size=size)


def _grade_with_depth(size: float, slope: float) -> None:
    """Background size field size + slope x depth (gmsh clamps it at Mesh.MeshSizeMax)."""
    if slope <= 0:
        return
    field = gmsh.model.mesh.field
    tag = field.add("MathEval")
    field.setString(tag, "F", f"{size!r} - {slope!r} * z")  # z ≤ 0 in the liquid
    field.setAsBackgroundMesh(tag)


def _gmsh_model(size: float, graded: bool = False) -> AbstractContextManager[None]:
    """A fresh gmsh model with the fixed meshing options for element size ``size`` [m] (at most)."""
    return gmsh_model(
        {
            "Mesh.MeshSizeMax": size,
            "Mesh.MeshSizeExtendFromBoundary": 0 if graded else 1,
            "Mesh.MeshSizeMin": 0.0,
            "Mesh.MeshSizeFromPoints": 0,
            "Mesh.MeshSizeFromCurvature": 0,
            "Mesh.Algorithm": 6,
            "Mesh.Algorithm3D": 1,
            "Mesh.ElementOrder": 2,
            "Mesh.SecondOrderLinear": 0,
            # untangle curved P2 elements that coarse sizes on curved walls invert (gmsh's optimiser
            # moves only poor elements' nodes, boundary nodes stay on the geometry); the
            # elastic+optimisation variant (2) aborts the whole process on some inputs
            "Mesh.HighOrderOptimize": 1,
            "Mesh.Optimize": 1,
        }
    )
