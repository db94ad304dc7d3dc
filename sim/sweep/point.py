"""One point of a sweep: plan the maneuver, optionally run it in MuJoCo and in the FE model.

With ``SweepOptions.task`` (a task file) the point plans that task in 3-D (its path; the point's
duration, tray mass, pivot height and method) and its episode runs the task on the robot.

`evaluate_point` is a plain top-level function of picklable arguments, so local processes and dask
workers run the same code and give the same numbers. A process keeps the model of the record and the
method's design per tray (:func:`~sloshtray.control.maneuvers.design`: the tuning, not the duration)
for the next points. With ``--sim`` a line's episode simulates the move and SIMULATED_HOLD after it;
the rest of the residual window is the pendulums' free swing from MuJoCo's state then
(``EpisodeOptions.simulated_hold``), and it leaves out the checks no column reports
(``EpisodeOptions.checks``); the arm's contacts with itself or the table are a column. A method
without a tray moves the same whatever the tray: its episode runs once per duration and distance,
the other tray masses and pivot heights take its cells (but the real-time factor, which they did not
run). A point that fails (no tray length, a plan beyond the robot's limits) becomes a row with its
reason in the ``error`` column; the sweep goes on.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sloshtray.control.maneuvers import Design, design
from sloshtray.control.planner import Plan, plan_maneuver
from sloshtray.control.task.spatial_plan import SpatialPlan, plan_task
from sloshtray.control.task.task import load_task, task_content
from sloshtray.control.validation.fe_check import validate_plan
from sloshtray.defaults import CONTROL_MODES, PHYSICS_RATE, SAMPLE_RATE
from sloshtray.errors import SloshtrayError
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.fe.model_kind import default_model_kind
from sloshtray.identification.geometry.container import Container, load_container
from sloshtray.identification.model_json import model_from_dict
from sloshtray.identification.model_source import container_source
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.episode.run import EpisodeOptions, run_episode
from sloshtray.sim.episode.setup_cache import kept
from sloshtray.sim.robot.description import RobotDescription, load_robot
from sloshtray.sim.robot.robot_options import DEFAULT_ROBOT
from sloshtray.sim.sweep.grid import INPUT_COLUMNS, SweepPoint
from sloshtray.sim.sweep.store import SweepStore

PLAN_COLUMNS = (
    "tray_length_mm",
    "max_pitch",
    "max_acceleration",
    "residual_elevation_mm",
    "peak_elevation_mm",
)
SIM_COLUMNS = (
    "residual_elevation_mm",
    "peak_elevation_mm",
    "max_pitch",
    "max_tracking_error_mm",
    "max_orientation_error_mrad",
    "max_joint_speed_ratio",
    "max_torque_ratio",
    "arm_contact_seconds",
    "feasible",
    "real_time_factor",
)
FE_COLUMNS = ("force_nrmse", "torque_nrmse", "peak_elevation_mm", "residual_elevation_mm")
_NEEDS_CONTAINER = "--sim and --fe need"
SIMULATED_HOLD = 0.1
"""[s] simulated after a line's move with --sim: the servos have settled (a point's residual elevation
is then within 1.5 % of the whole window simulated, tests/test_sweep.py)."""


@dataclass(frozen=True)
class SweepOptions:
    """What every point does besides planning, and the settings shared by all points."""

    sim: bool = False
    fe: bool = False
    control_modes: int = CONTROL_MODES
    sample_rate: float = (
        SAMPLE_RATE  # [Hz] plan sampling (the episode's IK/control rate with --sim)
    )
    physics_rate: float = PHYSICS_RATE  # [Hz] MuJoCo step rate with --sim
    robot: str = DEFAULT_ROBOT  # the arm of --sim: bundled name or MJCF path
    flange_site: str | None = None  # its flange site (a user MJCF)
    task: str | None = None  # a task file (absolute path): planned in 3-D instead of the line


def sweep_columns(n_pendulums: int, options: SweepOptions) -> list[str]:
    """The CSV header: inputs, plan outputs (per-mode residual/peak), then sim_*, fe_*, error."""
    columns = [*INPUT_COLUMNS, *PLAN_COLUMNS]
    if options.task is not None:
        columns.append("max_deviation_mm")
    columns += [f"residual_rad_{i + 1}" for i in range(n_pendulums)]
    columns += [f"peak_rad_{i + 1}" for i in range(n_pendulums)]
    if options.sim:
        columns += [f"sim_{c}" for c in SIM_COLUMNS]
    if options.fe:
        columns += [f"fe_{c}" for c in FE_COLUMNS]
    return [*columns, "error"]


def _canonical(model_record: dict[str, Any]) -> str:
    return json.dumps(model_record, sort_keys=True, separators=(",", ":"))


def model_hash(model_record: dict[str, Any]) -> str:
    """A short content hash of the model's JSON record: which model a sweep file's rows belong to."""
    return hashlib.sha256(_canonical(model_record).encode()).hexdigest()[:16]


@functools.lru_cache(maxsize=2)
def _model(text: str) -> PendulumModel:
    """The model of a canonical record text (the points of a sweep share it)."""
    return model_from_dict(json.loads(text))


@functools.lru_cache(maxsize=64)
def _design(text: str, method: str, tray_mass: float, pivot_height: float, modes: int) -> Design:
    """The method's design for the model of ``text`` and this tray (shared by its durations)."""
    return design(_model(text), method, tray_mass, pivot_height, modes)


def open_sweep_store(
    path: str | os.PathLike[str], model_record: dict[str, Any], options: SweepOptions
) -> SweepStore:
    """The sweep's CSV for this model and these options (new, or resumed if it matches them)."""
    columns = sweep_columns(len(model_record["pendulums"]), options)
    fixed = {"model": model_hash(model_record), "control_modes": options.control_modes}
    if options.sim:
        fixed["robot"] = options.robot
    if options.task is not None:  # the task's name and content: a resume never mixes two tasks
        text = task_content(Path(options.task))
        fixed["task"] = f"{Path(options.task).stem}-{hashlib.sha256(text).hexdigest()[:12]}"
    return SweepStore(path, columns, fixed)


def _per_mode(prefix: str, values: list[float] | None) -> dict[str, float]:
    return {f"{prefix}_{i + 1}": v for i, v in enumerate(values or [])}


def evaluate_point(
    model_record: dict[str, Any], point: SweepPoint, options: SweepOptions
) -> dict[str, Any]:
    """The flat CSV row of one point: its inputs, its outputs, or its error."""
    row: dict[str, Any] = point.cells()
    try:
        text = _canonical(model_record)
        model = _model(text)
        robot = load_robot(options.robot, options.flange_site) if options.sim else None
        plan = _planned(text, point, options, robot)
        summary = plan.to_record()
        row.update({c: summary.get(c) for c in PLAN_COLUMNS if c != "tray_length_mm"})
        if options.task is not None:
            row["max_deviation_mm"] = summary["max_deviation_mm"]
        row["tray_length_mm"] = None if plan.tray_length is None else plan.tray_length * 1e3
        row.update(_per_mode("residual_rad", summary["residual_rad"]))
        row.update(_per_mode("peak_rad", summary["peak_rad"]))
        if options.sim:
            row["sim_feasible"] = False  # stays so when the episode refuses the plan (see error)
            row.update(_simulated(text, plan, point, options, robot))
        if options.fe:
            row.update(_fe_checked(model, plan))
    except SloshtrayError as exc:  # includes InputError: the point's own reason, the sweep goes on
        row["error"] = str(exc)
    return row


def _planned(
    text: str, point: SweepPoint, options: SweepOptions, robot: RobotDescription | None
) -> Plan | SpatialPlan:
    """The point's plan (the model of record ``text``): the straight line of its distance (along
    ``robot``'s task line with --sim), or the task of ``options.task``."""
    model = _model(text)
    shape = {
        "method": point.method,
        "duration": point.duration,
        "tray_mass": point.tray_mass,
        "pivot_height": point.pivot_height,
        "control_modes": options.control_modes,
        "sample_rate": options.sample_rate,
    }
    if options.task is not None:
        return plan_task(model, load_task(options.task), **shape)
    # Along the robot's default task line, as `sloshtray episode --robot` plans it.
    direction = (1.0, 0.0) if robot is None else robot.task_direction[:2]
    plan_design = _design(
        text, point.method, point.tray_mass, point.pivot_height, options.control_modes
    )
    return plan_maneuver(
        model, distance=point.distance, direction=direction, plan_design=plan_design, **shape
    )


@functools.lru_cache(maxsize=4)
def _container(spec: str) -> Container:
    return load_container(spec)


@functools.lru_cache(maxsize=2)
def _fe_model(spec: str) -> Any:
    container = _container(spec)
    return build_fe_model(container, default_model_kind(container))


_TRAYLESS: OrderedDict[tuple[Any, ...], dict[str, Any]] = OrderedDict()
"""The sim_* cells of the last episodes of methods without a tray, by model, method, duration,
distance and options."""
_TRAYLESS_SIZE = 256


def _simulated(
    text: str,
    plan: Plan | SpatialPlan,
    point: SweepPoint,
    options: SweepOptions,
    robot: RobotDescription | None,
) -> dict[str, Any]:
    """The MuJoCo episode of the point's plan on the default task line, or of its task (`sloshtray
    episode`); the cells of an earlier one where the plan is the same (a line without a tray)."""
    episode = functools.partial(_episode_cells, text, plan, options, robot)
    if not (isinstance(plan, Plan) and plan.design.flat is None):
        return episode()
    key = (text, point.method, point.duration, point.distance, options)  # no tray: mass unused
    reused = key in _TRAYLESS
    cells = kept(_TRAYLESS, key, episode, _TRAYLESS_SIZE)
    # the figures of that episode; no real-time factor for a point that ran none
    return {**cells, "sim_real_time_factor": None} if reused else dict(cells)


def _episode_cells(
    text: str, plan: Plan | SpatialPlan, options: SweepOptions, robot: RobotDescription | None
) -> dict[str, Any]:
    """The sim_* cells of the plan's episode."""
    model = _model(text)
    result = run_episode(
        model,
        plan,
        _container(container_source(model.container, _NEEDS_CONTAINER)).rim_profile(),
        options=EpisodeOptions(
            physics_rate=options.physics_rate,
            pose_rate=0.0,
            simulated_hold=None if isinstance(plan, SpatialPlan) else SIMULATED_HOLD,
            checks=False,
        ),
        robot=robot,
    )
    record = {**result.record, "feasible": True}  # run_episode raises on a plan beyond the limits
    return {f"sim_{c}": record.get(c) for c in SIM_COLUMNS}


def _fe_checked(model: PendulumModel, plan: Plan) -> dict[str, Any]:
    """The FE time integration of the point's plan against the pendulum model (`sloshtray validate`)."""
    metrics = validate_plan(
        model, _fe_model(container_source(model.container, _NEEDS_CONTAINER)), plan
    ).metrics.to_record()
    return {f"fe_{c}": metrics.get(c) for c in FE_COLUMNS}
