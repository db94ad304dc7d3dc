"""Replaying measured traces with the chosen model and assumptions, and again under the alternatives.

:class:`Setup` holds what every trace is replayed with; :func:`replay_traces` gives the
:class:`~.result.ReplayResult` that ``sloshtray replay`` and ``st.replay`` both return or write.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from sloshtray.errors import InputError
from sloshtray.identification.pendulum_model import PendulumModel
from sloshtray.sim.replay.drive import Replay, container_size, replay
from sloshtray.sim.replay.measured_trace import MeasuredTrace
from sloshtray.sim.replay.result import ReplayResult, TraceReplay
from sloshtray.sim.replay.stokes_damping import mikishev_dorozhkin_damping, stokes_damping
from sloshtray.sim.replay.trace_comparison import TraceComparison, compare, in_mm

ABOVE_SURFACE = 0.08  # [m] the alternative tracked point above the free surface (sensitivity)


@dataclass(frozen=True)
class Setup:
    """What every trace is replayed with: the model, its source and the assumptions."""

    model: PendulumModel
    source: str
    damping: str | tuple[float, ...]  # stokes, fitted, none, or the ratios ζ_i
    tracked_point_height: float
    stokes: np.ndarray | None  # None unless the container is an upright cylinder
    analytic: PendulumModel | None  # the closed-form model when ``model`` is an identified cylinder


def analytic_model(spec: str, n: int) -> PendulumModel:
    """The closed-form model of the upright cylinder that container ``spec`` is."""
    from sloshtray.identification.analytic import cylinder_model
    from sloshtray.identification.geometry.container import load_container

    container = load_container(spec)
    radius, depth = container.free_surface_radius, container.fill_height
    if abs(container.volume - np.pi * radius**2 * depth) > 1e-6 * container.volume:
        raise InputError(
            f"The container '{spec}' is not an upright cylinder, so it has no analytic model; "
            "use --model identified."
        )
    return cylinder_model(radius, depth, n, density=container.density, g=container.g)


def resolve_model(spec: str, n: int, source: str) -> tuple[PendulumModel, str]:
    """The model and a word on where it came from."""
    from sloshtray.identification.model_source import is_model_file, load_model

    if source == "analytic":
        return analytic_model(spec, n), "analytic"
    try:
        return load_model(spec, n), "identified"
    except InputError as exc:
        if source == "identified" or is_model_file(spec):
            raise
        print(f"sloshtray replay: note: {exc} Using the analytic cylinder model.", file=sys.stderr)
        return analytic_model(spec, n), "analytic"


def damping_ratios(setup: Setup, fitted: float | None) -> np.ndarray:
    """ζ_i for the pendulums from the ``--damping`` choice (``fitted``: mode 1 from the decay)."""
    n = setup.model.n_pendulums
    if setup.damping == "stokes":
        if setup.stokes is None:
            raise InputError(
                f"The Stokes estimate is for an upright cylinder and "
                f"'{setup.model.container.get('name')}' is not one; give --damping none or ratios."
            )
        return setup.stokes
    if setup.damping == "none":
        return np.zeros(n)
    if setup.damping == "fitted":
        zeta = np.zeros(n) if setup.stokes is None else setup.stokes.copy()
        if fitted is not None:
            zeta[0] = fitted
        return zeta
    if isinstance(setup.damping, str):
        text = setup.damping
        try:
            values = np.array([float(v) for v in text.split(",")])
        except ValueError:
            raise InputError(
                f"--damping '{text}' is not stokes, fitted, none or numbers."
            ) from None
    else:  # the ratios as numbers (the Python API)
        values = np.array(setup.damping)
        text = ",".join(f"{v:g}" for v in values)  # for the refusal only
    if values.size != n or not np.all((values >= 0) & (values < 1)) or "_" in text:
        raise InputError(f"--damping '{text}' must hold {n} ratios in [0, 1), one per pendulum.")
    return values


def run_trace(setup: Setup, trace: MeasuredTrace) -> TraceReplay:
    """Replay one trace with the chosen assumptions, compare, and redo it under the alternatives."""

    def once(
        model: PendulumModel, height: float, zeta: np.ndarray, exact_tilt: bool = True
    ) -> tuple[Replay, TraceComparison]:
        prediction = replay(model, trace, height, zeta, exact_tilt=exact_tilt)
        return prediction, compare(trace, prediction, float(model.natural_frequencies[0]))

    first_zeta = damping_ratios(setup, None)
    prediction, comparison = once(setup.model, setup.tracked_point_height, first_zeta)
    if setup.damping == "fitted":
        zeta = damping_ratios(setup, comparison.decay_damping_measured)
        prediction, comparison = once(setup.model, setup.tracked_point_height, zeta)
    else:
        zeta = first_zeta
    _, depth, _ = container_size(setup.model)
    variants = {
        "tracked point at the bottom": (setup.model, -depth, zeta, True),
        f"tracked point {ABOVE_SURFACE * 1e3:g} mm above": (setup.model, ABOVE_SURFACE, zeta, True),
    }
    variants["linearised tilt term R·φ"] = (setup.model, setup.tracked_point_height, zeta, False)
    variants["undamped"] = (setup.model, setup.tracked_point_height, 0 * zeta, True)
    if comparison.decay_damping_measured is not None and setup.damping != "fitted":
        fitted = zeta.copy()
        fitted[0] = comparison.decay_damping_measured
        variants["fitted damping"] = (setup.model, setup.tracked_point_height, fitted, True)
    if setup.analytic is not None:
        variants["analytic model"] = (setup.analytic, setup.tracked_point_height, zeta, True)
    sensitivity = {}
    for label, (model, height, z, exact) in variants.items():
        _, alternative = once(model, height, z, exact)
        sensitivity[label] = in_mm(
            {
                key: getattr(alternative, key)
                for key in ("peak_predicted", "nrmse_motion", "nrmse_decay", "shift")
            }
        )
    return TraceReplay(trace, prediction, comparison, sensitivity)


def model_record(setup: Setup) -> dict[str, Any]:
    """What the JSON says about the model and the assumptions."""
    radius, depth, cylinder = container_size(setup.model)
    return {
        "container": setup.model.container.get("name"),
        "source": setup.source,
        "pendulums": setup.model.n_pendulums,
        "frequencies_hz": (setup.model.natural_frequencies / (2 * np.pi)).tolist(),
        "radius": radius,
        "fill_height": depth,
        "damping": setup.damping if isinstance(setup.damping, str) else list(setup.damping),
        "stokes_damping": None if setup.stokes is None else setup.stokes.tolist(),
        "mikishev_dorozhkin_damping": (
            mikishev_dorozhkin_damping(radius, depth, g=setup.model.g) if cylinder else None
        ),
        "tracked_point_height": setup.tracked_point_height,
        "assumptions": [
            "linear potential theory: the vertical acceleration is neglected (it would modulate g)",
            "the liquid does not follow a twist about the container axis (inviscid, axisymmetric)",
            "height = max over the wall of cos θ·Δη_x + sin θ·Δη_y, tilt term R tan φ exact",
            "tracked point height above the free surface as given (not in the data)",
        ],
    }


def make_setup(
    model: PendulumModel,
    source: str,
    damping: str | Sequence[float] = "stokes",
    tracked_point_height: float = 0.0,
) -> Setup:
    """The setup of a replay with ``model`` (``source``: identified, analytic, given): the Stokes
    estimate for an upright cylinder, and, for an identified one, its closed-form model to compare."""
    from sloshtray.identification.analytic import cylinder_model
    from sloshtray.lengths import check_length

    check_length("--tracked-point-height", tracked_point_height)  # 1e308 m gave NaN predictions
    radius, depth, cylinder = container_size(model)
    setup = Setup(
        model=model,
        source=source,
        damping=damping if isinstance(damping, str) else tuple(float(z) for z in damping),
        tracked_point_height=tracked_point_height,
        stokes=stokes_damping(radius, depth, model.n_pendulums, g=model.g) if cylinder else None,
        analytic=None,
    )
    damping_ratios(setup, None)  # reject a bad damping before the work
    if source == "identified" and cylinder:
        return replace(setup, analytic=cylinder_model(radius, depth, model.n_pendulums))
    return setup


def replay_traces(setup: Setup, traces: Sequence[MeasuredTrace]) -> ReplayResult:
    """Every trace replayed, compared and redone under the alternative assumptions."""
    if setup.damping == "fitted" and not all(t.has_height for t in traces):
        raise InputError("--damping fitted needs a measured height for every trace.")
    return ReplayResult(model_record(setup), tuple(run_trace(setup, t) for t in traces))
