"""The arm's accelerations of the hand (issue 25; docs/decisions.md, "Accelerations the arm gives the
hand"): `[required.palm_accelerations]`. In the palm's frame a palm acceleration a is a fictitious gravity
−a on the object and on every finger link alike, so every REFS vertex (w, g̃) with every a_h is the vertex
(w + m (a_h, 0), g̃ − a_h). Checked against the claim a user can verify without our model: a palm
accelerating upwards at a holds exactly what gravity g + a asks of a palm at rest (object and fingers)."""

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt import _core
from test_spatial_results import small_spatial

REPO = Path(__file__).resolve().parents[1]
G = 9.81


def planar_case1(**search):
    """Case I on the 3 × 3 bases around its optimum, REFS one vertex: gravity straight down (−y)."""
    d = tomllib.loads((REPO / "examples" / "paper-case1.toml").read_text())
    d["search"]["base_x"] = {"min": 0.005, "max": 0.015, "step": 0.005}
    d["search"]["base_y"] = {"min": -0.07, "max": -0.06, "step": 0.005}
    d.pop("reference", None)
    return d


def solve(d):
    return graspopt.solve(graspopt.build(d), threads=1)


def test_an_upward_palm_acceleration_is_more_gravity_planar():
    base = planar_case1()
    m = graspopt.build(base).object.mass
    a = 3.0
    # At rest under gravity g + a: the fingers supply m (g + a) upwards, every link weighs (g + a).
    heavier = copy.deepcopy(base)
    heavier["required"]["wrenches"] = {"vertices": [{"wrench": [0.0, m * (G + a), 0.0], "gravity": [0.0, -(G + a)]}]}
    # Accelerated upwards at a under gravity g.
    moving = copy.deepcopy(base)
    moving["required"]["wrenches"] = {"vertices": [{"wrench": [0.0, m * G, 0.0], "gravity": [0.0, -G]}]}
    moving["required"]["palm_accelerations"] = {"vertices": [[0.0, a]]}
    r1, r2 = solve(heavier), solve(moving)
    assert r1.status == r2.status == "optimal"
    assert r2.rho == pytest.approx(r1.rho, rel=1e-12)
    assert r2.optimum.candidate.points == r1.optimum.candidate.points
    assert np.allclose(r2.optimum.candidate.base, r1.optimum.candidate.base)
    # and it costs: ρ grows over the palm at rest
    still = copy.deepcopy(moving)
    still["required"].pop("palm_accelerations")
    assert solve(still).rho < r2.rho - 1e-6


def test_an_upward_palm_acceleration_is_more_gravity_spatial():
    base = small_spatial(4)
    m = graspopt.build(base).object.mass
    a = 2.5
    heavier = copy.deepcopy(base)
    heavier["required"]["wrenches"] = {"gravity_cap": {"count": 1, "cap_angle": 0.0, "up": [0.0, 1.0, 0.0], "g": G + a}}
    moving = copy.deepcopy(base)
    moving["required"]["wrenches"] = {"gravity_cap": {"count": 1, "cap_angle": 0.0, "up": [0.0, 1.0, 0.0], "g": G}}
    moving["required"]["palm_accelerations"] = {"vertices": [[0.0, a, 0.0]]}
    r1, r2 = solve(heavier), solve(moving)
    assert r2.rho == pytest.approx(r1.rho, rel=1e-12)
    assert r2.optimum.candidate.points == r1.optimum.candidate.points
    assert m > 0


def test_every_refs_vertex_meets_every_palm_acceleration():
    """The combined vertices written out by hand: ξ outer, h inner; (w + m (a, 0), g̃ − a)."""
    d = planar_case1()
    d["required"]["wrenches"] = {"vertices": [{"wrench": [1.0, 2.0, 0.5], "gravity": [0.0, -G]},
                                              {"wrench": [-1.0, 4.0, 0.0], "gravity": [0.5, -G]}]}
    d["required"]["palm_accelerations"] = {"vertices": [[0.0, 1.0], [2.0, 0.0], [0.0, -1.0]]}
    s = graspopt.build(d)
    m = s.object.mass
    for per_pose in s.sets.wrenches:
        assert len(per_pose) == 6
        for xi, (w, g) in enumerate([([1.0, 2.0, 0.5], [0.0, -G, 0.0]), ([-1.0, 4.0, 0.0], [0.5, -G, 0.0])]):
            for h, acc in enumerate([[0.0, 1.0], [2.0, 0.0], [0.0, -1.0]]):
                v = per_pose[3 * xi + h]
                assert np.allclose(v.wrench, [w[0] + m * acc[0], w[1] + m * acc[1], w[2]], atol=1e-15)
                assert np.allclose(v.gravity, [g[0] - acc[0], g[1] - acc[1], 0.0], atol=1e-15)
    # the library's function, on the REFS without them, gives the same
    d["required"].pop("palm_accelerations")
    plain = graspopt.build(d).sets.wrenches
    again = _core.with_palm_accelerations(plain, [np.array([0.0, 1.0]), np.array([2.0, 0.0]), np.array([0.0, -1.0])], m, 3)
    assert all(np.array_equal(a.wrench, b.wrench) and np.array_equal(a.gravity, b.gravity)
               for pa, pb in zip(again, s.sets.wrenches) for a, b in zip(pa, pb))


def test_no_palm_accelerations_leave_the_problem_as_it_was():
    d = planar_case1()
    s0 = graspopt.build(d)
    d["required"]["palm_accelerations"] = {"vertices": [[0.0, 0.0]]}
    s1 = graspopt.build(d)
    assert [len(p) for p in s1.sets.wrenches] == [len(p) for p in s0.sets.wrenches]
    assert all(np.array_equal(a.wrench, b.wrench) and np.array_equal(a.gravity, b.gravity)
               for p0, p1 in zip(s0.sets.wrenches, s1.sets.wrenches) for a, b in zip(p0, p1))


@pytest.mark.parametrize("table, field, says", [
    ({"vertices": [[0.0, 1.0, 2.0]]}, "required.palm_accelerations.vertices[0]", "2"),
    ({"vertices": []}, "required.palm_accelerations.vertices", "at least 1"),
    ({"vertices": [[0.0, 1e12]]}, "required.palm_accelerations.vertices[0][1]", "at most 1000000000.0"),
    ({"vertices": [[0.0, 1.0]], "angular": [[0.0, 0.0, 1.0]]}, "required.palm_accelerations", "angular"),
])
def test_bad_palm_accelerations_are_refused_by_name(table, field, says):
    d = planar_case1()
    d["required"]["palm_accelerations"] = table
    with pytest.raises(graspopt.ScenarioError) as e:
        graspopt.build(d)
    assert field in str(e.value) and says in str(e.value), str(e.value)


def test_a_description_with_palm_accelerations_round_trips():
    d = planar_case1()
    d["required"]["palm_accelerations"] = {"vertices": [[0.0, 1.5], [0.5, 0.0]]}
    text = graspopt.dump(d)
    assert "[required.palm_accelerations]" in text
    s = graspopt.loads(text)
    assert len(s.sets.wrenches[0]) == 33 * 2
