"""The sampled linear model (control/task/sampled_motion.py) against the planner's linear check of the L path.

References: the plan's exact pose jets (the tilt frame's body angular acceleration vee(R_tᵀ R̈_t) and
f' = R_tᵀ(a_O + g e_z), no differences) through the same solver; the order of the two checks' gap in
the move's amplitude (distances halved: a third-order term falls 8x, the first-order mode 3 2x or less,
a discretisation error not at all). The nonlinear reference (point-mass pendulums in the exact pose,
MuJoCo's 0.0225 mm) is in tests/benchmarks/bench_tilt_order.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from sloshtray.control.slosh_measures import first_mode_period, peak_and_residual
from sloshtray.control.task import sampled_motion
from sloshtray.control.task.spatial_plan import amplitude, plan_task
from sloshtray.control.task.task import task_from_mapping
from sloshtray.control.task.varying_gravity import specific_force
from sloshtray.identification.model_source import load_model

START = np.array([-0.15, 0.20, 0.25])  # assets/tasks/l-path.toml
VIA, GOAL = np.array([0.075, 0.20, 0.25]), np.array([0.075, 0.425, 0.25])


@pytest.fixture(scope="module")
def model():
    return load_model("martini")


def _l_path(model, scale):
    """The tray's plan of the L path with its distances scaled about the start (same 2.0 s)."""
    via, goal = START + scale * (VIA - START), START + scale * (GOAL - START)
    spec = {"start": START.tolist(), "via": [via.tolist()], "goal": goal.tolist()}
    return plan_task(model, task_from_mapping({**spec, "duration": 2.0, "tolerance": 0.02 * scale}))


def _body_spin(rotation):
    """Ω̇ (T, 3) = vee(R_tᵀ R̈_t) of the tilt frames' jet (≥ 3, T, 3, 3), in them."""
    s = np.einsum("tji,tjk->tik", rotation[0], rotation[2])
    return 0.5 * np.column_stack(
        [s[:, 2, 1] - s[:, 1, 2], s[:, 0, 2] - s[:, 2, 0], s[:, 1, 0] - s[:, 0, 1]]
    )


def _residual(model, tr, angles, rates):
    swing = amplitude(model, angles, rates)
    return peak_and_residual(tr.t, swing, tr.duration, first_mode_period(model))[1]


def test_the_gap_to_the_plans_check_is_the_tilt_frames_cubic_term_not_the_sampling(model):
    mode_1, mode_3 = {}, {}
    for scale in (1.0, 0.5):
        plan = _l_path(model, scale)
        tr = plan.trajectory
        rotation = tr.tilt_rotation
        spin = _body_spin(rotation)
        # the sampled tilt frames turn as the exact ones (np.gradient twice, ends included)
        numeric = sampled_motion.tilt_angular_acceleration(tr.t, rotation[0])
        assert np.abs(numeric - spin).max() < 1e-3 * np.abs(spin).max()
        sampled = _residual(
            model, tr, *sampled_motion.sampled_response(model, tr.t, tr.origin[0], rotation[0])[:2]
        )
        force, _ = specific_force(tr.origin, rotation, model.g)
        body = np.column_stack([spin[:, 1], -spin[:, 0]])
        exact = _residual(model, tr, *sampled_motion.tilt_frame_response(model, tr.t, force, body))
        design = _residual(
            model, tr, *sampled_motion.tilt_frame_response(model, tr.t, force, tr.tilt[2])
        )
        planned = np.asarray(plan.summary["residual_rad"])
        # the differencing is not the gap: exact jets, same residual (modes 1 and 3; mode 2, 1e-5 rad,
        # is within the first-order hold's error); the design's φ̈ instead of Ω̇: the plan's
        assert sampled[[0, 2]] == pytest.approx(exact[[0, 2]], rel=0.03)
        assert design[0] < 1e-8 and planned[0] < 1e-10
        assert design[2] == pytest.approx(planned[2], rel=0.01)
        mode_1[scale], mode_3[scale] = sampled[0], sampled[2]
    assert mode_1[1.0] > 1e-5  # 1.2e-4 rad: Ω̇ − φ̈ = O(|φ|² φ̈) where the L bends
    assert 6.5 < mode_1[1.0] / mode_1[0.5] < 9.0  # third order (7.0 measured)
    assert mode_3[1.0] / mode_3[0.5] < 2.1  # first order (1.46: the time-varying g adds a little)
