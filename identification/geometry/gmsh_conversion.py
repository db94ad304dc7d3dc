"""The current gmsh model meshed and handed over as a scikit-fem P2 mesh with named boundaries
(``free_surface``, ``wall``, ``axis`` or ``symmetry``, classified by position)."""

from __future__ import annotations

import gmsh
import numpy as np
from skfem import MeshTet2, MeshTri2

from sloshtray.errors import InputError, SloshtrayError
from sloshtray.identification.geometry.gmsh_geometry import SHARP_EDGE_DEGREES

_TRIANGLE6, _TETRA10 = 9, 11
# gmsh numbers the last two edges of a 10-node tetrahedron (2-3, 1-3) the other way round from
# scikit-fem (1-3, 2-3); the same permutation as meshio's gmsh reader.
_TETRA10_TO_SKFEM = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]


def generate_mesh(dim: int, half: bool, size: float) -> MeshTri2 | MeshTet2:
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
