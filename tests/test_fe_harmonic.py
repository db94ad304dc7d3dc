"""Harmonic sway/pitch responses (eq. 13): exactness, limits, reciprocity, analytic cylinder, 3-D vs axisymmetric."""

import numpy as np
import pytest
from scipy.sparse.linalg import spsolve

from sloshtray.errors import InputError
from sloshtray.identification import analytic
from sloshtray.identification.fe import surface_route
from sloshtray.identification.fe.harmonic_response import harmonic_response
from sloshtray.identification.fe.model import build_fe_model
from sloshtray.identification.fe.sloshing_modes import model_modes
from sloshtray.identification.fe.sparse_modes import SparseModalBasis
from sloshtray.identification.geometry.container import load_container

R, H = 0.040, 0.050
OFF_PEAK_HZ = np.array([1.0, 2.5, 4.5, 6.5, 8.0])  # between the cylinder's m = 1 modes


@pytest.fixture(scope="module")
def cylinder_fe():
    return build_fe_model(load_container("cylinder"), mesh_size=0.001)


@pytest.fixture(scope="module")
def martini():
    return load_container("martini")


@pytest.mark.parametrize(("kind", "mesh_size"), [("axisymmetric", 0.004), ("3d", 0.012)])
def test_condensed_response_equals_a_direct_sparse_solve(kind, mesh_size):
    fe = build_fe_model(load_container("cylinder"), kind, mesh_size=mesh_size)
    omega = 2 * np.pi * np.array([0.3, 3.3, 7.4])
    pivot = -H
    result = harmonic_response(fe, omega, pivot)
    E = fe.elevation_operator(result.points)
    for k, w in enumerate(omega):
        A = (fe.K - w**2 / fe.g * fe.M_s).tocsc()
        sway = spsolve(A, fe.density * w**2 * fe.force_x)
        pitch = spsolve(A, fe.density * w**2 * fe.torque_y(pivot))
        direct = {
            "H_xx": fe.force_x @ sway,
            "H_xphi": fe.torque_y(pivot) @ sway,
            "H_phix": fe.force_x @ pitch,
            "H_phiphi": fe.torque_y(pivot) @ pitch,
        }
        for name, value in direct.items():
            assert getattr(result, name)[k] == pytest.approx(value, rel=1e-10), name
        eta = E @ sway / (fe.density * fe.g)
        assert np.allclose(result.eta_sway[k], eta, rtol=1e-10, atol=1e-12 * np.abs(eta).max())


def test_sparse_route_equals_the_condensation(monkeypatch):
    """The large-surface route (sparse modes plus their remainder series), forced on a small 3-D mesh:
    the same transfer functions and elevations as the exact condensation, to round-off."""
    omega = 2 * np.pi * np.linspace(0.1, 5.0, 25)  # up to past the second m = 1 mode
    complete = harmonic_response(build_fe_model(load_container("cylinder"), "3d", 0.012), omega, -H)
    monkeypatch.setattr(surface_route, "DENSE_SURFACE_LIMIT", 0)
    fe = build_fe_model(load_container("cylinder"), "3d", 0.012)
    sparse = harmonic_response(fe, omega, -H)
    assert isinstance(fe.modal_basis(0), SparseModalBasis)
    for name in ("H_xx", "H_xphi", "H_phix", "H_phiphi", "eta_sway", "eta_pitch"):
        a, b = getattr(sparse, name), getattr(complete, name)
        assert np.max(np.abs(a - b)) < 1e-10 * np.max(np.abs(b)), name


def test_low_frequency_limits_and_reciprocity(cylinder_fe):
    fe, pivot = cylinder_fe, 0.234
    omega = np.array([1e-3, 1.0, 20.0, 40.0, 0.0])
    result = harmonic_response(fe, omega, pivot)
    m_liq = fe.liquid_mass
    assert m_liq == pytest.approx(998.2 * np.pi * R**2 * H, rel=1e-12)
    assert result.H_xx[0] / omega[0] ** 2 == pytest.approx(m_liq, rel=1e-9)
    # Potential flow: M_y/ω² → −m(L_P + h/2) + ρ∫_Γf x² dA (= Σ m_i l_i of the pendulum model)
    static_torque = -m_liq * (pivot + H / 2) + fe.density * np.pi * R**4 / 4
    assert result.H_xphi[0] / omega[0] ** 2 == pytest.approx(static_torque, rel=1e-8)
    assert np.allclose(result.H_xphi, result.H_phix, rtol=1e-8, atol=0)
    # Dynamic pressure only: no static part at ω = 0 (eq. 11b).
    assert result.H_xx[-1] == result.H_phiphi[-1] == 0.0


def test_cylinder_transfer_functions_match_the_analytic_pendulum_series(cylinder_fe):
    omega = 2 * np.pi * OFF_PEAK_HZ
    result = harmonic_response(cylinder_fe, omega, pivot_height=-H)
    exact = analytic.cylinder_model(R, H, 60)
    H_xx, H_xphi, H_phiphi = exact.transfer_functions(omega, -H)
    assert np.allclose(result.H_xx, H_xx, rtol=1e-5, atol=0)
    assert np.allclose(result.H_xphi, H_xphi, rtol=1e-5, atol=0)
    # The analytic model leaves its frozen inertia I0 open (0): the rest is one constant I0 ω².
    inertia = (result.H_phiphi - H_phiphi) / omega**2
    assert np.allclose(inertia, inertia[0], rtol=1e-3)
    # Wall elevation per unit sway: pendulum response φ_i = −ω²/(g − l_i ω²) through the output map.
    angles = -(omega[:, None] ** 2) / (exact.g - exact.lengths * omega[:, None] ** 2)
    eta = exact.elevation.evaluate(angles, -(omega**2), exact.g)
    assert np.allclose(result.eta_sway, eta, rtol=1e-3, atol=0)
    assert np.allclose(result.points, [[R, 0.0], [-R, 0.0]])
    # Pitch about B: φ_i = (L̄_i ω² − g)/(g − l_i ω²) (eq. 8c), the origin accelerates by ω² L_P φ̂;
    # the output map gives the elevation relative to the tilted container, the FE's η + x φ̂.
    bar = -H + exact.hinge_depths + exact.lengths
    angles = (bar * omega[:, None] ** 2 - exact.g) / (exact.g - exact.lengths * omega[:, None] ** 2)
    eta = exact.elevation.evaluate(angles, -H * omega**2 - exact.g, exact.g)
    assert np.allclose(result.eta_pitch + result.points[:, 0], eta, rtol=2e-3, atol=0)


def test_axisymmetric_and_3d_agree_on_the_martini_glass(martini):
    axisymmetric = build_fe_model(martini)
    volume = build_fe_model(martini, "3d", mesh_size=0.005)  # graded: 5 mm on the surface
    f_axi = [m.frequency_hz for m in model_modes(axisymmetric, 3)]
    f_3d = [m.frequency_hz for m in model_modes(volume, 30) if m.excitable][:3]
    assert np.allclose(f_3d, f_axi, rtol=5e-3, atol=0)
    omega = 2 * np.pi * np.array([1.0, 3.5, 5.5, 6.6])  # away from the peaks (2.35, 4.72, 6.09 Hz)
    a = harmonic_response(axisymmetric, omega, pivot_height=-martini.fill_height)
    b = harmonic_response(volume, omega, pivot_height=-martini.fill_height)
    for name in ("H_xx", "H_xphi", "H_phix", "H_phiphi"):
        assert np.allclose(getattr(b, name), getattr(a, name), rtol=5e-3, atol=0), name


def test_bad_frequencies_are_rejected(cylinder_fe):
    with pytest.raises(InputError, match="omega"):
        harmonic_response(cylinder_fe, [-1.0, 2.0], pivot_height=0.0)
    with pytest.raises(InputError, match="outside the free surface"):
        harmonic_response(cylinder_fe, [1.0], pivot_height=0.0, points=[[0.1, 0.0]])
