"""The tray design for a time-varying axial specific force (control/task/varying_gravity.py).

References: the linear check with the vertical term (the planner's pose, recomputed f' = Rᵀ(a + g e_z));
and, independently, the time-varying tray system M q̈ + σ(t) K q = −M e_0 ẍ_P integrated by an ODE
solver under the plan's own pivot acceleration and σ(t) = f_z'/g: its modes end at rest, mode 1 stays
at rest throughout, and its pitch is the plan's.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from sloshtray.control.task.spatial_plan import plan_task
from sloshtray.control.task.task import load_task, task_from_mapping
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model

RATE = 300.0  # [Hz]


@pytest.fixture(scope="module")
def model():
    return cylinder_model(0.04, 0.05, 3)


@pytest.fixture(scope="module")
def l_path(model):
    return plan_task(model, load_task("l-path"), sample_rate=RATE)


def test_the_l_path_rests_the_designed_modes_where_the_constant_g_design_does_not(model, l_path):
    """Modes 1 and 2 (those the tray design knows, N' = 2 of 3) at rest to solver precision in the
    linear check with the vertical term; the constant-g design leaves mode 2 swinging."""
    constant_g = plan_task(model, load_task("l-path"), sample_rate=RATE, varying_g=False)
    assert max(l_path.summary["residual_rad"][:2]) < 1e-9
    assert constant_g.summary["residual_rad"][1] > 1e-4
    assert l_path.summary["goal_miss_mm"] < 1e-6
    assert l_path.summary["max_deviation_mm"] <= l_path.summary["tolerance_mm"]


def test_the_time_varying_tray_system_under_the_plan_ends_at_rest(model, l_path):
    """ODE solver on θ̈ = −σ(t) M_θθ⁻¹K_θθ θ − M_θθ⁻¹M_θx ẍ_P (one axis), driven by the plan."""
    tr, system = l_path.trajectory, l_path.design.system
    M, K = system.mass, system.stiffness
    stiffness = np.linalg.solve(M[1:, 1:], K[1:, 1:])
    coupling = np.linalg.solve(M[1:, 1:], M[1:, 0])
    eigenvalues, vectors = np.linalg.eig(stiffness)
    modal = np.linalg.inv(vectors)
    mode_1 = int(np.argmin(np.abs(np.sqrt(eigenvalues) - model.natural_frequencies[0])))
    end = round(tr.duration * RATE)
    t = tr.t[: end + 1]
    accel = CubicHermiteSpline(t, tr.pivot[2, : end + 1, 0], tr.pivot[3, : end + 1, 0])
    sigma = CubicSpline(t, tr.specific_force[: end + 1, 2] / model.g)
    size = stiffness.shape[0]

    def rhs(time, y):
        return np.concatenate(
            [y[size:], -sigma(time) * stiffness @ y[:size] - coupling * accel(time)]
        )

    result = solve_ivp(rhs, (0, t[-1]), np.zeros(2 * size), t_eval=t, rtol=1e-10, atol=1e-13)
    theta = result.y[:size]
    eta = np.abs(modal @ theta).max(axis=1)
    assert eta[mode_1] < 1e-6 * eta.max()  # mode 1 stays uncontrollable under σ(t)
    assert np.abs(result.y[:, -1]).max() < 1e-6 * np.abs(theta).max()  # every mode at rest
    assert np.abs(theta[0] - tr.tilt[0, : end + 1, 0]).max() < 1e-6 * np.abs(theta[0]).max()


def test_a_lift_and_sway_task_rests_the_designed_modes(model):
    """0.2 m sideways and 0.15 m up in 1.2 s: z̈ up to 1.5 m/s² (ε = 0.15)."""
    task = task_from_mapping({"start": [0.0, 0.3, 0.15], "goal": [0.2, 0.3, 0.3], "duration": 1.2})
    plan = plan_task(model, task, sample_rate=RATE).summary
    constant_g = plan_task(model, task, sample_rate=RATE, varying_g=False).summary
    assert plan["max_vertical_acceleration"] > 1.4
    assert max(plan["residual_rad"][:2]) < 1e-8 < 1e-3 < max(constant_g["residual_rad"][:2])


def test_an_axial_force_that_swings_by_more_than_90_percent_of_g_is_refused(model):
    """0.2 m up in 0.4 s: f_z' would swing by 193 % of g, beyond the linear design (near free fall)."""
    task = task_from_mapping(
        {"start": [0.0, 0.3, 0.15], "goal": [0.02, 0.3, 0.35], "duration": 0.4}
    )
    with pytest.raises(InputError, match="axial specific force would change by 193% of g"):
        plan_task(model, task, sample_rate=RATE)
