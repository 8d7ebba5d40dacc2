"""What result.json tells a controller (issue 26): each finger's joint names and kinds, and its joint angles at
every pose of S_B (`optimum.configurations`), checked by forward kinematics: at each pose the fingertip the
angles give is the candidate point carried by that pose."""

import importlib.metadata
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.result_json import joint_names, result_dict
from test_cli import validate
from test_spatial_results import small_spatial

REPO = Path(__file__).resolve().parents[1]


def _fingertips_match(scenario, data, result):
    """Each configuration's fingertip (forward kinematics from the palm) is the pose's contact point."""
    palm = np.asarray(result.optimum.candidate.palm)
    for p, pose in enumerate(scenario.poses):
        for i, finger in enumerate(scenario.hand.fingers):
            q = np.array(data["optimum"]["configurations"][p][i])
            tip = finger.link_points(q, palm)[-1] if scenario.hand.urdf is None else None  # mount included
            if tip is None:
                continue
            point = scenario.object.candidates[data["optimum"]["points"][i]].point
            target = (np.asarray(pose) @ np.append(point, 1.0))[:3]
            assert np.allclose(tip, target, atol=1e-7), (p, i, tip, target)


def test_case1_configurations_at_every_pose(case1):
    result = graspopt.solve(case1, threads=1)
    data = result_dict(case1, result, reference=(None, None))
    validate(data)
    opt = data["optimum"]
    assert len(opt["configurations"]) == len(case1.poses) == 5
    assert all(len(c) == 2 and all(len(q) == 2 for q in c) for c in opt["configurations"])
    assert opt["joint_names"] == [["finger 1 joint 1", "finger 1 joint 2"], ["finger 2 joint 1", "finger 2 joint 2"]]
    assert opt["joint_kinds"] == [["revolute"] * 2] * 2
    # pose 2 turns by 0: it is B_r, and its angles are joint_angles
    assert np.allclose(np.asarray(case1.poses[2]), np.eye(4)) and opt["configurations"][2] == opt["joint_angles"]
    assert opt["configurations"][0] != opt["configurations"][4]  # the fingers follow the object
    _fingertips_match(case1, data, result)


def test_spatial_configurations_at_every_pose(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(graspopt.dump(small_spatial(8)))
    s = graspopt.load(path)
    result = graspopt.solve(s, threads=1)
    data = result_dict(s, result, reference=(None, None))
    validate(data)
    assert len(data["optimum"]["configurations"]) == len(s.poses)
    _fingertips_match(s, data, result)


def test_a_urdf_hand_names_its_joints_as_its_urdf_does():
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (scripts/setup.sh installs it)")
    s = graspopt.load(REPO / "examples/allegro-box.toml")
    names = joint_names(s)
    assert names[0] == ["joint_0.0", "joint_1.0", "joint_2.0", "joint_3.0"]
    assert [len(n) for n in names] == [f.joints for f in s.hand.fingers]
