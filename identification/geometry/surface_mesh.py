"""A closed triangulated surface of a liquid body (the ``mesh`` container kind).

Read with meshio (STL, OBJ, PLY, VTK, gmsh MSH, ...); checked to be closed, manifold and consistently
oriented, with a flat top at its highest z: the free surface. Volume and centre of mass are exact for
the polyhedron (divergence theorem on the triangles).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sloshtray.errors import InputError


@dataclass(frozen=True, eq=False)
class SurfaceMesh:
    """Vertices (n, 3) [m] and outward-oriented triangles (m, 3) of a closed surface."""

    points: np.ndarray
    triangles: np.ndarray

    @classmethod
    def from_arrays(cls, points: np.ndarray, triangles: np.ndarray, label: str) -> SurfaceMesh:
        """Merge duplicate vertices, check closed and manifold, orient outwards."""
        points, triangles = merge_vertices(points, triangles)
        scale = float(np.max(np.ptp(points, axis=0)))
        area = 0.5 * np.linalg.norm(_cross(points, triangles), axis=1)
        if np.any(area <= 1e-12 * scale**2):
            raise InputError(f"mesh: the surface {label!r} has degenerate (zero-area) triangles")
        _check_closed(triangles, label)
        surface = cls(points, triangles)
        if surface.volume_and_centroid()[0] < 0:
            surface = cls(points, triangles[:, ::-1].copy())
        surface._check_flat_top(label)
        return surface

    def volume_and_centroid(self) -> tuple[float, np.ndarray]:
        """Enclosed volume [m³] (positive for outward triangles) and centroid (3,) [m]."""
        a, b, c = (self.points[self.triangles[:, i]] for i in range(3))
        signed = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
        volume = float(signed.sum())
        centroid = (signed[:, None] * (a + b + c)).sum(axis=0) / (4.0 * volume)
        return volume, centroid

    @property
    def top(self) -> float:
        """Highest z of the surface: the free-surface level [m]."""
        return float(self.points[:, 2].max())

    def top_triangles(self) -> np.ndarray:
        """Boolean mask of the triangles in the flat top (the free surface)."""
        tol = 1e-9 * float(np.max(np.ptp(self.points, axis=0)))
        return np.all(self.points[self.triangles, 2] >= self.top - tol, axis=1)

    def shifted(self, dz: float) -> SurfaceMesh:
        """The same surface moved by dz along z."""
        return SurfaceMesh(self.points + np.array([0.0, 0.0, dz]), self.triangles)

    def _check_flat_top(self, label: str) -> None:
        top = self.top_triangles()
        normals = _cross(self.points, self.triangles[top])
        if not np.any(top) or np.any(normals[:, 2] <= 0):
            raise InputError(
                f"mesh: the surface {label!r} has no flat top at its highest z = {self.top:g} "
                "to serve as the free surface"
            )


def read_triangles(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and triangles (m, 3) of a surface file, duplicate vertices merged."""
    import meshio  # only a mesh container reads one (meshio is slow to import)

    try:
        with warnings.catch_warnings():  # meshio's STL reader probes binary first and may overflow
            warnings.simplefilter("ignore", RuntimeWarning)
            data = meshio.read(path)
    except Exception as exc:
        raise InputError(f"mesh: cannot read the surface file {str(path)!r} ({exc})") from None
    triangles = [block.data for block in data.cells if block.type == "triangle"]
    if not triangles:
        raise InputError(f"mesh: the file {str(path)!r} holds no triangles")
    bad = np.flatnonzero(~np.isfinite(data.points).all(axis=1))
    if bad.size:
        raise InputError(
            f"mesh: the file {str(path)!r} has {bad.size} vertices that are not finite numbers "
            f"(the first is vertex {bad[0]}: {data.points[bad[0]].tolist()})"
        )
    return merge_vertices(data.points, np.vstack(triangles))


def merge_vertices(points: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same surface with vertices closer than 1e-9 of its size merged, unused ones dropped."""
    points = np.asarray(points, dtype=float)[:, :3]
    scale = float(np.max(np.ptp(points, axis=0)))
    keys = np.round(points / (1e-9 * scale)).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    triangles = inverse.reshape(-1)[np.asarray(triangles)]
    used, compact = np.unique(triangles, return_inverse=True)  # drop vertices no triangle uses
    return points[first][used], compact.reshape(triangles.shape)


def _cross(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted normals (2 × area) of the triangles."""
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


def _check_closed(triangles: np.ndarray, label: str) -> None:
    """Every edge in exactly two triangles, once in each direction (closed, manifold, oriented)."""
    directed = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    _, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    if np.any(counts == 1):
        raise InputError(
            f"mesh: the surface {label!r} is open ({int(np.sum(counts == 1))} edges bound only one "
            "triangle); the liquid body must be closed"
        )
    if np.any(counts > 2):
        raise InputError(
            f"mesh: the surface {label!r} is non-manifold ({int(np.sum(counts > 2))} edges are shared "
            "by more than two triangles)"
        )
    if len(np.unique(directed, axis=0)) != len(directed):
        raise InputError(
            f"mesh: the triangles of the surface {label!r} are not consistently oriented "
            "(neighbours run a shared edge the same way)"
        )
