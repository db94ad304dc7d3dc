"""Contacts of the arm's collision geoms (itself, the table), found geometrically on the rollout's states.

The episode's physics runs with MuJoCo's collision detection off: the planned move touches nothing
(a move that does fails the episode with exit 3), so contact work at every physics step would add
nothing but time. Instead every physics state is checked afterwards, each geom pair that MuJoCo's
collision filter lets touch measured exactly:

- the pairs: the filter of MuJoCo's collision driver, replicated (contype/conaffinity bitmasks, no
  pair within one weld body or between a weld body and its weld parent unless that is the world,
  no excluded body pair), of which at least one geom is on the arm (the subtree of its base);
- the distance: one side of every pair is a sphere or a capsule, i.e. the points within its radius of
  a segment; the pair touches where the segment comes closer to the other geom (a plane's half-space,
  a sphere, capsule, cylinder or box) than that radius plus the pair's margin. Segment against
  segment in closed form; segment against a convex solid by minimising the point-to-solid distance,
  a convex function along the segment, by golden-section search;
- the rows: one in CHECK_STRIDE first, with a bound on how far the geoms move until the next, and the
  rest only where a pair comes that near (:func:`touching`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import mujoco
import numpy as np

from sloshtray.errors import SloshtrayError
from sloshtray.sim.robot.chain_kinematics import frame_poses

_GEOM = mujoco.mjtGeom
SEGMENT_TYPES = (int(_GEOM.mjGEOM_SPHERE), int(_GEOM.mjGEOM_CAPSULE))
SOLID_TYPES = (
    *SEGMENT_TYPES,
    *map(int, (_GEOM.mjGEOM_PLANE, _GEOM.mjGEOM_CYLINDER, _GEOM.mjGEOM_BOX)),
)
GOLDEN_STEPS = 48  # bracket 0.618^48 ≈ 1e-10 of the segment's length
SAMPLES = 9  # points along a segment that decide most rows against a solid
CHECK_STRIDE = 20  # rows between the ones measured first (see touching)
PAIRS_AT_ONCE = 5  # segment pairs measured in one call (memory: ~250 B per pair and row)


@dataclass(frozen=True)
class ContactPairs:
    """The geom pairs that can touch: ``segment`` (sphere or capsule) against ``other``, ids (P,)."""

    segment: np.ndarray
    other: np.ndarray


def collision_geoms(model: mujoco.MjModel) -> np.ndarray:
    """Ids of the geoms that take part in collisions at all (a contype or conaffinity bit)."""
    return np.flatnonzero((model.geom_contype != 0) | (model.geom_conaffinity != 0))


def arm_pairs(model: mujoco.MjModel, arm_base: int) -> ContactPairs:
    """The geom pairs MuJoCo's collision filter lets touch, one geom at least on the subtree of body
    ``arm_base``; SloshtrayError for a pair of shapes this module does not measure."""
    geoms = collision_geoms(model)
    on_arm = _subtree(model, arm_base)
    weld = model.body_weldid
    parent_filter = not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_FILTERPARENT
    excluded = set(model.exclude_signature.tolist())
    segment, other = [], []
    for i, g1 in enumerate(geoms):
        for g2 in geoms[i + 1 :]:
            b1, b2 = sorted((int(model.geom_bodyid[g1]), int(model.geom_bodyid[g2])))
            w1, w2 = int(weld[b1]), int(weld[b2])
            if not (on_arm[b1] or on_arm[b2]) or w1 == w2:
                continue
            if not (
                model.geom_contype[g1] & model.geom_conaffinity[g2]
                or model.geom_contype[g2] & model.geom_conaffinity[g1]
            ):
                continue
            parents = int(weld[model.body_parentid[w1]]), int(weld[model.body_parentid[w2]])
            if parent_filter and w1 and w2 and (w1 == parents[1] or w2 == parents[0]):
                continue
            if (b1 << 16) + b2 in excluded:
                continue
            pair = sorted(
                (int(g1), int(g2)), key=lambda g: int(model.geom_type[g]) not in SEGMENT_TYPES
            )
            if int(model.geom_type[pair[0]]) not in SEGMENT_TYPES or any(
                int(model.geom_type[g]) not in SOLID_TYPES for g in pair
            ):
                kinds = [mujoco.mjtGeom(model.geom_type[g]).name for g in pair]
                raise SloshtrayError(
                    f"The arm's geoms {pair} ({', '.join(kinds)}) can touch, but the contact check "
                    "measures only spheres and capsules against planes, spheres, capsules, "
                    "cylinders and boxes."
                )
            segment.append(pair[0])
            other.append(pair[1])
    return ContactPairs(np.array(segment, dtype=int), np.array(other, dtype=int))


def touching(
    model: mujoco.MjModel, pairs: ContactPairs, qpos: np.ndarray, stride: int = CHECK_STRIDE
) -> np.ndarray:
    """(T, P) True where pair p touches, at the joint states ``qpos`` (T, nq).

    Every ``stride``-th row is measured first (forward kinematics, then the distances), against the
    reach plus how far the pair's geoms can move apart or together until the next such row (the
    joints' steps times :func:`lever_arms`, but for the joints that carry both); the rows in between
    are measured only where a pair came that near.
    """
    rows = qpos.shape[0]
    starts = np.arange(0, rows, stride)
    geoms = sorted({*pairs.segment.tolist(), *pairs.other.tolist()})
    levers = dict(zip(geoms, lever_arms(model, geoms).T, strict=True))  # (nq,) each
    first, second = pairs.segment.tolist(), pairs.other.tolist()
    # A joint that moves both geoms of a pair moves them as one: it leaves their distance alone.
    weights = np.column_stack(
        [
            np.where((levers[a] > 0) & (levers[b] > 0), 0.0, levers[a] + levers[b])
            for a, b in zip(first, second, strict=True)
        ]
    )  # (nq, P)
    moving = np.flatnonzero(weights.any(axis=1))
    steps = np.zeros((rows, moving.size))  # |Δq| of each joint from each row to the next
    for column, address in enumerate(moving):
        np.subtract(qpos[1:, address], qpos[:-1, address], out=steps[:-1, column])
    np.abs(steps, out=steps)
    slack = np.add.reduceat(steps, starts, axis=0) @ weights[moving]  # (C, P)
    shapes = _shapes_at(model, geoms, qpos[starts])
    margins = np.maximum(model.geom_margin[pairs.segment], model.geom_margin[pairs.other])
    reach = model.geom_size[pairs.segment, 0] + margins
    near = np.zeros((pairs.segment.size, starts.size), dtype=bool)
    both = [p for p, g in enumerate(second) if shapes[g].ends is not None]
    for group in (both[k : k + PAIRS_AT_ONCE] for k in range(0, len(both), PAIRS_AT_ONCE)):
        # Segment against segment, a few pairs in one call.
        ends = [
            np.hstack([shapes[pair[p]].ends[k] for p in group])
            for pair in (first, second)
            for k in (0, 1)
        ]
        radii = np.repeat([shapes[second[p]].size[0] for p in group], starts.size)
        extra = np.concatenate([reach[p] + slack[:, p] for p in group])
        near[group] = (segment_distances(*ends) - radii < extra).reshape(len(group), starts.size)
    for p in range(pairs.segment.size):
        if p not in both:
            extra = reach[p] + slack[:, p]
            near[p] = _touch(shapes[first[p]], shapes[second[p]], extra)
    found = np.zeros((rows, pairs.segment.size), dtype=bool)
    close = np.flatnonzero(near.any(axis=1))
    if not close.size:
        return found
    # The rows after each near row, for every near pair; their geoms posed once, at all such rows.
    checked = {p: (starts[near[p]][:, None] + np.arange(stride)).ravel() for p in close}
    checked = {p: at[at < rows] for p, at in checked.items()}
    union = np.unique(np.concatenate(list(checked.values())))
    close_geoms = sorted({g for p in close for g in (first[p], second[p])})
    poses = _poses_at(model, close_geoms, qpos[union])
    for p, at in checked.items():
        index = np.searchsorted(union, at)
        exact = [
            _shape(model, g, *(pose[index] for pose in poses[g])) for g in (first[p], second[p])
        ]
        found[at, p] = _touch(*exact, np.full(at.size, reach[p]))
    return found


def lever_arms(model: mujoco.MjModel, geoms: list[int]) -> np.ndarray:
    """(nq, G): how far a point of geom g can move per unit step of qpos coordinate i, at most.

    A hinge turning by Δ moves a point at distance r from its axis by at most r |Δ|, a slide by |Δ|;
    r is at most the distance from the hinge's anchor to the geom's body origin, itself at most the
    body offsets along the chain between them, plus the geom's reach from that origin (its offset
    and bounding radius). Over a step of all coordinates the motion is at most the sum.
    """
    levers = np.zeros((model.nq, len(geoms)))
    for column, geom in enumerate(geoms):
        body = int(model.geom_bodyid[geom])
        reach = float(np.linalg.norm(model.geom_pos[geom]) + model.geom_rbound[geom])
        chain = 0.0  # body offsets from the current body's origin down to the geom's body
        while body > 0:
            for joint in range(
                model.body_jntadr[body], model.body_jntadr[body] + model.body_jntnum[body]
            ):
                kind, address = int(model.jnt_type[joint]), int(model.jnt_qposadr[joint])
                if kind == int(mujoco.mjtJoint.mjJNT_HINGE):
                    levers[address, column] = np.linalg.norm(model.jnt_pos[joint]) + chain + reach
                elif kind == int(mujoco.mjtJoint.mjJNT_SLIDE):
                    levers[address, column] = 1.0
                else:
                    raise SloshtrayError(
                        f"The contact check handles hinge and slide joints only, not joint {joint}."
                    )
            chain += float(np.linalg.norm(model.body_pos[body]))
            body = int(model.body_parentid[body])
    return levers


def _shapes_at(model: mujoco.MjModel, geoms: list[int], qpos: np.ndarray) -> dict[int, _Shape]:
    """The geoms at joint rows qpos (n, nq)."""
    return {g: _shape(model, g, *pose) for g, pose in _poses_at(model, geoms, qpos).items()}


def _poses_at(
    model: mujoco.MjModel, geoms: list[int], qpos: np.ndarray
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Each geom's world positions (n, 3) and rotations (n, 3, 3) at joint rows qpos (n, nq)."""
    positions, rotations = frame_poses(model, mujoco.mjtObj.mjOBJ_GEOM, geoms, qpos)
    return {g: (positions[:, i], rotations[:, i]) for i, g in enumerate(geoms)}


@dataclass(frozen=True)
class _Shape:
    """One geom at n rows: type, sizes, centre (3, n) and rotation (3, 3, n), a sphere's or capsule's
    axis segment ``ends`` (two (3, n)); ``fixed``: welded to the world (every row alike)."""

    kind: int
    size: np.ndarray
    position: np.ndarray
    rotation: np.ndarray
    ends: tuple[np.ndarray, np.ndarray] | None
    fixed: bool


def _shape(model: mujoco.MjModel, geom: int, position: np.ndarray, rotation: np.ndarray) -> _Shape:
    """The geom at world positions (n, 3) and rotations (n, 3, 3)."""
    kind, size = int(model.geom_type[geom]), model.geom_size[geom]
    fixed = bool(model.body_weldid[model.geom_bodyid[geom]] == 0)
    position, rotation = position.T, rotation.transpose(1, 2, 0)  # (3, n), (3, 3, n)
    ends = None
    if kind in SEGMENT_TYPES:
        half = size[1] if kind == int(_GEOM.mjGEOM_CAPSULE) else 0.0
        axis = half * rotation[:, 2]  # the geom's z axis
        ends = (position - axis, position + axis)
    return _Shape(kind, size, position, rotation, ends, fixed)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products (n,) of (3, n) with (3, n)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _touch(first: _Shape, second: _Shape, reach: np.ndarray) -> np.ndarray:
    """(n,) True where sphere or capsule ``first`` comes within ``reach`` (n,) of ``second``, both
    at the same n rows."""
    assert first.ends is not None
    start, end = first.ends
    if second.ends is not None:
        return segment_distances(start, end, *second.ends) < reach + second.size[0]
    # The segment in the geom's frame, Rᵀ (x − p): one matrix for all rows of a fixed geom.
    if second.fixed:
        rotation, origin = second.rotation[:, :, 0].T, second.position[:, :1]
        local = [rotation @ (point - origin) for point in (start, end)]
    else:
        local = [
            np.einsum("jit,jt->it", second.rotation, point - second.position)
            for point in (start, end)
        ]
    if second.kind == int(_GEOM.mjGEOM_PLANE):  # the half-space z < 0 of the plane's frame
        return np.minimum(local[0][2], local[1][2]) < reach
    solid = _box_distance if second.kind == int(_GEOM.mjGEOM_BOX) else _cylinder_distance
    return _comes_within(partial(solid, size=second.size), *local, reach)


def segment_distances(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Closest distances (n,) between segments a0a1 and b0b1, end points (3, n) each (Ericson,
    Real-Time Collision Detection, 5.1.9: the closest points' parameters clamped in turn)."""
    u, v, w = a1 - a0, b1 - b0, a0 - b0
    a, e, b, c, f = _dot(u, u), _dot(v, v), _dot(u, v), _dot(u, w), _dot(v, w)
    point_a, point_b = a <= 1e-300, e <= 1e-300  # a segment that is a point (a sphere's)
    a_, e_ = np.where(point_a, 1.0, a), np.where(point_b, 1.0, e)
    denominator = a * e - b * b  # 0 for parallel segments: start from s = 0 then
    s = np.clip(
        (b * f - c * e) / np.where(denominator > 1e-12 * a_ * e_, denominator, np.inf), 0, 1
    )
    t = (b * s + f) / e_
    s = np.where(
        t < 0.0, np.clip(-c / a_, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / a_, 0, 1), s)
    )
    t = np.clip(t, 0.0, 1.0)
    # Either segment a point: the other's parameter alone.
    s = np.where(point_b, np.clip(-c / a_, 0.0, 1.0), s)
    t = np.where(point_b, 0.0, np.where(point_a, np.clip(f / e_, 0.0, 1.0), t))
    s = np.where(point_a, 0.0, s)
    gap = w + s * u - t * v
    return np.sqrt(_dot(gap, gap))


def _box_distance(local: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Distance (n,) of points (3, n) in a box's frame to the solid box of half sizes ``size``
    (0 inside)."""
    outside = np.maximum(np.abs(local) - size[:3, None], 0.0)
    return np.sqrt(_dot(outside, outside))


def _cylinder_distance(local: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Distance (n,) of points (3, n) in a cylinder's frame to the solid cylinder of radius
    size[0] and half height size[1] about z (0 inside)."""
    radial = np.maximum(np.hypot(local[0], local[1]) - size[0], 0.0)
    axial = np.maximum(np.abs(local[2]) - size[1], 0.0)
    return np.hypot(radial, axial)


def _comes_within(
    distance: Callable[[np.ndarray], np.ndarray],
    start: np.ndarray,
    end: np.ndarray,
    reach: np.ndarray,
) -> np.ndarray:
    """(n,) True where a point of segment start–end (3, n) comes within ``reach`` (n,) of a convex
    solid, ``distance`` its 1-Lipschitz point distance. Rows are decided by the distances at evenly
    spaced points where these settle it (every point of the segment is within half their spacing
    of one): first the midpoint alone, then SAMPLES points; the rest by the minimum along the
    segment (a convex function: golden-section search)."""
    within = np.zeros(start.shape[1], dtype=bool)
    unsure = np.arange(start.shape[1])
    length = np.sqrt(_dot(end - start, end - start))
    for count in (1, SAMPLES):
        fractions = np.linspace(0.0, 1.0, count) if count > 1 else np.array([0.5])
        a, b = start[:, unsure], end[:, unsure]
        nearest = np.min([distance(a + f * (b - a)) for f in fractions], axis=0)
        spread = 0.5 * length[unsure] / max(count - 1, 1)
        within[unsure] = nearest < reach[unsure]
        unsure = unsure[~within[unsure] & (nearest - spread < reach[unsure])]
        if not unsure.size:
            return within
    within[unsure] = _minimum_along(distance, start[:, unsure], end[:, unsure]) < reach[unsure]
    return within


def _minimum_along(
    distance: Callable[[np.ndarray], np.ndarray], start: np.ndarray, end: np.ndarray
) -> np.ndarray:
    """min over s in [0, 1] of a convex distance(start + s (end − start)) (n,), end points (3, n):
    golden-section search."""
    ratio = (np.sqrt(5.0) - 1.0) / 2.0

    def at(s: np.ndarray) -> np.ndarray:
        return distance(start + s * (end - start))

    low, high = np.zeros(start.shape[1]), np.ones(start.shape[1])
    best = np.minimum(at(low), at(high))
    left, right = high - ratio * (high - low), low + ratio * (high - low)
    f_left, f_right = at(left), at(right)
    for _ in range(GOLDEN_STEPS):
        best = np.minimum(best, np.minimum(f_left, f_right))
        keep_left = f_left <= f_right  # the minimum lies in [low, right]
        low, high = np.where(keep_left, low, left), np.where(keep_left, right, high)
        kept, f_kept = np.where(keep_left, left, right), np.where(keep_left, f_left, f_right)
        new = np.where(keep_left, high - ratio * (high - low), low + ratio * (high - low))
        f_new = at(new)
        left, f_left = np.where(keep_left, new, kept), np.where(keep_left, f_new, f_kept)
        right, f_right = np.where(keep_left, kept, new), np.where(keep_left, f_kept, f_new)
    return np.minimum(best, np.minimum(f_left, f_right))


def _subtree(model: mujoco.MjModel, root: int) -> np.ndarray:
    """(nbody,) True for ``root`` and its descendants (parents come before children)."""
    inside = np.zeros(model.nbody, dtype=bool)
    inside[root] = True
    for body in range(root + 1, model.nbody):
        inside[body] = inside[model.body_parentid[body]]
    return inside
