"""``sloshtray identify``, the MODEL resolver ``load_model`` and the identification cache."""

import json

import numpy as np
import pytest
from units_check import assert_units_declared

from sloshtray.errors import InputError
from sloshtray.identification.fit.cache import cache_key
from sloshtray.identification.fit.identify import identify
from sloshtray.identification.model_json import model_to_dict, read_model, write_model
from sloshtray.identification.model_source import load_model
from sloshtray.sim.cli import main

MESH = "0.006"  # coarse: these tests check plumbing, the physics is checked elsewhere


def test_identify_writes_the_model_the_plots_and_prints_the_table(tmp_path, capsys):
    out, plot = tmp_path / "params.json", tmp_path / "tf.png"
    status = main(
        [
            "identify",
            "cylinder",
            "--mesh-size",
            MESH,
            "--out",
            str(out),
            "--plot",
            str(plot),
            "--study",
        ]
    )
    assert status == 0
    printed = capsys.readouterr().out
    for text in ("pend 3", "H_xx", "smallest normalised singular value", "A,B,C"):
        assert text in printed
    model = read_model(out)
    assert model.n_pendulums == 3 and model.elevation is not None
    record = model.identification
    assert {"grid", "objective", "normalised_singular_values", "relative_errors"} <= set(record)
    assert model.container["name"] == "cylinder"
    assert assert_units_declared(out)["s"] == ["kg", "kg m", "kg m^2"]  # each transfer scale
    for png in (plot, tmp_path / "tf-regions.png"):
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*part*"))


def test_the_transfer_function_figures_are_titled_and_name_the_modes(tmp_path):
    from figure_checks import assert_titled_and_labelled

    from sloshtray.identification.fit.region_study import region_study

    assert (
        main(["identify", "cylinder", "--mesh-size", MESH, "--out", str(tmp_path / "params.json")])
        == 0
    )
    from sloshtray.identification.fit.transfer_plot import region_figure, transfer_figure

    result = identify("cylinder", mesh_size=float(MESH))  # the command's, cached
    written = json.loads((tmp_path / "params.json").read_text())
    assert result.to_record() == {
        k: v for k, v in written.items() if k not in ("sloshtray_version", "units")
    }
    fig = transfer_figure(result)
    assert_titled_and_labelled(fig, "Transfer functions of cylinder: FE and 3-pendulum model")
    marks = [text.get_text() for text in fig.axes[0].texts]
    assert marks[:3] == ["mode 1", "mode 2", "mode 3"]
    fig = region_figure(result, region_study(result))
    assert_titled_and_labelled(fig, "Region study of cylinder")


@pytest.mark.parametrize(
    "arguments",
    [
        ["no-such-container"],
        ["cylinder", "--pendulums", "0"],
        ["cylinder", "--fmax", "2", "--frequencies", "1,2"],
        ["cylinder", "--frequencies", "FIRST-PEAK"],  # a fit frequency on an undamped peak
    ],
)
def test_bad_input_exits_2_with_one_sentence_and_no_output(arguments, tmp_path, capsys):
    out = tmp_path / "params.json"
    if "FIRST-PEAK" in arguments:
        peak = float(identify("cylinder", mesh_size=float(MESH)).fe.peaks_hz[0])
        arguments = ["cylinder", "--frequencies", f"1,{peak!r}"]
    status = main(["identify", *arguments, "--mesh-size", MESH, "--out", str(out)])
    assert status == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("sloshtray identify: error: ") and "\n" not in error
    assert not out.exists() and not list(tmp_path.iterdir())


def test_malformed_container_file_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\nkind = "axisymmetric"\nprofile = [[0.0, 0.0], [0.04, 0.0]]\n')
    out = tmp_path / "params.json"
    assert main(["identify", str(bad), "--out", str(out)]) == 2
    assert "error" in capsys.readouterr().err
    assert not out.exists()


def test_load_model_reads_a_json_and_identifies_a_container(tmp_path):
    identified = identify("cylinder", mesh_size=float(MESH))
    path = tmp_path / "model.json"
    write_model(identified.model, path)
    assert model_to_dict(load_model(str(path))) == model_to_dict(identified.model)
    from_container = load_model("cylinder", n_pendulums=2)
    assert from_container.n_pendulums == 2


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda r: r.update(schema="sloshtray.pendulum-model/0"), "schema"),
        (lambda r: r["pendulums"][1].pop("L"), "pendulums[1].L"),
        (lambda r: r["frozen_mass"].update(m="heavy"), "frozen_mass.m"),
        (lambda r: r.pop("container"), "container"),
    ],
)
def test_load_model_refuses_a_malformed_model_naming_the_field(tmp_path, edit, field):
    record = model_to_dict(identify("cylinder", mesh_size=float(MESH)).model)
    edit(record)
    path = tmp_path / "model.json"
    path.write_text(json.dumps(record))
    with pytest.raises(InputError, match=field.replace("[", r"\[").replace("]", r"\]")):
        load_model(str(path))


def test_second_identification_comes_from_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SLOSHTRAY_CACHE_DIR", str(tmp_path))
    first = identify("cylinder", mesh_size=float(MESH))
    assert not first.from_cache and len(list(tmp_path.glob("*.json"))) == 1
    second = identify("cylinder", mesh_size=float(MESH))
    assert second.from_cache
    assert model_to_dict(second.model) == model_to_dict(first.model)
    assert np.array_equal(second.fe.plot.stacked(), first.fe.plot.stacked())
    assert second.identifiability.smallest == first.identifiability.smallest
    # other settings, other entry
    assert not identify("cylinder", n_pendulums=2, mesh_size=float(MESH)).from_cache


@pytest.mark.parametrize("damaged", ["json", "npz"])
def test_a_damaged_cache_entry_is_recomputed(tmp_path, monkeypatch, damaged):
    monkeypatch.setenv("SLOSHTRAY_CACHE_DIR", str(tmp_path))
    first = identify("cylinder", mesh_size=float(MESH))
    (entry,) = tmp_path.glob(f"*.{damaged}")
    entry.write_bytes(
        entry.read_bytes()[:100]
    )  # a truncated file, as a crash or a full disk leaves
    again = identify("cylinder", mesh_size=float(MESH))
    assert not again.from_cache
    assert model_to_dict(again.model) == model_to_dict(first.model)
    assert identify("cylinder", mesh_size=float(MESH)).from_cache


def test_cache_key_follows_the_container_content_and_the_settings():
    settings = {"n_pendulums": 3, "fmax_hz": None}
    assert cache_key("abc", settings) == cache_key("abc", dict(settings))
    assert cache_key("abc", settings) != cache_key("abd", settings)
    assert cache_key("abc", settings) != cache_key("abc", {**settings, "fmax_hz": 6.2})
