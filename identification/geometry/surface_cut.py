"""Cutting a triangulated surface by a plane: a container's inside at a fill level, or a half body.

The surface (the container's inside, open at the rim or closed by a lid) is clipped by the plane
z = z_cut: triangles below are kept, crossing ones are split exactly on the plane, and the cut loops are
capped by a flat free surface triangulated by gmsh (no extra points on the loops, so the cap fits the
clipped triangles edge for edge). Vertices within a tolerance of the plane are snapped onto it. When
the cut is ambiguous (the plane grazes a vertex or runs along a face, or the surface is open below
it) it is refused with an InputError rather than guessed.

The same clip and cap give the y ≥ 0 half of a symmetric body (``half_body``) for the half model.
Volume and first moment below the plane need no cap: with z measured from the plane, the divergence
theorem on ∮ z n_z dA (and ∮ z²/2 n_z dA) gets no contribution from the cap at z = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshtray.errors import InputError
from sloshtray.identification.geometry.surface_mesh import SurfaceMesh


@dataclass(frozen=True)
class Plane:
    """How error messages name a cutting plane: the input field, the plane, what to do."""

    field: str
    name: str
    advice: str


FILL = Plane("fill_height", "fill level", "choose a slightly different fill")
SYMMETRY = Plane("half", "symmetry plane y = 0", "mesh this container whole")
# (x, y, z) -> (x, z, -y), a rotation: the half y >= 0 becomes the part "below" z' = 0
_Y_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def clip_below(
    points: np.ndarray, triangles: np.ndarray, z_cut: float, tol: float, plane: Plane = FILL
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and outward triangles of the part of the surface below z_cut (open along the cut)."""
    points = points.copy()
    s = points[:, 2] - z_cut
    on = np.abs(s) <= tol
    points[on, 2], s[on] = z_cut, 0.0
    sign = np.sign(s).astype(int)[triangles]
    if np.any(np.all(sign == 0, axis=1)):
        raise InputError(
            f"{plane.field}: the {plane.name} runs along a flat face of the surface; {plane.advice}"
        )
    kept = [triangles[sign.max(axis=1) <= 0]]
    new_points: list[np.ndarray] = []
    crossing: dict[tuple[int, int], int] = {}

    def cross(a: int, b: int) -> int:
        key = (min(a, b), max(a, b))
        if key not in crossing:
            t = s[a] / (s[a] - s[b])
            point = points[a] + t * (points[b] - points[a])
            point[2] = z_cut
            crossing[key] = len(points) + len(new_points)
            new_points.append(point)
        return crossing[key]

    for tri, sg in zip(triangles, sign, strict=True):
        if sg.min() >= 0 or sg.max() <= 0:
            continue
        k = int(np.argmin(sg))  # rotate so that a vertex below comes first
        a, b, c = np.roll(tri, -k)
        _, sb, sc = np.roll(sg, -k)
        if sb < 0:  # two below (a, b), c above
            kept.append(np.array([[a, b, cross(b, c)], [a, cross(b, c), cross(c, a)]]))
        elif sc < 0:  # two below (c, a), b above
            kept.append(np.array([[c, a, cross(a, b)], [c, cross(a, b), cross(b, c)]]))
        elif sb > 0 and sc > 0:  # a alone below
            kept.append(np.array([[a, cross(a, b), cross(a, c)]]))
        elif sb == 0:  # a below, b on the plane, c above
            kept.append(np.array([[a, b, cross(c, a)]]))
        else:  # a below, b above, c on the plane
            kept.append(np.array([[a, cross(a, b), c]]))
    all_points = np.vstack([points, *new_points]) if new_points else points
    return all_points, np.vstack(kept)


def volume_and_moment_below(
    points: np.ndarray, triangles: np.ndarray, z_cut: float
) -> tuple[float, float]:
    """Volume [m³] below z_cut and its first moment ∫(z − z_cut) dV [m⁴] from the clipped surface."""
    a, b, c = (points[triangles[:, i]] for i in range(3))
    normal_z = 0.5 * np.cross(b - a, c - a)[:, 2]  # n_z dA of each triangle
    za, zb, zc = (q[:, 2] - z_cut for q in (a, b, c))
    mean = (za + zb + zc) / 3
    mean_square = (za**2 + zb**2 + zc**2 + za * zb + zb * zc + zc * za) / 6
    return float(normal_z @ mean), float(normal_z @ mean_square) / 2


def cut_tolerance(points: np.ndarray) -> float:
    """Distance [m] within which a vertex counts as on the cutting plane (1e-7 of the size)."""
    return 1e-7 * float(np.max(np.ptp(points, axis=0)))


def oriented_outwards(points: np.ndarray, triangles: np.ndarray, label: str) -> np.ndarray:
    """The triangles, reversed if they face inwards.

    Judged by ∮(z − z_rim) n_z dA, the volume below the rim: a cap on a flat rim adds nothing to it.
    """
    volume = volume_and_moment_below(points, triangles, rim_level(points, triangles))[0]
    if volume == 0:
        raise InputError(f"mesh: the surface {label!r} encloses no volume below its rim")
    return triangles if volume > 0 else triangles[:, ::-1].copy()


def rim_level(points: np.ndarray, triangles: np.ndarray) -> float:
    """Highest fill level [m]: the lowest point of the open edges (the rim), else the top."""
    directed = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    edges, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    open_edges = edges[counts == 1]
    return float(points[open_edges.ravel(), 2].min() if len(open_edges) else points[:, 2].max())


def cut_surface(
    points: np.ndarray, triangles: np.ndarray, z_cut: float, label: str, plane: Plane = FILL
) -> tuple[np.ndarray, np.ndarray]:
    """The closed surface of the body below z_cut: clipped (outward) surface plus a flat cap."""
    points, kept = clip_below(points, triangles, z_cut, cut_tolerance(points), plane)
    loops = _cut_loops(points, kept, z_cut, label, plane)
    cap_points, cap_triangles = _triangulate_loops(points, loops, label)
    all_points = np.vstack([points, cap_points])
    normals_z = _normals_z(all_points, cap_triangles)
    cap_triangles[normals_z < 0] = cap_triangles[normals_z < 0, ::-1]
    return all_points, np.vstack([kept, cap_triangles])


def half_body(surface: SurfaceMesh, label: str) -> SurfaceMesh:
    """The y ≥ 0 half of a body symmetric about the plane y = 0, closed by its symmetry face.

    Symmetry is checked through its consequences: the centroid on y = 0 and half the volume.
    """
    volume, centroid = surface.volume_and_centroid()
    size = float(np.max(np.ptp(surface.points, axis=0)))
    if abs(centroid[1]) > 1e-6 * size:
        raise InputError(
            f"half: the surface {label!r} is not symmetric about the plane y = 0 "
            f"(its centroid lies at y = {centroid[1]:g} m); mesh it whole"
        )
    rotated = surface.points @ _Y_DOWN.T
    points, triangles = cut_surface(rotated, surface.triangles, 0.0, label, SYMMETRY)
    half = SurfaceMesh.from_arrays(points @ _Y_DOWN, triangles, label)
    if abs(2 * half.volume_and_centroid()[0] - volume) > 1e-6 * volume:
        raise InputError(
            f"half: the surface {label!r} is not symmetric about the plane y = 0 (its halves hold "
            "different volumes); mesh it whole"
        )
    return half


def _normals_z(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return np.cross(b - a, c - a)[:, 2]


def _cut_loops(
    points: np.ndarray, triangles: np.ndarray, z_cut: float, label: str, plane: Plane
) -> list[list[int]]:
    """The closed loops of vertex indices along which the clipped surface is open (on the plane)."""
    directed = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    reverse = {(int(b), int(a)) for a, b in directed}
    rim = [(int(a), int(b)) for a, b in directed if (int(a), int(b)) not in reverse]
    if not rim:
        raise InputError(f"{plane.field}: the surface {label!r} lies wholly below the {plane.name}")
    if np.any(points[np.array(rim).ravel(), 2] != z_cut):
        raise InputError(
            f"mesh: the surface {label!r} is open below the {plane.name}, or not consistently oriented"
        )
    successor: dict[int, int] = {}
    for a, b in rim:
        if a in successor:
            raise InputError(
                f"{plane.field}: the {plane.name} touches the surface {label!r} at a single point "
                f"({points[a, 0]:g}, {points[a, 1]:g}); {plane.advice}"
            )
        successor[a] = b
    loops = []
    while successor:
        loop = [next(iter(successor))]
        while successor[loop[-1]] != loop[0]:
            loop.append(successor.pop(loop[-1]))
        successor.pop(loop[-1])
        loops.append(loop)
    return loops


def _triangulate_loops(
    points: np.ndarray, loops: list[list[int]], label: str
) -> tuple[np.ndarray, np.ndarray]:
    """Flat triangulation of the region inside the loops (holes by nesting): new points, triangles.

    The loops run clockwise (seen from above) around outer boundaries and anticlockwise around
    holes, as the boundary of an outward surface below the plane does. gmsh meshes the region with
    one segment per loop edge, so the cap shares its edges with the clipped surface.
    """
    import gmsh  # only a mesh container is cut (gmsh is slow to import)

    from sloshtray.identification.geometry.gmsh_session import gmsh_model

    xy = points[:, :2]
    area = [_signed_area(xy[loop]) for loop in loops]
    outers = [i for i, a in enumerate(area) if a < 0]
    holes: dict[int, list[int]] = {i: [] for i in outers}
    for j in (j for j, a in enumerate(area) if a > 0):
        around = [i for i in outers if _inside(xy[loops[j][0]], xy[loops[i]])]
        if not around:
            raise InputError(f"mesh: the surface {label!r} is not oriented consistently at the cut")
        holes[max(around, key=lambda i: area[i])].append(j)  # the smallest loop around it
    z = float(points[loops[0][0], 2])
    coarse = {"Mesh.MeshSizeMax": 1e22, "Mesh.MeshSizeExtendFromBoundary": 0, "Mesh.Algorithm": 6}
    with gmsh_model(coarse):
        geo = gmsh.model.geo
        vertex_of_point: dict[int, int] = {}

        def curve_loop(loop: list[int]) -> int:
            tags = []
            for v in loop:
                tags.append(geo.addPoint(xy[v, 0], xy[v, 1], z))
                vertex_of_point[tags[-1]] = v
            lines = [geo.addLine(tags[k], tags[(k + 1) % len(tags)]) for k in range(len(tags))]
            for line in lines:
                geo.mesh.setTransfiniteCurve(line, 2)
            return geo.addCurveLoop(lines)

        surfaces = [
            geo.addPlaneSurface([curve_loop(loops[i]), *(curve_loop(loops[j]) for j in holes[i])])
            for i in outers
        ]
        geo.synchronize()
        gmsh.model.mesh.generate(2)
        index = {
            int(gmsh.model.mesh.getNodes(0, tag)[0][0]): vertex
            for tag, vertex in vertex_of_point.items()
        }
        extra: list[np.ndarray] = []
        for surface in surfaces:
            tags, coords, _ = gmsh.model.mesh.getNodes(2, surface)
            for tag, xyz in zip(tags, coords.reshape(-1, 3), strict=True):
                index[int(tag)] = len(points) + len(extra)
                extra.append(xyz)
        _, element_nodes = gmsh.model.mesh.getElementsByType(2)
    triangles = np.array([index[int(n)] for n in element_nodes], dtype=np.int64).reshape(-1, 3)
    return np.array(extra).reshape(-1, 3), triangles


def _signed_area(polygon: np.ndarray) -> float:
    """Shoelace area of a closed polygon (n, 2): positive when it runs anticlockwise."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _inside(point: np.ndarray, polygon: np.ndarray) -> bool:
    """Even-odd point-in-polygon test."""
    x, y = point
    xa, ya = polygon[:, 0], polygon[:, 1]
    xb, yb = np.roll(xa, -1), np.roll(ya, -1)
    crosses = (ya > y) != (yb > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = xa + (y - ya) * (xb - xa) / (yb - ya)
    return bool(np.sum(crosses & (x < x_at)) % 2)
