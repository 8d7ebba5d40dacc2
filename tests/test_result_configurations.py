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


def _obj_centroid(path: Path) -> np.ndarray:
    """The centre of mass of a closed triangle mesh of uniform density, from its OBJ text (signed tetrahedra
    from the origin): independent of the core's mass properties."""
    vertices, faces = [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        if parts and parts[0] == "v":
            vertices.append([float(x) for x in parts[1:4]])
        elif parts and parts[0] == "f":
            faces.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
    v = np.array(vertices)
    volume, moment = 0.0, np.zeros(3)
    for f in faces:
        for k in range(1, len(f) - 1):  # a polygon as a fan of triangles
            a, b, c = v[f[0]], v[f[k]], v[f[k + 1]]
            dv = np.dot(a, np.cross(b, c)) / 6.0
            volume += dv
            moment += dv * (a + b + c) / 4.0
    return moment / volume


def test_result_json_says_where_the_object_frame_is(tmp_path):
    """The mug (a mesh) is moved to its centre of mass: result.json's object_frame.offset is that centre in the
    OBJ file's frame (computed here from the file); a box stays where it is (no object_frame)."""
    from graspopt import cli
    mug = REPO / "examples/mug.toml"
    out = tmp_path / "mug"
    assert cli.main(["solve", str(mug), "--out", str(out), "--quiet", "--no-figures", "--no-bracket"]) == 0
    data = __import__("json").loads((out / "result.json").read_text())
    validate(data)
    assert np.allclose(data["object_frame"]["offset"], _obj_centroid(REPO / "examples/mug.obj"), atol=1e-6)
    assert np.allclose(data["object_frame"]["offset"], [0.0062, 0.0, 0.0414], atol=1e-4)  # the file's comment
    assert graspopt.load_file(str(REPO / "examples/paper-case1.toml")).object_offset.tolist() == [0.0, 0.0, 0.0]
