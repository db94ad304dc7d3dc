"""A compiled MuJoCo model's visual geoms as static rerun archetypes, one entity per body.

Each body becomes ``/world/bodies/<name>`` (its world pose is logged over time by the caller) and each
of its visual geoms a child entity with a static transform in the body frame and its shape: boxes,
spheres, ellipsoids, capsules, cylinders and meshes. Collision geoms (group 3) and planes are left out.
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr

WORLD = "/world"
COLLISION_GROUP = 3


def body_entity(model: mujoco.MjModel, body: int) -> str:
    """Entity path of a body; '/' in scoped MJCF names becomes '-' so that bodies stay siblings."""
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or f"body_{body}"
    return f"{WORLD}/bodies/{name.replace('/', '-')}"


def xyzw(quaternion_wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo's (w, x, y, z) quaternions as rerun's (x, y, z, w), last axis."""
    return np.roll(np.asarray(quaternion_wxyz, dtype=float), -1, axis=-1)


def _colour(model: mujoco.MjModel, geom: int) -> np.ndarray:
    material = model.geom_matid[geom]
    rgba = model.mat_rgba[material] if material >= 0 else model.geom_rgba[geom]
    return (np.clip(rgba, 0.0, 1.0) * 255).astype(np.uint8)


def _shape(model: mujoco.MjModel, geom: int) -> rr.AsComponents | None:
    """The rerun archetype of one geom in its own frame, or None for what is not drawn."""
    kind, size, colour = model.geom_type[geom], model.geom_size[geom], _colour(model, geom)
    geom_type = mujoco.mjtGeom
    if kind == geom_type.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[colour], fill_mode="solid")
    if kind == geom_type.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[colour], fill_mode="solid")
    if kind == geom_type.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size], colors=[colour], fill_mode="solid")
    if kind == geom_type.mjGEOM_CAPSULE:
        return rr.Capsules3D(
            lengths=[2 * size[1]],
            radii=[size[0]],
            translations=[[0.0, 0.0, -size[1]]],
            colors=[colour],
        )
    if kind == geom_type.mjGEOM_CYLINDER:
        return rr.Cylinders3D(
            lengths=[2 * size[1]], radii=[size[0]], colors=[colour], fill_mode="solid"
        )
    if kind == geom_type.mjGEOM_MESH:
        mesh = model.geom_dataid[geom]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        face_start, face_count = model.mesh_faceadr[mesh], model.mesh_facenum[mesh]
        return rr.Mesh3D(
            vertex_positions=model.mesh_vert[start : start + count],
            triangle_indices=model.mesh_face[face_start : face_start + face_count],
            albedo_factor=colour,
        )
    return None


def log_static_geoms(rec: rr.RecordingStream, model: mujoco.MjModel) -> list[int]:
    """Log every visual geom under its body's entity; return the ids of the bodies that carry some."""
    bodies: set[int] = set()
    for geom in range(model.ngeom):
        body = int(model.geom_bodyid[geom])
        if body == 0 or model.geom_group[geom] == COLLISION_GROUP:
            continue
        shape = _shape(model, geom)
        if shape is None:
            continue
        entity = f"{body_entity(model, body)}/geom_{geom}"
        transform = rr.Transform3D(
            translation=model.geom_pos[geom], quaternion=xyzw(model.geom_quat[geom])
        )
        rec.log(entity, transform, shape, static=True)
        bodies.add(body)
    return sorted(bodies)


def log_body_poses(
    rec: rr.RecordingStream,
    model: mujoco.MjModel,
    bodies: list[int],
    t: np.ndarray,
    positions: np.ndarray,
    quaternions: np.ndarray,
    timeline: str,
) -> None:
    """World poses of the bodies over time: positions (T, B, 3), quaternions (T, B, 4) (w, x, y, z).

    A body welded to the world (base, table) gets one static pose instead of a column.
    """
    time = rr.TimeColumn(timeline, duration=t)  # one column object for every body
    for column, body in enumerate(bodies):
        if model.body_weldid[body] == 0:
            rec.log(
                body_entity(model, body),
                rr.Transform3D(
                    translation=positions[0, column], quaternion=xyzw(quaternions[0, column])
                ),
                static=True,
            )
            continue
        rec.send_columns(
            body_entity(model, body),
            indexes=[time],
            columns=rr.Transform3D.columns(
                translation=positions[:, column], quaternion=xyzw(quaternions[:, column])
            ),
        )
