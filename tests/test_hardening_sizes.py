"""Sizes bounded from an estimate before any allocation; --max-memory raises the limit; a coarse
mesh is warned about with its expected error (issue 16, class 5)."""

import pytest

from sloshtray.errors import InputError
from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.fe import surface_route
from sloshtray.identification.fe.memory_estimate import check_fe_memory, fe_memory
from sloshtray.identification.geometry.container import load_container
from sloshtray.identification.model_json import write_model
from sloshtray.sim.cli import main
from sloshtray.sizes import check_memory


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "cylinder.json"
    write_model(cylinder_model(0.04, 0.05, 3), path)
    return path


def _refused(argv, capsys, *named) -> str:
    """The one sentence ``main(argv)`` refuses with (exit 2), holding every word of ``named``."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for word in named:
        assert word in err[0], err[0]
    return err[0]


def test_a_plan_of_days_is_refused_with_its_estimate(model_file, capsys):
    _refused(["plan", str(model_file), "--duration", "1e5"], capsys, "5e+07 samples", "20 GB")
    _refused(
        ["plan", str(model_file), "--sample-rate", "1e9", "--max-memory", "1"],
        capsys,
        "limit of 1 GB",
        "--max-memory",
    )


def test_an_episode_of_days_of_physics_is_refused_before_any_work(tmp_path, capsys):
    """2.9 s at 10 MHz is 2.9e7 MuJoCo steps, ~35 GB of traces: refused from the estimate at once."""
    record = tmp_path / "e.json"
    episode = ["episode", "martini", "--json", str(record)]
    _refused([*episode, "--physics-rate", "1e7"], capsys, "2.87e+07 physics steps", "34.5 GB")
    _refused(
        [*episode, "--physics-rate", "2e4", "--max-memory", "0.01"],
        capsys,
        "5.75e+04 physics steps",
        "limit of 0.01 GB",
        "--max-memory",
    )
    assert not record.exists()
    check_memory("A library call after the command", 1e9)  # --max-memory was that command's only


def test_a_tenth_of_a_millimetre_mesh_is_refused_before_meshing(capsys):
    _refused(["modes", "martini", "--mesh-size", "1e-5"], capsys, "mesh_size 1e-05 m", "GB")
    _refused(["identify", "martini", "--mesh-size", "1e-5"], capsys, "GB")
    # A mesh coarser than the container was a warning of 'about inf %', and results, exit 0.
    _refused(["modes", "cylinder", "--mesh-size", "1e308"], capsys, "1e+308 m", "(0.08 m)")


def test_an_fe_transient_of_1e11_steps_a_period_is_refused_by_its_estimate(tmp_path, capsys):
    record = tmp_path / "v.json"  # it ran out of memory part way: a sentence naming no field
    validate = [
        "validate",
        "cylinder49",
        "--steps-per-period",
        "100000000000",
        "--json",
        str(record),
    ]
    _refused(validate, capsys, "An FE transient of 1.7e+12 steps", "--steps-per-period", "GB")
    assert not record.exists()
    # The estimate counts the integrator's states, rates and loads at every step (8192 steps a
    # period of cylinder49: 0.34 GB; it said 0.001 GB and took 0.3 GB past a 0.1 GB limit).
    validate[3:4] = ["8192", "--max-memory", "0.1"]
    _refused(validate, capsys, "1.39e+05 steps", "0.343 GB", "limit of 0.1 GB")
    assert not record.exists()


def test_a_task_of_1e308_seconds_is_refused_by_its_size_without_an_impossible_hint(
    model_file, tmp_path, capsys
):
    task = tmp_path / "t.toml"  # a task's plan skipped the line's size check: an OverflowError
    task.write_text("start = [-0.1, 0.3, 0.25]\ngoal = [0.1, 0.3, 0.25]\nduration = 1e308\n")
    sentence = _refused(["plan", str(model_file), "--task", str(task)], capsys, "inf GB", "less.")
    assert "--max-memory" not in sentence  # it suggested '--max-memory inf'
    # However high the limit: an infinite estimate is refused (--max-memory 1e308 let it through
    # into an OverflowError).
    _refused(
        ["plan", str(model_file), "--task", str(task), "--max-memory", "1e308"], capsys, "inf GB"
    )


def test_a_3d_mesh_beyond_the_machine_is_refused_and_2_mm_meshes_are_not(
    tmp_path, capsys, monkeypatch
):
    """0.2 mm of the cylinder (~1e8 tetrahedra) is refused from the estimate before meshing, with no
    file; 2 mm meshes are not: their large free surfaces take the sparse route, which never forms the
    dense surface map, and the estimate counts the route taken (the Martini glass's at 2 mm: 1.1 GB;
    with the dense map it would be 3.8 GB, near the default limit of 4 GB)."""
    out = tmp_path / "model.json"
    identify = ["identify", "cylinder", "--model", "3d", "--no-cache", "--out", str(out)]
    _refused([*identify, "--mesh-size", "0.0002"], capsys, "volume mesh of 'cylinder'", "GB")
    assert not out.exists()
    martini = load_container("martini")
    for container in (load_container("cylinder"), martini):
        check_fe_memory(container, "3d", 0.002)
    _, sparse = fe_memory(martini, "3d", 0.002)
    monkeypatch.setattr(surface_route, "DENSE_SURFACE_LIMIT", float("inf"))
    _, dense = fe_memory(martini, "3d", 0.002)
    assert sparse < 0.3 * dense


def test_huge_lists_and_profiles_are_refused(model_file, tmp_path, capsys):
    sweep = ["sweep", str(model_file), "--out", str(tmp_path / "s.csv")]
    _refused(
        [*sweep, "--tray-mass", "0.1:1:1000000000", "--duration", "1.6"],
        capsys,
        "more than 10000 values",
    )
    grid = ["--tray-mass", "0.1:1:1000", "--duration", "1:2:1000"]
    _refused([*sweep, *grid], capsys, "1000000 points")
    one = ["--tray-mass", "0.3", "--duration", "1.6"]
    _refused(
        [*sweep, *one, "--distance", "0.45,1e308"],
        capsys,
        "--distance must lie within ±1000 m, not 1e+308 m.",
    )
    _refused(
        [*sweep, *one, "--pivot-height=2e3"],
        capsys,
        "--pivot-height must lie within ±1000 m, not 2000 m.",
    )
    points = ", ".join(f"[{0.04 * i / 1e3:.6f}, 0.0]" for i in range(1001))
    container = tmp_path / "c.toml"
    container.write_text(
        f'name = "c"\nkind = "axisymmetric"\nprofile = [{points}]\nfill_height = 0.01\n'
    )
    _refused(["modes", str(container)], capsys, "1001 points")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml"]


def test_a_coarse_mesh_is_warned_about_with_its_expected_error(capsys):
    assert main(["modes", "cylinder", "--count", "1", "--mesh-size", "0.08"]) == 0
    warning = capsys.readouterr().err.strip()
    assert warning.startswith("sloshtray modes: warning: mesh_size 0.08 m is coarse")
    assert "about 0.6 %" in warning


def test_a_million_modes_are_refused_by_their_memory_and_max_memory_moves_the_bound(capsys):
    # No fixed cap: the modes' estimated memory (20 kB each at the default mesh) against the limit.
    _refused(["modes", "martini", "--count", "1000000"], capsys, "1000000 modes of 'martini'")
    _refused(["modes", "cylinder", "--count", "40", "--max-memory", "0.0005"], capsys, "0.0008 GB")


def test_the_dense_condensation_checks_its_own_size_whatever_route_led_to_it():
    # A large free surface is estimated on the sparse route before meshing; a request for many of
    # its modes can still fall back to the dense condensation, which checks (surface DOFs)² itself.
    from sloshtray.identification.fe.model import build_fe_model
    from sloshtray.sizes import memory_limit

    fe = build_fe_model(load_container("cylinder"), "3d", mesh_size=0.012)
    n = fe.surface_dofs.size
    with memory_limit(10 * 8 * n**2 * 0.9), pytest.raises(InputError, match=f"{n} DOFs"):
        _ = fe.condensation
    with memory_limit(10 * 8 * n**2 * 1.1):
        assert fe.condensation.eigenvalues.size == n
