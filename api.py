"""The public Python API behind ``import sloshtray as st``: the command line's steps as functions.

Each function takes what the matching command takes, with the same defaults (:mod:`sloshtray.defaults`),
and returns a result object (frozen dataclasses of numpy arrays and floats) whose ``to_record()`` is
the JSON the command writes. A MODEL is a :class:`PendulumModel`, a pendulum-model JSON path or a
container (preset name or TOML path; identified with the defaults and cached), as on the command line.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy.typing as npt

from sloshtray import defaults
from sloshtray.errors import InputError
from sloshtray.threads import single_blas_thread

if TYPE_CHECKING:
    from sloshtray.control.planner import Plan
    from sloshtray.control.validation.fe_check import Validation
    from sloshtray.identification.fe.sloshing_modes import SloshingMode
    from sloshtray.identification.geometry.container import Container
    from sloshtray.identification.pendulum_model import PendulumModel
    from sloshtray.sim.episode.run import EpisodeOptions, EpisodeResult
    from sloshtray.sim.replay.result import ReplayResult
    from sloshtray.sim.robot.workspace import TaskPlacement
    from sloshtray.sim.sweep.result import SweepResult

ModelLike = "PendulumModel | str | os.PathLike[str]"


def _model_and_container(
    model: PendulumModel | str | os.PathLike[str], needed_for: str
) -> tuple[PendulumModel, Container]:
    """The pendulum model and the container it was identified from (with the staleness warning)."""
    from sloshtray.identification.model_source import container_of, load_model

    if isinstance(model, str | os.PathLike):
        spec = os.fspath(model)
        resolved = load_model(spec)
        return resolved, container_of(resolved, spec, needed_for)
    from sloshtray.identification.model_source import container_source

    source = container_source(model.container, needed_for)
    return model, container_of(model, source, needed_for)


def _model(model: PendulumModel | str | os.PathLike[str]) -> PendulumModel:
    from sloshtray.identification.model_source import load_model

    return load_model(os.fspath(model)) if isinstance(model, str | os.PathLike) else model


@single_blas_thread
def load_model(spec: str | os.PathLike[str], n_pendulums: int = 3) -> PendulumModel:
    """The pendulum model of a model JSON, or of a container identified with the defaults (cached)."""
    from sloshtray.identification.model_source import load_model as load

    return load(os.fspath(spec), n_pendulums)


@single_blas_thread
def modes(
    container: str | os.PathLike[str] | Container,
    count: int = 30,
    *,
    model: str | None = None,
    mesh_size: float | None = None,
) -> list[SloshingMode]:
    """The ``count`` lowest sloshing modes of a container's liquid (``sloshtray modes``).

    ``model`` "axisymmetric" or "3d", default the container's own (axisymmetric where it can be).
    """
    from sloshtray.identification.fe.model_kind import default_model_kind
    from sloshtray.identification.fe.sloshing_modes import compute_modes
    from sloshtray.identification.geometry.container import Container, load_container

    if not isinstance(container, Container):
        container = load_container(os.fspath(container))
    kind = model or default_model_kind(container)
    return compute_modes(container, count=count, model=kind, mesh_size=mesh_size)


@single_blas_thread
def plan(
    model: PendulumModel | str | os.PathLike[str],
    *,
    method: str = defaults.METHOD,
    distance: float = defaults.DISTANCE,
    duration: float = defaults.DURATION,
    tray_mass: float = defaults.TRAY_MASS,
    pivot_height: float = defaults.PIVOT_HEIGHT,
    control_modes: int = defaults.CONTROL_MODES,
    sample_rate: float = defaults.SAMPLE_RATE,
    direction: npt.ArrayLike = (1.0, 0.0),
    hold: float | None = None,
) -> Plan:
    """Plan a rest-to-rest move (``sloshtray plan``); ``plan.summary`` holds the linear check.

    The paper's task by default: 0.45 m in 1.6 s on the virtual tray (m_T 0.3 kg, L_P 0.234 m,
    N' = 2), sampled at the episode's 500 Hz; ``hold`` [s] after the move, default three first-mode
    periods. Methods: tray, tray-untuned, upright, zv, zvd, waiter.
    """
    from sloshtray.control.planner import plan_maneuver

    return plan_maneuver(
        _model(model),
        method=method,
        distance=distance,
        duration=duration,
        tray_mass=tray_mass,
        pivot_height=pivot_height,
        control_modes=control_modes,
        sample_rate=sample_rate,
        direction=direction,
        hold=hold,
    )


@single_blas_thread
def run_episode(
    model: PendulumModel | str | os.PathLike[str],
    plan: Plan | None = None,
    *,
    placement: TaskPlacement | None = None,
    options: EpisodeOptions | None = None,
    container: Container | None = None,
) -> EpisodeResult:
    """Run a plan on the simulated UR3e in MuJoCo and measure it (``sloshtray episode``).

    ``plan`` defaults to :func:`plan` with its defaults; the glass is the model's own container
    unless ``container`` is given; ``placement`` the task line (default: the plan's direction and
    distance from the default start). ``result.metrics`` are the printed figures.
    """
    from sloshtray.identification.model_source import require_axisymmetric
    from sloshtray.sim.episode.run import run_episode as run

    resolved, glass = _model_and_container(model, "the episode needs for the glass")
    glass = container or glass
    require_axisymmetric(glass, "The episode needs")
    plan = plan if plan is not None else globals()["plan"](resolved)
    return run(resolved, plan, glass.rim_profile(), placement=placement, options=options)


@single_blas_thread
def validate(
    model: PendulumModel | str | os.PathLike[str],
    plan: Plan | None = None,
    *,
    fe: str | None = None,
    mesh_size: float | None = None,
) -> Validation:
    """Drive the FE model and the pendulum model with the plan's motion (``sloshtray validate``).

    ``plan`` defaults to the default plan sampled at 1000 Hz (the FE check's rate); ``fe``
    "axisymmetric" or "3d", default the container's own.
    """
    from sloshtray.control.validation.fe_check import validate_plan
    from sloshtray.identification.fe.model import build_fe_model
    from sloshtray.identification.fe.model_kind import default_model_kind

    resolved, container = _model_and_container(model, "validate needs to build the FE model")
    if plan is None:
        plan = globals()["plan"](resolved, sample_rate=defaults.VALIDATE_SAMPLE_RATE)
    fe_model = build_fe_model(container, fe or default_model_kind(container), mesh_size=mesh_size)
    return validate_plan(resolved, fe_model, plan)


@single_blas_thread
def sweep(
    model: PendulumModel | str | os.PathLike[str],
    tray_masses: Sequence[float],
    durations: Sequence[float],
    *,
    distances: Sequence[float] = (defaults.DISTANCE,),
    pivot_heights: Sequence[float] = (defaults.PIVOT_HEIGHT,),
    methods: Sequence[str] = (defaults.METHOD,),
    out: str | os.PathLike[str] = "sweep.csv",
    sim: bool = False,
    fe: bool = False,
    control_modes: int = defaults.CONTROL_MODES,
    workers: int = 1,
) -> SweepResult:
    """Plan (and with ``sim``/``fe`` simulate, FE-check) every point of the grid (``sloshtray sweep``).

    Rows are appended to the CSV ``out`` as they finish and a re-run resumes it; returns the file's
    rows (``result.column(name)`` as floats, ``.to_record()`` the rows, ``.plot(path)`` heat maps).
    """
    from sloshtray.files import check_outputs
    from sloshtray.identification.model_json import model_to_dict
    from sloshtray.sim.sweep.grid import sweep_points
    from sloshtray.sim.sweep.point import SweepOptions, open_sweep_store
    from sloshtray.sim.sweep.result import SweepResult
    from sloshtray.sim.sweep.runner import run_sweep

    check_outputs({"out": out})
    if workers < 1:
        raise InputError(f"The number of workers must be at least 1, not {workers}.")
    points = sweep_points(
        [float(v) for v in tray_masses],
        [float(v) for v in durations],
        [float(v) for v in distances],
        [float(v) for v in pivot_heights],
        list(methods),
    )
    options = SweepOptions(sim=sim, fe=fe, control_modes=control_modes)
    record = model_to_dict(_model(model))
    store = open_sweep_store(out, record, options)
    with store:
        run_sweep(record, points, store, options, workers=workers, progress=False)
    return SweepResult.read(out)


@single_blas_thread
def replay(
    trajectory: str | os.PathLike[str],
    height: str | os.PathLike[str] | None = None,
    *,
    model: PendulumModel | str | os.PathLike[str] = "cylinder49",
    pendulums: int = 3,
    damping: str | Sequence[float] = "stokes",
    tracked_point_height: float = 0.0,
) -> ReplayResult:
    """Predict a measured trace from its commanded motion (``sloshtray replay TRAJECTORY_CSV``).

    ``height`` the measured height CSV (then the comparison holds the measured figures);
    ``model`` a container (identified when the FE identification is available, else the analytic
    cylinder model, as the command's ``--model auto``), a model JSON or a :class:`PendulumModel`;
    ``damping`` "stokes" (the boundary-layer estimate for an upright cylinder), "fitted", "none" or
    the ratios ζ_i. ``result.comparison`` holds the figures, ``result.prediction`` the predicted
    height, ``result.to_record()`` the JSON of ``--json``, ``result.plot(path)`` the figure.
    """
    from sloshtray.sim.replay.measured_trace import load_trace
    from sloshtray.sim.replay.run import make_setup, replay_traces, resolve_model

    trace = load_trace(trajectory, height)
    if isinstance(model, str | os.PathLike):
        resolved, source = resolve_model(os.fspath(model), pendulums, "auto")
    else:
        resolved, source = model, "given"
    setup = make_setup(resolved, source, damping, tracked_point_height)
    return replay_traces(setup, [trace])


@single_blas_thread
def write_recording(
    path: str | os.PathLike[str],
    model: PendulumModel | str | os.PathLike[str],
    result: EpisodeResult,
    *,
    name: str = "episode",
) -> None:
    """Write an episode's rerun recording (.rrd, as ``sloshtray episode --rrd``).

    ``result`` must come from an episode run with body poses (``EpisodeOptions.pose_rate`` > 0,
    the default); ``name`` names the recording in the viewer.
    """
    from sloshtray.sim.recording.write import write_episode_recording

    resolved, container = _model_and_container(model, "the recording needs for the glass")
    write_episode_recording(path, resolved, container, result, name=name)
