"""What a spatial solve gives its users: result.json's bracket and palm, the 3-D
figures, `evaluate` of one palm, and the Python API behind them (solve_bracket,
Object.surface, SearchSpace.palm, Candidate.rotation).

On the paper's Case I written as a spatial file (tests/test_spatial_cli.py's
spatial_case1) around its optimum's base, checked against things computed
here: the planar solve of the same grasps (the exact cone's ρ: in-plane sets
and z-axis joints, so an out-of-plane force costs no torque and helps nothing),
the fingers' forward kinematics written out by hand (two links of 0.05 m on
mounts ±0.015 m from the base), the box's volume from its surface by the
divergence theorem, and a rotation matrix built in the test."""

from __future__ import annotations

import json
import math
import tomllib

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

import graspopt  # noqa: E402
from graspopt import cli, figures3d  # noqa: E402

from test_cli import small_toml, validate  # noqa: E402
from test_spatial_cli import spatial_case1  # noqa: E402

BASE_X = {"min": 0.005, "max": 0.015, "step": 0.005}
BASE_Y = {"min": -0.07, "max": -0.06, "step": 0.005}
MOUNT, LINK = 0.015, 0.05  # examples/paper-case1.toml: spacing 0.03, links of 0.05


def small_spatial(sides: int, **search) -> dict:
    """The spatial Case I on the 3 × 3 bases around its optimum (0.01, −0.065), with an m-sided pyramid."""
    d = spatial_case1()
    xs = np.arange(BASE_X["min"], BASE_X["max"] + 1e-12, BASE_X["step"])
    ys = np.arange(BASE_Y["min"], BASE_Y["max"] + 1e-12, BASE_Y["step"])
    d["search"]["bases"] = [[float(x), float(y), 0.0] for x in xs for y in ys]
    d["search"].update(search)
    d["solver"]["cone_sides"] = sides
    d["name"] = f"case1-3d-{sides}"
    return d


@pytest.fixture(scope="module")
def planar_rho(tmp_path_factory):
    path = small_toml(tmp_path_factory.mktemp("planar"), base_x=BASE_X, base_y=BASE_Y)
    result = graspopt.solve(graspopt.load_file(str(path)).scenario)
    assert result.status == "optimal"
    return result.rho


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """The 8-sided spatial Case I solved by the command line, figures and all."""
    tmp = tmp_path_factory.mktemp("spatial8")
    path = tmp / "case1-3d-8.toml"
    path.write_text(graspopt.dump(small_spatial(8)))
    out = tmp / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet"]) == 0
    return path, out, json.loads((out / "result.json").read_text())


def test_the_bracket_holds_the_exact_rho(solved, planar_rho):
    _, _, data = solved
    validate(data)
    b = data["bracket"]
    assert b["sides"] == 8
    assert b["inscribed"] >= planar_rho - 1e-9 >= b["circumscribed"] - 2e-9
    assert b["width"] == pytest.approx(b["inscribed"] - b["circumscribed"], abs=1e-15)
    assert data["rho"] == b["inscribed"]  # the file's (default) model on top: the safe one
    assert b["circumscribed_optimum"]["points"] and len(b["circumscribed_optimum"]["points"]) == 2


def test_no_bracket_and_an_inscribed_file_gives_the_same_top(solved, tmp_path):
    path, _, data = solved
    out = tmp_path / "nb"
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet", "--no-figures", "--no-bracket"]) == 0
    alone = json.loads((out / "result.json").read_text())
    assert "bracket" not in alone
    assert alone["rho"] == data["rho"] and alone["optimum"]["points"] == data["optimum"]["points"]


def test_a_circumscribed_file_keeps_its_model_on_top_with_the_same_bracket(solved, tmp_path):
    _, _, data = solved
    d = small_spatial(8)
    d["solver"]["cone_approximation"] = "circumscribed"
    path = tmp_path / "out8.toml"
    path.write_text(graspopt.dump(d))
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o"), "--quiet", "--no-figures"]) == 0
    other = json.loads((tmp_path / "o" / "result.json").read_text())
    assert other["rho"] == pytest.approx(data["bracket"]["circumscribed"], rel=1e-12)
    assert other["bracket"]["inscribed"] == pytest.approx(data["bracket"]["inscribed"], rel=1e-12)


def test_the_palm_block_is_the_optimum_s_placement(solved):
    _, _, data = solved
    palm = data["optimum"]["palm"]
    assert palm["position"] == data["optimum"]["base"]
    assert np.array(palm["rotation"]) == pytest.approx(np.eye(3), abs=0)


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_palm_orientations_reach_result_json_and_the_api(tmp_path):
    """A quarter turn about z is one of the orientations; the unturned palm is the paper's optimum, so the
    optimum's palm is the identity; SearchSpace.palm(b) is [[R, p], [0, 1]] for every base, position outer."""
    turn = _rot_z(math.pi / 2)
    d = small_spatial(4, orientations=[np.eye(3).tolist(), turn.tolist()])
    path = tmp_path / "turned.toml"
    path.write_text(graspopt.dump(d))
    sc = graspopt.load_file(str(path)).scenario
    positions = np.array(d["search"]["bases"])
    assert len(sc.search.rotations) == 2 * len(positions)
    for b in range(2 * len(positions)):
        P = np.eye(4)
        P[:3, :3], P[:3, 3] = (np.eye(3), turn)[b % 2], positions[b // 2]
        assert np.asarray(sc.search.palm(b)) == pytest.approx(P, abs=1e-15)
    with pytest.raises(IndexError):
        sc.search.palm(2 * len(positions))
    result = graspopt.solve(sc)
    assert np.asarray(result.optimum.candidate.rotation) == pytest.approx(np.eye(3), abs=1e-15)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o"), "--quiet", "--no-figures", "--no-bracket"]) == 0
    data = json.loads((tmp_path / "o" / "result.json").read_text())
    validate(data)
    assert data["rho"] == pytest.approx(result.rho, rel=1e-12)


def test_evaluate_one_palm_gives_the_search_s_value(solved, tmp_path, capsys):
    """evaluate --palm K (the optimum's base in the file's list) and --base X Y Z: Subproblem 1 of that one
    grasp, which must equal the search's ρ (a different path: no bound, no tables)."""
    path, _, data = solved
    bases = np.array(small_spatial(8)["search"]["bases"])
    k = int(np.argmin(np.linalg.norm(bases - np.array(data["optimum"]["base"]), axis=1)))
    points = [str(p) for p in data["optimum"]["points"]]
    for where, figures in ((["--palm", str(k)], []), (["--base", *(repr(float(x)) for x in bases[k])], ["--no-figures"])):
        out = tmp_path / where[0].strip("-")
        assert cli.main(["evaluate", str(path), *where, "--points", *points, "--out", str(out), "--quiet", *figures]) == 0
        ev = json.loads((out / "result.json").read_text())
        assert ev["rho"] == pytest.approx(data["rho"], rel=1e-12)
        written = ["result.json"] if figures else ["grasp.html", "grasp.png", "result.json"]
        assert sorted(p.name for p in out.iterdir()) == written
    assert cli.main(["evaluate", str(path), "--base", "0.01", "-0.065", "--points", *points]) == 2
    assert "--base: expected 3 numbers (X Y Z)" in capsys.readouterr().err
    assert cli.main(["evaluate", str(path), "--palm", str(len(bases)), "--points", *points]) == 2
    assert f"--palm: expected an index below {len(bases)}" in capsys.readouterr().err


def test_evaluate_palm_is_refused_in_the_plane(tmp_path, capsys):
    path = small_toml(tmp_path)
    assert cli.main(["evaluate", str(path), "--palm", "0", "--points", "12", "29"]) == 2
    assert "--palm: a planar scenario has no palm placements" in capsys.readouterr().err


def _hand_chain(base, q):
    """Case I's fingers by hand: joint 1 at base ∓ 0.015 along x, two links of 0.05 at q1 and q1 + q2."""
    chains = []
    for sign, (q1, q2) in zip((-1, 1), q):
        p0 = np.array(base) + [sign * MOUNT, 0.0, 0.0]
        p1 = p0 + LINK * np.array([math.cos(q1), math.sin(q1), 0.0])
        p2 = p1 + LINK * np.array([math.cos(q1 + q2), math.sin(q1 + q2), 0.0])
        chains.append((p0, p1, p2))
    return chains


def _distance_to_segment(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def test_the_figures_draw_the_fingers_where_their_kinematics_puts_them(solved):
    """At B_r each finger's capsules are the links of the hand-derived chain at result.json's joint angles: every
    mesh vertex lies at the drawing radius from one of its two links (and no vertex is elsewhere)."""
    path, out, data = solved
    sc = graspopt.load_file(str(path)).scenario
    result = graspopt.solve(sc)
    scene = figures3d.scene_from_evaluation(sc, result.optimum)
    assert len(scene.poses) == 1 + len(sc.poses)
    assert scene.worst_pose == data["worst"]["pose"] + 1
    r = figures3d.LINK_RADIUS
    for i, chain in enumerate(_hand_chain(data["optimum"]["base"], data["optimum"]["joint_angles"])):
        meshes = scene.fingers[0][i]
        assert len(meshes) == 2
        for (v, _), a, b in zip(meshes, chain[:-1], chain[1:]):
            d = np.array([_distance_to_segment(p, a, b) for p in v])
            assert d == pytest.approx(np.full(len(d), r), abs=1e-9)
    tips = [c.point for c in scene.contacts[0] if c.kind == "fingertip"]
    assert np.array(tips) == pytest.approx(np.array(data["optimum"]["fingertips"]), abs=1e-12)
    html = (out / "grasp.html").read_text()
    assert "<script" in html and "plotly" in html.lower() and "<script src=" not in html  # self-contained
    img = matplotlib.image.imread(out / "grasp.png")
    assert img.shape[0] > 400 and img.shape[1] > 1000 and np.ptp(img[..., :3]) > 0.5


def test_solve_bracket_from_python_equals_the_command_line(solved):
    path, _, data = solved
    sc = graspopt.load_file(str(path)).scenario
    b = graspopt.solve_bracket(sc)
    assert b.upper == pytest.approx(data["bracket"]["inscribed"], rel=1e-12)
    assert b.lower == pytest.approx(data["bracket"]["circumscribed"], rel=1e-12)
    assert b.width == pytest.approx(b.upper - b.lower, abs=1e-15)
    assert b.inscribed.status == b.circumscribed.status == "optimal"
    with pytest.raises(ValueError, match="planar"):
        graspopt.solve_bracket(graspopt.paper.case1())


def test_object_surface_is_the_closed_box(solved):
    """The box 0.05 × 0.10 × 0.03 (spatial_case1's): its surface's volume by the divergence theorem
    (Σ over triangles of a · (b × c) / 6) is the product of its sides, positive (outward), and every vertex a corner."""
    path, _, _ = solved
    d = tomllib.loads(path.read_text())
    size = np.array(d["object"]["size"])
    v, t = graspopt.load_file(str(path)).scenario.object.surface
    volume = sum(np.dot(v[a], np.cross(v[b], v[c])) for a, b, c in t) / 6
    assert volume == pytest.approx(float(np.prod(size)), rel=1e-12)
    assert np.abs(v) == pytest.approx(np.tile(size / 2, (len(v), 1)), abs=1e-15)
    assert graspopt.paper.case1().object.surface is None


def test_a_candidate_s_rotation_must_be_one():
    with pytest.raises(ValueError, match="rotation"):
        graspopt.Candidate(np.zeros(3), [0, 1], 2 * np.eye(3))
    turned = graspopt.Candidate(np.array([0.1, 0.2, 0.3]), [0, 1], _rot_z(0.3))
    P = np.asarray(turned.palm)
    assert P[:3, :3] == pytest.approx(_rot_z(0.3), abs=1e-15) and P[:3, 3] == pytest.approx([0.1, 0.2, 0.3])


def test_a_urdf_hand_is_drawn_with_its_own_collision_shapes():
    """The Allegro example's optimum: the palm is the URDF's collision box (0.0408 × 0.1130 × 0.095 at
    (−0.0093, 0, −0.0475) in palm_link, read off allegro_right_hand.urdf here) placed by the palm pose, and
    at every pose each fingertip's sphere (the URDF's radius 0.012 collision sphere on its tip link) is
    centred where the hand's forward kinematics puts the contact sphere, the contact on its surface."""
    pytest.importorskip("plotly")
    from test_urdf import allegro_path  # noqa: F401  (skips without example-robot-data)

    allegro_path()
    from test_allegro_box import EXAMPLE

    sc = graspopt.load_file(str(EXAMPLE)).scenario
    ev = graspopt.evaluate(sc, sc.candidate_at(28224466))  # the example's optimum (README; issue 25)
    assert ev.feasible
    scene = figures3d.scene_from_evaluation(sc, ev)
    assert "collision shapes" in scene.hand_note
    P = np.asarray(ev.candidate.palm)
    half, offset = np.array([0.0408, 0.1130, 0.095]) / 2, np.array([-0.0093, 0.0, -0.0475])
    corners = np.array([offset + half * [sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    (v, _), = scene.palm[0]
    placed = corners @ P[:3, :3].T + P[:3, 3]
    assert sorted(map(tuple, np.round(v, 12))) == sorted(map(tuple, np.round(placed, 12)))
    hand = sc.hand.urdf
    for k in range(len(scene.poses)):
        for i, track in enumerate(ev.fingers):
            fp = track.reference if k == 0 else track.poses[k - 1]
            centre = np.asarray(hand.contact_centre(i, np.asarray(fp.q), P))
            spheres = [m for m in scene.fingers[k][i]
                       if np.allclose(np.linalg.norm(m[0] - m[0].mean(axis=0), axis=1), 0.012, atol=1e-9)]
            assert len(spheres) == 1
            assert spheres[0][0].mean(axis=0) == pytest.approx(centre, abs=1e-9)
            tip = np.asarray(fp.contacts[0].point)
            assert np.linalg.norm(tip - centre) == pytest.approx(0.012, abs=1e-9)
