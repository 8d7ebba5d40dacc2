"""Unit slips that load without error are warned about with the figure that looks wrong (issue 26), and the
examples, which are right, give no warning. The figures in the messages are the slips' own (a 40 m box, a
base 50 m away, a 150 kg object, μ = 30, a 35 rad limit): written here, not read back from the program."""

from pathlib import Path

import pytest

import graspopt
from graspopt import cli
from graspopt.scale_check import scale_warnings

REPO = Path(__file__).resolve().parents[1]
CASE1 = (REPO / "examples/paper-case1.toml").read_text()


@pytest.mark.parametrize("example", sorted(p.name for p in (REPO / "examples").glob("*.toml")))
def test_the_examples_give_no_warning(example):
    assert scale_warnings(graspopt.load(REPO / "examples" / example)) == []


@pytest.mark.parametrize("old,new,expected", [
    ("width = 0.05", "width = 40.0", "the object is 40 m across and the hand spans 0.115 m"),
    ("base_x = { min = -0.05, max = 0.05, step = 0.005 }", "base_x = { min = -50.0, max = 50.0, step = 5.0 }",
     "a base position is 50 m from the object"),  # |(50, -0.155)|
    ("weight = 4.0", "weight = 1470.0", "the object's mass is 150 kg, over 100 times the hand's links' (0.1 kg)"),
    ("friction = 0.5", "friction = 30.0", "friction μ = 30, above 2"),
    ('upper = "pi"', "upper = 35.0", "finger 1 (finger 1) joint 1: limits [1.57, 35] rad go beyond ±2π"),
])
def test_each_slip_is_warned_with_its_figure(tmp_path, capsys, old, new, expected):
    assert old in CASE1
    path = tmp_path / "slip.toml"
    path.write_text(CASE1.replace(old, new, 1))
    assert cli.main(["validate", str(path)]) == 0  # a warning, not a refusal
    err = capsys.readouterr().err
    assert f"graspopt: warning: {path}: {expected}" in err, err
