"""Bad input on the command line, in model JSON, in container files, and a broken cache (issue 16,
classes 6, 7, 9, 11 and the staleness warning of 12): one sentence naming the field, exit 2, no file.
"""

import json
import os
import subprocess
import warnings

import numpy as np
import pytest

from sloshtray.identification.analytic import cylinder_model
from sloshtray.identification.fit.cache import IdentificationCache
from sloshtray.identification.model_json import model_to_dict
from sloshtray.resources import asset_path
from sloshtray.sim.cli import main


@pytest.fixture(scope="module")
def record():
    return model_to_dict(cylinder_model(0.04, 0.05, 3))


def _refused(argv, capsys, *named):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    for word in named:
        assert word in err[0], err[0]
    return err[0]


def _edited(record, edit):
    copy = json.loads(json.dumps(record))
    edit(copy)
    return copy


@pytest.mark.parametrize(
    ("edit", "named"),
    [
        (lambda r: [p.update(m=0.0) for p in r["pendulums"]], "'pendulums[2].m'"),
        (lambda r: r["pendulums"][0].update(m=1e308), "'pendulums[0].m'"),
        (lambda r: r.update(frozen_mass=[1, 2, 3]), "'frozen_mass' must be an object"),
        (lambda r: r.update(pendulums={"m": 1}), "'pendulums' must be a list"),
        (lambda r: r["container"].update(g=0), "'container.g'"),
        (lambda r: r["container"].update(g=-9.81), "'container.g'"),
        (lambda r: r["container"].update(source=7), "'container.source' must be a text"),
        (lambda r: r.update(identification=[]), "'identification'"),
        (
            lambda r: r["elevation_output"].update(
                C=[row[:2] for row in r["elevation_output"]["C"]]
            ),
            "'elevation_output.C[0]' must be a list of 3 numbers",
        ),
        (
            lambda r: r["elevation_output"].update(D=r["elevation_output"]["D"][:1]),
            "'elevation_output.D' must be a list of 2 rows",
        ),
    ],
)
def test_a_bad_model_field_is_named(record, tmp_path, capsys, edit, named):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(_edited(record, edit)))
    _refused(["plan", str(path), "--json", str(tmp_path / "out.json")], capsys, named)
    assert sorted(os.listdir(tmp_path)) == ["m.json"]


def test_every_bad_field_is_named_at_once(record, tmp_path, capsys):
    path = tmp_path / "m.json"
    bad = _edited(record, lambda r: (r["container"].update(g=0), r["frozen_mass"].update(I=-1)))
    path.write_text(json.dumps(bad))
    _refused(["plan", str(path)], capsys, "'container.g'", "'frozen_mass.I'")


def test_nan_in_the_elevation_output_and_non_utf8_are_refused(record, tmp_path, capsys):
    path = tmp_path / "m.json"
    text = json.dumps(record)
    path.write_text(text.replace(str(record["elevation_output"]["D"][0]), "NaN", 1))
    _refused(["plan", str(path)], capsys, "NaN")
    path.write_bytes(b"\xff\xfe" + text.encode())
    _refused(["plan", str(path)], capsys, "not UTF-8", "0xff")


@pytest.mark.parametrize(
    "options",
    [
        ["--duration", "nan"],
        ["--duration", "1_6"],
        ["--distance", "inf"],
        ["--tray-mass", "-inf"],
        ["--control-modes", "1_0"],
        ["--sample-rate", "NaN"],
    ],
)
def test_nan_inf_and_underscores_on_the_command_line_are_refused(record, tmp_path, capsys, options):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(record))
    _refused(["plan", str(path), *options], capsys, options[0])


def test_comma_lists_refuse_nan(capsys):
    _refused(["episode", "martini", "--damping", "nan,0,0"], capsys, "--damping", "finite")
    _refused(
        ["sweep", "m.json", "--tray-mass", "0.3,nan", "--duration", "1.6"], capsys, "--tray-mass"
    )


def test_a_folder_is_not_a_missing_container_and_a_nan_vertex_is_named(tmp_path, capsys):
    _refused(["modes", str(tmp_path)], capsys, "is a folder")
    (tmp_path / "shape").mkdir()
    toml = tmp_path / "c.toml"
    toml.write_text('name = "c"\nkind = "mesh"\nmesh = "shape"\nfill_height = 0.01\n')
    _refused(["modes", str(toml)], capsys, "is a folder")
    stl = tmp_path / "glass.stl"
    facets = [
        ((0, 0, 0), (1, 0, 0), (0, 1, 0)),
        ((0, 0, 0), (0, 1, 0), (0, 0, "nan")),
        ((0, 0, 0), (0, 0, 1), (1, 0, 0)),
        ((1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ]
    lines = ["solid glass"]
    for facet in facets:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += [f"vertex {x} {y} {z}" for x, y, z in facet]
        lines += ["endloop", "endfacet"]
    stl.write_text("\n".join([*lines, "endsolid glass", ""]))
    toml.write_text('name = "c"\nkind = "mesh"\nmesh = "glass.stl"\n')
    _refused(["modes", str(toml)], capsys, "not finite")


def test_a_changed_container_is_warned_about_in_every_command(record, tmp_path, capsys):
    container = tmp_path / "cylinder.toml"
    container.write_bytes(asset_path("containers", "cylinder.toml").read_bytes())
    stale = _edited(
        record, lambda r: r["container"].update(source=str(container), content_hash="0" * 64)
    )
    path = tmp_path / "m.json"
    path.write_text(json.dumps(stale))
    assert main(["plan", str(path)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"sloshtray plan: warning: the container '{container}' of the model '{path}' has changed "
        "since the model was identified; identify it again (sloshtray identify) if the model "
        "should describe it."
    ]


@pytest.fixture
def read_only_folder(tmp_path):
    """A read-only tmpfs (permissions alone do not stop root), or a skip where we cannot mount."""
    folder = tmp_path / "ro"
    folder.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(folder)], capture_output=True
    )
    if done.returncode != 0:
        pytest.skip("cannot mount a read-only tmpfs here (not root)")
    yield folder
    subprocess.run(["umount", str(folder)], check=True)


def _cache_cases(tmp_path, read_only_folder):
    a_file = tmp_path / "cache-file"
    a_file.write_text("not a folder")
    entry_folder = tmp_path / "entries"
    (entry_folder / "k.json").mkdir(parents=True)
    (entry_folder / "k.npz").mkdir()
    return [read_only_folder, a_file, entry_folder]


def test_a_broken_cache_warns_once_and_never_fails(tmp_path, read_only_folder):
    model = cylinder_model(0.04, 0.05, 3)
    arrays = {"x": np.arange(3.0)}
    for directory in _cache_cases(tmp_path, read_only_folder):
        cache = IdentificationCache(directory)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            assert cache.load("k") is None
            cache.store("k", model, arrays)
            cache.store("k", model, arrays)
        assert len(caught) == 1 and str(directory) in str(caught[0].message)
        assert "computed anyway" in str(caught[0].message)


def test_task_lists_take_a_negative_first_value_and_refuse_what_numbers_refuse(
    record, tmp_path, capsys
):
    from sloshtray.sim.cli import build_parser

    # '-0.15,0.2,0.25' is a value, not an option (argparse alone took only a single number).
    words = [
        "--start",
        "-0.15,0.2,0.25",
        "--via",
        "-0.1,0.2,0.25;0,0.3,0.25",
        "--goal",
        "0,0.4,0.2",
    ]
    args = build_parser("plan").parse_args(["plan", "m.json", *words])
    assert args.start == [-0.15, 0.2, 0.25] and args.via == [[-0.1, 0.2, 0.25], [0, 0.3, 0.25]]
    path = tmp_path / "m.json"
    path.write_text(json.dumps(record))
    plan = ["plan", str(path), "--start", "0,0.3,0.25", "--duration", "2"]
    _refused([*plan, "--goal", "1_6,0.3,0.25"], capsys, "--goal", "'1_6'")
    # planned the task and ignored the distance, exit 0
    _refused([*plan, "--goal", "0,0.4,0.25", "--distance", "0.3"], capsys, "--distance 0.3")
    _refused(["plan", str(path), "--tolerance", "0.01"], capsys, "--tolerance is a task's")
    _refused([*plan, "--goal", "1e308,0.3,0.25"], capsys, "'goal'", "±1000 m", "1e+308")
    csv = tmp_path / "p.csv"
    csv.write_text("t,x,y,z\n0,0,0,0\n1,1e308,0,0\n2,0.2,0.05,0\n")
    _refused([*plan, "--path", str(csv)], capsys, "p.csv'", "±1000 m")  # was a scipy traceback
    csv.write_text("t,x,y,z\n0,0,0,0\n1,0.1,0,0\n2,0.2,0.05,0\n")
    task = tmp_path / "t.toml"
    task.write_text('start = [-0.1, 0.3, 0.25]\npath = "p.csv"\nscale = 1e308\nduration = 2\n')
    _refused(["plan", str(path), "--task", str(task)], capsys, "scale 1e+308", "±1000 m")
    for fields, named in [
        ("path = 5\nduration = 2\n", "'path' must be a file name, not 5"),  # read a file '5'
        ("start = [true, 0.3, 0.25]\ngoal = [0, 0.3, 0.25]\nduration = 2\n", "'start'"),
        ("start = [0, 0.3, 0.25]\ngoal = [0, 0.3, 0.25]\nyaw = [0, 0]\nduration = 2\n", "repeats"),
    ]:  # true was the coordinate 1; a task that neither moves nor turns was planned, exit 0
        task.write_text(fields)
        _refused(["plan", str(path), "--task", str(task)], capsys, named)
    assert sorted(os.listdir(tmp_path)) == ["m.json", "p.csv", "t.toml"]


def test_a_two_sample_move_and_a_huge_frequency_error_are_one_sentence(record, tmp_path, capsys):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(record))
    csv = tmp_path / "move.csv"  # moves between its first two rows only (was a numpy traceback)
    rows = ["t,x_P,xd_P,xdd_P,phi,phid,phidd,x_O,z_O"]
    rows += [f"{0.002 * k},{min(k, 1) * 1e-6},0,0,0,0,0,{min(k, 1) * 1e-6},0" for k in range(4)]
    csv.write_text("\n".join(rows) + "\n")
    _refused(["evaluate", str(csv), str(path)], capsys, "'", "ends at row 2", "three samples")
    robustness = ["robustness", str(path), "--method", "tray", "--damping", "0"]
    _refused([*robustness, "--frequency-error", "1e308"], capsys, "frequency error", "1e+308")


def test_a_trajectory_or_start_beyond_a_kilometre_is_named(tmp_path, capsys):
    csv = tmp_path / "far_trajectory.csv"  # the replay format episode --trajectory drives
    rows = [f"{0.002 * k},{1e306 * (k > 1)},0,0,0,0,0,1" for k in range(4)]
    csv.write_text("t_s,x_m,y_m,z_m,qx,qy,qz,qw\n" + "\n".join(rows) + "\n")
    episode = ["episode", "cylinder49", "--json", str(tmp_path / "e.json")]
    # Both were overflow warnings and a solver's sentence, or a mink traceback.
    _refused([*episode, "--trajectory", str(csv)], capsys, "csv: the position", "at line 4")
    _refused([*episode, "--start=1e308,0.3,0.25"], capsys, "start", "1e+308", "±1000 m")
    assert sorted(os.listdir(tmp_path)) == ["far_trajectory.csv"]


def test_huge_lengths_masses_and_ranges_and_negative_zero(record, tmp_path, capsys):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(record))
    plan = ["plan", str(path)]  # three tracebacks and a 'pitch of nan rad' before
    _refused([*plan, "--distance", "1e308"], capsys, "distance", "1000 m", "1e+308")
    _refused([*plan, "--pivot-height", "1e308"], capsys, "pivot height", "1e+308")
    _refused([*plan, "--tray-mass", "1e308"], capsys, "tray mass", "10000 kg", "1e+308")
    out = tmp_path / "s.csv"  # it was a failed row and exit 1
    sweep = ["sweep", str(path), "--duration", "1.6", "--out", str(out)]
    _refused([*sweep, "--tray-mass", "1e308"], capsys, "tray mass", "1e+308")
    robustness = ["robustness", str(path), "--method", "tray", "--csv", str(out)]
    # linspace overflowed to NaN: 'lists nan', a value the user never wrote
    _refused([*robustness, "--frequency-error=-1e308:1e308:3"], capsys, "'-1e308:1e308:3'")
    assert not out.exists()
    assert main([*robustness, "--damping", "-0.0", "--frequency-error=-0.0"]) == 0
    assert "ζ 0:" in capsys.readouterr().out  # was 'ζ -0: -0.00..-0.00 %'
    assert out.read_text().splitlines()[-1].startswith("frequency,0.0,tray,0,")


def test_a_glass_a_direction_and_frequencies_of_1e308(tmp_path, capsys):
    record = tmp_path / "e.json"
    episode = ["episode", "cylinder49", "--json", str(record)]
    # A MuJoCo 'non-finite vertex' traceback; the identify sentence named no option.
    _refused([*episode, "--wall-thickness", "1e308"], capsys, "--wall-thickness", "1e+308")
    _refused(["identify", "cylinder49", "--fmax", "1e308"], capsys, "--fmax", "1e+308")
    assert not record.exists()
    from sloshtray.errors import InputError
    from sloshtray.identification.fit.frequency_grid import user_grid

    with pytest.raises(InputError, match="at most 10000 Hz"):  # --frequencies 1,1e308
        user_grid([1.0, 1e308])
    from sloshtray.sim.robot.workspace import TaskPlacement

    # Its norm overflowed, and the planner was given the direction (0, 0).
    placement = TaskPlacement.from_options(direction=(1e308, 0.0))
    assert placement.direction.tolist() == [1.0, 0.0, 0.0]


@pytest.mark.parametrize(
    ("fields", "named"),
    [  # an OverflowError, a gmsh exception, 'mesh_size ... not None', a hang (g = 1e308)
        ('kind = "box"\nsize = [1e308, 0.06]\nheight = 0.08', "1e+308 x 0.06 x 0.05 m"),
        ('kind = "box"\nsize = [1e-308, 0.06]\nheight = 0.08', "within 0.0001..1000 m"),
        ('kind = "axisymmetric"\nprofile = [[0, 0], [1e308, 0], [1e308, 1e308]]', "inf x inf"),
        ('kind = "axisymmetric"\nprofile = [[0, 0], [0.04, 0], [0.04, 0.08]]\ng = 1e308', "g must"),
        (
            'kind = "axisymmetric"\nprofile = [[0, 0], [0.04, 0], [0.04, 0.08]]\ndensity = 1e308',
            "density must lie within 0..100000 kg/m³",
        ),
        (  # a LinAlgError traceback in validate
            'kind = "axisymmetric"\nprofile = [[0, 0], [0.04, 0], [0.04, 0.08]]\ng = 1e-300',
            "g must lie within 0.01..1000 m/s², not 1e-300",
        ),
    ],
)
def test_a_container_of_absurd_size_gravity_or_density_is_refused(tmp_path, capsys, fields, named):
    toml = tmp_path / "c.toml"
    toml.write_text(f'name = "c"\n{fields}\nfill_height = 0.05\n')
    _refused(["modes", str(toml), "--count", "1"], capsys, named)
