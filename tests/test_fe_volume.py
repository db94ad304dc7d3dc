"""3-D FE model (P2 tetrahedra) against the closed-form box and cylinder solutions, half against whole."""

import numpy as np
import pytest
from skfem import MeshTet
from test_meshing import facet_nodes

from sloshtray.errors import InputError, SloshtrayError
from sloshtray.identification import analytic
from sloshtray.identification.fe.harmonic_response import harmonic_response
from sloshtray.identification.fe.model import FEModel, build_fe_model
from sloshtray.identification.fe.sloshing_modes import model_modes
from sloshtray.identification.fe.sparse_modes import SparseModalBasis
from sloshtray.identification.fe.volume import VolumeDiscretisation
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.geometry.meshing import volume_mesh


def excited(fe: FEModel, count: int):
    """The sway/pitch-excitable modes among the ``count`` lowest."""
    return [mode for mode in model_modes(fe, count) if mode.excitable]


@pytest.mark.parametrize(
    "preset", ["box", "box-mesh"]
)  # box sizes, or the same tank as an STL body
def test_box_modes_along_x_match_the_rectangular_tank(preset):
    box = load_container(preset)
    length, depth = box.free_surface_size[0], box.fill_height
    fe = build_fe_model(box, "3d", mesh_size=0.0075)  # 2.5 x the default: a small graded mesh
    assert fe.half
    modes = excited(fe, 20)[:2]
    omega = np.array([mode.omega for mode in modes])
    masses = np.array([mode.effective_mass for mode in modes])
    assert np.abs(omega / analytic.box_frequencies(length, depth, 2) - 1).max() < 1e-2
    exact_masses = analytic.box_pendulum_masses(length, depth, 2, box.liquid_mass)
    assert np.abs(masses / exact_masses - 1).max() < 1e-2


def bessel_errors(fe: FEModel, count: int) -> np.ndarray:
    """Relative errors of the excitable FE frequencies nearest the ``count`` lowest m = 1 Bessel ones."""
    exact = analytic.cylinder_frequencies(0.04, 0.05, count)
    omega = np.array([mode.omega for mode in excited(fe, 30)])
    nearest = omega[np.argmin(np.abs(omega[:, None] / exact - 1), axis=0)]
    return nearest / exact - 1


def test_cylinder_3d_frequencies_converge_to_bessel_on_graded_meshes():
    # Graded meshes (the size grows with depth, scaled as a whole) at 5x and 2.5x the default size:
    # halving the size divides the errors of the first two m = 1 modes by more than 4 (order > 2).
    cylinder = load_container("cylinder")
    coarse, fine = (build_fe_model(cylinder, "3d", mesh_size=size) for size in (0.012, 0.006))
    e_coarse, e_fine = np.abs(bessel_errors(coarse, 2)), np.abs(bessel_errors(fine, 2))
    assert np.all(e_fine < [3e-4, 3e-3])
    assert np.all(e_coarse / e_fine > 4)
    assert fine.volume == pytest.approx(np.pi * 0.04**2 * 0.05, rel=1e-4)


def test_a_smooth_profile_of_hundreds_of_points_meshes_in_3d(tmp_path):
    # The wine glass's spline sampled at 241 points and splined again (240 pieces): gmsh gets the
    # wetted wall as one exact B-spline (it failed on 166 thin revolved patches). Every wall node of a
    # coarse 3-D mesh lies on the spline, and its first sloshing frequency is the axisymmetric one.
    points = load_container("wineglass").profile.sample(48)
    rows = ", ".join(f"[{float(r)!r}, {float(z - points[0, 1])!r}]" for r, z in points)
    toml = tmp_path / "wineglass241.toml"
    toml.write_text(
        f'name = "w"\nkind = "axisymmetric"\nsmooth = true\nprofile = [{rows}]\n'
        "fill_height = 0.044\n"
    )
    glass = load_container(toml)
    assert len(points) == 241 and len(glass.wetted_profile.pieces) > 100
    mesh = volume_mesh(glass, 0.008, half=True)
    x, y, z = facet_nodes(mesh, "wall")
    wall = glass.wetted_profile.sample(64)  # (r, z) rising along the wall
    assert np.abs(np.hypot(x, y) - np.interp(z, wall[:, 1], wall[:, 0])).max() < 1e-8
    # finer than its pieces' merge length once was (0.1 x the element size): still one curve
    x, y, z = facet_nodes(volume_mesh(glass, 0.003, half=True), "wall")
    assert np.abs(np.hypot(x, y) - np.interp(z, wall[:, 1], wall[:, 0])).max() < 1e-8
    fe = FEModel(VolumeDiscretisation.of_mesh(mesh, half=True), kind="3d", half=True)
    first = excited(fe, 6)[0].omega
    reference = excited(build_fe_model(glass, "axisymmetric", mesh_size=0.004), 3)[0].omega
    assert first == pytest.approx(reference, rel=1e-3)


def tensor_box(half: bool) -> FEModel:
    """A 100 x 60 x 50 mm box on scikit-fem's structured tetrahedra (whole, or the y >= 0 half)."""
    y = np.linspace(0, 0.03, 4) if half else np.linspace(-0.03, 0.03, 7)
    mesh = MeshTet.init_tensor(np.linspace(-0.05, 0.05, 9), y, np.linspace(-0.05, 0, 5))
    return FEModel(VolumeDiscretisation.of_mesh(mesh, half=half), kind="3d", half=half)


def test_half_model_carries_the_whole_bodys_reactions():
    half, whole = tensor_box(True), tensor_box(False)
    assert half.volume == pytest.approx(whole.volume, rel=1e-12)
    omega = 2 * np.pi * np.array([0.01, 1.5, 3.3])  # away from the modes (2.7, 4.8 Hz)
    a = harmonic_response(half, omega, pivot_height=-0.05)
    b = harmonic_response(whole, omega, pivot_height=-0.05)
    for name in ("H_xx", "H_xphi", "H_phiphi", "eta_sway"):
        assert np.allclose(getattr(a, name), getattr(b, name), rtol=2e-2, atol=0), name
    assert a.H_xx[0] / omega[0] ** 2 == pytest.approx(half.liquid_mass, rel=1e-4)


def test_half_model_mesh_must_be_the_upper_half():
    mesh = MeshTet.init_tensor(np.linspace(-1, 1, 3), np.linspace(-1, 1, 3), np.linspace(-1, 0, 2))
    with pytest.raises(InputError, match="y ≥ 0 half"):
        VolumeDiscretisation.of_mesh(mesh, half=True)


def test_coarse_curved_elements_are_integrated():
    # 30 mm elements on the Martini bowl are strongly curved (scikit-fem's own inverse map fails on them).
    martini = load_container("martini")
    fe = build_fe_model(martini, "3d", mesh_size=0.03)  # graded: up to 4x coarser below
    assert fe.volume == pytest.approx(martini.volume, rel=2e-3)
    fundamental = model_modes(build_fe_model(martini, mesh_size=0.004), 1)[0].omega
    assert excited(fe, 5)[0].omega == pytest.approx(fundamental, rel=1e-3)
    assert harmonic_response(fe, [1.0], 0.0).eta_sway.shape == (1, 2)


def test_sparse_lanczos_modes_match_the_dense_condensation():
    # The route of large free surfaces (shift-invert Lanczos on the surface), forced on a small mesh:
    # the same modes and modal loads as the exact condensation, and (with the remainder series) the
    # same transfer to round-off from μ = 0 up to its reach, between and near the modes.
    fe = build_fe_model(load_container("cylinder"), "3d", mesh_size=0.012)
    dense = fe.condensation
    sparse = SparseModalBasis.of(fe.K, fe.M_s, fe.surface_dofs, 12)
    assert np.count_nonzero(sparse.zero_modes) == np.count_nonzero(dense.zero_modes) == 1
    assert np.allclose(sparse.eigenvalues[1:13], dense.eigenvalues[1:13], rtol=1e-10, atol=0)
    walls = np.column_stack([fe.force_x, fe.torque_y(-0.05)])
    loads = [basis.modal_loads(walls)[1:13] for basis in (sparse, dense)]
    assert np.allclose(np.abs(loads[0]), np.abs(loads[1]), rtol=1e-8, atol=1e-12)
    lam = dense.eigenvalues
    mu = np.array([0.0, 0.5 * lam[1], 0.5 * (lam[1] + lam[2]), 0.999 * lam[3], sparse.reach])
    assert sparse.reach > lam[4]
    a, b = sparse.transfer(walls, walls, mu), dense.transfer(walls, walls, mu)
    assert np.allclose(a, b, rtol=1e-10, atol=0)
    with pytest.raises(SloshtrayError, match="reach"):
        sparse.transfer(walls, walls, [1.01 * sparse.reach])
