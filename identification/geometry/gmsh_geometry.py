"""The liquid body as gmsh geometry: the meridian section from the container's wall pieces (exact
Bézier curves; tangent short pieces as one B-spline) and a closed surface mesh as discrete patches."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import gmsh
import numpy as np
from scipy.interpolate import BSpline
from scipy.sparse.linalg import spsolve

from sloshtray.errors import SloshtrayError
from sloshtray.identification.geometry.container import Container
from sloshtray.identification.geometry.profile import bezier_points
from sloshtray.identification.geometry.surface_mesh import SurfaceMesh

# A mesh container's surface is split into patches where neighbouring triangles meet at more than this
# angle; the free surface must be one of them (gmsh remeshes each patch on its own parametrisation).
SHARP_EDGE_DEGREES = 20.0
SMOOTH_JOINT_TOLERANCE = 1e-9
"""Sine of the angle below which two wall pieces join tangentially (a smooth spline's joins are G1 to
rounding) and are handed to gmsh as one curve when short (SHORT_PIECE_FRACTION)."""
SHORT_PIECE_FRACTION = 0.1
"""A wall piece shorter than this fraction of the element size is merged with its tangent neighbours
(a spline through hundreds of points); longer pieces keep their own curve, whose end nodes follow the
wall more closely on coarse meshes (the Martini glass's volume at 30 mm: 1.2e-3 off, merged 4.0e-3)."""
FINE_PIECE_FRACTION = 0.1
"""On fine meshes the merge length is SHORT_PIECE_FRACTION x this fraction of the wall's length, not of
the element size: a spline through hundreds of points stays one curve at any size (the 241-point wine
glass failed to mesh at 3 and 4 mm with 166 pieces of ~0.4 mm each)."""


def add_meridian_surface(container: Container, plane: str, size: float) -> int:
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


def add_discrete_body(surface: SurfaceMesh) -> None:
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
