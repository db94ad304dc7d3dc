"""The pendulum model's closed forms (9)-(11) against its own Lagrange matrices (8), the analytic
cylinder against independent references (geometry, tabulated Bessel root, hydrostatics), the JSON."""

import json

import numpy as np
import pytest

from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.model_json import (
    model_from_dict,
    model_to_dict,
    read_model,
    write_model,
)


def transfer_matrix_from_lagrange(model, omega, pivot_height):
    """Condense the pendulum coordinates out of K − ω²M: the 2x2 map [x_P, φ] -> −[F_x, M_y]."""
    M, K = model.mass_matrix(pivot_height), model.stiffness_matrix(pivot_height)
    Z = K - omega**2 * M
    c, i = slice(0, 2), slice(2, None)
    return -(Z[c, c] - Z[c, i] @ np.linalg.solve(Z[i, i], Z[i, c]))


@pytest.fixture(scope="module")
def model():
    return cylinder_model(0.04, 0.05, 3, frozen_inertia=2e-5)


@pytest.mark.parametrize("pivot_height", [0.234, 0.0, -0.05])
def test_closed_form_transfer_functions_match_the_lagrange_equations(model, pivot_height):
    omega = np.array([0.3, 7.0, 25.0, 40.0, 60.0])
    H_xx, H_xphi, H_phiphi = model.transfer_functions(omega, pivot_height)
    static = transfer_matrix_from_lagrange(model, 0.0, pivot_height)[1, 1]
    for k, w in enumerate(omega):
        H = transfer_matrix_from_lagrange(model, w, pivot_height)
        assert H[0, 1] == pytest.approx(H[1, 0], rel=1e-12)  # reciprocity H_xφ = H_φx
        assert H_xx[k] == pytest.approx(H[0, 0], rel=1e-10)
        assert H_xphi[k] == pytest.approx(H[1, 0], rel=1e-10)
        assert H_phiphi[k] == pytest.approx(H[1, 1] - static, rel=1e-9, abs=1e-12)


def test_low_frequency_sway_force_is_the_whole_liquid_mass(model):
    H_xx, _, _ = model.transfer_functions(np.array([1e-3]), 0.0)
    assert H_xx[0] / 1e-6 == pytest.approx(model.total_mass, rel=1e-6)


def test_analytic_cylinder_model_against_independent_references(model):
    # Geometry (ρπR²h, centroid h/2), the first root of J1' from the tables (Abramowitz & Stegun
    # 9.5: 1.841183781) in the dispersion relation ω² = g k tanh(k h), and hydrostatics.
    R, h = 0.04, 0.05
    liquid_mass = 998.2 * np.pi * R**2 * h
    assert model.total_mass == pytest.approx(liquid_mass, rel=1e-14)
    assert model.centre_of_mass_depth == pytest.approx(h / 2, rel=1e-12)
    k = 1.841183781 / R
    assert model.natural_frequencies[0] == pytest.approx(
        np.sqrt(9.81 * k * np.tanh(k * h)), rel=1e-9
    )
    # A slow sway tilts the surface by −a/g: the wall elevation is −R a/g, modes plus direct term.
    static = model.elevation.evaluate(model.masses * 0 + 0.1 / 9.81, 0.1, 9.81)
    np.testing.assert_allclose(static, [-R * 0.1 / 9.81, R * 0.1 / 9.81], rtol=1e-12)


def test_json_round_trip_keeps_every_parameter(model, tmp_path):
    path = tmp_path / "model.json"
    write_model(model, path)
    back = read_model(path)
    assert back.frozen == model.frozen
    assert back.pendulums == model.pendulums
    np.testing.assert_array_equal(back.elevation.C, model.elevation.C)


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda r: r.update(schema="other/1"), "schema"),
        (lambda r: r.pop("frozen_mass"), "frozen_mass"),
        (lambda r: r["pendulums"][1].pop("L"), "pendulums[1].L"),
        (lambda r: r["container"].update(g="fast"), "container.g"),
        (lambda r: r["pendulums"][0].update(l=-0.1), "pendulums[0].l"),
        (lambda r: r["pendulums"][2].update(m=-0.01), "pendulums[2].m"),
        (lambda r: r["frozen_mass"].update(I=-1.0), "frozen_mass.I"),
    ],
)
def test_malformed_model_json_is_refused_naming_the_field(model, edit, field):
    record = json.loads(json.dumps(model_to_dict(model)))
    edit(record)
    with pytest.raises(InputError, match=field.replace("[", r"\[").replace("]", r"\]")):
        model_from_dict(record)


def test_invalid_json_text_names_the_file_and_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"schema": \n oops}')
    with pytest.raises(InputError, match=r"broken\.json.*line 2"):
        read_model(path)


def test_written_files_are_whole_and_readable_like_plain_files(model, tmp_path):
    import os
    import stat

    from sloshtray.files import atomic_output

    write_model(model, tmp_path / "model.json")
    mode = stat.S_IMODE((tmp_path / "model.json").stat().st_mode)
    umask = os.umask(0)
    os.umask(umask)
    assert mode == 0o666 & ~umask
    with pytest.raises(RuntimeError), atomic_output(tmp_path / "half.json") as handle:
        handle.write("{")
        raise RuntimeError("crash while writing")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.json"]
