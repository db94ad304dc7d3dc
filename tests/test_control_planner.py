"""The virtual-tray planner and its baselines on the reference cylinder of DESIGN.md (and the Martini glass).

References: the closed-form cylinder model (Abramson), DESIGN.md's reference-planner figures, the linear
check (an independent exact discretisation), and the paper's limits (Sect. 4.2: L_T → L_1 + l_1).
"""

from fractions import Fraction
from math import comb, factorial

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import CubicSpline
from scipy.special import j1, jnp_zeros

from sloshtray.control.planner import fastest_duration, plan_maneuver
from sloshtray.control.rest_to_rest import transition
from sloshtray.control.tray_system import liquid_matrices, state_space, tray_system
from sloshtray.control.tray_tuning import _signed, tune_tray_length
from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_source import load_model

R, H = 0.04, 0.05
METHODS = ("tray", "tray-untuned", "upright", "zv", "zvd", "waiter")


def impulsive_pitch_inertia(radius: float, depth: float, density: float = 998.2) -> float:
    """High-frequency pitch inertia [kg m²] of the liquid in an upright cylinder, about the surface centre.

    Potential flow with p = 0 on the free surface (ω → ∞): Ψ = x z + χ, χ = cos θ Σ a_n J1(k_n r)
    sinh(k_n z)/(k_n cosh(k_n h)), a_n the Dini coefficients of −2r (J1'(k_n R) = 0); I = ρ ∮ Ψ ∂Ψ/∂n.
    """
    xi = jnp_zeros(1, 300)
    k = xi / radius
    a = -4 * radius / ((xi**2 - 1) * j1(xi))

    def sinh_over_cosh(
        z: float,
    ) -> np.ndarray:  # sinh(k z)/cosh(k h), overflow-free for z in [−h, 0]
        return (np.exp(k * (z - depth)) - np.exp(-k * (z + depth))) / (1 + np.exp(-2 * k * depth))

    def wall(z: float) -> float:
        return z * (radius * z + np.sum(a * j1(xi) * sinh_over_cosh(z) / k))

    def bottom(r: float) -> float:
        return r * r * (-depth * r - np.sum(a * j1(k * r) * np.tanh(k * depth) / k))

    side = quad(wall, -depth, 0, limit=200)[0] * radius
    return float(density * np.pi * (side + quad(bottom, 0, radius, limit=400)[0]))


def reference_model(n: int = 3):
    """The cylinder model with I_0 matching the liquid's exact impulsive pitch inertia (~1.9e-5 kg m²)."""
    bare = cylinder_model(R, H, n)
    frozen_inertia = impulsive_pitch_inertia(R, H) - bare.frozen.m * bare.frozen.L**2
    return cylinder_model(R, H, n, frozen_inertia=frozen_inertia)


@pytest.fixture(scope="module")
def model():
    return reference_model()


@pytest.fixture(scope="module")
def plans(model):
    return {method: plan_maneuver(model, method=method) for method in METHODS}


def _residual(plan) -> np.ndarray:
    return np.asarray(plan.summary.residual_rad)


def test_frozen_inertia_choice_and_the_sensitivity_of_the_tray_length(model):
    assert 1.5e-5 < model.frozen.I < 2.5e-5
    lengths = [
        tune_tray_length(cylinder_model(R, H, 3, frozen_inertia=i), 0.234, 0.3, 2).tray_length
        for i in (0.0, 1e-4)
    ]
    # dL_T/dI_0 ≈ −11.7 m/(kg m²): the free choice of I_0 (0 or 1.9e-5) moves L_T by 0.22 mm here.
    assert -13 < (lengths[1] - lengths[0]) / 1e-4 < -10


def test_reference_cylinder_against_the_reference_planner(plans):
    tray = plans["tray"]
    assert tray.summary.tray_length_roots == (tray.tray_length,)  # a single root
    assert tray.tray_length == pytest.approx(43.4e-3, abs=0.1e-3)
    assert tray.summary.residual_elevation_mm == pytest.approx(3e-4, rel=0.3)
    assert plans["upright"].summary.residual_elevation_mm == pytest.approx(0.17, rel=0.05)
    assert plans["zv"].summary.residual_elevation_mm == pytest.approx(3e-3, rel=0.3)
    assert tray.summary.hautus_residual < 1e-12 < tray.summary.hautus_margin


def test_tray_brings_the_controller_modes_to_rest(plans):
    residual = _residual(plans["tray"])
    assert np.all(residual[:2] < 1e-9)
    assert residual[2] > 1e-5  # the left-out third mode is reported, not hidden
    for method in ("zv", "zvd"):
        assert _residual(plans[method])[0] < 1e-9


def test_only_the_coupled_mode_is_uncontrollable(plans):
    ratio = plans["tray"].summary.peak_rad[0] / plans["upright"].summary.peak_rad[0]
    assert 1e-5 < ratio < 1e-3  # small, not zero (an independent implementation: 2.3e-4)


def test_tray_beats_the_baselines_on_the_cylinder(plans):
    tray = _residual(plans["tray"]).max()
    for method in ("upright", "zv", "zvd", "waiter", "tray-untuned"):
        assert tray < _residual(plans[method]).max(), method


def test_flat_output_structure_and_rest_value(model, plans):
    tray = plans["tray"]
    flat, tuning = tray.design.flat, tray.design.tuning
    n = tuning.system.n_coordinates
    assert np.abs(flat.coefficients[n:]).max() < 1e-9  # only positions in (26)
    # Relative degree n_c = 2N' + 2: c_fᵀ A^k b = 0 for k < n_c − 1.
    A, b, c = tuning.system.A, tuning.system.b, flat.coefficients
    markov = [c @ np.linalg.matrix_power(A, k) @ b for k in range(flat.order)]
    assert np.abs(markov[:-1]).max() < 1e-9 * abs(markov[-1])
    trajectory = tray.trajectory
    q = np.column_stack([trajectory.x_P, trajectory.phi, trajectory.angles[:, :2]])
    y_f = q @ flat.position_coefficients
    distance = tray.summary.pivot_distance  # the flat output's, rescaled for the exact pose
    assert distance == pytest.approx(0.45, abs=2e-3)
    expected = distance * transition(trajectory.t, trajectory.duration, 6, 1)[0]
    assert np.abs(y_f - expected).max() < 1e-9  # the linear check's angles reproduce (26)
    rest = trajectory.t >= trajectory.duration
    assert np.abs(trajectory.x_P[rest] - distance).max() < 1e-12  # y_f = x_P at rest
    assert np.abs(trajectory.phi[rest]).max() < 1e-12


def test_flat_output_ode_gives_the_input(plans):
    tray = plans["tray"]
    flat, t = tray.design.flat, tray.trajectory.t
    y = tray.summary.pivot_distance * transition(t, tray.trajectory.duration, 6, flat.order + 1)
    by_states = flat.states(y[1:].T)[:, flat.coefficients.size // 2]  # ẍ_P from d/dt of (27)
    assert np.allclose(flat.input(y.T), by_states, atol=1e-9)


def test_signed_coupling_of_the_symmetric_pencil_equals_the_left_eigenvector_of_a(model):
    # The tuning's root function (the symmetric pencil K φ = ω² M φ) against the general eigen
    # solve of A (21): w_sᵀ b of the unit left eigenvector with its φ̇_1 entry real and positive.
    mass, stiffness = liquid_matrices(model, 0.234, 2)
    levers = 0.234 + np.concatenate([np.linspace(0.0, 0.1, 40), np.geomspace(0.1, 5.0, 20)])
    for tray_mass in (0.3, 2.0, 1e4):
        A, b, M, K = state_space(mass, stiffness, tray_mass, levers, model.g)
        eigenvalues, vectors = np.linalg.eig(np.swapaxes(A, 1, 2))
        general = []
        for values, w, forcing in zip(eigenvalues, vectors, b, strict=True):
            w = w[:, values.imag > 0] / np.linalg.norm(w[:, values.imag > 0], axis=0)
            rates_1 = w[A.shape[-1] // 2 + 2]  # the φ̇_1 entries
            target = np.argmax(np.abs(rates_1))
            general.append(
                (w[:, target] * np.conj(rates_1[target]) / abs(rates_1[target])) @ forcing
            )
        general = np.asarray(general)
        assert np.abs(general.imag).max() < 1e-12 * np.abs(general).max()  # undamped: real
        np.testing.assert_allclose(_signed(M, K), general.real, atol=1e-13 * np.abs(general).max())


def test_heavy_tray_collocates_with_the_first_pendulum(model):
    tuning = tune_tray_length(model, 0.234, 1e4, 2)
    first = model.pendulums[0]
    assert tuning.tray_length == pytest.approx(first.L + first.l, abs=1e-4)


def test_rest_to_rest_polynomial():
    inside = transition(np.linspace(0.1, 0.9, 5), 1.0, 6, 15)
    assert np.ptp(inside[13]) < 1e-6 * abs(inside[13, 0]) and np.abs(inside[14]).max() == 0
    # ... order 13 = 4N' + 5 for N' = 2: the 13th derivative is constant, the 14th zero.
    s = transition(np.array([0.0, 0.5, 1.0]), 1.0, 6, 8)
    assert s[0].tolist() == [0.0, 0.5, 1.0]
    assert np.all(s[1:7, [0, 2]] == 0) and np.all(s[7, [0, 2]] != 0)
    # Against exact rational arithmetic on the power series (29), for r = 10 (order 21) up to k = 13.
    r, taus = 10, [Fraction(1, 7), Fraction(1, 2), Fraction(5, 6), Fraction(99, 100)]
    exact = [Fraction(0)] * (r + 1) + [
        Fraction(comb(r, j) * (-1) ** j * factorial(2 * r + 1), (r + j + 1) * factorial(r) ** 2)
        for j in range(r + 1)
    ]
    values = transition(np.array([float(x) for x in taus]) * 2.0, 2.0, r, 14)
    for k in range(14):
        reference = np.array([float(sum(c * x**i for i, c in enumerate(exact))) for x in taus])
        assert np.allclose(
            values[k] * 2.0**k, reference, rtol=0, atol=1e-13 * np.abs(reference).max()
        )
        exact = [c * i for i, c in enumerate(exact)][1:]


def test_all_controller_modes_come_to_rest_for_n_prime_equal_n():
    five = cylinder_model(R, H, 5)
    residual = _residual(plan_maneuver(five, control_modes=5))
    assert residual.max() < 1e-9  # order-25 polynomial: needs the cancellation-free evaluation


def test_container_pose_is_exact_and_rests_at_the_distance(plans, model):
    trajectory = plans["tray"].trajectory
    origin, rotation = trajectory.container_origin(), trajectory.container_rotation()
    lp, phi = trajectory.pivot_height, trajectory.phi
    assert np.allclose(origin[:, 2], lp * (1 - np.cos(phi)), atol=1e-15)  # the tray's lift
    # Horizontally within a millimetre of the pendulum kinematics x_P − L_P sin φ ...
    assert np.abs(origin[:, 0] - (trajectory.x_P - lp * np.sin(phi))).max() < 1e-3
    # ... and exactly the linear design's lateral specific force in the container frame.
    force = np.einsum(
        "ti,ti->t",
        trajectory.container_origin_acceleration() + np.array([0, 0, model.g]),
        rotation[:, :, 0],
    )
    design = trajectory.xdd_P - lp * trajectory.phidd - model.g * phi
    assert np.abs(force - design).max() < 1e-12
    assert origin[-1] == pytest.approx([0.45, 0.0, 0.0], abs=1e-11)
    assert np.abs(trajectory.container_origin_velocity()[-1]).max() < 1e-11
    assert np.allclose(rotation @ np.swapaxes(rotation, 1, 2), np.eye(3), atol=1e-14)
    dt = trajectory.t[1] - trajectory.t[0]
    velocity = np.gradient(origin, dt, axis=0)
    assert np.allclose(velocity[5:-5], trajectory.container_origin_velocity()[5:-5], atol=1e-5)


def _nonlinear_first_pendulum(model, trajectory, origin_x):
    """Peak |φ_1| of the EXACT (large-angle) first pendulum hinged in the container, by solve_ivp.

    l θ̈ = ẍ_h cos θ − (z̈_h + g) sin θ, θ = φ + φ_1, hinge h = O + R(φ)(0, 0, −L_1). The hinge's
    acceleration is known on the samples; one spline of it keeps the right-hand side cheap, and the
    8th-order DOP853 reaches the tolerance in few steps.
    """
    t, g, first = trajectory.t, model.g, model.pendulums[0]
    phi, phid, phidd = trajectory.phi, trajectory.phid, trajectory.phidd
    lift = CubicSpline(t, trajectory.container_origin()[:, 2])(t, 2)
    hinge_x = np.gradient(np.gradient(origin_x, t), t) - first.L * (
        np.cos(phi) * phidd - np.sin(phi) * phid**2
    )
    hinge_z = lift + first.L * (np.sin(phi) * phidd + np.cos(phi) * phid**2)
    hinge = CubicSpline(t, np.stack([hinge_x, hinge_z + g], axis=1))

    def rhs(time, state):
        xh, zh_g = hinge(time)
        theta = state[0]
        return [state[1], (xh * np.cos(theta) - zh_g * np.sin(theta)) / first.l]

    solution = solve_ivp(
        rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-13, method="DOP853"
    )
    return np.abs(solution.y[0] - phi).max()


def test_large_pitch_compensation_keeps_mode_1_quiet_in_the_exact_pendulum(plans, model):
    # An independent nonlinear model: with the plain pendulum kinematics x_O = x_P − L_P sin φ the
    # 0.23 rad pitch drives mode 1 to ~1.5 % of the upright move; the compensated pose does not.
    trajectory = plans["tray"].trajectory
    upright = plans["upright"].summary.peak_rad[0]
    plain = trajectory.x_P - trajectory.pivot_height * np.sin(trajectory.phi)
    assert _nonlinear_first_pendulum(model, trajectory, plain) / upright > 5e-3
    assert _nonlinear_first_pendulum(model, trajectory, trajectory.x_O) / upright < 1e-3


def test_waiter_keeps_the_axis_along_the_specific_force(plans, model):
    trajectory = plans["waiter"].trajectory
    axis = trajectory.container_rotation()[:, :, 2]
    force = trajectory.container_origin_acceleration() + np.array([0, 0, model.g])
    assert np.allclose(np.cross(axis, force), 0, atol=1e-12)
    dt = trajectory.t[1] - trajectory.t[0]
    for value, rate in [
        (trajectory.phi, trajectory.phid),
        (trajectory.phid, trajectory.phidd),
        (trajectory.phidd, trajectory.phiddd),
    ]:
        assert np.allclose(np.gradient(value, dt)[5:-5], rate[5:-5], atol=1e-3 * np.abs(rate).max())


def test_any_horizontal_direction(model):
    plan = plan_maneuver(model, direction=(0.0, -2.0))
    origin = plan.trajectory.container_origin()
    assert origin[-1] == pytest.approx([0.0, -0.45, 0.0], abs=1e-12)
    assert np.allclose(plan.trajectory.container_rotation()[:, 0, 0], 1.0)  # pitch about ±x


def test_fastest_duration_meets_the_limits(model):
    duration = fastest_duration(model, 0.45, method="tray", max_pitch=0.2, tolerance=1e-3)
    assert plan_maneuver(model, duration=duration).summary.max_pitch <= 0.2
    assert plan_maneuver(model, duration=duration - 2e-3).summary.max_pitch > 0.2
    # A caller's check (the robot's joint limits in the episode) is honoured the same way.
    duration = fastest_duration(
        model, 0.45, method="zv", feasible=lambda plan: plan.summary.max_acceleration < 1.5
    )
    assert plan_maneuver(model, method="zv", duration=duration).summary.max_acceleration < 1.5
    assert duration - 2e-3 < fastest_duration(model, 0.45, method="zv", max_acceleration=1.5)


def test_untuned_tray_hangs_its_mass_at_the_liquids_centre(plans, model):
    assert plans["tray-untuned"].tray_length == pytest.approx(model.centre_of_mass_depth)
    assert plans["tray-untuned"].tray_length == pytest.approx(H / 2)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"duration": 0.0}, "duration"),
        ({"duration": -1.0}, "duration"),
        ({"control_modes": 4}, "control modes"),
        ({"method": "zv", "duration": 0.1}, "shaper"),
        ({"duration": 0.5}, "too short"),
        ({"method": "magic"}, "method"),
        ({"pivot_height": 0.05, "tray_mass": 1e-5}, "No tray length"),
        ({"sample_rate": 10.0}, "sample rate 10 Hz is too low"),
    ],
)
def test_bad_requests_give_one_clear_sentence(model, options, message):
    with pytest.raises(InputError, match=message) as error:
        plan_maneuver(model, **options)
    text = str(error.value)
    assert text.endswith(".") and text.count(". ") == 0


def test_tray_system_sign_of_the_liquid_moment(model):
    # LHS(20) + LHS(8b) = 0: with a heavy tray at the pendulum mass the system has the tray's and the
    # first pendulum's frequency sqrt(g / (L_P + L_1 + l_1)) near sqrt(g/l_1) only in the right sign.
    first = model.pendulums[0]
    system = tray_system(model, 0.234, 1e4, first.L + first.l, 2)
    omega = np.sort(np.abs(np.linalg.eigvals(system.A).imag))
    assert np.any(np.isclose(omega, np.sqrt(model.g / (0.234 + first.L + first.l)), rtol=1e-3))


def test_martini_tray_beats_the_baselines():
    martini = load_model("martini")
    tray = plan_maneuver(martini, method="tray")
    assert tray.summary.tray_length_roots == (tray.tray_length,)
    for method in ("upright", "zv", "zvd", "waiter"):
        other = plan_maneuver(martini, method=method)
        assert _residual(tray).max() < _residual(other).max(), method
        assert tray.summary.residual_elevation_mm < other.summary.residual_elevation_mm
