"""A name per finger of a URDF hand (issue 26): `hand.fingers[i].name` renames the finger in every output
(the summary, result.json, the figures, messages), while the URDF still gives its joints' names; without
it the finger is called after its tip link, as before."""

import json
from pathlib import Path

import pytest

import graspopt
from graspopt import cli
from conftest import urdf_case1_text

DATA = Path(__file__).resolve().parent / "data"


def named_text(names):
    text = urdf_case1_text()
    for tip, name in zip(["l_tip", "r_tip"], names):
        if name is not None:
            text = text.replace(f'tip = "{tip}"\n', f'tip = "{tip}"\nname = "{name}"\n')
    return text


def test_names_from_the_file_reach_every_output(tmp_path, capsys):
    s = graspopt.loads(named_text(["left", None]), base_dir=DATA)
    assert [f.name for f in s.hand.fingers] == ["left", "r_tip"]
    assert s.hand.urdf.tips == ["l_tip", "r_tip"]  # the URDF's links are unchanged
    path = tmp_path / "named.toml"
    path.write_text(named_text(["left", "right"]).replace('urdf = "planar_two_finger_hand.urdf"',
                                                          f'urdf = "{DATA / "planar_two_finger_hand.urdf"}"'))
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--no-figures", "--threads", "1"]) == 0
    printed = capsys.readouterr().out
    assert "  left: " in printed and "  right: " in printed and "l_tip:" not in printed
    data = json.loads((out / "result.json").read_text())
    plain = graspopt.loads(urdf_case1_text(), base_dir=DATA)
    from graspopt.result_json import joint_names
    assert data["optimum"]["joint_names"] == joint_names(plain)  # the URDF's joint names either way


def test_the_same_grasp_whatever_the_names():
    a = graspopt.solve(graspopt.loads(named_text(["left", "right"]), base_dir=DATA), threads=1)
    b = graspopt.solve(graspopt.loads(urdf_case1_text(), base_dir=DATA), threads=1)
    assert a.rho == b.rho and a.optimum_index == b.optimum_index


def test_an_empty_name_is_refused_by_field():
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.name"):
        graspopt.loads(named_text([""]), base_dir=DATA)


def test_a_link_hand_keys_stay_refused_with_a_urdf():
    text = named_text([None]).replace('tip = "l_tip"\n', 'tip = "l_tip"\nmount = { x = 0.0, y = 0.0 }\n', 1)
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.mount"):
        graspopt.loads(text, base_dir=DATA)


def test_the_python_spec_takes_a_name():
    hand = graspopt.load_hand(str(DATA / "planar_two_finger_hand.urdf"), palm="palm",
                              fingers=[{"tip": "l_tip", "name": "left"}, "r_tip"])
    assert [f.name for f in hand.fingers] == ["left", "r_tip"]
