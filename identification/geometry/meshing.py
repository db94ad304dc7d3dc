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

import itertools
import math
import warnings
from collections.abc import Callable
from contextlib import AbstractContextManager

import gmsh
import numpy as np
from scipy.interpolate import BSpline
from scipy.sparse.linalg import spsolve
from skfem import MeshTet2, MeshTri2

from sloshtray.errors import InputError, SloshtrayError
from sloshtray.identification.geometry.container import Container
from sloshtray.identification.geometry.gmsh_session import gmsh_model
from sloshtray.identification.geometry.profile import bezier_points
from sloshtray.identification.geometry.surface_cut import half_body
from sloshtray.identification.geometry.surface_mesh import SurfaceMesh
from sloshtray.sizes import check_memory

# Default element size, tuned on the FE model: meridian 0.01 of the container's characteristic length
# gives the 30 lowest sloshing frequencies converged to 1e-5 (P2 error ~h⁴); volume 0.03 of the
# free surface's extent (on the surface; GRADING below it) gives the first three excitable frequencies
# of a cylinder of any proportions within 8e-4 of Bessel's and the Martini glass's within 5e-4 of
# its axisymmetric model (tests/benchmarks/bench_fe_3d.py).
MESH_SIZE_FRACTION: dict[str, float] = {"meridian": 0.01, "volume": 0.03}
GRADING = 6.0
"""3-D element size at depth d below the free surface: mesh_size x (1 + GRADING d / D), D the free
surface's extent. The sloshing modes decay with depth (mode n as exp(k_n z)), so the deep liquid needs
far fewer elements; the size scales as a whole with mesh_size (a self-similar refinement)."""
MAX_GROWTH = 4.0
"""Largest element size of a graded mesh, in surface element sizes."""

# A mesh container's surface is split into patches where neighbouring triangles meet at more than this
# angle; the free surface must be one of them (gmsh remeshes each patch on its own parametrisation).
SHARP_EDGE_DEGREES = 20.0
SMOOTH_JOINT_TOLERANCE = 1e-9
"""Sine of the angle below which two wall pieces join tangentially (a smooth spline's joins are G1 to
rounding) and are handed to gmsh as one curve when short (SHORT_PIECE_FRACTION)."""
SHORT_PIECE_FRACTION = 0.1
FINE_PIECE_FRACTION = 0.1
"""On fine meshes the merge length is SHORT_PIECE_FRACTION x this fraction of the wall's length, not of
the element size: a spline through hundreds of points stays one curve at any size (the 241-point wine
glass failed to mesh at 3 and 4 mm with 166 pieces of ~0.4 mm each)."""
"""A wall piece shorter than this fraction of the element size is merged with its tangent neighbours
(a spline through hundreds of points); longer pieces keep their own curve, whose end nodes follow the
wall more closely on coarse meshes (the Martini glass's volume at 30 mm: 1.2e-3 off, merged 4.0e-3)."""

_TRIANGLE6, _TETRA10 = 9, 11
# gmsh numbers the last two edges of a 10-node tetrahedron (2-3, 1-3) the other way round from
# scikit-fem (1-3, 2-3); the same permutation as meshio's gmsh reader.
_TETRA10_TO_SKFEM = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]


ELEMENTS_PER_CELL = {"meridian": 2.0, "volume": 6.0}
"""Triangles per square, tetrahedra per cube of side mesh_size (a structured estimate)."""
BYTES_PER_ELEMENT = {"meridian": 3e3, "volume": 3e4}
"""Memory per quadratic element through assembly and the sparse factorisation (its fill-in in 3-D)."""
SURFACE_NODES_PER_CELL = 5.0
"""P2 nodes per square of side mesh_size on the free surface (measured: 2186 on the R 40 mm half disc
at 2.4 mm, 4.95 per cell)."""
DENSE_SURFACE_COPIES = 10
"""Dense (surface DOFs)² arrays alive at once in the free-surface condensation and its eigensolve."""
COARSE_FRACTION = 0.5
"""A mesh size above this fraction of the container's size is warned about as inaccurate."""
COARSE_ERROR = 0.6
"""[%] error of the first frequency with mesh_size = the size (cylinder R 40 mm, h 50 mm, whose
size is 80 mm: 3.368 Hz against 3.3483 Hz analytic; 0.15 % at half that size, so ~ mesh_size²)."""


def characteristic_length(container: Container) -> float:
    """The largest of the free-surface extents and the depth [m]."""
    return max(*container.free_surface_size, container.fill_height)


def default_mesh_size(container: Container, model: str = "volume") -> float:
    """Element size [m] for ``model`` ('meridian' or 'volume'): the TOML's mesh_size, else a fraction
    of the characteristic length (meridian) or of the free surface's extent (volume, on the surface)."""
    if container.mesh_size is not None:
        return container.mesh_size
    if model == "volume":
        return MESH_SIZE_FRACTION[model] * max(container.free_surface_size)
    return MESH_SIZE_FRACTION[model] * characteristic_length(container)


def meridian_mesh(container: Container, mesh_size: float | None = None) -> MeshTri2:
    """P2 triangles on the meridian section (x = r ≥ 0, y = z ≤ 0) of an axisymmetric container."""
    if container.kind != "axisymmetric":
        raise InputError(
            f"a meridian mesh needs an axisymmetric container, not kind {container.kind!r}"
        )
    size = _checked_size(mesh_size, container, "meridian")
    with _gmsh_model(size):
        _add_meridian_surface(container, plane="xy", size=size)
        gmsh.model.occ.synchronize()
        return _generate(dim=2, half=False, size=size)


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
    size = _checked_size(mesh_size, container, "volume", grading, half)
    slope = _slope(container, size, grading)
    body = container.surface
    if body is not None and half:
        body = half_body(body, container.name)
    with _gmsh_model(size * _growth(container, size, slope), graded=slope > 0):
        _grade_with_depth(size, slope)
        occ = gmsh.model.occ
        if container.kind == "axisymmetric":
            surface = _add_meridian_surface(container, plane="xz", size=size)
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
            _add_discrete_body(body)
        return _generate(dim=3, half=half, size=size)


def _checked_size(
    mesh_size: float | None,
    container: Container,
    model: str,
    grading: float = 0.0,
    half: bool = False,
) -> float:
    size = default_mesh_size(container, model) if mesh_size is None else mesh_size
    if not (isinstance(size, int | float) and math.isfinite(size) and size > 0):
        raise InputError(f"mesh_size must be a positive length in m, not {mesh_size!r}")
    length = characteristic_length(container)
    if model == "meridian":
        elements = ELEMENTS_PER_CELL[model] * (length / size) ** 2
        nbytes = elements * BYTES_PER_ELEMENT[model]
    else:
        share = 0.5 if half else 1.0
        elements = share * estimated_volume_elements(container, size, grading)
        lx, ly = container.free_surface_size
        surface_dofs = share * SURFACE_NODES_PER_CELL * lx * ly / size**2
        nbytes = elements * BYTES_PER_ELEMENT[model] + DENSE_SURFACE_COPIES * 8 * surface_dofs**2
    check_memory(
        f"A {model} mesh of {container.name!r} with mesh_size {size:g} m (~{elements:.2g} elements)",
        nbytes,
    )
    if size > COARSE_FRACTION * length:
        expected = COARSE_ERROR * (size / length) ** 2
        warnings.warn(
            f"mesh_size {size:g} m is coarse for a container of size {length:g} m: expect the first "
            f"frequency off by about {expected:.2g} % ({COARSE_ERROR:g} % x (mesh_size / size)², "
            "as measured on the reference cylinder) and higher modes by more.",
            UserWarning,
            stacklevel=3,
        )
    return float(size)


def _slope(container: Container, size: float, grading: float) -> float:
    """Growth of the element size per unit depth: grading x size / D."""
    return grading * size / max(container.free_surface_size)


def _growth(container: Container, size: float, slope: float) -> float:
    """Largest element size over surface size: 1 + slope x depth / size, at most MAX_GROWTH."""
    return min(MAX_GROWTH, 1.0 + slope * container.fill_height / size)


def estimated_volume_elements(container: Container, size: float, grading: float) -> float:
    """Tetrahedra of a graded whole-body mesh: ELEMENTS_PER_CELL x ∫ lx ly dz / h(z)³ over the depth,
    (lx, ly) the body's horizontal extents."""
    lx, ly = _horizontal_extents(container)
    depth = container.fill_height
    slope = _slope(container, size, grading)
    if slope <= 0:
        return ELEMENTS_PER_CELL["volume"] * lx * ly * depth / size**3
    cap = size * _growth(container, size, slope)  # h(z) = size + slope z up to the cap
    graded_depth = (cap - size) / slope
    graded = (size**-2 - cap**-2) / (2 * slope) + (depth - graded_depth) / cap**3
    return ELEMENTS_PER_CELL["volume"] * lx * ly * graded


def _horizontal_extents(container: Container) -> tuple[float, float]:
    """Extents along x and y [m] of the whole liquid body (it may bulge below the free surface)."""
    if container.kind == "axisymmetric":
        diameter = 2 * float(container.wall_profile()[:, 0].max())
        return diameter, diameter
    if container.kind == "mesh":
        assert container.surface is not None
        lx, ly = np.ptp(container.surface.points[:, :2], axis=0)
        return float(lx), float(ly)
    return container.free_surface_size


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


def _add_meridian_surface(container: Container, plane: str, size: float) -> int:
    """The meridian section as an OCC plane surface, in the xy plane (2-D) or the xz plane (3-D);
    tangent wall pieces far shorter than the element size ``size`` as one curve."""
    occ = gmsh.model.occ

    def point(r: float, z: float) -> int:
        return occ.addPoint(r, z, 0.0) if plane == "xy" else occ.addPoint(r, 0.0, z)

    pieces = container.wetted_profile.pieces
    bottom = point(*pieces[0][0])
    start, curves = bottom, []
    for run in _smooth_runs(pieces, max(size, FINE_PIECE_FRACTION * _wall_length(pieces))):
        end = point(*run[-1][-1])
        if len(run) > 1:
            curves.append(_add_bezier_chain(run, start, end, point))
        elif len(run[0]) == 2:
            curves.append(occ.addLine(start, end))
        else:
            inner = [point(*c) for c in run[0][1:-1]]
            curves.append(occ.addBezier([start, *inner, end]))
        start = end
    centre = point(0.0, 0.0)
    curves.append(occ.addLine(start, centre))
    curves.append(occ.addLine(centre, bottom))
    return occ.addPlaneSurface([occ.addCurveLoop(curves)])


def _wall_length(pieces: tuple[np.ndarray, ...]) -> float:
    """Length of the wall's control polygon [m] (at least its arc length)."""
    return float(sum(np.linalg.norm(np.diff(piece, axis=0), axis=1).sum() for piece in pieces))


def _smooth_runs(pieces: tuple[np.ndarray, ...], size: float) -> list[list[np.ndarray]]:
    """The wall pieces in runs: a piece shorter than SHORT_PIECE_FRACTION x ``size`` joins its
    neighbour of the same degree where they meet tangentially (curved pieces: G1 to
    SMOOTH_JOINT_TOLERANCE) or, straight ones, at less than SHARP_EDGE_DEGREES (a polyline through
    hundreds of points; the mesh cannot follow kinks far below its element size anyway).

    A revolved wall becomes one gmsh surface per curve: hundreds of pieces would give hundreds of
    thin patches (each edge a mesh line, far below the element size), which the 3-D mesher fails on.
    """
    runs = [[pieces[0]]]
    for piece in pieces[1:]:
        last = runs[-1][-1]
        before, after = last[-1] - last[-2], piece[1] - piece[0]
        sine = abs(before[0] * after[1] - before[1] * after[0]) / (
            np.linalg.norm(before) * np.linalg.norm(after)
        )
        allowed = (
            SMOOTH_JOINT_TOLERANCE if len(piece) > 2 else math.sin(math.radians(SHARP_EDGE_DEGREES))
        )
        short = min(np.linalg.norm(last[-1] - last[0]), np.linalg.norm(piece[-1] - piece[0])) < (
            SHORT_PIECE_FRACTION * size
        )
        if short and len(piece) == len(last) and float(before @ after) > 0 and sine <= allowed:
            runs[-1].append(piece)
        else:
            runs.append([piece])
    return runs


def _add_bezier_chain(
    run: list[np.ndarray], start: int, end: int, point: Callable[[float, float], int]
) -> int:
    """Bézier pieces of one degree k that join C^(k−1) (a spline) as one exact OCC B-spline with
    simple knots: each piece's parameter length from the tangent match at its joins, the poles by
    least squares on the pieces' own points (exact to rounding; checked)."""
    degree = len(run[0]) - 1
    lengths = [1.0]
    for before, after in itertools.pairwise(run):
        lengths.append(
            lengths[-1]
            * np.linalg.norm(after[1] - after[0])
            / np.linalg.norm(before[-1] - before[-2])
        )
    breaks = np.cumsum([0.0, *lengths]) / sum(lengths)
    knots = np.concatenate([[0.0] * degree, breaks, [1.0] * degree])
    t = np.linspace(0.0, 1.0, degree + 3)
    u = np.concatenate([a + (b - a) * t for a, b in itertools.pairwise(breaks)])
    xy = np.vstack([bezier_points(piece, t) for piece in run])
    design = BSpline.design_matrix(np.clip(u, 0.0, 1.0), knots, degree).tocsc()
    poles = spsolve((design.T @ design).tocsc(), design.T @ xy)  # banded normal equations
    scale = float(np.ptp(xy, axis=0).max())
    if np.abs(design @ poles - xy).max() > 1e-9 * scale:
        raise SloshtrayError(
            "the merged wall pieces are not one spline (their joins are not C^(k−1))"
        )
    tags = [start, *(point(*c) for c in poles[1:-1]), end]
    return gmsh.model.occ.addBSpline(
        tags,
        degree=degree,
        knots=list(breaks),
        multiplicities=[degree + 1, *([1] * (len(run) - 1)), degree + 1],
    )


def _add_discrete_body(surface: SurfaceMesh) -> None:
    """The closed surface as gmsh discrete patches (split at sharp edges) bounding one volume."""
    patch = gmsh.model.addDiscreteEntity(2)
    n = len(surface.points)
    gmsh.model.mesh.addNodes(2, patch, np.arange(1, n + 1), surface.points.ravel())
    gmsh.model.mesh.addElementsByType(patch, 2, [], (surface.triangles + 1).ravel())
    gmsh.model.mesh.classifySurfaces(math.radians(SHARP_EDGE_DEGREES), True, True, math.pi)
    gmsh.model.mesh.createGeometry()
    loop = gmsh.model.geo.addSurfaceLoop([tag for _, tag in gmsh.model.getEntities(2)])
    gmsh.model.geo.addVolume([loop])
    gmsh.model.geo.synchronize()


def _generate(dim: int, half: bool, size: float) -> MeshTri2 | MeshTet2:
    """Mesh the current model and convert it to scikit-fem with named boundaries."""
    gmsh.model.mesh.generate(dim)  # order 2 (Mesh.ElementOrder), then untangled
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    index[node_tags.astype(np.int64)] = np.arange(len(node_tags))
    xyz = coords.reshape(-1, 3)
    etype, per_element, vertices = (_TRIANGLE6, 6, 3) if dim == 2 else (_TETRA10, 10, 4)
    element_tags, element_nodes = gmsh.model.mesh.getElementsByType(etype)
    if len(element_tags) == 0:
        raise InputError(
            f"gmsh made no {'triangles' if dim == 2 else 'tetrahedra'} of the liquid body with "
            f"mesh_size = {size:g} m; try another mesh_size"
        )
    inverted = int(np.sum(gmsh.model.mesh.getElementQualities(element_tags, "minDetJac") <= 0))
    if inverted:
        raise InputError(
            f"mesh_size = {size:g} m is too coarse for the curved wall: {inverted} curved elements "
            "come out inverted; use a smaller mesh_size"
        )
    t = index[element_nodes.astype(np.int64)].reshape(-1, per_element).T
    if dim == 3:
        t = t[_TETRA10_TO_SKFEM]
    mesh_class = MeshTri2 if dim == 2 else MeshTet2
    mesh = mesh_class(np.ascontiguousarray(xyz[:, :dim].T), np.ascontiguousarray(t))
    # scikit-fem renumbers the vertices to 0..nv-1 in the order of np.unique (Mesh.__post_init__)
    renumber = np.full(len(node_tags), -1, dtype=np.int64)
    used = np.unique(t[:vertices])
    renumber[used] = np.arange(len(used))
    return mesh.with_boundaries(_boundaries(mesh, index, renumber, xyz, dim, half))


def _boundaries(
    mesh: MeshTri2 | MeshTet2,
    index: np.ndarray,
    renumber: np.ndarray,
    xyz: np.ndarray,
    dim: int,
    half: bool,
) -> dict[str, np.ndarray]:
    """Facet indices of each named boundary, from gmsh's boundary entities (classified by position)."""
    facet_vertices = dim  # a facet has 2 (lines) or 3 (triangles) vertices
    keys = _facet_keys(np.sort(mesh.facets, axis=0), mesh.nvertices)
    order = np.argsort(keys)
    scale = float(np.max(np.ptp(xyz, axis=0)))
    found: dict[str, list[np.ndarray]] = {}
    domain = gmsh.model.getEntities(dim)
    for _, tag in gmsh.model.getBoundary(domain, combined=True, oriented=False):
        _, elements, nodes = gmsh.model.mesh.getElements(dim - 1, tag)
        if not elements:
            continue
        per = len(nodes[0]) // len(elements[0])
        local = index[nodes[0].astype(np.int64)].reshape(-1, per)[:, :facet_vertices]
        name = _classify(xyz[local.ravel()], dim, half, 1e-9 * scale)
        want = _facet_keys(np.sort(renumber[local].T, axis=0), mesh.nvertices)
        pos = order[np.minimum(np.searchsorted(keys, want, sorter=order), len(keys) - 1)]
        if not np.array_equal(keys[pos], want):
            raise SloshtrayError(
                f"gmsh boundary entity {tag} does not match the volume mesh facets"
            )
        found.setdefault(name, []).append(pos)
    boundaries = {name: np.sort(np.concatenate(parts)) for name, parts in found.items()}
    if "free_surface" not in boundaries:
        raise InputError(
            "the free surface could not be told apart from the wall: they must meet at an angle of "
            f"more than {SHARP_EDGE_DEGREES:g}°"
        )
    tagged = np.concatenate(list(boundaries.values()))
    if len(tagged) != len(np.unique(tagged)) or not np.array_equal(
        np.sort(tagged), np.sort(mesh.boundary_facets())
    ):
        raise SloshtrayError("the named boundaries do not cover every boundary facet exactly once")
    return boundaries


def _classify(points: np.ndarray, dim: int, half: bool, tol: float) -> str:
    """Boundary name of a gmsh entity from its nodes: flat at z = 0, on the axis, or y = 0."""
    z = points[:, dim - 1]
    if np.all(np.abs(z) <= tol):
        return "free_surface"
    if dim == 2 and np.all(np.abs(points[:, 0]) <= tol):
        return "axis"
    if dim == 3 and half and np.all(np.abs(points[:, 1]) <= tol):
        return "symmetry"
    return "wall"


def _facet_keys(sorted_facets: np.ndarray, n: int) -> np.ndarray:
    """One int64 key per facet from its sorted vertex indices (columns)."""
    keys = np.zeros(sorted_facets.shape[1], dtype=np.int64)
    for row in sorted_facets:
        keys = keys * n + row.astype(np.int64)
    return keys
