"""gmsh P2 meshes: volumes against closed forms, convergence, curved walls, complete boundary tags."""

from __future__ import annotations

import gmsh
import numpy as np
import pytest
from skfem import Basis, ElementTetP2, ElementTriP2, Functional
from test_containers import write_cup

from sloshtray.errors import InputError
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.geometry.gmsh_session import gmsh_model
from sloshtray.identification.geometry.mesh_size import default_mesh_size
from sloshtray.identification.geometry.meshing import meridian_mesh, volume_mesh


@Functional
def revolved_volume(w):
    """∫ 2π r dA over the meridian section."""
    return 2 * np.pi * w.x[0]


@Functional
def revolved_moment(w):
    """∫ 2π r z dA over the meridian section."""
    return 2 * np.pi * w.x[0] * w.x[1]


@Functional
def volume(w):
    return 1.0 + 0.0 * w.x[0]


def tri_basis(mesh):
    return Basis(mesh, ElementTriP2())


def tet_basis(mesh):
    return Basis(mesh, ElementTetP2())


@pytest.mark.parametrize("name", ["cylinder", "cone45"])
def test_meridian_volume_is_exact_for_straight_walls(name):
    c = load_container(name)
    basis = tri_basis(meridian_mesh(c, 0.01))
    assert revolved_volume.assemble(basis) == pytest.approx(c.volume, rel=1e-13)
    assert -revolved_moment.assemble(basis) / c.volume == pytest.approx(
        c.centre_of_mass_depth, rel=1e-12
    )


def test_meridian_volume_converges_on_the_curved_martini_wall():
    c = load_container("martini")
    errors = []
    for size in (0.004, 0.002, 0.001):
        basis = tri_basis(meridian_mesh(c, size))
        errors.append(abs(revolved_volume.assemble(basis) / c.volume - 1))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-8
    moment = revolved_moment.assemble(basis) / revolved_volume.assemble(basis)
    assert -moment == pytest.approx(c.centre_of_mass_depth, rel=1e-8)


def test_volume_mesh_converges_for_the_cylinder():
    c = load_container("cylinder")
    errors = []
    for size in (0.016, 0.008):  # uniform meshes (grading 0)
        mesh = volume_mesh(c, size, grading=0.0)
        errors.append(abs(volume.assemble(tet_basis(mesh)) / c.volume - 1))
    assert errors[1] < 2e-6
    assert errors[0] / errors[1] > 2**3  # P2 geometry: about h⁴
    half = volume.assemble(tet_basis(volume_mesh(c, 0.008, half=True, grading=0.0)))
    assert 2 * half == pytest.approx(c.volume, rel=2e-6)


@pytest.mark.parametrize(
    ("name", "half"), [("box", False), ("box", True), ("box-mesh", False), ("box-mesh", True)]
)
def test_volume_mesh_is_exact_for_flat_walls(name, half):
    c = load_container(name)
    mesh = volume_mesh(c, 0.02, half=half)
    assert volume.assemble(tet_basis(mesh)) == pytest.approx(
        c.volume / (2 if half else 1), rel=1e-13
    )
    # P2 node order: on straight edges every edge node sits at its edge's midpoint
    edge_nodes = mesh.doflocs[:, mesh.nvertices : mesh.nvertices + mesh.nedges]
    midpoints = mesh.p[:, mesh.edges].mean(axis=1)
    assert np.max(np.abs(edge_nodes - midpoints)) < 1e-12


def assert_tags_complete(mesh, names):
    tagged = np.concatenate([mesh.boundaries[n] for n in names])
    assert set(mesh.boundaries) == set(names)
    assert len(tagged) == len(np.unique(tagged))
    assert np.array_equal(np.sort(tagged), np.sort(mesh.boundary_facets()))


def facet_nodes(mesh, name):
    """Coordinates of every node (vertices and edge nodes) of the named boundary's facets."""
    basis = tri_basis(mesh) if mesh.dim() == 2 else tet_basis(mesh)
    return mesh.doflocs[:, basis.get_dofs(mesh.boundaries[name]).flatten()]


def test_meridian_tags_and_curved_wall():
    c = load_container("cylinder")
    mesh = meridian_mesh(c, 0.01)
    assert_tags_complete(mesh, ["free_surface", "wall", "axis"])
    assert np.allclose(facet_nodes(mesh, "free_surface")[1], 0.0, atol=1e-15)
    assert np.allclose(facet_nodes(mesh, "axis")[0], 0.0, atol=1e-15)
    r, z = facet_nodes(mesh, "wall")
    assert np.all(np.isclose(r, 0.04, atol=1e-15) | np.isclose(z, -0.05, atol=1e-15))
    glass = meridian_mesh(load_container("martini"), 0.004)
    assert_tags_complete(glass, ["free_surface", "wall", "axis"])


@pytest.mark.parametrize("half", [False, True])
def test_volume_tags_and_curved_wall(half):
    c = load_container("cylinder")
    mesh = volume_mesh(c, 0.012, half=half)
    names = ["free_surface", "wall", *(["symmetry"] if half else [])]
    assert_tags_complete(mesh, names)
    assert np.allclose(facet_nodes(mesh, "free_surface")[2], 0.0, atol=1e-15)
    x, y, z = facet_nodes(mesh, "wall")
    on_side = np.isclose(np.hypot(x, y), 0.04, rtol=1e-12)  # edge nodes too: the wall stays curved
    assert np.all(on_side | np.isclose(z, -0.05, atol=1e-15))
    assert np.min(mesh.p[1]) > -1e-15 if half else np.min(mesh.p[1]) < -0.039
    if half:
        assert np.allclose(facet_nodes(mesh, "symmetry")[1], 0.0, atol=1e-15)


@pytest.mark.parametrize(("size", "half"), [(0.02, False), (0.02, True), (0.008, True)])
def test_no_inverted_elements_on_the_curved_martini(size, half):
    """Coarse P2 tetrahedra on the curved bowl are untangled (they inverted before optimisation)."""
    mesh = volume_mesh(load_container("martini"), size, half=half)
    basis = tet_basis(mesh)
    assert np.all(basis.mapping.detDF(basis.quadrature[0]) > 0)
    assert_tags_complete(mesh, ["free_surface", "wall", *(["symmetry"] if half else [])])


def test_meshing_is_deterministic_and_leaves_gmsh_as_found():
    c = load_container("wineglass")
    a, b = volume_mesh(c, 0.012), volume_mesh(c, 0.012)
    # the same elements; gmsh's graded high-order placement varies in the last bit (~1e-16 m)
    assert np.array_equal(a.t, b.t) and np.allclose(a.doflocs, b.doflocs, rtol=0, atol=1e-15)
    uniform = volume_mesh(c, 0.012, grading=0.0)
    assert np.array_equal(uniform.doflocs, volume_mesh(c, 0.012, grading=0.0).doflocs)
    assert not gmsh.isInitialized()
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.model.add("someone-else")
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.5)
        with gmsh_model({}):  # nested sessions (a half body is capped while meshing) are safe
            meridian_mesh(c, 0.01)
        assert gmsh.isInitialized() and gmsh.model.getCurrent() == "someone-else"
        assert gmsh.option.getNumber("Mesh.MeshSizeMax") == 0.5
    finally:
        gmsh.finalize()


def test_default_mesh_size_and_bad_requests(tmp_path):
    c = load_container("martini")
    assert 0 < default_mesh_size(c, "meridian") < default_mesh_size(c, "volume") < c.fill_height
    toml = tmp_path / "c.toml"
    toml.write_text(
        'name = "c"\nkind = "axisymmetric"\nprofile = [[0, 0], [0.04, 0.05]]\n'
        "fill_height = 0.03\nmesh_size = 0.007\n"
    )
    assert default_mesh_size(load_container(toml), "volume") == 0.007
    with pytest.raises(InputError, match="mesh_size"):
        meridian_mesh(c, -1.0)
    with pytest.raises(InputError, match="axisymmetric"):
        meridian_mesh(load_container("box"), 0.01)


def test_volume_mesh_of_a_cut_container_surface(tmp_path):
    write_cup(tmp_path)
    (tmp_path / "c.toml").write_text(
        'name = "cup"\nkind = "mesh"\nmesh = "cup.stl"\nfill_height = 0.03\n'
    )
    c = load_container(tmp_path / "c.toml")
    mesh = volume_mesh(c, 0.012)
    assert_tags_complete(mesh, ["free_surface", "wall"])
    # gmsh remeshes the curved facetted wall on its own reparametrisation: close, not exact
    assert volume.assemble(tet_basis(mesh)) == pytest.approx(c.volume, rel=5e-4)
    assert np.allclose(facet_nodes(mesh, "free_surface")[2], 0.0, atol=1e-15)


def test_half_model_of_a_surface_mesh(tmp_path):
    """The cut cup (symmetric about y = 0) halves; an off-centre body is refused."""
    write_cup(tmp_path)
    (tmp_path / "c.toml").write_text(
        'name = "cup"\nkind = "mesh"\nmesh = "cup.stl"\nfill_height = 0.03\n'
    )
    c = load_container(tmp_path / "c.toml")
    mesh = volume_mesh(c, 0.012, half=True)
    assert_tags_complete(mesh, ["free_surface", "wall", "symmetry"])
    assert np.min(mesh.p[1]) > -1e-12
    assert 2 * volume.assemble(tet_basis(mesh)) == pytest.approx(c.volume, rel=5e-4)
    stl = (tmp_path / "cup.stl").read_text()
    (tmp_path / "cup.stl").write_text(stl.replace("vertex 0.0 0.0 0.0", "vertex 0.0 0.01 -0.01"))
    with pytest.raises(InputError, match="symmetric"):
        volume_mesh(load_container(tmp_path / "c.toml"), 0.012, half=True)
