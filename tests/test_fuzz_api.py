"""Property-based fuzzing (hypothesis) of the Python API, URDF files and mesh
files: public functions and constructors called with one or two arguments of
a valid call replaced (wrong shapes, None, NaN, inf, empty, huge and negative
integers, numpy arrays and integers, strings, objects of another type);
URDF text truncated or with its numbers changed; meshes with degenerate,
out-of-range and non-manifold triangles, and mesh files cut short.

Invariant: a result or ValueError/TypeError (MemoryError under the address
space limit set here, for counts a caller could ask for), never a crash.
GRASPOPT_FUZZ_EXAMPLES=N runs N examples per property (README, "Reliability")."""

from __future__ import annotations

import math
import os
import resource
import tempfile
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import graspopt  # noqa: E402
from conftest import tier_budget  # noqa: E402
from graspopt import paper  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"
# The long tier's budget is the README's (its reliability section); GRASPOPT_FUZZ_EXAMPLES sets another.
LONG = int(os.environ.get("GRASPOPT_FUZZ_EXAMPLES", str(tier_budget(0, 1500))))
pytestmark = pytest.mark.budget
ALLOWED = (ValueError, TypeError, MemoryError)


def fuzz_settings(default: int):
    return settings(max_examples=LONG or default, deadline=None, derandomize=not LONG, database=None,
                    suppress_health_check=list(HealthCheck))


@pytest.fixture(autouse=True)
def limited_memory():
    """A count of 2^31 must fail as MemoryError, not take the machine's memory."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/statm") as f:
        used = int(f.read().split()[0]) * resource.getpagesize()
    cap = used + (3 << 30)
    resource.setrlimit(resource.RLIMIT_AS, (cap if hard == resource.RLIM_INFINITY else min(cap, hard), hard))
    yield
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


# ------------------------------------------------------------------------------------------ valid calls
S = paper.case1()
F = S.hand.fingers[0]
LINK = F.links[0]
Q = np.array([2.0, -1.0])
CONTACT = graspopt.Contact(0, 1, [0.01, 0.08], [1.0, 0.0], 0.5)
STATE = graspopt.finger_state(graspopt.Space.PLANAR, F, Q, [CONTACT])
POSE = np.eye(4)
V, T = graspopt.box_mesh([0.01, 0.02, 0.03])
HULL = graspopt.convex_hull(V)
CAND = graspopt.Candidate([0.01, -0.065], [10, 30])


def _instance():
    return graspopt.assemble_grasp(graspopt.Space.PLANAR, [STATE], S.object, POSE)


CALLS = {
    "Link": (graspopt.Link, ([0.05, 0, 0], 0.025, [0.025, 0, 0], np.eye(3) * 1e-6, 0.0, 1.0)),
    "rod_link": (graspopt.rod_link, (0.05, 0.025, 0.0, 1.0)),
    "Finger": (graspopt.Finger, ([LINK, LINK], np.eye(4), "f")),
    "Hand": (graspopt.Hand, ([F, F],)),
    "Contact": (graspopt.Contact, (0, 1, [0.01, 0.08], [1.0, 0.0], 0.5)),
    "CandidatePoint": (graspopt.CandidatePoint, ([0.0, 0.0], [1.0, 0.0])),
    "Candidate": (graspopt.Candidate, ([0.01, -0.065], [10, 30])),
    "SearchSpace": (graspopt.SearchSpace, (np.zeros((4, 2)), 2, 2, 0.001, 1e-9)),
    "rectangle_object": (graspopt.rectangle_object, (0.05, 0.1, 0.4, 0.5)),
    "side_candidates": (graspopt.side_candidates, (0.05, 0.1, 3, 2)),
    "per_edge_candidates": (graspopt.per_edge_candidates, ([[0, 0], [1, 0], [0, 1]], 3)),
    "polygon_inertia": (graspopt.polygon_inertia, ([[0, 0], [1, 0], [0, 1]], 1.0)),
    "half_circle_wrenches": (graspopt.half_circle_wrenches, (4.0, 5, 0.4)),
    "rotation_workspace": (graspopt.rotation_workspace, ([0.0, 0.0], [-0.1, 0.1])),
    "translation_workspace": (graspopt.translation_workspace, ([0.0, 0.01], [0.0], 0.0)),
    "axis_rotation_workspace": (graspopt.axis_rotation_workspace, ([0, 0, 1.0], [0, 0, 0.0], [0.1])),
    "rotation_accelerations": (graspopt.rotation_accelerations, ([POSE], [0.0, 0.0], [0.5])),
    "range_values": (graspopt.range_values, (0.0, 1.0, 0.25)),
    "spaced_base": (graspopt.spaced_base, (2, 0.03)),
    "planar_pose": (graspopt.planar_pose, (0.0, 0.0, 0.1)),
    "finger_state": (graspopt.finger_state, (graspopt.Space.PLANAR, F, Q, [CONTACT], POSE)),
    "inverse_kinematics_planar": (graspopt.inverse_kinematics_planar, (F, [0.02, 0.05])),
    "assemble_grasp": (graspopt.assemble_grasp, (graspopt.Space.PLANAR, [STATE], S.object, POSE)),
    "grasp_matrix": (graspopt.grasp_matrix, (graspopt.Space.PLANAR, [CONTACT], [0.0, 0.0])),
    "epsilon_quality": (graspopt.epsilon_quality, (graspopt.Space.PLANAR, [CONTACT, CONTACT], [0.0, 0.0], 0.05, 8)),
    "primitive_wrenches": (graspopt.primitive_wrenches, (graspopt.Space.PLANAR, [CONTACT], [0.0, 0.0], 0.05, 8)),
    "ball_in_hull_radius": (graspopt.ball_in_hull_radius, (np.array([[1.0, -1, 0, 0], [0, 0, 1, -1]]),)),
    "box_mesh": (graspopt.box_mesh, ([0.01, 0.02, 0.03],)),
    "convex_hull": (graspopt.convex_hull, (V,)),
    "check_closed_mesh": (graspopt.check_closed_mesh, (V, T)),
    "mesh_mass_properties": (graspopt.mesh_mass_properties, (V, T, 1000.0)),
    "mesh_surface_candidates": (graspopt.mesh_surface_candidates, (V, T, 0.01)),
    "polyhedron_mass_properties": (graspopt.polyhedron_mass_properties, (HULL, 1000.0)),
    "face_lattice_candidates": (graspopt.face_lattice_candidates, (HULL, 0.01)),
    "box_face_candidates": (graspopt.box_face_candidates, ([0.01, 0.02, 0.03], 2)),
    "cylinder_candidates": (graspopt.cylinder_candidates, (0.02, 0.05, 6, 2, 0.0)),
    "spherical_cap_directions": (graspopt.spherical_cap_directions, ([0, 0, 1.0], 0.5, 5)),
    "gravity_cap_wrenches": (graspopt.gravity_cap_wrenches, (0.4, 9.8, [0, 0, 1.0], 0.5, 5)),
    "Shape.mesh": (graspopt.Shape.mesh, (V, T, POSE)),
    "Shape.sphere": (graspopt.Shape.sphere, (0.01,)),
    "evaluate": (graspopt.evaluate, (S, CAND, 1)),
    "Scenario.candidate_at": (S.candidate_at, (5,)),
    "max_radius": (graspopt.max_radius, ([np.zeros(2), np.ones(2)], [0.0, 0.0])),
    "urdf_fingers_from_string": (graspopt.urdf_fingers_from_string,
                                 ((DATA / "planar_two_finger_hand.urdf").read_text(), "palm", ["l_tip", "r_tip"])),
    "lp_solve": (graspopt.lp_solve, ([1.0, 1.0], [[1.0, 1.0]], [1.0])),
}

NASTY = [None, math.nan, math.inf, -math.inf, -1, 0, 2**31, 2**63, 10**30, -2**31 - 1, 2**31 - 1, 1e308, 5e-324,
         np.int64(3), np.int32(-2), np.float64(math.nan), np.uint64(2**64 - 1), True, "x", "", b"\x00", object(),
         [], [[]], [None], [math.nan, 0.0], [1.0, 2.0, 3.0, 4.0], np.zeros(0), np.zeros((0, 3)), np.zeros((2, 2)),
         np.full(3, math.nan), np.full((3, 3), math.inf), np.ones((5, 3)), np.arange(9).reshape(3, 3),
         np.array([[0, 1, 1]]), np.array([[0, 0, 0], [1, 2, 99]]), np.zeros((4, 4, 4)), np.array(["a", "b"]),
         [LINK], [F], [], [CONTACT] * 3, S, CONTACT, F, POSE * math.nan]


@st.composite
def api_calls(draw):
    name = draw(st.sampled_from(sorted(CALLS)))
    fn, args = CALLS[name]
    args = list(args)
    for _ in range(draw(st.integers(1, 2))):
        if not args:
            break
        i = draw(st.integers(0, len(args) - 1))
        args[i] = draw(st.sampled_from(NASTY))
    if draw(st.booleans()) and args:
        args = args[:draw(st.integers(0, len(args)))]  # missing arguments too
    return name, fn, args


def test_valid_calls_work():
    for name, (fn, args) in CALLS.items():
        fn(*args)


@fuzz_settings(300)
@given(api_calls())
def test_api_with_wrong_arguments(call):
    name, fn, args = call
    try:
        fn(*args)
    except ALLOWED:
        pass


def test_vertex_lp_of_a_fuzzed_instance_never_crashes():
    inst = _instance()
    lp = graspopt.VertexLp()
    for bad in (None, math.nan, [math.nan] * 3, np.zeros(0), np.zeros(7)):
        for k in range(3):
            args = [np.zeros(3), np.zeros(3), np.zeros(3)]
            args[k] = bad
            with pytest.raises(ALLOWED):
                graspopt.solve_vertex(inst, *args, graspopt.ConeModel())
    with pytest.raises(ALLOWED):
        lp.solve(np.zeros(3), np.zeros(3), np.zeros(3))  # not prepared


# ------------------------------------------------------------------------------------------ URDF
URDF = (DATA / "planar_two_finger_hand.urdf").read_text()


@st.composite
def mutated_urdf(draw):
    text = URDF
    kind = draw(st.sampled_from(["truncate", "numbers", "bytes"]))
    if kind == "truncate":
        return text[:draw(st.integers(0, len(text)))]
    if kind == "numbers":
        import re
        numbers = list(re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", text))
        for _ in range(draw(st.integers(1, 4))):
            m = draw(st.sampled_from(numbers))
            new = draw(st.sampled_from(["nan", "inf", "-inf", "1e308", "5e-324", "0", "-1", "1e400", "", "x", "1 2 3 4"]))
            text = text[:m.start()] + new + text[m.end():]
            numbers = list(re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", text))
        return text
    data = bytearray(text.encode())
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(data) - 1))
        data[i] = draw(st.sampled_from(list(b"<>/\"=\x00\xff 0")))
    return data.decode("utf-8", "replace")


@fuzz_settings(100)
@given(mutated_urdf(), st.sampled_from([["l_tip", "r_tip"], ["l_tip"], [], ["palm"], ["nope"], ["l_tip", "l_tip"]]))
def test_urdf_text_never_crashes(text, tips):
    try:
        graspopt.urdf_fingers_from_string(text, "palm", tips)
    except ALLOWED:
        pass
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "hand.urdf"
        path.write_text(text)
        try:
            graspopt.load_hand(str(path), palm="palm", fingers=[{"tip": t} for t in tips])
        except ALLOWED:
            pass


# ------------------------------------------------------------------------------------------ meshes
@st.composite
def meshes(draw):
    n = draw(st.integers(0, 8))
    coords = st.one_of(st.floats(-1, 1), st.sampled_from([0.0, math.nan, math.inf, 1e308, 5e-324]))
    v = np.array(draw(st.lists(st.tuples(coords, coords, coords), min_size=n, max_size=n)), dtype=float).reshape(-1, 3)
    idx = st.one_of(st.integers(0, max(0, n - 1)), st.sampled_from([-1, n, 2**31 - 1]))
    t = np.array(draw(st.lists(st.tuples(idx, idx, idx), max_size=12)), dtype=np.int64).reshape(-1, 3)
    return v, t


@fuzz_settings(150)
@given(meshes())
def test_degenerate_meshes_never_crash(mesh):
    v, t = mesh
    for fn, extra in ((graspopt.check_closed_mesh, ()), (graspopt.mesh_mass_properties, (1000.0,)),
                      (graspopt.mesh_surface_candidates, (0.01,)), (graspopt.Shape.mesh, ()),
                      (graspopt.convex_hull, None)):
        try:
            fn(v) if extra is None else fn(v, t, *extra)
        except ALLOWED:
            pass


def _obj_text(v, t) -> str:
    return "".join(f"v {a} {b} {c}\n" for a, b, c in v) + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in t)


@fuzz_settings(60)
@given(meshes(), st.sampled_from(["obj", "stl"]), st.floats(0, 1))
def test_mesh_files_never_crash(mesh, ext, cut):
    v, t = mesh
    if ext == "obj":
        data = _obj_text(v, t).encode()
    else:  # ASCII STL of the same triangles (indices out of range dropped), cut short by `cut`
        ok = [tri for tri in t if all(0 <= k < len(v) for k in tri)]
        data = ("solid x\n" + "".join("facet normal 0 0 1\nouter loop\n" + "".join(
            f"vertex {v[k][0]} {v[k][1]} {v[k][2]}\n" for k in tri) + "endloop\nendfacet\n" for tri in ok)
            + "endsolid x\n").encode()
    data = data[:int(len(data) * cut)] if cut < 0.9 else data
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"m.{ext}"
        path.write_bytes(data)
        try:
            graspopt.load_mesh(str(path))
        except ALLOWED:
            pass


# ------------------------------------------------------------------------------------------ regressions (issue 17)
def test_search_space_refuses_negative_grid_sizes():
    for nx, ny, field in ((-2, -2, "grid_nx"), (2, -1, "grid_ny")):
        with pytest.raises(ValueError, match=field):
            graspopt.SearchSpace(np.zeros((4, 2)), nx, ny)


def test_contact_fields_are_checked_when_set():
    c = graspopt.Contact(0, 1, [0.01, 0.08], [1.0, 0.0], 0.5)
    for field, value in (("point", [math.nan, 0.0]), ("point", [1.0]), ("normal", [0.0, 0.0]),
                         ("normal", [math.inf, 0.0]), ("friction", math.nan), ("friction", -0.1)):
        with pytest.raises(ValueError, match=field):
            setattr(c, field, value)
    assert np.array_equal(c.point, [0.01, 0.08, 0.0]) and c.friction == 0.5  # unchanged by the refusals
    c.normal = [0.0, 2.0]  # normalised, as the constructor does
    assert np.allclose(c.normal, [0.0, 1.0, 0.0])


@pytest.mark.parametrize("threads", [2**31, 2**70, -1, 1025, np.int64(2**40)])
def test_threads_out_of_range_is_a_value_error(threads):
    with pytest.raises(ValueError, match="threads"):
        graspopt.solve(S, threads=threads)
    with pytest.raises(ValueError, match="threads"):
        graspopt.evaluate(S, CAND, threads)


def test_numpy_integer_threads_are_accepted():
    assert graspopt.evaluate(S, CAND, np.int64(1)).rho == graspopt.evaluate(S, CAND, 1).rho


def test_build_accepts_numpy_arrays_and_scalars():
    import tomllib
    plain = tomllib.loads((DATA.parent.parent / "examples" / "paper-case1.toml").read_text())
    d = tomllib.loads((DATA.parent.parent / "examples" / "paper-case1.toml").read_text())
    d["workspace"]["rotation"]["angles"] = np.array(d["workspace"]["rotation"]["angles"])
    d["workspace"]["rotation"]["about"] = np.array(d["workspace"]["rotation"]["about"])
    d["object"]["candidates"] = {"vertical_sides": np.int64(20)}
    d["required"]["wrenches"]["half_circle"]["count"] = np.int32(33)
    d["reference"]["points"] = np.array([10, 30])
    d["search"]["base_x"]["step"] = np.float64(0.005)
    a, b = graspopt.build(d), graspopt.build(plain)
    assert a.candidate_count == b.candidate_count
    assert all(np.array_equal(p, q) for p, q in zip(a.poses, b.poses))
    assert graspopt.evaluate(a, a.reference).rho == graspopt.evaluate(b, b.reference).rho


# ------------------------------------------------------------------------------------------ refinement
def _small(**change) -> "graspopt.Scenario":
    """The paper's Case I on 3 x 3 bases around its optimum (cheap to solve and refine), `change` applied."""
    import tomllib
    d = tomllib.loads((DATA.parent.parent / "examples" / "paper-case1.toml").read_text())
    d["search"]["base_x"] = {"min": 0.005, "max": 0.015, "step": 0.005}
    d["search"]["base_y"] = {"min": -0.07, "max": -0.06, "step": 0.005}
    for key, value in change.items():
        section, field = key.split("__")
        d[section][field] = value
    return graspopt.build(d)


SMALL = _small()
SMALL_RESULT = graspopt.solve(SMALL, threads=1)
HEAVY = _small(object__weight=6.0)  # the same grid and candidates, another object: other values
HEAVY_RESULT = graspopt.solve(HEAVY, threads=1)
FAR = _small(search__base_x={"min": 0.5, "max": 0.51, "step": 0.005})  # out of reach: nothing feasible
FAR_RESULT = graspopt.solve(FAR, threads=1)
STOPPED_RESULT = graspopt.solve(SMALL, threads=1, time_limit=1e-9)
INFEASIBLE_EVALUATION = graspopt.evaluate(SMALL, graspopt.Candidate([0.5, 0.5], [0, 20]), 1)
REFINE_NASTY = [None, math.nan, math.inf, -math.inf, -1, 0, 1e308, 5e-324, 2**63, "x", "", object(), [], np.zeros(3),
                S, SMALL, HEAVY, SMALL_RESULT, HEAVY_RESULT, FAR_RESULT, STOPPED_RESULT, SMALL_RESULT.optimum,
                HEAVY_RESULT.optimum, INFEASIBLE_EVALUATION, CAND, "slsqp", "mma", "cobyla", np.float64(0.001)]


def test_refinement_fixtures_are_what_they_say():
    assert SMALL_RESULT.status == HEAVY_RESULT.status == "optimal" and SMALL_RESULT.rho != HEAVY_RESULT.rho
    assert FAR_RESULT.status == "infeasible" and STOPPED_RESULT.status == "stopped"
    assert not INFEASIBLE_EVALUATION.feasible


@fuzz_settings(40)
@given(st.lists(st.sampled_from(REFINE_NASTY), min_size=1, max_size=2),
       st.lists(st.integers(0, 5), min_size=1, max_size=2), st.booleans())
def test_refine_with_wrong_arguments(values, where, problem):
    """graspopt.refine (or RefineProblem) with one or two of scenario, result, algorithm, base_box,
    max_evaluations (kept small: a huge count is a long refinement, not a fault), side_margin replaced."""
    args = [SMALL, SMALL_RESULT, "slsqp", -1.0, 3, 1e-3]
    for v, i in zip(values, where):
        args[i] = v if i != 4 or not isinstance(v, int) or abs(v) < 10 else v % 7
    try:
        if problem:
            p = graspopt.RefineProblem(args[0], args[1], args[2], args[3], args[5])
            p.value(p.start, True)
        else:
            r = graspopt.refine(*args)
            assert isinstance(r, graspopt.RefineResult)
            assert r.refined or r.reason
    except ALLOWED:
        pass


def test_refine_refuses_a_result_of_another_scenario():
    """The same grid and candidates, another object weight: the result's grasp has another ρ here."""
    for sc, res in ((SMALL, HEAVY_RESULT), (HEAVY, SMALL_RESULT), (SMALL, HEAVY_RESULT.optimum)):
        with pytest.raises(ValueError, match="not this scenario's"):
            graspopt.refine(sc, res, max_evaluations=3)
        with pytest.raises(ValueError, match="not this scenario's"):
            graspopt.RefineProblem(sc, res if isinstance(res, graspopt.Evaluation) else res.optimum)
    assert graspopt.refine(HEAVY, HEAVY_RESULT, max_evaluations=3).grid_rho == HEAVY_RESULT.rho  # its own: fine


def test_refine_refuses_nan_and_infinite_options():
    for kw in ({"base_box": math.nan}, {"base_box": math.inf}, {"side_margin": math.nan}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            graspopt.refine(SMALL, SMALL_RESULT, **kw)
        if "base_box" in kw:  # solve_refined's own option (side_margin is refine's only)
            with pytest.raises(ValueError, match="base_box"):
                graspopt.solve_refined(SMALL, threads=1, **kw)


def test_refine_of_a_result_without_optimum_says_why():
    """A stopped or infeasible search, an infeasible evaluation: not refined, the reason given (no exception:
    the grid answer stands, as result.json writes it); solve_refined gives None."""
    for res in (STOPPED_RESULT, FAR_RESULT):
        r = graspopt.refine(SMALL if res is STOPPED_RESULT else FAR, res)
        assert not r.refined and "no proven optimum" in r.reason
    r = graspopt.refine(SMALL, INFEASIBLE_EVALUATION)
    assert not r.refined and "not feasible" in r.reason
    assert graspopt.solve_refined(FAR, threads=1)[1] is None


def test_refine_problem_refuses_non_finite_parameters():
    p = graspopt.RefineProblem(SMALL, SMALL_RESULT.optimum)
    for theta in (np.full(len(p.start), math.nan), np.where(np.arange(len(p.start)) == 0, math.inf, p.start)):
        for method in (p.grasp_at, p.scenario_at, p.candidate_at):
            with pytest.raises(ValueError, match="finite"):
                method(theta)
        assert not p.value(theta, False)["feasible"]
