"""Continuous refinement of spatial grasps (issue 16, the spatial half): the palm's position (and, when
asked, its rotation vector) and each contact's two coordinates in the plane of its face.

Checked against things independent of the refinement's own arithmetic: central differences of the
vertex values (each a fresh step 1 and LP sweep) for the LP-dual gradients, a scenario file written here
with the refined contacts as its candidates (load, step 1 and Subproblem 1 through `graspopt.evaluate`),
and the planar refinement of the same Case I (planar step 1, planar side parametrisation), which the
spatial Case I must reproduce: its fingers' joints are along z, so every out-of-plane parameter is pinned.

Two scenarios, both tests/test_spatial_results.py's small spatial Case I (3 × 3 bases around its
optimum, the aligned 4-sided pyramid):
- as it is (planar two-link fingers), for the embedded check;
- "reaching": each finger gets a roll joint first (a 0.01 m link along the palm's x, axis x), the mounts
  moved so that the other joints sit where they were. At roll 0 it is the same hand; the roll lets the
  fingertip leave the plane, so the palm's z, its rotation and the contacts' out-of-plane coordinates
  all move and have gradients.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

import graspopt
from graspopt import cli
from graspopt.result_json import refined_json

from test_cli import small_toml, validate
from test_spatial_results import BASE_X, BASE_Y, small_spatial

ROLL = 0.01


def load(description: dict, tmp_path, name: str):
    path = tmp_path / f"{name}.toml"
    path.write_text(graspopt.dump(description))
    return graspopt.load_file(str(path)).scenario


def reaching(description: dict) -> dict:
    d = copy.deepcopy(description)
    hand = d["hand"]
    spacing = hand.pop("base")["spacing"]
    first_joints = [-spacing / 2, spacing / 2]
    for x, finger in zip(first_joints, hand["fingers"]):
        finger["mount"] = [[1, 0, 0, x - ROLL], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        finger["links"] = [{"tip": [ROLL, 0, 0], "axis": [1, 0, 0], "mass": 0.001, "inertia": "rod",
                            "lower": -0.5, "upper": 0.5}] + finger["links"]
    hand["base_segments"] = [[[first_joints[0], 0, 0], [first_joints[1], 0, 0]]]
    d["name"] = "case1-3d-reaching"
    return d


@pytest.fixture(scope="module")
def spatial(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("refine_spatial")
    description = small_spatial(4)
    sc = load(description, tmp, "case1-3d")
    return description, sc, graspopt.solve(sc)


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("refine_reach")
    description = reaching(small_spatial(4))
    sc = load(description, tmp, "reaching")
    # A fingertip grasp of the grid (no enveloping link, so the base moves too): the symmetric pair at
    # mid-height (points 10 and 30), from the base grid's middle.
    candidate = graspopt.Candidate([0.01, -0.065, 0.0], [10, 30])
    ev = graspopt.evaluate(sc, candidate)
    assert ev.feasible, ev.reason
    assert not ev.enveloping
    return description, sc, ev


def fd_check(problem, theta, h=1e-5):
    """The LP-dual gradient of every vertex value and of their max against central differences."""
    v = problem.value(theta, True)
    assert v["feasible"], v["reason"]
    g = np.asarray(v["gradient"])
    values = np.asarray(v["values"])
    worst = int(np.argmax(values))
    unique_max = np.sort(values)[-2] < values[worst] - 1e-9
    checked = total = 0
    for k in range(len(theta)):
        tp, tm = theta.copy(), theta.copy()
        tp[k] += h
        tm[k] -= h
        vp, vm = problem.value(tp), problem.value(tm)
        assert vp["feasible"] and vm["feasible"], (problem.names[k], vp["reason"], vm["reason"])
        fp, fm = np.asarray(vp["values"]), np.asarray(vm["values"])
        fd = (fp - fm) / (2 * h)
        kink = np.abs(fp + fm - 2 * values) / h
        smooth = kink <= 1e-4 * (1 + np.abs(fd))
        total += len(values)
        checked += int(smooth.sum())
        np.testing.assert_allclose(g[smooth, k], fd[smooth], atol=1e-4, rtol=1e-4, err_msg=problem.names[k])
        if unique_max and smooth[worst]:  # the candidate's max: the gradient of its worst vertex
            fd_max = (vp["rho"] - vm["rho"]) / (2 * h)
            assert g[worst, k] == pytest.approx(fd_max, rel=1e-4, abs=1e-4), problem.names[k]
    return checked, total


def test_spatial_parameters_and_their_charts(reach):
    _, sc, ev = reach
    problem = graspopt.RefineProblem(sc, ev, rotation_box=0.05)
    assert problem.names == ["base x", "base y", "base z", "palm rotation x", "palm rotation y", "palm rotation z",
                             "finger 1 contact u", "finger 1 contact v", "finger 2 contact u", "finger 2 contact v"]
    start, lo, hi = (np.asarray(a) for a in (problem.start, problem.lower, problem.upper))
    # Base: ± the grid step (5 mm) on x and y; z has a single value: the finest other step.
    assert hi[:3] - start[:3] == pytest.approx([0.005] * 3, abs=1e-15)
    assert start[:3] == pytest.approx(ev.candidate.base, abs=0)
    assert hi[3:6] == pytest.approx([0.05] * 3) and lo[3:6] == pytest.approx([-0.05] * 3)
    # Contacts: on the box's side faces x = ∓0.025 (0.1 tall, 0.03 deep), u along the long edge; the
    # bounds keep 1e-3 of 0.1 from the face's edges, measured from the grid point.
    g = problem.grasp_at(problem.start)
    for i, c in enumerate(g.contacts):
        grid_point = np.asarray(sc.object.candidates[ev.candidate.points[i]].point)
        assert np.asarray(c.point) == pytest.approx(grid_point, abs=1e-15)
        assert np.asarray(c.normal) == pytest.approx([1.0 if i == 0 else -1.0, 0, 0], abs=1e-15)
        u_lo, v_lo = lo[6 + 2 * i: 8 + 2 * i]
        u_hi, v_hi = hi[6 + 2 * i: 8 + 2 * i]
        assert sorted([-u_lo, u_hi]) == pytest.approx(sorted([0.05 - 1e-4 + grid_point[1], 0.05 - 1e-4 - grid_point[1]]))
        assert (v_lo, v_hi) == pytest.approx((-0.015 + 1e-4, 0.015 - 1e-4))
        moved = problem.grasp_at(np.where(np.arange(len(start)) == 7 + 2 * i, 0.01, start)).contacts[i].point
        assert abs(moved[2] - grid_point[2]) == pytest.approx(0.01)  # v is out of the plane
    C, d = problem.linear_constraints
    assert C.shape[0] == 0  # a rectangle's edges are the box


def movable(problem, h=1e-6):
    """Hold what cannot move at the start (as refine() does): both neighbours infeasible."""
    for k in reversed(range(len(problem.names))):
        if not any(problem.value(np.asarray(problem.start) + s * h * (np.arange(len(problem.start)) == k))["feasible"]
                   for s in (1.0, -1.0)):
            problem.fix(k)
    return problem


@pytest.fixture(scope="module")
def enveloping(reach):
    """The reaching hand on Case I's grid optimum (finger 1 envelops the box's edge): three contacts, so
    finger 2's contact may leave the plane (a two-contact grasp cannot: the required moment about z has a
    component along a tilted contact line, which no pair of point contacts resists)."""
    _, sc, _ = reach
    points = [int(np.argmin([np.linalg.norm(np.asarray(c.point) - q) for c in sc.object.candidates]))
              for q in ([-0.025, 0.0125, 0], [0.025, -0.0025, 0])]
    ev = graspopt.evaluate(sc, graspopt.Candidate([0.01, -0.065, 0.0], points))
    assert ev.feasible and ev.enveloping, ev.reason
    return ev


def test_vertex_gradients_match_central_differences(reach, enveloping):
    """Every spatial parameter kind (palm position, rotation vector, both face coordinates) at random
    feasible points around a fingertip grasp and an enveloping one; every parameter that can move at
    either is checked, and together they are all but finger 1's v (held at both: see `enveloping`)."""
    _, sc, tip = reach
    rng = np.random.default_rng(16)
    covered = set()
    for ev in (tip, enveloping):
        problem = movable(graspopt.RefineProblem(sc, ev, rotation_box=0.05))
        assert problem.value(problem.start, True)["feasible"]
        points = checked = total = 0
        for _ in range(12):
            if points == 2:
                break
            theta = np.clip(np.asarray(problem.start) + rng.uniform(-5e-4, 5e-4, len(problem.start)),
                            problem.lower, problem.upper)
            if not problem.value(theta)["feasible"]:
                continue
            points += 1
            c, t = fd_check(problem, theta)
            checked += c
            total += t
        assert points == 2, "too few feasible random points"
        assert checked >= total / 2, "most vertices must be smooth there"
        covered |= set(problem.names)
    every = {"base x", "base y", "base z", "palm rotation x", "palm rotation y", "palm rotation z",
             "finger 1 contact u", "finger 1 contact v", "finger 2 contact u", "finger 2 contact v"}
    assert every - covered == {"finger 1 contact v"}


def verify_by_file(description: dict, refined, tmp_path):
    """ρ of the refined grasp from a scenario file holding its contacts as the only candidates."""
    d = copy.deepcopy(description)
    d["object"]["candidates"] = [{"point": [float(x) for x in c.point], "normal": [float(x) for x in c.normal]}
                                 for c in refined.grasp.contacts]
    d["search"]["bases"] = [[float(x) for x in refined.grasp.base]]
    sc = load(d, tmp_path, "verify")
    rotation = np.asarray(refined.grasp.rotation)
    return graspopt.evaluate(sc, graspopt.Candidate(list(refined.grasp.base), [0, 1], rotation))


def test_reaching_grasp_refines_below_the_grid_and_verifies(reach, tmp_path):
    description, sc, ev = reach
    refined = graspopt.refine(sc, ev, rotation_box=0.05, max_evaluations=25)  # a few steps: test time
    assert refined.verified and refined.refined, refined.reason
    assert refined.rho <= refined.grid_rho == ev.rho
    check = verify_by_file(description, refined, tmp_path)
    assert check.feasible, check.reason  # step 1 at every pose
    assert check.rho == pytest.approx(refined.rho, rel=1e-12)
    # Each contact stays on its face (x = ∓0.025, inside its 0.1 × 0.03 rectangle), normal held.
    for i, c in enumerate(refined.grasp.contacts):
        assert c.point[0] == pytest.approx(-0.025 if i == 0 else 0.025, abs=1e-15)
        assert abs(c.point[1]) < 0.05 and abs(c.point[2]) < 0.015
    R = np.asarray(refined.grasp.rotation)
    assert R.T @ R == pytest.approx(np.eye(3), abs=1e-12)
    # result.json's refined block for a spatial result: 3-vectors, valid against the schema.
    block = refined_json(sc, refined)
    assert len(block["base"]) == 3 and all(len(t) == 3 for t in block["fingertips"])
    print(f"reaching grasp: grid {refined.grid_rho:.6f} -> {refined.rho:.6f} ({refined.evaluations} evaluations)")


def test_a_grasp_step1_refuses_is_never_reported(reach, tmp_path):
    description, sc, ev = reach
    problem = graspopt.RefineProblem(sc, ev, base_box=0.05)
    far = np.asarray(problem.start).copy()
    far[:2] = np.asarray(problem.lower)[:2]  # 5 cm off: the fingers cannot reach
    v = problem.value(far, True)
    assert not v["feasible"] and "step 1" in v["reason"]
    off = np.asarray(problem.start).copy()
    off[4] = problem.upper[4] + 1e-3  # the first contact's v past its face's edge: refused before step 1
    assert "leaves its face" in problem.value(off)["reason"]
    refined = graspopt.refine(sc, ev, base_box=0.05, rotation_box=0.1, max_evaluations=15)
    assert refined.verified
    if refined.refined:
        assert verify_by_file(description, refined, tmp_path).feasible


def test_embedded_case1_reaches_the_planar_refinement(spatial, tmp_path):
    """The spatial Case I (z-axis joints) refines as the planar Case I does: every out-of-plane parameter is
    pinned (a fingertip off the fingers' plane is unreachable), the base by the enveloping finger, and the
    two in-face coordinates reach the planar refinement's ρ from the same grid optimum."""
    description, sc, result = spatial
    planar_sc = graspopt.load_file(str(small_toml(tmp_path, base_x=BASE_X, base_y=BASE_Y))).scenario
    planar = graspopt.solve(planar_sc)
    assert result.rho == pytest.approx(planar.rho, rel=1e-9)
    planar_refined = graspopt.refine(planar_sc, planar)
    refined = graspopt.refine(sc, result)
    assert planar_refined.refined and refined.refined, (planar_refined.reason, refined.reason)
    assert sorted(refined.fixed) == sorted(["base x", "base y", "base z", "finger 1 contact v", "finger 2 contact v"])
    assert refined.rho <= result.rho
    # Both are SLSQP's best point within the same trust-region rules; their charts differ (u from the grid
    # point, possibly reversed, against the arc from a side's first vertex), so the runs differ in round-off.
    assert refined.rho == pytest.approx(planar_refined.rho, rel=1e-6)
    assert refined.rho == pytest.approx(0.298267, abs=5e-7)  # docs/decisions.md's planar Case I refined
    for c, p in zip(refined.grasp.contacts, planar_refined.grasp.contacts):
        assert np.asarray(c.point) == pytest.approx([*np.asarray(p.point)[:2], 0.0], abs=1e-6)
    assert verify_by_file(description, refined, tmp_path).rho == pytest.approx(refined.rho, rel=1e-12)


def test_cli_refine_spatial_writes_a_3d_block_and_no_refined_figure(tmp_path):
    """`solve --refine` on a spatial file: the refined block in 3-D, valid against the schema; grasp.html
    and grasp.png as without --refine, and no refined.png (planar only)."""
    path = tmp_path / "case1-3d.toml"
    description = small_spatial(4)
    description["search"]["bases"] = [[0.01, -0.065, 0.0]]  # the grid optimum's base alone: a quick solve
    path.write_text(graspopt.dump(description))
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet", "--no-bracket", "--refine"]) == 0
    import json
    data = json.loads((out / "result.json").read_text())
    validate(data)
    ref = data["refined"]
    assert ref["refined"] and ref["verified"] and ref["rho"] <= data["rho"]
    assert len(ref["base"]) == 3 and all(len(t) == 3 for t in ref["fingertips"])
    assert ref["palm"]["position"] == ref["base"] and np.shape(ref["palm"]["rotation"]) == (3, 3)  # as optimum.palm
    assert not (out / "refined.png").exists()
    assert (out / "grasp.png").exists()


def test_a_face_that_is_no_rectangle_keeps_its_contact_inside(tmp_path):
    """The box made a polyhedron whose side faces x = ∓0.025 are trapezoids (0.03 deep at the bottom, 0.02 at
    the top): u runs along a slanted edge, so the box of (u, v) no longer implies the face, and the edges it
    leaves are linear constraints. Checked against the trapezoid written here: C θ ≤ d exactly when the
    contact is at least the margin inside every edge of the face."""
    d = small_spatial(4)
    top, bottom = 0.01, 0.015
    corners = [[x, y, z * (top if y > 0 else bottom)] for x in (-0.025, 0.025) for y in (-0.05, 0.05) for z in (-1, 1)]
    d["object"] = dict(d["object"], shape="polyhedron", vertices=corners)
    d["object"].pop("size")
    # The mid-height pair only: the solid's centroid (its Σ_O) lies below the box's, so points near the
    # bottom would be off the shifted surface.
    d["object"]["candidates"] = [d["object"]["candidates"][k] for k in (10, 30)]
    sc = load(d, tmp_path, "trapezoid")
    ev = graspopt.evaluate(sc, graspopt.Candidate([0.01, -0.065, 0.0], [0, 1]))
    assert ev.feasible, ev.reason
    problem = graspopt.RefineProblem(sc, ev)
    C, dd = problem.linear_constraints
    assert C.shape[0] >= 2  # at least a slanted edge and a vertical one per face are not the box's
    # The face in Σ_O (the centroid is on x = 0 and z = 0 by symmetry; only y moves).
    vertices = np.asarray(sc.object.surface[0])  # (vertices, triangles)
    y_lo, y_hi = vertices[:, 1].min(), vertices[:, 1].max()
    margin = 1e-3 * np.hypot(y_hi - y_lo, bottom - top)  # side_margin × the longest edge (a slanted one)

    def inside(p):
        """At least `margin` inside the trapezoid |z| ≤ bottom + (top − bottom)(y − y_lo)/(y_hi − y_lo)."""
        slope = (top - bottom) / (y_hi - y_lo)
        to_slant = (bottom + slope * (p[1] - y_lo) - abs(p[2])) / np.hypot(1.0, slope)
        return min(to_slant, p[1] - y_lo, y_hi - p[1]) >= margin

    rng = np.random.default_rng(3)
    lo, hi = np.asarray(problem.lower), np.asarray(problem.upper)
    agree = outside = 0
    for _ in range(2000):
        theta = rng.uniform(lo, hi)
        by_rows = bool(np.all(C @ theta <= dd + 1e-15))
        by_hand = all(inside(np.asarray(c.point)) for c in problem.grasp_at(theta).contacts)
        if abs(max(C @ theta - dd)) < 1e-12:
            continue  # on an edge of the region: either answer
        agree += by_rows == by_hand
        outside += not by_hand
    assert agree >= 1990 and outside > 100
    refined = graspopt.refine(sc, ev, max_evaluations=15)
    assert refined.verified
    assert all(inside(np.asarray(c.point)) for c in refined.grasp.contacts)
