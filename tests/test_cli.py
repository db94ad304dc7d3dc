"""The command line: every registered module is a command under its own name; bad input exits 2."""

import importlib

import pytest

from sloshtray.sim.cli import COMMANDS, build_parser, main


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_command_module_is_registered_under_its_own_name(name):
    module = importlib.import_module(COMMANDS[name])
    assert module.NAME == name
    assert callable(module.add_arguments) and callable(module.run)


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in COMMANDS)


def test_a_command_imports_only_its_own_module():
    parser = build_parser("plan")
    assert parser.parse_args(["plan", "m.json"]).command == "plan"
    with pytest.raises(SystemExit):
        parser.parse_args(["episode", "m.json"])


def test_bad_input_is_one_sentence_and_exit_status_2(tmp_path, capsys):
    (tmp_path / "bad.json").write_text("{")
    assert main(["plan", str(tmp_path / "bad.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.json" in err[0] and "not valid JSON" in err[0]
