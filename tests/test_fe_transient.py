"""HHT-α integrator against closed-form responses, then the FE transient against the FE's own physics.

Generic systems first (energy, spectral radius, order of accuracy, the singular-mass DAE), so the
integrator is checked independently of the FE; then the FE model under prescribed container motion.
"""

import numpy as np
import pytest
import scipy.linalg as la
from harmonic_ramp import ramped_sine, steady_amplitude

from sloshtray.control.planner import plan_maneuver
from sloshtray.control.validation.fe_check import nrmse
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.fe import surface_route
from sloshtray.identification.fe.harmonic_response import harmonic_response
from sloshtray.identification.fe.hht_integrator import (
    HHTIntegrator,
    amplification_matrix,
    spectral_radius,
    time_step,
)
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.fe.sparse_modes import SparseModalBasis
from sloshtray.identification.fe.transient import (
    highest_mode_of_interest,
    simulate_fe_transient,
)
from sloshtray.identification.geometry.container import load_container


def random_system(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A symmetric positive-definite pair (M, K) with coupled (non-diagonal) matrices."""
    rng = np.random.default_rng(seed)
    A, B = rng.normal(size=(n, n)), rng.normal(size=(n, n))
    return A @ A.T + n * np.eye(n), B @ B.T + 0.1 * np.eye(n)


def energy(M, K, x, v):
    return 0.5 * np.einsum("ti,ij,tj->t", v, M, v) + 0.5 * np.einsum("ti,ij,tj->t", x, K, x)


def test_trapezoidal_rule_conserves_energy_over_100_periods():
    M, K = random_system(6, seed=1)
    omega = np.sqrt(la.eigh(K, M, eigvals_only=True))
    dt = time_step(omega.max(), steps_per_period=20)
    steps = int(100 * 2 * np.pi / omega.min() / dt)
    rng = np.random.default_rng(2)
    integrator = HHTIntegrator(M, K, np.zeros((6, 1)), dt, alpha=0.0)
    result = integrator.run(np.zeros(steps), x0=rng.normal(size=6), v0=rng.normal(size=6))
    E = energy(M, K, result.y, result.yd)
    assert np.max(np.abs(E / E[0] - 1)) < 1e-6


def test_trapezoidal_rule_conserves_energy_with_a_singular_mass_matrix():
    """Two algebraic (massless) DOFs: the energy of the condensed system is conserved."""
    M, K = random_system(6, seed=3)
    M[4:, :] = 0.0
    M[:, 4:] = 0.0
    d = slice(0, 4)
    schur = K[d, d] - K[d, 4:] @ np.linalg.solve(K[4:, 4:], K[4:, d])
    omega = np.sqrt(la.eigh(schur, M[d, d], eigvals_only=True))
    dt = time_step(omega.max(), steps_per_period=20)
    steps = int(100 * 2 * np.pi / omega.min() / dt)
    integrator = HHTIntegrator(M, K, np.zeros((6, 1)), dt, alpha=0.0)
    x0 = np.r_[1.0, -0.5, 0.3, 0.2, 0.0, 0.0]
    result = integrator.run(np.zeros(steps), x0=x0, v0=np.r_[0.1, 0.2, 0.0, -0.3, 0.0, 0.0])
    constraint = result.y @ K[4:, :].T
    assert np.max(np.abs(constraint)) < 1e-10 * np.abs(K).max()
    E = energy(M, K, result.y, result.yd)
    assert np.max(np.abs(E / E[0] - 1)) < 1e-6


def test_spectral_radius_limits_of_the_scheme():
    """ρ = 1 for α = 0 at any ωΔt; ρ∞ = (1 + α)/(1 − α) (Hilber, Hughes & Taylor 1977)."""
    for omega_dt in (0.1, 1.0, 10.0, 1e4):
        assert spectral_radius(omega_dt, 0.0) == pytest.approx(1.0, abs=1e-12)
    for alpha in (-0.05, -0.1, -1 / 3):
        assert spectral_radius(1e6, alpha) == pytest.approx((1 + alpha) / (1 - alpha), rel=1e-3)
    assert amplification_matrix(0.0, -0.1)[0, 0] == pytest.approx(1.0)


def test_hht_damps_the_highest_mode_and_spares_the_lowest():
    """Amplitude loss per period of the lowest mode vs per step of the highest, against ρ(ωΔt)."""
    alpha = -0.1
    omega = np.array([1.0, 2000.0])
    steps_per_period = 40
    dt = time_step(omega[0], steps_per_period)  # the highest mode is far from resolved
    periods = 20
    steps = periods * steps_per_period + 1
    integrator = HHTIntegrator(np.eye(2), np.diag(omega**2), np.zeros((2, 1)), dt, alpha=alpha)
    result = integrator.run(np.zeros(steps), x0=np.ones(2))
    amplitude_low = np.sqrt(result.y[:, 0] ** 2 + (result.yd[:, 0] / omega[0]) ** 2)
    loss_per_period = 1 - (amplitude_low[-1] / amplitude_low[0]) ** (1 / periods)
    expected_low = 1 - spectral_radius(omega[0] * dt, alpha) ** steps_per_period
    assert loss_per_period == pytest.approx(expected_low, rel=0.05)
    assert loss_per_period < 1e-3
    # Highest mode: once the spurious root has died out, x_k follows the dominant complex pair λ:
    # x_{k+2} = 2 Re(λ) x_{k+1} − |λ|² x_k. Fit that recurrence; |λ| is the decay factor per step.
    high = result.y[10:40, 1]
    (_, q), *_ = np.linalg.lstsq(np.c_[high[1:-1], high[:-2]], high[2:], rcond=None)
    rate = np.sqrt(-q)
    assert rate == pytest.approx(spectral_radius(omega[1] * dt, alpha), rel=1e-3)
    assert rate == pytest.approx((1 + alpha) / (1 - alpha), rel=1e-3)


def pulse_response(omega: float, T: float, t: np.ndarray) -> np.ndarray:
    """Exact x(t) of ẍ + ω²x = sin²(πt/T) for t < T (then free vibration), from rest."""
    Om = 2 * np.pi / T

    def during(s):
        x = (1 - np.cos(omega * s)) / (2 * omega**2) - (np.cos(Om * s) - np.cos(omega * s)) / (
            2 * (omega**2 - Om**2)
        )
        xd = np.sin(omega * s) / (2 * omega) - (
            -Om * np.sin(Om * s) + omega * np.sin(omega * s)
        ) / (2 * (omega**2 - Om**2))
        return x, xd

    xT, vT = during(T)
    x_in, _ = during(t)
    x_after = xT * np.cos(omega * (t - T)) + vT / omega * np.sin(omega * (t - T))
    return np.where(t < T, x_in, x_after)


@pytest.mark.parametrize("alpha", [0.0, -0.1])
def test_second_order_convergence_on_a_pulse(alpha):
    omega, T, t_end = 2 * np.pi * 1.3, 0.5, 2.0
    errors = []
    for steps_per_period in (16, 32, 64):
        dt = t_end / round(t_end / time_step(omega, steps_per_period))
        t = dt * np.arange(round(t_end / dt) + 1)
        u = np.where(t < T, np.sin(np.pi * t / T) ** 2, 0.0)
        result = HHTIntegrator([[1.0]], [[omega**2]], [[1.0]], dt, alpha=alpha).run(u)
        errors.append(np.max(np.abs(result.y[:, 0] - pulse_response(omega, T, result.t))))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 2) < 0.15), orders


def test_bad_parameters_are_input_errors():
    with pytest.raises(InputError, match="alpha"):
        HHTIntegrator([[1.0]], [[1.0]], [[1.0]], 0.1, alpha=-0.5)
    with pytest.raises(InputError, match="time step"):
        HHTIntegrator([[1.0]], [[1.0]], [[1.0]], 0.0)


# --- The FE model under prescribed container motion -------------------------------------------------


PIVOT = 0.234
TEST_MESH_SIZE = 0.008  # [m] a coarse P2 mesh (~200-300 DOFs) keeps the tests fast


@pytest.fixture(scope="module")
def cylinder_fe():
    """The cylinder preset (R 40 mm, h 50 mm) on its default axisymmetric P2 mesh."""
    return build_fe_model(load_container("cylinder"), "axisymmetric", mesh_size=TEST_MESH_SIZE)


def test_fe_free_vibration_conserves_energy_with_alpha_zero(cylinder_fe):
    """Free sloshing from a random surface state: ½ṗᵀ(M_s/g)ṗ + ½pᵀKp over 100 first-mode periods."""
    model = cylinder_fe
    M, K = (model.M_s / model.g).toarray(), model.K.toarray()
    omega_1 = np.sqrt(model.g * model.condensation.eigenvalues[0])
    end = 100 * 2 * np.pi / omega_1
    dt = time_step(highest_mode_of_interest(model), 32)
    steps = int(end / dt) + 1
    x0 = np.zeros(model.n_dofs)
    x0[model.surface_dofs] = np.random.default_rng(5).normal(size=model.surface_dofs.size)
    loads = np.zeros((model.n_dofs, 1))
    integrator = HHTIntegrator(
        model.M_s / model.g, model.K, loads, dt, alpha=0.0, differential=model.surface_dofs
    )
    result = integrator.run(np.zeros(steps), x0=x0)
    E = energy(M, K, result.y, result.yd)
    assert np.max(np.abs(E / E[0] - 1)) < 1e-6


def exact_fe_pulse(model, duration, t):
    """Exact semi-discrete F_x(t) for ẍ_P = sin²(πt/T), t < T: static part plus the complete modal sum.

    From the free-surface condensation (H2): the condensed modes obey q̈_n + ω_n² q_n = g ρ ẍ_P U_n,
    and F_x = ρ ẍ_P s + Σ V_n q_n with U, V the modal loads of sway_load and force_x.
    """
    condensation = model.condensation
    rho, g = model.density, model.g
    U = condensation.modal_loads(model.sway_load)[:, 0]
    V = condensation.modal_loads(model.force_x)[:, 0]
    lam = condensation.eigenvalues
    static = condensation.transfer(model.force_x, model.sway_load, [0.0])[0, 0, 0] - V @ (U / lam)
    acceleration = np.where(t < duration, np.sin(np.pi * t / duration) ** 2, 0.0)
    q = np.array(
        [
            g * rho * u * pulse_response(np.sqrt(g * l), duration, t)
            for u, l in zip(U, lam, strict=True)
        ]
    )
    return rho * acceleration * static + V @ q


@pytest.mark.parametrize("alpha", [0.0, -0.05])
def test_fe_sway_impulse_converges_with_order_two(cylinder_fe, alpha):
    T, end = 0.3, 1.0
    motion_t = np.linspace(0.0, T, 3001)
    pulse = np.sin(np.pi * motion_t / T) ** 2
    zero = np.zeros_like(motion_t)
    errors = []
    for steps_per_period in (16, 32, 64):
        result = simulate_fe_transient(
            cylinder_fe,
            motion_t,
            pulse,
            zero,
            zero,
            PIVOT,
            end_time=end,
            alpha=alpha,
            steps_per_period=steps_per_period,
        )
        exact = exact_fe_pulse(cylinder_fe, T, result.t)
        errors.append(np.max(np.abs(result.force_x - exact)) / np.max(np.abs(exact)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 2e-3
    assert np.all(np.abs(orders - 2) < 0.2), (errors, orders)


def test_harmonic_sway_steady_state_reproduces_the_harmonic_analysis(cylinder_fe):
    """x_P = s(t) sin ωt, ramped up smoothly over 12 periods; F_x then oscillates with H_xx(ω) x̂."""
    model = cylinder_fe
    omega = 2 * np.pi * 4.5  # between the first two sloshing modes
    period = 2 * np.pi / omega
    t = np.linspace(0.0, 24 * period, 24 * 400 + 1)
    _, xdd = ramped_sine(t, omega, ramp=12 * period)
    zero = np.zeros_like(t)
    result = simulate_fe_transient(
        model, t, xdd, zero, zero, PIVOT, alpha=0.0, highest_mode=omega, steps_per_period=400
    )
    free = tuple(np.sqrt(model.g * model.condensation.eigenvalues[:6]))  # leftovers of the ramp
    in_phase, quadrature = steady_amplitude(
        result.t, result.force_x, omega, t[-1] - 10 * period, free=free
    )
    H_xx = harmonic_response(model, [omega], PIVOT).H_xx[0]
    assert in_phase == pytest.approx(H_xx, rel=1e-3)
    assert abs(quadrature) < 1e-3 * abs(H_xx)


def test_3d_and_axisymmetric_transients_agree(cylinder_fe):
    """The half 3-D model (tetrahedra) and the meridian model, same motion: the upright move."""
    model = cylinder_model(0.04, 0.05, 3)
    trajectory = plan_maneuver(model, method="upright").trajectory
    motion = (trajectory.t, trajectory.xdd_P, trajectory.phi, trajectory.phidd, PIVOT)
    volume = build_fe_model(load_container("cylinder"), "3d", mesh_size=0.012)
    axisymmetric = simulate_fe_transient(cylinder_fe, *motion)
    solid = simulate_fe_transient(volume, *motion)
    assert np.max(np.abs(solid.points - axisymmetric.points)) < 1e-6
    for name in ("force_x", "torque_y"):
        reference = getattr(axisymmetric, name)
        other = np.interp(axisymmetric.t, solid.t, getattr(solid, name))
        assert nrmse(reference, other) < 1e-3, name
    for k in range(2):
        other = np.interp(axisymmetric.t, solid.t, solid.elevation[:, k])
        assert nrmse(axisymmetric.elevation[:, k], other) < 2e-3


def test_condensed_and_direct_routes_are_the_same_scheme(cylinder_fe):
    """HHT-α on the sparse DAE equals HHT-α on the condensed surface modes (module docstring)."""
    trajectory = plan_maneuver(cylinder_model(0.04, 0.05, 3), method="tray").trajectory
    motion = (trajectory.t, trajectory.xdd_P, trajectory.phi, trajectory.phidd, PIVOT)
    runs = [
        simulate_fe_transient(cylinder_fe, *motion, alpha=-0.1, snapshot_times=[0.8], route=route)
        for route in ("condensed", "direct")
    ]
    for name in ("force_x", "torque_y", "elevation", "snapshots"):
        condensed, direct = (getattr(run, name) for run in runs)
        assert np.max(np.abs(condensed - direct)) < 1e-9 * np.max(np.abs(direct)), name


def test_sparse_modes_route_matches_the_complete_condensation(monkeypatch):
    """The large-surface route (sparse modes up to √2 x the third excitable, the others quasi-static),
    forced on a small 3-D mesh, against HHT-α on every surface mode: the same step, outputs within
    the truncation (measured 1.7e-6 force and torque, 3.1e-3 wall elevation: the 63 modes of 118
    leave the rest quasi-static, which they are not in the first steps from rest)."""
    trajectory = plan_maneuver(cylinder_model(0.04, 0.05, 3), method="tray").trajectory
    motion = (trajectory.t, trajectory.xdd_P, trajectory.phi, trajectory.phidd, PIVOT)
    complete = simulate_fe_transient(
        build_fe_model(load_container("cylinder"), "3d", 0.012), *motion, steps_per_period=64
    )
    monkeypatch.setattr(surface_route, "DENSE_SURFACE_LIMIT", 0)
    monkeypatch.setattr(surface_route, "SPARSE_SHARE", 1.0)
    model = build_fe_model(load_container("cylinder"), "3d", 0.012)
    sparse = simulate_fe_transient(model, *motion, steps_per_period=64)
    basis = model.modal_basis(0)
    assert isinstance(basis, SparseModalBasis)
    assert basis.eigenvalues.size < model.surface_dofs.size
    assert sparse.time_step == complete.time_step
    for name, tolerance in (("force_x", 1e-5), ("torque_y", 1e-5), ("elevation", 5e-3)):
        a, b = getattr(sparse, name), getattr(complete, name)
        assert np.max(np.abs(a - b)) < tolerance * np.max(np.abs(b)), name
