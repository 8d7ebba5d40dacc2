"""`hand.urdf = "package://PKG/path"` (docs/scenario-format.md, "URDF hands"):
PKG is looked up in GRASPOPT_PACKAGE_PATH, then ROS_PACKAGE_PATH (a directory
named PKG, or holding PKG/); a package found nowhere is exit 2 on hand.urdf.

The packages are temporary directory trees holding a copy of tests/data's
planar two-finger URDF; which one was read is told by the scenario it gives
(the same fingers as the file read by its plain path) or by a broken copy
placed where the lookup must not go."""

from __future__ import annotations

import importlib.metadata
import os
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt import cli, scenario_file

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).resolve().parent / "data"
URDF = DATA / "planar_two_finger_hand.urdf"


def case1_with_hand(urdf: str) -> str:
    """The paper's Case I with its hand read from a URDF (the fingers tests/data's file has)."""
    d = tomllib.loads((REPO / "examples/paper-case1.toml").read_text())
    d["hand"] = {"urdf": urdf, "palm": "palm", "fingers": [{"tip": "l_tip"}, {"tip": "r_tip"}]}
    return graspopt.dump(d)


def package(root: Path, name: str = "twofinger", text: str | None = None) -> Path:
    """root/name/urdf/hand.urdf, a copy of the test URDF (or `text`); returns root."""
    (root / name / "urdf").mkdir(parents=True)
    (root / name / "urdf" / "hand.urdf").write_text(URDF.read_text() if text is None else text)
    return root


def fingers_of(scenario):
    q = [np.array([2.0, -1.0]), np.array([0.5, 1.0])]
    return [np.asarray(f.link_points(q[i])) for i, f in enumerate(scenario.hand.fingers)]


@pytest.fixture
def env(monkeypatch):
    """Neither variable set, and example-robot-data not appended (so that only the test's directories count)."""
    monkeypatch.delenv("GRASPOPT_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    return monkeypatch


PKG_TEXT = case1_with_hand("package://twofinger/urdf/hand.urdf")


def test_package_resolves_through_graspopt_package_path_to_the_same_hand(tmp_path, env):
    direct = graspopt.loads(case1_with_hand(str(URDF)))
    ws = package(tmp_path / "ws")
    for value in (str(ws), f"/nonexistent:{ws}", f"{ws / 'twofinger'}", f"{ws / 'twofinger'}/", f"::{ws}:"):
        env.setenv("GRASPOPT_PACKAGE_PATH", value)  # a folder holding the package, or the package itself
        s = graspopt.loads(PKG_TEXT)
        assert len(s.hand.fingers) == 2
        for a, b in zip(fingers_of(s), fingers_of(direct)):
            assert np.array_equal(a, b), value


def test_graspopt_package_path_first_then_ros_package_path(tmp_path, env):
    good = package(tmp_path / "good")
    broken = package(tmp_path / "broken", text="<robot name='broken'>")  # not a URDF hand: hand.urdf fails
    env.setenv("GRASPOPT_PACKAGE_PATH", str(good))
    env.setenv("ROS_PACKAGE_PATH", str(broken))
    graspopt.loads(PKG_TEXT)  # GRASPOPT_PACKAGE_PATH's package wins
    env.setenv("GRASPOPT_PACKAGE_PATH", str(broken))
    env.setenv("ROS_PACKAGE_PATH", str(good))
    with pytest.raises(graspopt.ScenarioError) as e:
        graspopt.loads(PKG_TEXT)
    assert e.value.field == "hand.urdf"
    env.setenv("GRASPOPT_PACKAGE_PATH", str(tmp_path / "nothing-here"))
    graspopt.loads(PKG_TEXT)  # ROS_PACKAGE_PATH when the first has no such package
    env.delenv("GRASPOPT_PACKAGE_PATH")
    graspopt.loads(PKG_TEXT)


def test_missing_package_is_exit_2_naming_hand_urdf(tmp_path, env, capsys):
    elsewhere = package(tmp_path / "ws", name="another_package")
    env.setenv("GRASPOPT_PACKAGE_PATH", str(elsewhere))
    path = tmp_path / "missing.toml"
    path.write_text(PKG_TEXT)
    for command in (["validate", str(path)], ["solve", str(path), "--out", str(tmp_path / "out"), "--quiet"]):
        assert cli.main(command) == 2
        err = capsys.readouterr().err
        assert "hand.urdf" in err and "'twofinger'" in err, err
        assert str(elsewhere) in err and "ROS_PACKAGE_PATH" in err, err  # the directories searched
        assert "pip install example-robot-data" in err and "GRASPOPT_PACKAGE_PATH" in err, err
        assert "Traceback" not in err
    assert not (tmp_path / "out" / "result.json").exists()


def test_a_malformed_package_name_is_an_error_of_hand_urdf(env):
    for bad in ("package://", "package:///urdf/hand.urdf", "package://twofinger", "package://twofinger/"):
        with pytest.raises(graspopt.ScenarioError) as e:
            graspopt.loads(case1_with_hand(bad))
        assert e.value.field == "hand.urdf", bad


def test_example_robot_data_is_appended_to_the_package_path(monkeypatch):
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed")
    monkeypatch.setenv("GRASPOPT_PACKAGE_PATH", "/first")
    scenario_file._package_path()
    dirs = os.environ["GRASPOPT_PACKAGE_PATH"].split(":")
    assert dirs[0] == "/first" and len(dirs) == 2  # appended: the user's directories come first
    assert (Path(dirs[1]) / "allegro_hand_description/urdf/allegro_right_hand.urdf").is_file()
    scenario_file._package_path()
    assert os.environ["GRASPOPT_PACKAGE_PATH"].split(":") == dirs  # not twice


@pytest.mark.parametrize("layout", ["share/{pkg}", "share/example-robot-data/robots/{pkg}"])
@pytest.mark.parametrize("variable", ["AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"])
def test_the_core_alone_finds_a_package_in_an_install_prefix(tmp_path, env, layout, variable):
    """The C++ reader (no Python appending anything) finds PKG in a prefix's share/PKG (ROS 2) or
    share/example-robot-data/robots/PKG (example-robot-data's layout, a pip wheel's cmeel.prefix among them)."""
    env.delenv("AMENT_PREFIX_PATH", raising=False)
    env.delenv("CMAKE_PREFIX_PATH", raising=False)
    prefix = tmp_path / "prefix"
    where = prefix / layout.format(pkg="twofinger")
    where.parent.mkdir(parents=True)
    package(where.parent)
    (tmp_path / "s.toml").write_text(PKG_TEXT)
    with pytest.raises(graspopt.ScenarioError, match="share/example-robot-data/robots/twofinger"):
        graspopt._core._load_scenario_file(str(tmp_path / "s.toml"))  # not found yet: the message says where it looked
    env.setenv(variable, f"/nonexistent:{prefix}")
    loaded = graspopt._core._load_scenario_file(str(tmp_path / "s.toml"))
    reference = graspopt.loads(case1_with_hand(str(URDF)))
    for a, b in zip(fingers_of(loaded["scenario"]), fingers_of(reference)):
        assert np.allclose(a, b, atol=0)
