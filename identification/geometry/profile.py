"""The inner wall of an axisymmetric container: a chain of Bézier pieces in the (r, z) half-plane.

The wall runs from the bottom point on the axis up to the rim. Straight segments are Bézier pieces of
degree 1; a smooth wall (``smooth = true``) is the C2 cubic spline through the points in chord-length
parameter, leaving the axis horizontally (so the revolved surface has no tip) with a natural end at the
rim, written as cubic Bézier pieces. gmsh meshes exactly these pieces, and volume and centre of mass are
integrated exactly (Gauss-Legendre, exact for these polynomials) on the very same curve.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from math import comb

import numpy as np
import numpy.typing as npt
from numpy.polynomial import Polynomial
from scipy.linalg import solve_banded

from sloshtray.errors import InputError
from sloshtray.roots import bracketed_root

# Gauss-Legendre rule on [0, 1], exact for polynomials up to degree 19 (r² z z' of a cubic is 11).
_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(10)
_GAUSS_T = 0.5 * (_GAUSS_T + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def bezier_points(control: np.ndarray, t: npt.ArrayLike) -> np.ndarray:
    """Points (len(t), 2) of the Bézier curve with control points (k+1, 2) at parameters t ∈ [0, 1]."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    k = len(control) - 1
    basis = np.array([comb(k, i) * t**i * (1 - t) ** (k - i) for i in range(k + 1)])
    return basis.T @ control


def bezier_derivative(control: np.ndarray) -> np.ndarray:
    """Control points of the derivative (a Bézier curve of one degree less)."""
    return (len(control) - 1) * np.diff(control, axis=0)


def bezier_split(control: np.ndarray, t: float) -> np.ndarray:
    """Control points of the part t' ∈ [0, t] of a Bézier curve (de Casteljau)."""
    left = [control[0]]
    level = control
    while len(level) > 1:
        level = (1 - t) * level[:-1] + t * level[1:]
        left.append(level[0])
    return np.array(left)


def _component_minimum(values: np.ndarray) -> float:
    """Exact minimum over t ∈ [0, 1] of the scalar Bézier polynomial with coefficients ``values``."""
    k = len(values) - 1
    # power-basis coefficients (lowest first): c_j = Σ_i v_i C(k, i) C(k − i, j − i) (−1)^(j − i)
    coefficients = np.array(
        [
            sum(values[i] * comb(k, i) * comb(k - i, j - i) * (-1) ** (j - i) for i in range(j + 1))
            for j in range(k + 1)
        ]
    )
    poly = Polynomial(coefficients)
    roots = poly.deriv().roots() if k > 1 else np.array([])
    inner = [r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < 1.0]
    return float(min(poly(np.array([0.0, 1.0, *inner]))))


@dataclass(frozen=True, eq=False)
class Profile:
    """Wall pieces (Bézier control points, (k+1, 2) arrays of (r, z) [m]) from the axis to the rim.

    The first piece starts on the axis at the bottom point; z never decreases along the wall.
    """

    pieces: tuple[np.ndarray, ...]

    @classmethod
    def from_points(cls, points: npt.ArrayLike, smooth: bool = False) -> Profile:
        """The validated wall through ``points`` [[r, z], ...] [m]; raises InputError on bad geometry."""
        pts = np.ascontiguousarray(_check_points(points), dtype=float)
        return cls(_validated_pieces(pts.tobytes(), pts.shape[0], smooth))

    @property
    def bottom(self) -> np.ndarray:
        """The bottom point (0, z_b) on the axis."""
        return self.pieces[0][0]

    @property
    def rim(self) -> np.ndarray:
        """The rim point (r, z) at the top of the wall."""
        return self.pieces[-1][-1]

    @property
    def depth(self) -> float:
        """Height of the rim above the bottom point [m]."""
        return float(self.rim[1] - self.bottom[1])

    def shifted(self, dz: float) -> Profile:
        """The same wall moved by dz along the axis."""
        return Profile(tuple(p + np.array([0.0, dz]) for p in self.pieces))

    def cut(self, height: float) -> Profile:
        """The wall below ``height`` above the bottom point (the wetted wall at that fill) [m].

        The cut is where the wall first reaches that height, so a ledge at the fill level stays dry.
        """
        z_cut = float(self.bottom[1]) + height
        kept: list[np.ndarray] = []
        for piece in self.pieces:
            z0, z1 = float(piece[0, 1]), float(piece[-1, 1])
            if z1 < z_cut:
                kept.append(piece)
                continue
            if z0 < z_cut:
                if z1 == z_cut:
                    kept.append(piece)
                else:
                    part = bezier_split(piece, _parameter_at_height(piece, z_cut))
                    part[-1, 1] = z_cut
                    kept.append(part)
            break
        return Profile(tuple(kept))

    def volume_and_moment(self) -> tuple[float, float]:
        """V = ∫π r² dz [m³] and the first moment ∫π r² (z − z_b) dz [m⁴] of the body of revolution."""
        volume = moment = 0.0
        z_b = float(self.bottom[1])
        for piece in self.pieces:
            xy = bezier_points(piece, _GAUSS_T)
            dz = bezier_points(bezier_derivative(piece), _GAUSS_T)[:, 1]
            integrand = np.pi * xy[:, 0] ** 2 * dz
            volume += float(_GAUSS_W @ integrand)
            moment += float(_GAUSS_W @ (integrand * (xy[:, 1] - z_b)))
        return volume, moment

    def sample(self, per_piece: int = 24) -> np.ndarray:
        """Dense points (n, 2) of (r, z) along the wall, enough to draw it smoothly."""
        chunks = [
            bezier_points(p, np.linspace(0.0, 1.0, (per_piece if len(p) > 2 else 1) + 1))[:-1]
            for p in self.pieces
        ]
        return np.vstack([*chunks, self.rim[None, :]])

    def _check_curve(self) -> None:
        """z non-decreasing, r ≥ 0, and no fold-back along a horizontal stretch (self-intersection)."""
        scale = max(self.depth, max(float(np.max(p[:, 0])) for p in self.pieces), 1e-300)
        for i, piece in enumerate(self.pieces):
            if _component_minimum(bezier_derivative(piece)[:, 1]) < -1e-12 * scale:
                raise InputError(
                    f"profile: the smooth wall between points {i + 1} and {i + 2} dips downwards "
                    "(z must not decrease); add points there or use straight segments"
                )
            if _component_minimum(piece[:, 0]) < -1e-12 * scale:
                raise InputError(
                    f"profile: the smooth wall between points {i + 1} and {i + 2} swings to a "
                    "negative radius; add points there or use straight segments"
                )
        direction = 0.0
        for i, piece in enumerate(self.pieces):
            if np.ptp(piece[:, 1]) > 1e-12 * scale:
                direction = 0.0
                continue
            dr = np.diff(bezier_points(piece, np.linspace(0.0, 1.0, 33))[:, 0])
            signs = np.sign(dr[np.abs(dr) > 1e-12 * scale])
            if (direction and np.any(signs != direction)) or len(np.unique(signs)) > 1:
                raise InputError(
                    f"profile: the wall folds back on itself along the horizontal stretch at point "
                    f"{i + 1} (z = {piece[0, 1]:g}), so it self-intersects"
                )
            direction = signs[0] if len(signs) else direction


def _parameter_at_height(piece: np.ndarray, z: float) -> float:
    """The parameter t where a piece whose z rises through ``z`` reaches it."""
    return bracketed_root(lambda t: bezier_points(piece, t)[:, 1] - z, 0.0, 1.0)


def _check_points(points: npt.ArrayLike) -> np.ndarray:
    """The profile points as an (n, 2) float array, after the point-wise checks."""
    try:
        pts = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InputError(
            f"profile must be a list of [r, z] pairs of numbers, not {points!r}"
        ) from None
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise InputError(f"profile must be a list of at least two [r, z] pairs, not {points!r}")
    if not np.all(np.isfinite(pts)):
        raise InputError("profile holds a value that is not a finite number")
    if pts[0, 0] != 0.0:
        raise InputError(
            f"profile must start on the axis (r = 0 at the first point), but it starts at "
            f"r = {pts[0, 0]:g}"
        )
    for i in range(1, len(pts)):
        r, z = pts[i]
        if r < 0:
            raise InputError(f"profile point {i + 1} has a negative radius r = {r:g}")
        if r == 0:
            raise InputError(
                f"profile point {i + 1} lies on the axis (r = 0, z = {z:g}): only the first point may, "
                "otherwise the wall self-intersects at the axis"
            )
        if z < pts[i - 1, 1]:
            raise InputError(
                f"profile z must not decrease from the bottom up, but point {i + 1} has z = {z:g} "
                f"below the previous z = {pts[i - 1, 1]:g}"
            )
        if z == pts[i - 1, 1] and r == pts[i - 1, 0]:
            raise InputError(f"profile points {i} and {i + 1} coincide at ({r:g}, {z:g})")
    if pts[-1, 1] <= pts[0, 1]:
        raise InputError(
            f"profile rim z = {pts[-1, 1]:g} must lie above the bottom point z = {pts[0, 1]:g}"
        )
    return pts


def _spline_slopes(h: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Tangents d(r, z)/ds at the knots of the C2 cubic spline: leaving the axis horizontally
    (tangent (1, 0)) and free at the rim (zero second derivative), from the tridiagonal
    continuity equations h_i m_{i−1} + 2 (h_{i−1} + h_i) m_i + h_{i−1} m_{i+1} = 3 (h_i δ_{i−1} + h_{i−1} δ_i)."""
    n = len(pts)
    delta = np.diff(pts, axis=0) / h[:, None]
    bands = np.zeros((3, n))  # solve_banded's (1, 1) layout: super-, main and sub-diagonal
    rhs = np.zeros((n, 2))
    bands[1, 0], rhs[0] = 1.0, (1.0, 0.0)  # m_0 = (1, 0)
    bands[0, 2:] = h[:-1]
    bands[1, 1:-1] = 2 * (h[:-1] + h[1:])
    bands[2, :-2] = h[1:]
    rhs[1:-1] = 3 * (h[1:, None] * delta[:-1] + h[:-1, None] * delta[1:])
    bands[2, -2], bands[1, -1], rhs[-1] = 1.0, 2.0, 3 * delta[-1]  # m_{n−1} + 2 m_n = 3 δ_{n−1}
    return solve_banded((1, 1), bands, rhs)


def _smooth_pieces(pts: np.ndarray) -> tuple[np.ndarray, ...]:
    """Cubic Bézier pieces of the C2 spline through pts (chord-length parameter s): the Hermite
    piece from p_i to p_{i+1} with tangents m_i, m_{i+1} has control points p_i, p_i + m_i h_i/3,
    p_{i+1} − m_{i+1} h_i/3, p_{i+1}."""
    h = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    m = _spline_slopes(h, pts)
    return tuple(
        np.array([pts[i], pts[i] + m[i] * h[i] / 3, pts[i + 1] - m[i + 1] * h[i] / 3, pts[i + 1]])
        for i in range(len(h))
    )


@functools.lru_cache(maxsize=32)
def _validated_pieces(points: bytes, count: int, smooth: bool) -> tuple[np.ndarray, ...]:
    """The checked wall pieces of ``count`` (r, z) points, once per content: an episode or a sweep
    loads its glass again and again (the Martini profile's curve checks take 0.1-0.3 s)."""
    pts = np.frombuffer(points).reshape(count, 2)
    if not smooth:
        pieces = tuple(pts[i : i + 2].copy() for i in range(len(pts) - 1))
    else:
        pieces = _smooth_pieces(pts.copy())
    Profile(pieces)._check_curve()
    for piece in pieces:  # shared by every Profile of these points: nobody may change them
        piece.flags.writeable = False
    return pieces
