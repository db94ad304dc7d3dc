"""Identification of the upright cylinder (preset ``cylinder``: R = 40 mm, h = 50 mm) from its FE
model, checked against the closed forms of DESIGN.md (Abramson; Ibrahim), and the reciprocity of
both models."""

import numpy as np
import pytest

from sloshtray.identification import analytic
from sloshtray.identification.fit.elevation_fit import elevation_response
from sloshtray.identification.fit.identify import identify
from sloshtray.identification.geometry.container import load_container

R, H = 0.04, 0.05
MESH = 0.001  # fine enough for l_i to 1e-5 (P2, error ~h⁴); ~9000 DOFs, a fraction of a second


@pytest.fixture(scope="module")
def result():
    return identify("cylinder", mesh_size=MESH, use_cache=False)


@pytest.fixture(scope="module")
def liquid_mass():
    return load_container("cylinder").liquid_mass


def test_preset_is_the_reference_cylinder(liquid_mass):
    assert liquid_mass == pytest.approx(998.2 * np.pi * R**2 * H, rel=1e-12)


def test_first_two_masses_match_the_analytic_ones(result, liquid_mass):
    analytic_masses = analytic.cylinder_pendulum_masses(R, H, 3, liquid_mass)
    assert np.allclose(result.model.masses[:2], analytic_masses[:2], rtol=0.01, atol=0)


def test_lengths_match_the_bessel_frequencies(result):
    analytic_lengths = 9.81 / analytic.cylinder_frequencies(R, H, 3) ** 2
    assert np.allclose(result.model.lengths, analytic_lengths, rtol=1e-5, atol=0)


def test_mass_depths_of_the_first_two_modes_within_1_mm(result):
    depths = result.model.hinge_depths + result.model.lengths
    assert np.allclose(depths[:2], analytic.cylinder_mass_depths(R, H, 2), rtol=0, atol=1e-3)


def test_total_mass_is_rho_v_and_the_centre_of_mass_lands_on_the_liquids(result, liquid_mass):
    assert result.model.total_mass == pytest.approx(liquid_mass, rel=1e-14)
    # Sect. 5.3: not enforced by the fit, a check
    assert result.model.centre_of_mass_depth == pytest.approx(H / 2, abs=0.5e-3)


def test_fe_and_model_transfer_functions_are_reciprocal(result):
    assert result.model.identification["fe"]["reciprocity"] < 1e-10
    # the model: condense the harmonic equations (8a)-(8c) onto x_P, φ; the result is symmetric
    model, omega = result.model, result.fe.fit.omega
    for w in omega[::7]:
        D = model.stiffness_matrix(-H) - w**2 * model.mass_matrix(-H)
        reduced = D[:2, :2] - D[:2, 2:] @ np.linalg.solve(D[2:, 2:], D[2:, :2])
        assert reduced[0, 1] == pytest.approx(reduced[1, 0], rel=1e-12)
        H_xx, H_xphi, _ = model.transfer_functions([w], -H)
        # reaction of the liquid on the container = minus the generalised force of (8a)-(8b)
        assert -reduced[0, 0] == pytest.approx(H_xx[0], rel=1e-9)
        assert -reduced[0, 1] == pytest.approx(H_xphi[0], rel=1e-9)


def test_wall_elevation_output_reproduces_the_fe_within_5_percent(result):
    eta_sway, eta_pitch = elevation_response(result.model, result.fe.fit.omega, -H)
    for model_eta, fe_eta in ((eta_sway, result.fe.eta_sway), (eta_pitch, result.fe.eta_pitch)):
        error = np.abs(model_eta - fe_eta).max(axis=0) / np.abs(fe_eta).max(axis=0)
        assert error.max() < 0.05
    # first modal gain near the analytic 2R/(ξ₁² − 1), falling at x = +R as φ_1 grows
    gain = analytic.cylinder_wall_elevation_gains(R, 1)[0]
    assert result.model.elevation.C[0, 0] == pytest.approx(-gain, rel=0.02)


def test_modal_route_agrees_with_the_fit(result, liquid_mass):
    from sloshtray.identification.fe.model import build_fe_model
    from sloshtray.identification.fe.sloshing_modes import model_modes
    from sloshtray.identification.fit.modal_estimate import modal_pendulums

    fe = build_fe_model(load_container("cylinder"), mesh_size=0.002)
    masses, hinges = modal_pendulums(model_modes(fe, 3))
    analytic_masses = analytic.cylinder_pendulum_masses(R, H, 3, liquid_mass)
    assert np.allclose(masses[:3], analytic_masses, rtol=1e-3)
    assert np.allclose(hinges[:3], analytic.cylinder_hinge_depths(R, H, 3), rtol=0, atol=1e-5)
    # the SLSQP fit lands near the modal masses of the modes it represents best
    assert np.allclose(result.model.masses[:2], masses[:2], rtol=0.01)


def test_sparse_route_identifies_what_the_dense_condensation_does(monkeypatch):
    """identify --model 3d on a large free surface takes the sparse modes (``surface_route``); forced
    on a small mesh (231 surface DOFs, 165 sparse modes), its modes, FE data and fitted model are the
    dense condensation's: the modes and transfer functions to round-off (measured 4e-15, 2e-14), the
    SLSQP fit through them to its own sensitivity (masses 8e-10, hinge depths 1e-6)."""
    from sloshtray.identification.fe import surface_route

    dense = identify("cylinder", fe_model="3d", mesh_size=0.008, use_cache=False)
    monkeypatch.setattr(surface_route, "DENSE_SURFACE_LIMIT", 0)
    monkeypatch.setattr(surface_route, "SPARSE_SHARE", 1.0)
    built = []
    from sloshtray.identification.fe import model as fe_model

    build = fe_model.build_fe_model
    monkeypatch.setattr(
        fe_model, "build_fe_model", lambda *a, **k: built.append(build(*a, **k)) or built[-1]
    )
    sparse = identify("cylinder", fe_model="3d", mesh_size=0.008, use_cache=False)
    assert "condensation" not in built[0].__dict__  # the dense map was never formed
    assert np.allclose(sparse.fe.mode_frequencies_hz, dense.fe.mode_frequencies_hz, rtol=1e-12)
    assert np.array_equal(sparse.fe.excitable, dense.fe.excitable)
    assert np.allclose(sparse.grid.frequencies_hz, dense.grid.frequencies_hz, rtol=1e-12)
    for name in ("H_xx", "H_xphi", "H_phiphi"):
        for grid in ("fit", "plot"):
            a, b = getattr(getattr(sparse.fe, grid), name), getattr(getattr(dense.fe, grid), name)
            assert np.max(np.abs(a - b)) < 1e-10 * np.max(np.abs(b)), (grid, name)
    assert np.allclose(
        sparse.fe.eta_sway, dense.fe.eta_sway, rtol=0, atol=1e-10 * np.abs(dense.fe.eta_sway).max()
    )
    assert np.allclose(sparse.model.masses, dense.model.masses, rtol=1e-7)
    assert np.allclose(sparse.model.lengths, dense.model.lengths, rtol=1e-12)
    assert np.allclose(sparse.model.hinge_depths, dense.model.hinge_depths, rtol=1e-5)
