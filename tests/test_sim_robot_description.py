"""Robot descriptions: a user's MJCF gives the same facts as the bundled TOML; bad robot files refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sloshtray.errors import InputError
from sloshtray.sim.cli import main
from sloshtray.sim.robot.description import load_robot

UR3E = load_robot("ur3e")


def _user_copy(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    """ur3e.xml as a user's file, with text replacements."""
    text = UR3E.mjcf_path.read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "my_arm.xml"
    path.write_text(text)
    return path


def test_a_user_mjcf_gives_the_bundled_facts(tmp_path: Path) -> None:
    """Joints from the chain, torques from forcerange, speeds from the numeric, home from the key."""
    user = load_robot(str(_user_copy(tmp_path)))
    assert user.joints == UR3E.joints and user.actuators == UR3E.actuators
    np.testing.assert_array_equal(user.max_torque, [54, 54, 28, 9, 9, 9])
    np.testing.assert_allclose(user.max_speed, np.radians([180, 180, 180, 360, 360, 360]))
    np.testing.assert_array_equal(user.home, UR3E.home)
    # The derived task line: horizontal, 0.45 m, centred 0.12 m below the flange at home.
    assert user.task_direction[2] == 0.0 and np.linalg.norm(user.task_direction) == 1.0


@pytest.mark.parametrize(
    ("edits", "flange", "message"),
    [
        ((), "tool0", r"has no site 'tool0' for the flange .* --flange-site"),
        (
            (
                (
                    '<joint name="wrist_3_joint" range="-6.283185307179586 6.283185307179586" '
                    'actuatorfrcrange="-9 9"/>',
                    "",
                ),
                ('joint="wrist_3_joint"', 'joint="wrist_2_joint"'),
                ('-1.5707963267948966 0.0" ctrl', '-1.5707963267948966" ctrl'),
            ),
            None,
            r"drives 5 joint\(s\) .* needs at least 6",
        ),
        (
            (
                (
                    'range="-3.141592653589793 3.141592653589793" actuatorfrcrange',
                    'range="2 3" actuatorfrcrange',
                ),
            ),
            None,
            r"range \[2, 3\] rad of joint 'elbow_joint' excludes its home angle 1\.571",
        ),
        (
            (('<numeric name="max_joint_speed"', '<numeric name="speeds"'),),
            None,
            r"gives no joint speed limits",
        ),
    ],
)
def test_bad_robot_files_get_one_sentence(
    tmp_path: Path, edits: tuple[tuple[str, str], ...], flange: str | None, message: str
) -> None:
    with pytest.raises(InputError, match=message):
        load_robot(str(_user_copy(tmp_path, *edits)), flange)


def test_unknown_robot_name() -> None:
    with pytest.raises(InputError, match=r"neither a bundled arm \(.*ur3e.*\) nor an MJCF"):
        load_robot("ur7")


def test_a_robot_file_without_the_flange_site_on_the_command_line(tmp_path: Path, capsys) -> None:
    """Exit 2, one sentence naming the site, no output (checked before any work)."""
    out = tmp_path / "out"
    out.mkdir()
    robot = str(_user_copy(tmp_path))
    argv = ["episode", "martini", "--robot", robot, "--flange-site", "tool0"]
    assert main([*argv, "--json", str(out / "r.json")]) == 2
    assert "has no site 'tool0'" in capsys.readouterr().err
    assert not list(out.iterdir())
