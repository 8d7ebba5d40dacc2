"""A spatial scenario file from end to end through the command line: the
paper's Case I written as `space = "spatial"` (z-axis joints, a box 3 cm
deep, the planar file's candidates, bases and sets lifted to 3-D, an aligned
4-sided inscribed pyramid, whose section in the plane is the planar cone)
solves to the planar answer: the same feasible count, optimum and ρ. The two
runs share no step-1 code (planar_step1 against spatial_step1) and read
different file formats, so agreement checks both."""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest

import graspopt
from graspopt import cli

from test_cli import REPO, validate

CASE1 = REPO / "examples" / "paper-case1.toml"


def spatial_case1(depth: float = 0.03) -> dict:
    """The description of Case I in the spatial format, from the planar file and its loaded scenario."""
    d = tomllib.loads(CASE1.read_text())
    sc = graspopt.load_file(str(CASE1)).scenario
    o = d["object"]
    pivot = [*d["workspace"]["rotation"]["about"], 0.0]
    s = dict(d, space="spatial", name="case1-3d")
    s.pop("reference")
    s["object"] = {"shape": "box", "size": [o["width"], o["height"], depth], "mass": sc.object.mass,
                   "friction": o["friction"],
                   "candidates": [{"point": [float(x) for x in c.point], "normal": [float(x) for x in c.normal]}
                                  for c in sc.object.candidates]}
    s["workspace"] = {"rotation": {"axis": [0, 0, 1], "about": pivot, "angles": d["workspace"]["rotation"]["angles"]}}
    alphas = d["required"]["accelerations"]["rotation"]["angular_accelerations"]
    # (f_x, f_y, m_z) -> (f_x, f_y, 0, 0, 0, m_z): the same wrench, with the gravity it counteracts
    wrenches = [{"wrench": [float(w.wrench[0]), float(w.wrench[1]), 0.0, 0.0, 0.0, float(w.wrench[2])],
                 "gravity": [float(x) for x in w.gravity]} for w in sc.sets.wrenches[0]]
    s["required"] = {"accelerations": {"rotation": {"axis": [0, 0, 1], "about": pivot, "angular_accelerations": alphas}},
                     "wrenches": {"vertices": wrenches}}
    search = {k: v for k, v in d["search"].items() if k not in ("base_x", "base_y")}
    search["bases"] = [[float(b[0]), float(b[1]), 0.0] for b in np.asarray(sc.search.bases)]
    s["search"] = search
    s["solver"] = dict(d["solver"], cone_sides=4, cone_approximation="inscribed")
    return s


@pytest.fixture(scope="module")
def planar_result():
    return json.loads(_solve(CASE1, "planar").read_text())


_tmp = {}


def _solve(path, name, *options):
    out = _tmp["dir"] / name
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet", "--no-figures", *options]) == 0
    return out / "result.json"


@pytest.fixture(autouse=True, scope="module")
def _module_tmp(tmp_path_factory):
    _tmp["dir"] = tmp_path_factory.mktemp("spatial_cli")


@pytest.fixture(scope="module")
def spatial_result():
    """The spatial Case I solved by the command line, bracket and all (each test that reads it asks for it:
    under pytest-xdist the tests of a module may run in different processes)."""
    path = _tmp["dir"] / "case1-3d.toml"
    path.write_text(graspopt.dump(spatial_case1()))
    return json.loads(_solve(path, "spatial").read_text())


def test_spatial_case1_file_solves_to_the_planar_answer(planar_result, spatial_result):
    data = spatial_result
    validate(data)
    assert data["status"] == "optimal"
    assert data["rho"] == pytest.approx(planar_result["rho"], rel=1e-9, abs=0)
    assert data["rho"] == pytest.approx(0.302161, abs=5e-7)  # docs/paper-examples.md's Case I, as ours
    for key in ("candidates", "feasible", "enveloping"):
        assert data["stats"][key] == planar_result["stats"][key], key
    assert data["stats"]["rejected"] == planar_result["stats"]["rejected"]
    opt, ref = data["optimum"], planar_result["optimum"]
    assert opt["points"] == ref["points"]
    assert np.array(opt["base"]) == pytest.approx([*ref["base"], 0.0], abs=1e-15)
    assert np.array(opt["fingertips"])[:, :2] == pytest.approx(np.array(ref["fingertips"]), abs=1e-15)
    assert np.array(opt["joint_angles"]) == pytest.approx(np.array(ref["joint_angles"]), abs=1e-9)


def test_a_deeper_box_changes_nothing(planar_result):
    """Depth is out of the plane: every contact and link stays at z = 0, so the answer is the same."""
    data_path = _tmp["dir"] / "deep.toml"
    data_path.write_text(graspopt.dump(spatial_case1(depth=0.2)))
    data = json.loads(_solve(data_path, "deep", "--no-bracket").read_text())
    assert data["rho"] == pytest.approx(planar_result["rho"], rel=1e-9, abs=0)


def test_the_bracket_of_the_aligned_four_sided_pyramid_is_closed(planar_result, spatial_result):
    """The aligned 4-sided pyramids bound a contact's in-plane tangential force t by μ n either way (inscribed:
    |t| + |t_z| ≤ μ n; circumscribed: |t| ≤ μ n and |t_z| ≤ μ n), and an out-of-plane force t_z costs no torque
    of these z-axis joints but balances nothing the in-plane sets ask: so both searches give the planar ρ, and
    the command line's bracket (both pyramids solved) has width 0."""
    b = spatial_result["bracket"]
    assert b["sides"] == 4
    assert b["inscribed"] == pytest.approx(planar_result["rho"], rel=1e-9, abs=0)
    assert b["circumscribed"] == pytest.approx(planar_result["rho"], rel=1e-9, abs=0)
    assert b["width"] == pytest.approx(0.0, abs=1e-12)
    assert b["inscribed"] >= b["circumscribed"]  # never inverted by round-off (issue 26): written equal then
    assert b["circumscribed_optimum"]["points"] == planar_result["optimum"]["points"]
