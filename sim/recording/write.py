"""The rerun recording of an episode: 3-D scene, joints, slosh, liquid reaction and tracking errors.

Entity tree (the layout): ``/world`` holds the bodies (robot links, glass, pendulum masses, each with
its world pose over time), the liquid's free surface in the glass, and the planned and actual
container paths; ``/joints/commanded/<joint>``
and ``/joints/actual/<joint>`` the joint angles [rad]; ``/slosh/phi_<i>`` MuJoCo's pendulum angles
[rad] and ``/slosh/elevation/<k>`` the surface elevation [mm] at the model's points;
``/forces/force/<axis>`` [N] and ``/forces/torque/<axis>`` [N m] the liquid's reaction on the container,
carried to the flange (torque about the flange centre, world axes); ``/tracking/position_mm`` and ``/tracking/orientation_mrad``.
A task in 3-D adds the hinges about x ``/slosh/phi_<i>_x``, the y field's elevation
``/slosh/elevation_y/<k>`` and the container's tilt towards +x and +y ``/tilt/x``, ``/tilt/y`` [rad];
its free surface tilts in 2-D. Everything is on the time line ``time`` in seconds, sent as whole columns. The blueprint is saved
into the file, so the recording opens arranged; nothing opens a window unless a live viewer is asked
for (:mod:`~sloshtray.sim.recording.live`).
"""

from __future__ import annotations

import contextlib
import os
import uuid
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from sloshtray.files import atomic_path
from sloshtray.sim.episode.metrics import (
    BodySamples,
    EpisodeTraces,
    orientation_errors,
    position_errors,
)
from sloshtray.sim.recording.scene import WORLD, body_entity, log_body_poses, log_static_geoms

if TYPE_CHECKING:
    from sloshtray.identification.geometry.container import Container
    from sloshtray.identification.pendulum_model import PendulumModel
    from sloshtray.sim.episode.run import EpisodeResult
    from sloshtray.sim.recording.live import LiveViewer

TIMELINE = "time"
APPLICATION_ID = "sloshtray"


def episode_blueprint(with_tilt: bool = False) -> rrb.Blueprint:
    """3-D view on the left, the groups of plots stacked on the right (the tilt's: a task in 3-D)."""
    tilt = [rrb.TimeSeriesView(name="container tilt [rad]", origin="/tilt")] if with_tilt else []
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="scene", origin=WORLD),
            rrb.Vertical(
                rrb.TimeSeriesView(name="joint angles [rad]", origin="/joints"),
                rrb.TimeSeriesView(name="slosh", origin="/slosh"),
                *tilt,
                rrb.TimeSeriesView(name="liquid reaction on the container", origin="/forces"),
                rrb.TimeSeriesView(name="tracking errors", origin="/tracking"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _series(
    rec: rr.RecordingStream, entity: str, name: str, time: rr.TimeColumn, values: np.ndarray
) -> None:
    """One named scalar series on the ``time`` column (one column object for every series: its
    conversion is a third of a series' cost)."""
    rec.log(entity, rr.SeriesLines(names=name), static=True)
    rec.send_columns(
        entity,
        indexes=[time],
        columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)),
    )


@dataclass(frozen=True)
class FreeSurface:
    """The liquid's free surface drawn in the container body: its radius [m] and the elevation points.

    The surface is drawn as a plane through the mean elevation, tilted by the slope between the two
    elevation points furthest apart along x (the wall points on the motion axis): the first mode's
    shape, at true scale.
    """

    body: str  # full MJCF name of the container body, e.g. "glass/glass"
    radius: float
    points: np.ndarray  # (P, 2) (x, y) of the model's elevation points [m]


def _log_free_surface(
    rec: rr.RecordingStream,
    model: mujoco.MjModel,
    surface: FreeSurface,
    t: np.ndarray,
    elevation: np.ndarray,
    pose_times: np.ndarray,
    cross_elevation: np.ndarray | None = None,
) -> None:
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, surface.body)
    entity = f"{body_entity(model, body)}/free_surface"
    theta = np.linspace(0.0, 2 * np.pi, 49)[:-1]
    rim = surface.radius * np.column_stack([np.cos(theta), np.sin(theta), 0 * theta])
    vertices = np.vstack([[0.0, 0.0, 0.0], rim])
    triangles = [[0, 1 + k, 1 + (k + 1) % theta.size] for k in range(theta.size)]
    rec.log(
        f"{entity}/disk",
        rr.Mesh3D(
            vertex_positions=vertices, triangle_indices=triangles, albedo_factor=[60, 140, 230, 150]
        ),
        static=True,
    )
    a, b = int(np.argmax(surface.points[:, 0])), int(np.argmin(surface.points[:, 0]))
    if a == b:
        return
    eta = np.column_stack([np.interp(pose_times, t, elevation[:, k]) for k in (a, b)])
    span = surface.points[a, 0] - surface.points[b, 0]
    slope = (eta[:, 0] - eta[:, 1]) / span
    cross = np.zeros_like(slope)  # the y field's slope along y (its wall points are the x field's)
    if cross_elevation is not None:
        cross_eta = [np.interp(pose_times, t, cross_elevation[:, k]) for k in (a, b)]
        cross = (cross_eta[0] - cross_eta[1]) / span
    # The plane z = s_x x + s_y y: e_z turned about (s_y, −s_x, 0) by atan(hypot(s_x, s_y)).
    tilt = np.hypot(slope, cross)
    scale = np.sin(0.5 * np.arctan(tilt)) / np.where(tilt > 0, tilt, 1.0)
    quaternions = np.column_stack(
        [scale * cross, -scale * slope, 0 * tilt, np.cos(0.5 * np.arctan(tilt))]
    )  # x, y, z, w
    rec.send_columns(
        entity,
        indexes=[rr.TimeColumn(TIMELINE, duration=pose_times)],
        columns=rr.Transform3D.columns(
            translation=np.column_stack([0 * tilt, 0 * tilt, eta.mean(axis=1)]),
            quaternion=quaternions,
        ),
    )


def log_episode(
    rec: rr.RecordingStream,
    model: mujoco.MjModel,
    traces: EpisodeTraces,
    elevation: np.ndarray,
    joint_names: list[str],
    bodies: BodySamples,
    surface: FreeSurface | None = None,
    cross_elevation: np.ndarray | None = None,
) -> None:
    """Log one episode into ``rec``: static geometry first, then every trace as a column.

    ``cross_elevation`` (T, P) [m] is the elevation field of the container's y axis at the same
    points (a task in 3-D): the free surface then tilts in 2-D, and the hinges about x, the
    container's tilt about both axes and this field are logged too.
    """
    rec.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    log_static_geoms(rec, model)
    log_body_poses(
        rec, model, bodies.bodies, bodies.t, bodies.positions, bodies.quaternions, TIMELINE
    )
    if surface is not None:
        _log_free_surface(rec, model, surface, traces.t, elevation, bodies.t, cross_elevation)
    rec.log(
        f"{WORLD}/paths/planned",
        rr.LineStrips3D([traces.target_position], colors=[[80, 160, 255]], radii=[0.0015]),
        static=True,
    )
    rec.log(
        f"{WORLD}/paths/actual",
        rr.LineStrips3D([traces.container_position], colors=[[255, 120, 40]], radii=[0.001]),
        static=True,
    )
    t = rr.TimeColumn(TIMELINE, duration=traces.t)
    for k, name in enumerate(joint_names):
        _series(
            rec, f"/joints/commanded/{name}", f"{name} commanded", t, traces.joint_commands[:, k]
        )
        _series(rec, f"/joints/actual/{name}", f"{name} actual", t, traces.joint_positions[:, k])
    for i in range(traces.pendulum_angles.shape[1]):
        _series(rec, f"/slosh/phi_{i + 1}", f"φ_{i + 1} [rad]", t, traces.pendulum_angles[:, i])
    for k in range(elevation.shape[1]):
        _series(rec, f"/slosh/elevation/{k}", f"Δη point {k} [mm]", t, 1e3 * elevation[:, k])
    if cross_elevation is not None:
        for i in range(traces.lateral_angles.shape[1]):
            name = f"φ_{i + 1} about x [rad]"
            _series(rec, f"/slosh/phi_{i + 1}_x", name, t, traces.lateral_angles[:, i])
        for k in range(cross_elevation.shape[1]):
            name = f"Δη_y point {k} [mm]"
            _series(rec, f"/slosh/elevation_y/{k}", name, t, 1e3 * cross_elevation[:, k])
        axis = traces.container_rotation[:, :, 2]
        for k, label in enumerate("xy"):
            tilt = np.arctan2(axis[:, k], axis[:, 2])
            _series(rec, f"/tilt/{label}", f"tilt towards +{label} [rad]", t, tilt)
    for k, axis in enumerate("xyz"):
        _series(rec, f"/forces/force/{axis}", f"F_{axis} [N]", t, traces.liquid_force[:, k])
        _series(rec, f"/forces/torque/{axis}", f"M_{axis} [N m]", t, traces.liquid_torque[:, k])
    _series(rec, "/tracking/position_mm", "position error [mm]", t, 1e3 * position_errors(traces))
    _series(
        rec,
        "/tracking/orientation_mrad",
        "orientation error [mrad]",
        t,
        1e3 * orientation_errors(traces),
    )


def write_recording(
    path: str | os.PathLike[str] | None,
    model: mujoco.MjModel,
    traces: EpisodeTraces,
    elevation: np.ndarray,
    joint_names: list[str],
    bodies: BodySamples,
    surface: FreeSurface | None = None,
    cross_elevation: np.ndarray | None = None,
    name: str = "episode",
    live: LiveViewer | None = None,
) -> rr.RecordingStream | None:
    """Write the episode's .rrd file at ``path`` (whole or not at all; None: no file), with its
    blueprint, and stream it to the ``live`` viewer; the episode is logged once, to both sinks of
    one stream, unless ``live`` serves (--serve: the file needs its stream closed, the server keeps
    its own open), whose stream is returned, still serving.

    Each recording gets its own id (the viewer merges recordings that share one; the file and the
    live stream share theirs) and is named ``name`` in the viewer (the command that wrote it);
    ``cross_elevation``: see log_episode.
    """
    blueprint = episode_blueprint(cross_elevation is not None)
    recording_id = uuid.uuid4()
    logged = (model, traces, elevation, joint_names, bodies, surface, cross_elevation)
    serving = live if live is not None and live.serves else None
    viewer = None if serving is not None else live
    if path is not None or viewer is not None:
        with atomic_path(path) if path is not None else contextlib.nullcontext() as tmp:
            rec = rr.RecordingStream(
                APPLICATION_ID, recording_id=recording_id, send_properties=False
            )
            sinks = [] if tmp is None else [rr.FileSink(tmp)]
            if viewer is not None:
                sinks.append(viewer.sink())
            rec.set_sinks(*sinks, default_blueprint=blueprint)
            _log(rec, name, logged)
            if viewer is not None:
                viewer.flush(rec)  # one sentence if the viewer stopped answering
            rec.flush()
            rec.disconnect()
    if serving is None:
        return None
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id, send_properties=False)
    serving.start_server(rec, blueprint)
    _log(rec, name, logged)
    serving.flush(rec)
    return rec


def _log(rec: rr.RecordingStream, name: str, logged: tuple) -> None:
    """The recording's name, then the episode (:func:`log_episode`)."""
    rec.send_recording_name(name)
    log_episode(rec, *logged)


def write_episode_recording(
    path: str | os.PathLike[str],
    model: PendulumModel,
    container: Container,
    result: EpisodeResult,
    name: str = "episode",
    live: LiveViewer | None = None,
) -> rr.RecordingStream | None:
    """The .rrd of an episode ``result`` of ``model`` in ``container``'s glass (poses needed), and
    its ``live`` stream (see write_recording)."""
    from sloshtray.errors import InputError
    from sloshtray.sim.episode.metrics import surface_elevation
    from sloshtray.sim.episode.task_metrics import TaskMetrics, container_elevations

    if result.bodies is None:
        raise InputError(
            "The episode kept no body poses for a recording; run it with EpisodeOptions.pose_rate > 0."
        )
    surface = FreeSurface(
        body=result.scene.part.glass.full_identifier,
        radius=container.free_surface_radius,
        points=model.elevation.points,
    )
    elevation, cross = surface_elevation(model, result.traces), None
    if isinstance(result.metrics, TaskMetrics):  # a task in 3-D: the fields of both axes
        elevation, cross = np.moveaxis(container_elevations(model, result.traces), -1, 0)
    return write_recording(
        path,
        result.scene.physics.model.ptr,
        result.traces,
        elevation,
        list(result.scene.robot.joints),
        result.bodies,
        surface,
        cross,
        name=name,
        live=live,
    )
