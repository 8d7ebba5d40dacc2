"""Every file a scenario names is read only if it is a regular file of bounded size (issue 24): a FIFO as
`hand.urdf` or `object.file` blocked the loader forever, and `hand.urdf = "/dev/zero"` read until memory ran
out. Each is now refused at load time, naming the field and what the path is, within seconds."""

import os
import time
import tomllib
from pathlib import Path

import pytest

import graspopt
from conftest import urdf_case1_text
from graspopt import ScenarioError

REPO = Path(__file__).resolve().parents[1]


def load_within_seconds(path: Path, match: str):
    t0 = time.monotonic()
    with pytest.raises(ScenarioError, match=match):
        graspopt.load(path)
    assert time.monotonic() - t0 < 5


def test_the_urdf_case_loads(tmp_path):
    """The scenario of these tests is valid with a real URDF: the refusals below are the file's alone."""
    (tmp_path / "hand.urdf").write_bytes((REPO / "tests/data/planar_two_finger_hand.urdf").read_bytes())
    (tmp_path / "s.toml").write_text(urdf_case1_text("hand.urdf"))
    graspopt.load(tmp_path / "s.toml")


@pytest.mark.parametrize("kind", ["fifo", "device", "directory"])
def test_hand_urdf_must_be_a_regular_file(tmp_path, kind):
    target = tmp_path / "hand.urdf"
    if kind == "fifo":
        os.mkfifo(target)
        expected = "is not a regular file"
    elif kind == "device":  # a private node with /dev/zero's numbers: reading it never ends
        try:
            os.mknod(target, 0o600 | 0o020000, os.makedev(1, 5))
        except PermissionError:
            pytest.skip("making a device node needs root")
        expected = "is not a regular file"
    else:
        target.mkdir()
        expected = "is a directory"
    (tmp_path / "s.toml").write_text(urdf_case1_text("hand.urdf"))
    load_within_seconds(tmp_path / "s.toml", rf"hand\.urdf.*{expected}, expected a URDF file")


def test_object_file_must_be_a_regular_file(tmp_path):
    text = (REPO / "examples/mug.toml").read_text()
    assert 'file = "mug.obj"' in text
    os.mkfifo(tmp_path / "mug.obj")
    (tmp_path / "mug.toml").write_text(text)
    load_within_seconds(tmp_path / "mug.toml", r"object\.file.*is not a regular file, expected a mesh file")


def cube_stl(size: float) -> str:
    """A closed cube as ASCII STL: 12 facets, each with its own three corners and its face's normal."""
    h = size / 2
    corners = [(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    quads = [((0, 1, 3, 2), (-1, 0, 0)), ((4, 6, 7, 5), (1, 0, 0)), ((0, 4, 5, 1), (0, -1, 0)),
             ((2, 3, 7, 6), (0, 1, 0)), ((0, 2, 6, 4), (0, 0, -1)), ((1, 5, 7, 3), (0, 0, 1))]
    lines = ["solid cube"]
    for (a, b, c, d), n in quads:
        for tri in ((a, b, c), (a, c, d)):
            lines.append(f"facet normal {n[0]} {n[1]} {n[2]}\n outer loop")
            lines += [f"  vertex {corners[i][0]} {corners[i][1]} {corners[i][2]}" for i in tri]
            lines.append(" endloop\nendfacet")
    return "\n".join(lines + ["endsolid cube"]) + "\n"


def test_a_closed_stl_mesh_is_joined_and_loads_as_an_object(tmp_path):
    """Issue 26: a closed STL mesh was refused ("the mesh is not closed") while the same mesh as OBJ loads:
    its triangles' corners are now joined where they coincide."""
    (tmp_path / "cube.stl").write_text(cube_stl(0.06))
    vertices, triangles = graspopt.load_mesh(str(tmp_path / "cube.stl"))
    assert len(vertices) == 8 and len(triangles) == 12  # 36 corners joined into the cube's 8
    d = tomllib.loads((REPO / "examples/mug.toml").read_text())
    d["object"] = {"shape": "mesh", "file": str(tmp_path / "cube.stl"), "mass": 0.3, "friction": 0.6,
                   "candidates": {"spacing": 0.03}}
    scenario = graspopt.build(d, source="cube.toml")
    assert len(scenario.object.candidates) > 0
