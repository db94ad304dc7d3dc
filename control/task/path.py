"""The geometric path of a task: a smooth curve c(u), u in [0, 1], through given points or fitted to a path.

Through start, via-points and goal: the interpolating B-spline of degree min(n − 1, 9) on the
chord-length parameter (with up to ten points one polynomial, C∞; beyond, C⁸, enough for the flat
output's derivatives up to 2N' + 4 = 8). The via-points are points of the flat-output curve. A path
given as samples (a CSV's geometry) is fitted by the penalised least-squares B-spline of degree 9
with up to ``MAX_SEGMENTS`` segments (Eilers and Marx's P-spline: the squares of the coefficients'
third differences added with the weight ``SMOOTHING``, relative), its ends held (weights 1e4); only
its geometry is used (up to ten samples: the curve through them, as through via-points). The user's
path is then the polyline of the samples: the fit's distance from it (both ways, ``fit_deviation``)
and the container's (:func:`.tray_pose.path_deviation`) are measured from the samples, not from
the fit. The penalty keeps the fit's high derivatives near those of the geometry: the
plain least-squares fit follows each segment with its own polynomial, and its 4th to 8th derivatives,
which the tray's correction terms multiply by ṡ⁴..ṡ⁸, came out 10-1000 times larger than the
path's bends give (the AntiSloshing ``TRD_3D`` path at 0.35: |c⁗| 3e6 m at its ends against 2e4 in
its 14.6 mm bend); the penalised fit stays within 1.3 mm of those samples (the plain fit of
16 segments: 1.2 mm), cutting the bend.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline
from scipy.sparse import diags
from scipy.spatial import cKDTree

from sloshtray.errors import InputError

DEGREE = 9  # C^8: derivatives of the flat output to order 2N' + 4 = 8 (N' = 2) stay continuous
MAX_SEGMENTS = 32  # of a fitted path
SMOOTHING = 0.01  # weight of the fit's third-difference penalty, relative to its data term
_PENALTY_ORDER = 3
REPEAT_DISTANCE = 1e-3  # [m] a point closer than this to the previous one repeats it
DOUBLE_BACK_COSINE = -0.5  # segments turning by more than 120° double back on themselves
_END_WEIGHT = 1e4


@dataclass(frozen=True)
class GeometricPath:
    """c(u) (3,) [m] for u in [0, 1]; ``nodes`` are the parameters of the given points."""

    spline: BSpline | None  # None: a path that stays at one point (yaw-only or rest)
    points: (
        np.ndarray
    )  # (n, 3) the points it passes through (start, via..., goal) or the fit's ends
    nodes: np.ndarray  # (n,) their parameters
    samples: np.ndarray | None = None  # (m, 3) the samples of a sampled path the curve stands for
    fit_deviation: float = 0.0  # [m] the fit's largest distance from the samples, both ways

    @property
    def sampled(self) -> bool:
        """Fitted to a sampled path (re-timed on the path time law)."""
        return self.samples is not None

    @property
    def reference(self) -> np.ndarray:
        """The polyline (m, 3) the path stands for: the user's samples, else the curve itself."""
        return self.dense(4001) if self.samples is None else self.samples

    def derivatives(self, u: np.ndarray, orders: int) -> np.ndarray:
        """c^(j)(u) for j = 0..orders−1, (orders, T, 3)."""
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        out = np.zeros((orders, u.size, 3))
        if self.spline is None:
            out[0] = self.points[0]
            return out
        for j in range(min(orders, self.spline.k + 1)):
            out[j] = self.spline(u, nu=j)
        return out

    def dense(self, count: int = 2001) -> np.ndarray:
        """(count, 3) points of the curve, evenly spaced in u."""
        return self.derivatives(np.linspace(0.0, 1.0, count), 1)[0]

    @property
    def length(self) -> float:
        """Arc length [m] (from 2001 points)."""
        return float(np.linalg.norm(np.diff(self.dense(), axis=0), axis=1).sum())


def check_polyline(points: np.ndarray, names: list[str]) -> None:
    """No point repeats its predecessor (within 1 mm) and no corner doubles back (turn > 120°)."""
    steps = np.diff(points, axis=0)
    lengths = np.linalg.norm(steps, axis=1)
    for k, length in enumerate(lengths):
        if length < REPEAT_DISTANCE:
            raise InputError(
                f"The {names[k + 1]} {points[k + 1].tolist()} repeats the {names[k]} "
                f"(they are {length * 1e3:.3g} mm apart); remove one of them."
            )
    for k in range(lengths.size - 1):
        cosine = steps[k] @ steps[k + 1] / (lengths[k] * lengths[k + 1])
        if cosine < DOUBLE_BACK_COSINE:
            raise InputError(
                f"The path doubles back on itself at the {names[k + 1]} {points[k + 1].tolist()} "
                f"(it turns by {np.degrees(np.arccos(cosine)):.0f}°, more than 120°); "
                "split the task into two moves."
            )


POLYLINE_RESOLUTION = 1e-4
"""[m] The longest piece a polyline is cut into for :func:`polyline_distance` (its error bound x 2)."""


def polyline_distance(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance (T,) [m] of each point (T, 3) from the polyline (m, 3), at most POLYLINE_RESOLUTION / 2
    above the exact one: the polyline cut into pieces of at most that length, the distance from the
    two pieces about the point's nearest vertex (the nearest point's piece has a vertex within half
    a piece of it, so the nearest vertex is no farther than the distance plus that)."""
    polyline = _cut(np.asarray(polyline, dtype=float), POLYLINE_RESOLUTION)
    _, nearest = cKDTree(polyline).query(points)
    distance = np.full(points.shape[0], np.inf)
    for first in (np.maximum(nearest - 1, 0), np.minimum(nearest, polyline.shape[0] - 2)):
        start, step = polyline[first], polyline[first + 1] - polyline[first]
        length2 = np.maximum((step**2).sum(axis=1), 1e-30)
        u = np.clip(((points - start) * step).sum(axis=1) / length2, 0.0, 1.0)
        distance = np.minimum(distance, np.linalg.norm(start + u[:, None] * step - points, axis=1))
    return distance


def _cut(polyline: np.ndarray, longest: float) -> np.ndarray:
    """The polyline (m, 3) with each segment cut evenly into pieces of at most ``longest`` [m]."""
    if polyline.shape[0] < 2:
        return polyline
    steps = np.diff(polyline, axis=0)
    pieces = np.maximum(np.ceil(np.linalg.norm(steps, axis=1) / longest).astype(int), 1)
    segment = np.repeat(np.arange(steps.shape[0]), pieces)
    fraction = (np.arange(segment.size) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / pieces[
        segment
    ]
    return np.vstack([polyline[segment] + fraction[:, None] * steps[segment], polyline[-1:]])


def _chord_nodes(points: np.ndarray) -> np.ndarray:
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    nodes = np.concatenate([[0.0], np.cumsum(lengths)])
    return nodes / nodes[-1]


def through_points(points: np.ndarray) -> GeometricPath:
    """The smooth curve through start, via-points and goal (n, 3), in order (checked beforehand)."""
    points = np.asarray(points, dtype=float)
    if np.linalg.norm(points[-1] - points[0]) < REPEAT_DISTANCE and points.shape[0] == 2:
        return GeometricPath(None, points[:1].repeat(2, axis=0), np.array([0.0, 1.0]))
    nodes = _chord_nodes(points)
    degree = min(points.shape[0] - 1, DEGREE)
    return GeometricPath(make_interp_spline(nodes, points, k=degree), points, nodes)


def fitted_to_samples(samples: np.ndarray) -> GeometricPath:
    """The smooth curve fitted to a sampled path (n, 3): chord-length parameter, least squares."""
    samples = np.asarray(samples, dtype=float)
    keep = [0]
    for k in range(1, samples.shape[0]):
        if np.linalg.norm(samples[k] - samples[keep[-1]]) > 1e-6:
            keep.append(k)
    samples = samples[keep]
    if samples.shape[0] < 2:
        raise InputError("The path does not move: all its points coincide within 1 µm.")
    path = through_points(samples) if samples.shape[0] <= DEGREE + 1 else _smoothed(samples)
    dense = path.dense(4001)
    both_ways = max(
        polyline_distance(samples, dense).max(), polyline_distance(dense, samples).max()
    )
    return replace(path, samples=samples, fit_deviation=float(both_ways))


def _smoothed(samples: np.ndarray) -> GeometricPath:
    """The penalised least-squares B-spline through many samples (n, 3), chord-length parameter."""
    nodes = _chord_nodes(samples)
    segments = min(MAX_SEGMENTS, (samples.shape[0] - 1) // (DEGREE + 1))
    knots = np.concatenate([np.zeros(DEGREE), np.linspace(0.0, 1.0, segments + 1), np.ones(DEGREE)])
    # sparse (10 per row): its sums run in one fixed order, the same bits on any BLAS thread count
    basis = BSpline.design_matrix(nodes, knots, DEGREE)
    weights = np.ones(samples.shape[0])
    weights[[0, -1]] = _END_WEIGHT
    weighted = basis.T @ diags(weights)
    normal = (weighted @ basis).toarray()
    differences = np.diff(np.eye(basis.shape[1]), _PENALTY_ORDER, axis=0)
    penalty = differences.T @ differences
    penalty *= SMOOTHING * np.trace(normal) / np.trace(penalty)
    coefficients = np.linalg.solve(normal + penalty, weighted @ samples)
    spline = BSpline(knots, coefficients, DEGREE)
    return GeometricPath(spline, spline(np.array([0.0, 1.0])), np.array([0.0, 1.0]))
