"""Identification of the 45° cone (axisymmetric) and the rectangular tank (3-D FE model) against
the closed forms of DESIGN.md."""

import numpy as np
import pytest

from sloshtray.errors import InputError
from sloshtray.identification import analytic
from sloshtray.identification.fit.identify import identify
from sloshtray.identification.geometry.container import load_container


def test_cone45_pendulum_length_is_the_depth_and_sway_excites_one_mode_only():
    cone = load_container("cone45")
    # ω² = g/h exactly (potential x z), so l_1 = g/ω² = h
    result = identify("cone45", n_pendulums=1)
    assert result.model.lengths[0] == pytest.approx(cone.fill_height, rel=1e-8)
    assert result.model.total_mass == pytest.approx(cone.liquid_mass, rel=1e-14)
    assert result.model.centre_of_mass_depth == pytest.approx(cone.centre_of_mass_depth, abs=0.5e-3)
    with pytest.raises(InputError, match="Sway excites only 1 "):
        identify("cone45", n_pendulums=2)


def test_box_in_3d_matches_the_rectangular_tank_solution():
    box = load_container("box")
    result = identify("box", mesh_size=0.005)  # no axisymmetric model: 3-D by default
    assert result.model.identification["fe"]["model"] == "3d"
    length, depth = box.free_surface_size[0], box.fill_height
    masses = analytic.box_pendulum_masses(length, depth, 2, box.liquid_mass)
    assert np.allclose(result.model.masses[:2], masses, rtol=0.01)
    lengths = box.g / analytic.box_frequencies(length, depth, 3, box.g) ** 2
    assert np.allclose(result.model.lengths, lengths, rtol=1e-2)
    assert result.model.centre_of_mass_depth == pytest.approx(depth / 2, abs=0.5e-3)
