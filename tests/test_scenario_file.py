"""Scenario files: the paper's examples load to exactly paper.case1()/case2(),
descriptions round-trip through dump/loads, and every kind of bad input raises
ScenarioError naming the file and the field (exit status 2 through the CLI)."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt  # noqa: E402
from graspopt import ScenarioError, cli, paper  # noqa: E402
from graspopt.scenario_file import build, dump, load, loads  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"


def small_description() -> dict:
    """Case I from its file, on a 3 x 3 base grid around the optimum's base (0.01, -0.065)."""
    d = tomllib.loads((EXAMPLES / "paper-case1.toml").read_text())
    d["name"] = "small-case1"
    d["search"]["base_x"] = {"min": 0.005, "max": 0.015, "step": 0.005}
    d["search"]["base_y"] = {"min": -0.07, "max": -0.06, "step": 0.005}
    return d


# ----------------------------------------------------------------------------------------------- equality
def assert_same_scenario(a, b):
    assert a.name == b.name
    assert a.space == b.space
    assert len(a.hand.fingers) == len(b.hand.fingers)
    for fa, fb in zip(a.hand.fingers, b.hand.fingers):
        assert fa.name == fb.name
        np.testing.assert_array_equal(fa.mount, fb.mount)
        assert len(fa.links) == len(fb.links)
        for la, lb in zip(fa.links, fb.links):
            for k in ("tip", "mass", "com", "inertia", "lower", "upper", "axis", "radius"):
                np.testing.assert_array_equal(getattr(la, k), getattr(lb, k), err_msg=k)
    assert len(a.hand.base_segments) == len(b.hand.base_segments)
    for (p, q), (r, s) in zip(a.hand.base_segments, b.hand.base_segments):
        np.testing.assert_array_equal(p, r)
        np.testing.assert_array_equal(q, s)
    oa, ob = a.object, b.object
    np.testing.assert_array_equal(oa.vertices, ob.vertices)
    assert oa.mass == ob.mass and oa.friction == ob.friction
    np.testing.assert_array_equal(oa.inertia, ob.inertia)
    assert len(oa.candidates) == len(ob.candidates)
    for ca, cb in zip(oa.candidates, ob.candidates):
        np.testing.assert_array_equal(ca.point, cb.point)
        np.testing.assert_array_equal(ca.normal, cb.normal)
    assert len(a.poses) == len(b.poses)
    for pa, pb in zip(a.poses, b.poses):
        np.testing.assert_array_equal(pa, pb)
    np.testing.assert_array_equal(a.reference_pose, b.reference_pose)
    for la, lb in zip(a.sets.accelerations, b.sets.accelerations):
        assert len(la) == len(lb)
        for x, y in zip(la, lb):
            np.testing.assert_array_equal(x, y)
    for la, lb in zip(a.sets.wrenches, b.sets.wrenches):
        assert len(la) == len(lb)
        for x, y in zip(la, lb):
            np.testing.assert_array_equal(x.wrench, y.wrench)
            np.testing.assert_array_equal(x.gravity, y.gravity)
    np.testing.assert_array_equal(a.search.bases, b.search.bases)
    assert (a.search.grid_nx, a.search.grid_ny) == (b.search.grid_nx, b.search.grid_ny)
    assert a.search.enveloping_tolerance == b.search.enveloping_tolerance
    assert a.search.touch_tolerance == b.search.touch_tolerance
    assert (a.cones.sides, a.cones.approximation) == (b.cones.sides, b.cones.approximation)
    assert (a.reference is None) == (b.reference is None)
    if a.reference is not None:
        np.testing.assert_array_equal(a.reference.base, b.reference.base)
        assert list(a.reference.points) == list(b.reference.points)
    assert a.candidate_count == b.candidate_count
    assert len(a.obstacles) == len(b.obstacles)
    for x, y in zip(a.obstacles, b.obstacles):
        assert (x.shape, x.frame, x.file) == (y.shape, y.frame, y.file)
        for k in ("point", "normal", "size", "pose"):
            np.testing.assert_array_equal(getattr(x, k), getattr(y, k), err_msg=k)


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_paper_files_equal_paper_module(case):
    from_file = load(EXAMPLES / f"paper-{case.replace('case', 'case')}.toml")
    assert_same_scenario(from_file, getattr(paper, case)())


def test_paper_case1_numbers():
    s = load(EXAMPLES / "paper-case1.toml")
    assert s.candidate_count == 441 * 40 * 39
    assert len(s.poses) == 5 and len(s.sets.accelerations[0]) == 2 and len(s.sets.wrenches[0]) == 33
    np.testing.assert_allclose(s.sets.accelerations[2][0], [-0.0325, 0.0025, 0.5], atol=1e-15)
    assert s.object.mass == 4.0 / 9.8
    assert s.hand.fingers[0].links[0].lower == math.pi / 2


def test_round_trip_dump_loads_same_solve():
    d = small_description()
    direct = build(d)
    text = dump(d)
    assert tomllib.loads(text) == d
    again = loads(text)
    assert_same_scenario(direct, again)
    r1, r2 = graspopt.solve(direct, threads=1), graspopt.solve(again, threads=1)
    assert r1.status == r2.status == "optimal"
    assert r1.rho == r2.rho and r1.optimum_index == r2.optimum_index


def test_round_trip_explicit_forms():
    """Explicit lists (poses, vertices with gravity, bases, candidate points, mounts) dump and load back."""
    s = paper.case2()
    d = {
        "name": "explicit",
        "hand": {
            "base_segments": [[[-0.015, 0.0], [0.015, 0.0]]],
            "fingers": [
                {"name": "finger 1", "mount": [-0.015, 0.0, 0.0],
                 "links": [{"length": 0.05, "mass": 0.025, "lower": math.pi / 2, "upper": math.pi},
                           {"length": 0.05, "mass": 0.025, "lower": -math.pi, "upper": 0.0}]},
                {"name": "finger 2", "mount": np.asarray(graspopt.planar_pose(0.015, 0.0, 0.0)).tolist(),
                 "links": [{"tip": [0.05, 0.0], "mass": 0.025, "lower": 0.0, "upper": math.pi / 2},
                           {"length": 0.05, "mass": 0.025, "inertia": 0.025 * 0.05 ** 2 / 12, "lower": 0, "upper": "pi"}]},
            ],
        },
        "object": {"width": 0.05, "height": 0.1, "mass": 4.0 / 9.8, "friction": 0.5,
                   "candidates": [{"point": np.asarray(c.point)[:2].tolist(), "normal": np.asarray(c.normal)[:2].tolist()}
                                  for c in s.object.candidates]},
        "workspace": {"poses": [[dx, dy, 0.0] for dx in (-0.01, 0.0, 0.01) for dy in (-0.01, 0.0, 0.01)]},
        "required": {
            "accelerations": {"vertices": [[0.5, -0.5, 0.0], [-0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]]},
            "wrenches": {"vertices": [{"wrench": np.asarray(w.wrench).tolist(), "gravity": np.asarray(w.gravity)[:2].tolist()}
                                      for w in s.sets.wrenches[0]]},
        },
        "search": {"bases": [[0.0, -0.065], [0.005, -0.065], [0.0, -0.07]], "enveloping_tolerance": 0.001},
        "reference": {"base": [0.0, -0.08], "points": [10, 30]},
        "solver": {"threads": 1, "cone_sides": 8, "cone_approximation": "inscribed"},
    }
    a = build(d)
    b = loads(dump(d))
    assert_same_scenario(a, b)
    assert graspopt.solve(a).rho == graspopt.solve(b).rho
    # the explicit hand equals the generated one
    for fa, fb in zip(a.hand.fingers, s.hand.fingers):
        np.testing.assert_array_equal(fa.mount, fb.mount)
        for la, lb in zip(fa.links, fb.links):
            assert la.inertia[2, 2] == lb.inertia[2, 2]  # a number gives diag(0, 0, I): only I_zz acts in the plane
            np.testing.assert_array_equal(la.tip, lb.tip)
            np.testing.assert_array_equal(la.com, lb.com)


def test_polygon_object_and_per_edge_points():
    d = small_description()
    d["object"] = {"vertices": [[-0.025, -0.05], [0.025, -0.05], [0.025, 0.05], [-0.025, 0.05]], "weight": 4.0,
                   "friction": 0.5, "candidates": {"per_edge": 4}}
    d["reference"]["points"] = [15, 5]
    s = build(d)
    ref = paper.rectangle()
    np.testing.assert_allclose(s.object.inertia, ref.inertia, rtol=1e-12)
    assert len(s.object.candidates) == 16
    np.testing.assert_allclose(s.object.candidates[0].point[:2], [-0.01875, -0.05])
    np.testing.assert_allclose(s.object.candidates[0].normal[:2], [0.0, 1.0])
    np.testing.assert_allclose(s.object.candidates[5].normal[:2], [-1.0, 0.0])


# ----------------------------------------------------------------------------------------------- errors
def _set(path: str, value):
    def mutate(d):
        keys = path.replace("]", "").replace("[", ".").split(".")
        t = d
        for k in keys[:-1]:
            t = t[int(k)] if k.isdigit() else t[k]
        last = keys[-1]
        if value is _DELETE:
            del t[int(last) if last.isdigit() else last]
        else:
            t[int(last) if last.isdigit() else last] = value
    return mutate


_DELETE = object()

ERRORS = [
    # kind, mutation, field named, words expected
    ("wrong type", _set("hand.fingers[0].links[1].mass", "heavy"), "hand.fingers[0].links[1].mass", "number"),
    ("wrong type", _set("object.friction", True), "object.friction", "number"),
    ("wrong type", _set("search.base_x", 3), "search.base_x", "array"),
    ("wrong type", _set("hand.fingers", {"name": "x"}), "hand.fingers", "array"),
    ("wrong type", _set("required.wrenches.half_circle.count", 3.5), "required.wrenches.half_circle.count", "integer"),
    ("missing field", _set("hand.fingers[1].links[0].mass", _DELETE), "hand.fingers[1].links[0].mass", "missing"),
    ("missing field", _set("object.friction", _DELETE), "object.friction", "missing"),
    ("missing field", _set("workspace", _DELETE), "workspace", "missing"),
    ("missing field", _set("hand.fingers[0].links[0].upper", _DELETE), "hand.fingers[0].links[0].upper", "missing"),
    ("unknown field", _set("hand.fingers[0].links[0].colour", "red"), "hand.fingers[0].links[0].colour", "unknown field"),
    ("unknown field", _set("object.frction", 0.5), "object.frction", "unknown field"),
    ("unknown field", _set("solver.thread", 2), "solver.thread", "unknown field"),
    ("non-positive mass", _set("hand.fingers[0].links[1].mass", -0.025), "hand.fingers[0].links[1].mass", "positive"),
    ("non-positive mass", _set("hand.fingers[0].links[1].mass", 0), "hand.fingers[0].links[1].mass", "positive"),
    ("non-positive mass", _set("object.weight", 0.0), "object.weight", "positive"),
    ("non-positive length", _set("hand.fingers[1].links[0].length", 0.0), "hand.fingers[1].links[0].length", "positive"),
    ("non-positive length", _set("hand.fingers[1].links[0].length", -0.05), "hand.fingers[1].links[0].length", "positive"),
    ("non-positive length", _set("object.width", -1.0), "object.width", "positive"),
    ("inverted limits", _set("hand.fingers[0].links[0].lower", 4.0), "hand.fingers[0].links[0].lower", "inverted"),
    ("empty set", _set("workspace.rotation.angles", []), "workspace.rotation.angles", "empty"),
    ("empty set", _set("required.accelerations.rotation.angular_accelerations", []),
     "required.accelerations.rotation.angular_accelerations", "empty"),
    ("empty set", _set("hand.fingers", []), "hand.fingers", "empty"),
    ("empty set", _set("hand.fingers[0].links", []), "hand.fingers[0].links", "empty"),
    ("non-finite", _set("object.friction", math.nan), "object.friction", "finite"),
    ("non-finite", _set("hand.fingers[0].links[0].length", math.inf), "hand.fingers[0].links[0].length", "finite"),
    ("non-finite", _set("workspace.rotation.about", [0.0, math.inf]), "workspace.rotation.about[1]", "finite"),
    ("wrong dimension", _set("workspace.rotation.about", [0.0, 0.0, 0.0]), "workspace.rotation.about", "2 numbers"),
    ("wrong dimension", _set("reference.base", [0.0]), "reference.base", "2 numbers"),
    ("wrong dimension", _set("required.accelerations", {"vertices": [[0.5, 0.5]]}), "required.accelerations.vertices[0]",
     "3 numbers"),
    ("other", _set("object.friction", -0.1), "object.friction", "non-negative"),
    ("other", _set("reference.points", [10, 40]), "reference.points[1]", "below 40"),
    ("other", _set("reference.points", [10]), "reference.points", "one candidate point index per finger"),
    ("other", _set("search.base_x", {"min": 0.0, "max": 0.01, "step": 0.003}), "search.base_x.step", "whole number"),
    # a planar file turned spatial: its object's planar shape is what is wrong then
    ("other", _set("space", "spatial"), "object.shape", "'box', 'cylinder', 'polyhedron', 'mesh'"),
    ("other", _set("space", "conformal"), "space", "planar"),
    ("other", _set("object.mass", 1.0), "object.weight", "exactly one"),
]


@pytest.mark.parametrize("kind,mutate,field,words", ERRORS, ids=[f"{e[0]}:{e[2]}" for e in ERRORS])
def test_bad_description_names_field(kind, mutate, field, words):
    d = copy.deepcopy(small_description())
    mutate(d)
    with pytest.raises(ScenarioError) as info:
        build(d, source="bad.toml")
    e = info.value
    assert e.field == field, str(e)
    assert isinstance(e, ValueError)
    msg = str(e)
    assert msg.startswith("bad.toml: " + field + ":"), msg
    assert words in msg, msg


def _write(tmp_path, text, name="bad.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_file_errors_name_the_file(tmp_path):
    good = (EXAMPLES / "paper-case1.toml").read_text()
    # non-finite number written in TOML
    p = _write(tmp_path, good.replace("friction = 0.5", "friction = nan"))
    with pytest.raises(ScenarioError, match=r"bad\.toml: object\.friction: expected a finite number"):
        load(p)
    # syntax error
    p = _write(tmp_path, good + "\n[hand\n")
    with pytest.raises(ScenarioError, match=r"bad\.toml: not valid TOML"):
        load(p)
    # missing file
    with pytest.raises(ScenarioError, match="no such file"):
        load(tmp_path / "nope.toml")
    # a bad expression
    p = _write(tmp_path, good.replace('lower = "pi/2"', 'lower = "half pi"'))
    with pytest.raises(ScenarioError, match=r"hand\.fingers\[0\]\.links\[0\]\.lower: expected a number"):
        load(p)


def test_core_errors_become_scenario_errors(tmp_path):
    d = small_description()
    d["object"] = {"vertices": [[0.0, 0.0], [0.0, 0.1], [0.1, 0.0]], "mass": 1.0, "friction": 0.5,
                   "candidates": {"per_edge": 2}}
    with pytest.raises(ScenarioError,
                       match=r"object\.vertices: expected a simple polygon listed counter-clockwise: the vertices are listed clockwise"):
        build(d, source="x.toml")
    d = small_description()
    d["hand"]["fingers"][0]["links"][0]["inertia"] = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]
    with pytest.raises(ScenarioError, match=r"hand\.fingers\[0\]\.links\[0\]\.inertia: expected a positive semi-definite"):
        build(d, source="x.toml")


@pytest.mark.parametrize("kind,mutate,field,words", [ERRORS[i] for i in (0, 5, 9, 13, 16, 18, 19, 24, 26)],
                         ids=lambda v: v if isinstance(v, str) else "")
def test_cli_exit_2_on_bad_file(tmp_path, capsys, kind, mutate, field, words):
    d = small_description()
    mutate(d)
    p = _write(tmp_path, dump(d))
    out = tmp_path / "out"
    code = cli.main(["solve", str(p), "--out", str(out), "--quiet", "--no-figures"])
    err = capsys.readouterr().err
    assert code == 2
    assert str(p) in err and field in err and words in err, err
    assert not out.exists(), "nothing may be written for a bad file"


def test_nothing_half_written_on_error(tmp_path):
    """load() either returns a whole scenario or raises; a broken file leaves no trace."""
    d = small_description()
    d["required"]["wrenches"]["half_circle"]["radius"] = -4.0
    with pytest.raises(ScenarioError, match=r"required\.wrenches\.half_circle\.radius: expected a positive number"):
        loads(dump(d), source="w.toml")


# ----------------------------------------------------------------------------------------------- the core's reader
# SHA-256 of every number of the paper's scenarios as the Python reader built
# them before the reader moved into the core (repr of each double, see
# _numbers): the core's reader must give the same doubles, bit for bit.
OLD_READER_DIGESTS = {
    "case1": "dae6a6204c25a7cdbefbaad3fd28725c05128a96fe036a67dffff0f338e28f59",
    "case2": "c4369c71fd40cf69c7384d03709258b735b3b424c264808da5540abc605d087e",
}


def _numbers(s) -> dict:
    out = {}

    def put(k, a):
        out[k] = [repr(float(x)) for x in np.asarray(a, dtype=float).ravel()]
    for i, f in enumerate(s.hand.fingers):
        put(f"finger{i}.mount", f.mount)
        for j, link in enumerate(f.links):
            for k in ("tip", "mass", "com", "inertia", "lower", "upper", "axis", "radius"):
                put(f"finger{i}.link{j}.{k}", getattr(link, k))
    for i, (p, q) in enumerate(s.hand.base_segments):
        put(f"base_segment{i}", np.concatenate([p, q]))
    o = s.object
    put("object.vertices", o.vertices)
    put("object.mass", o.mass)
    put("object.inertia", o.inertia)
    put("object.friction", o.friction)
    put("object.points", [c.point for c in o.candidates])
    put("object.normals", [c.normal for c in o.candidates])
    put("poses", list(s.poses))
    put("reference_pose", s.reference_pose)
    put("accelerations", [v for lst in s.sets.accelerations for v in lst])
    put("wrenches", [w.wrench for lst in s.sets.wrenches for w in lst])
    put("gravity", [w.gravity for lst in s.sets.wrenches for w in lst])
    put("bases", s.search.bases)
    put("search", [s.search.grid_nx, s.search.grid_ny, s.search.enveloping_tolerance, s.search.touch_tolerance,
                   s.cones.sides, s.candidate_count])
    put("reference", list(s.reference.base) + list(s.reference.points))
    return out


def _digest(s) -> str:
    import hashlib
    import json
    return hashlib.sha256(json.dumps(_numbers(s), sort_keys=True).encode()).hexdigest()


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_paper_files_bit_for_bit_as_the_old_reader(case):
    from_file = load(EXAMPLES / f"paper-{case}.toml")
    assert _digest(from_file) == OLD_READER_DIGESTS[case]
    assert _digest(getattr(paper, case)()) == OLD_READER_DIGESTS[case]  # paper.py through the generators


def test_paper_case1_against_an_independent_computation():
    """The derived numbers from first principles (exact decimals as ratios of integers, numpy, math)."""
    s = load(EXAMPLES / "paper-case1.toml")
    pts = np.array([c.point for c in s.object.candidates])
    ys = [(50 * k - 475) / 10000 for k in range(20)]  # exact decimals: one correctly rounded division each
    np.testing.assert_array_equal(pts[:, 1], ys + ys)
    np.testing.assert_array_equal(pts[:, 0], [-0.025] * 20 + [0.025] * 20)
    np.testing.assert_array_equal([c.normal for c in s.object.candidates], [[1.0, 0, 0]] * 20 + [[-1.0, 0, 0]] * 20)
    mass = 4.0 / 9.8
    for per_pose in s.sets.wrenches:
        w = np.array([v.wrench for v in per_pose])
        np.testing.assert_array_equal(w, [[4.0 * math.cos(i * math.pi / 32), 4.0 * math.sin(i * math.pi / 32), 0.0]
                                          for i in range(33)])
        np.testing.assert_allclose(w[:, :2], 4.0 * np.c_[np.cos(np.linspace(0, np.pi, 33)), np.sin(np.linspace(0, np.pi, 33))],
                                   atol=1e-14)
        np.testing.assert_array_equal(np.array([v.gravity for v in per_pose])[:, :2], -w[:, :2] / mass)
    bases = np.asarray(s.search.bases)
    np.testing.assert_array_equal(bases[:, 0], np.repeat([(5 * i - 50) / 1000 for i in range(21)], 21))
    np.testing.assert_array_equal(bases[:, 1], np.tile([(5 * i - 155) / 1000 for i in range(21)], 21))
    pivot = np.array([-0.005, -0.065])
    for pose, theta, ras in zip(s.poses, [-0.2, -0.1, 0.0, 0.1, 0.2], s.sets.accelerations):
        R = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
        np.testing.assert_allclose(np.asarray(pose)[:2, :2], R, atol=1e-16)
        o = pivot - R @ pivot
        np.testing.assert_allclose(np.asarray(pose)[:2, 3], o, atol=1e-17)
        r = o - pivot
        np.testing.assert_allclose(ras, [[-a * r[1], a * r[0], a] for a in (0.5, -0.5)], atol=1e-17)


def test_round_decimals_is_pythons_round():
    rng = np.random.default_rng(12)
    xs = rng.uniform(-1, 1, 50000) * 10.0 ** rng.integers(-6, 8, 50000)
    xs = np.concatenate([xs, [0.5e-12, 1.5e-12, 2.5e-12, -0.0, 0.0, 1e300, -1e-300]])
    assert [graspopt.round_decimals(float(x)) for x in xs] == [round(float(x), 12) for x in xs]
    for lo, hi, step in [(-0.05, 0.05, 0.005), (-0.155, -0.055, 0.005), (-0.01, 0.01, 0.005), (0.005, 0.015, 0.005)]:
        n = int(round((hi - lo) / step))
        assert graspopt.range_values(lo, hi, step) == [round(lo + i * step, 12) for i in range(n + 1)]
    for _ in range(200):
        lo, step = float(rng.uniform(-10, 10)), float(rng.uniform(1e-4, 1))
        hi = lo + int(rng.integers(0, 200)) * step
        n = int(round((hi - lo) / step))
        assert graspopt.range_values(lo, hi, step) == [round(lo + i * step, 12) for i in range(n + 1)]


def test_unknown_field_first_with_the_near_name():
    d = small_description()
    d["object"]["frction"] = d["object"].pop("friction")  # a typo: reported as unknown, not as friction missing
    with pytest.raises(ScenarioError) as info:
        build(d, source="bad.toml")
    assert str(info.value) == "bad.toml: object.frction: unknown field; did you mean 'friction'?"
    assert (info.value.source, info.value.field, info.value.detail) == (
        "bad.toml", "object.frction", "unknown field; did you mean 'friction'?")
    d = small_description()
    d["solver"]["thread"] = 2
    with pytest.raises(ScenarioError, match=r"^bad\.toml: solver\.thread: unknown field; did you mean 'threads'\?$"):
        build(d, source="bad.toml")
    d = small_description()
    d["hand"]["fingers"][0]["links"][0]["colour"] = "red"
    with pytest.raises(ScenarioError, match=r"links\[0\]\.colour: unknown field \(expected one of: com, inertia, length, "
                                            r"lower, mass, radius, tip, torque_limit, upper\)$"):
        build(d, source="bad.toml")
    d = small_description()
    d["object"]["colour"] = "red"
    del d["object"]["friction"]  # the unknown field is reported before the missing one
    with pytest.raises(ScenarioError, match=r"object\.colour: unknown field"):
        build(d, source="bad.toml")


def test_scenario_error_is_graspopt_scenario_error():
    assert graspopt.ScenarioError is ScenarioError and issubclass(ScenarioError, ValueError)
    with pytest.raises(graspopt.ScenarioError) as info:
        loads("format = 'graspopt-scenario/2'", source="v.toml")
    assert (info.value.source, info.value.field) == ("v.toml", "format")
    assert str(info.value) == "v.toml: format: expected 'graspopt-scenario/1', got 'graspopt-scenario/2'"


def test_integers_beyond_the_core_types():
    d = small_description()
    d["solver"]["threads"] = 2 ** 31
    with pytest.raises(ScenarioError, match=r"solver\.threads: expected an integer <= 2147483647, got 2147483648"):
        build(d, source="big.toml")
    d["solver"]["threads"] = 2 ** 70
    with pytest.raises(ScenarioError, match=r"solver\.threads: expected an integer of at most 64 bits"):
        build(d, source="big.toml")
    # a TOML syntax error names the field on its line (toml++ gives only the line)
    with pytest.raises(ScenarioError, match=r"big\.toml: extra\.x: not valid TOML") as e:
        loads(dump(small_description()) + "\n[extra]\nx = 99999999999999999999\n", source="big.toml")
    assert e.value.field == "extra.x"
    text = dump(small_description()).replace("mass = 0.025", "mass = 1e999", 1)
    with pytest.raises(ScenarioError, match=r"not valid TOML") as e:
        loads(text, source="big.toml")
    assert e.value.field == "hand.fingers[0].links[0].mass"


def test_deeply_nested_expression_is_an_error():
    d = small_description()
    d["hand"]["fingers"][0]["links"][0]["lower"] = "(" * 100000 + "1" + ")" * 100000
    with pytest.raises(ScenarioError, match=r"hand\.fingers\[0\]\.links\[0\]\.lower: expected a number \(or an expression"):
        build(d, source="deep.toml")
    d["hand"]["fingers"][0]["links"][0]["lower"] = "-" * 100000 + "1"
    with pytest.raises(ScenarioError, match=r"links\[0\]\.lower: expected a number"):
        build(d, source="deep.toml")


def test_files_that_are_not_scenario_files(tmp_path):
    import os
    import time
    with pytest.raises(ScenarioError, match=r": is a directory, expected a TOML file$"):
        load(tmp_path)
    with pytest.raises(ScenarioError, match=r"^/dev/zero: is not a regular file"):
        load("/dev/zero")
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    with pytest.raises(ScenarioError, match=r"fifo\.toml: is not a regular file"):
        load(fifo)
    assert time.monotonic() - t0 < 5
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes(b'name = "caf\xe9"\n')
    with pytest.raises(ScenarioError, match=r"latin1\.toml: not UTF-8 text \(invalid continuation byte at byte 11\)"):
        load(latin1)


def test_numpy_values_are_accepted_in_descriptions():
    d = small_description()
    d["workspace"]["rotation"]["about"] = np.array([-0.005, -0.065])
    d["workspace"]["rotation"]["angles"] = np.array([-0.2, -0.1, 0.0, 0.1, 0.2])
    d["object"]["friction"] = np.float64(0.5)
    d["required"]["wrenches"]["half_circle"]["count"] = np.int64(33)
    assert_same_scenario(build(d), build(small_description()))


def test_loaded_scenario_keeps_the_files_extras():
    loaded = graspopt.load_file(EXAMPLES / "paper-case1.toml")
    assert loaded.solver == {"threads": 0, "epsilon": 1e-9, "exhaustive": False, "subsample": 0, "seed": 0}
    np.testing.assert_array_equal(loaded.pivot, [-0.005, -0.065])
    assert loaded.translation_grid is False
    assert loaded.source == str(EXAMPLES / "paper-case1.toml")
    assert loaded.description == tomllib.loads((EXAMPLES / "paper-case1.toml").read_text())
    assert list(loaded.description) == list(tomllib.loads((EXAMPLES / "paper-case1.toml").read_text()))
    two = graspopt.load_file(EXAMPLES / "paper-case2.toml")
    assert two.pivot is None and two.translation_grid is True
    d = small_description()
    assert graspopt.scenario_file.build_loaded(d).description is d


def test_generator_counts_are_capped():
    d = small_description()
    d["object"]["candidates"] = {"per_edge": 5_000_000}
    d["object"]["shape"] = "rectangle"
    with pytest.raises(ScenarioError, match=r"object\.candidates\.per_edge: expected at most 10000000 candidate points in all, "
                                            r"got 20000000"):
        build(d, source="big.toml")
    d["object"]["candidates"] = {"vertical_sides": 20_000_000}
    with pytest.raises(ScenarioError, match=r"object\.candidates\.vertical_sides: expected an integer <= 10000000"):
        build(d, source="big.toml")
