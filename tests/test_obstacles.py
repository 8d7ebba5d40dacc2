"""Obstacles and a table (`[[obstacles]]`, docs/decisions.md "Obstacles and a table").

The scene: a 4 cm cube of 0.1 kg (Σ_O at its centre; its bottom face at z = −0.02), lifted 1 cm through
S_B, held against its weight by a hand of two fingers of two 4 cm links each, joints about the palm's y, in
the palm's xz plane: finger 1 from (0, 0, 0.03) of the palm, finger 2 from (0, 0, −0.03), both pointing
along the palm's x, elbows bending away from each other (joint limits leave one inverse-kinematics branch
each). The palm, a segment between the two mounts, is placed three ways:

- "side": at (−0.07, 0, 0), unturned: a vertical pinch, finger 1 on the top face, finger 2 on the bottom;
- "above": at (0, 0, 0.07), the palm's x turned to −z: the fingers come down to the ±x faces;
- "below": at (0, 0, −0.07), the palm's x turned to +z: the fingers push up on the bottom face.

Every number a test compares with comes from numpy here (the circle–circle inverse kinematics of a two-link
finger and its forward kinematics), not from graspopt.
"""

from __future__ import annotations

import json
import math
import tomllib

import numpy as np
import pytest

import graspopt as go
from graspopt import cli

from test_cli import validate

HALF = 0.02      # the cube's half side
L = 0.04         # each link's length
MOUNT_Z = 0.03   # the fingers' mounts at palm z = ±MOUNT_Z
LIFT = 0.01      # S_B: the cube as placed and lifted by 1 cm
TOUCH = 1e-9     # search.touch_tolerance (the default)
LIMITS = [((-math.pi / 2, 0.0), (0.0, math.pi)),   # finger 1: elbow towards the palm's +z
          ((0.0, math.pi / 2), (-math.pi, 0.0))]   # finger 2: elbow towards the palm's −z


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def pose(R=np.eye(3), t=(0.0, 0.0, 0.0)) -> np.ndarray:
    P = np.eye(4)
    P[:3, :3], P[:3, 3] = R, t
    return P


PALMS = {"side": pose(t=(-0.07, 0.0, 0.0)),
         "above": pose(rot_y(math.pi / 2), (0.0, 0.0, 0.07)),
         "below": pose(rot_y(-math.pi / 2), (0.0, 0.0, -0.07))}


def description(obstacles=(), palms=("side", "above", "below")) -> dict:
    def finger(name, z, limits):
        return {"name": name, "mount": pose(t=(0.0, 0.0, z)).tolist(),
                "links": [{"axis": [0, 1, 0], "tip": [L, 0, 0], "mass": 0.01, "com": [L / 2, 0, 0],
                           "lower": lo, "upper": hi} for lo, hi in limits]}
    d = {"name": "cube-on-table", "space": "spatial",
         "hand": {"base_segments": [[[0, 0, MOUNT_Z], [0, 0, -MOUNT_Z]]],
                  "fingers": [finger("finger 1", MOUNT_Z, LIMITS[0]), finger("finger 2", -MOUNT_Z, LIMITS[1])]},
         "object": {"shape": "box", "size": [2 * HALF] * 3, "mass": 0.1, "friction": 0.5,
                    "candidates": {"per_side": 3}},
         "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0, LIFT]}},
         "required": {"accelerations": {"vertices": [[0, 0, 0, 0, 0, 0]]},
                      "wrenches": {"vertices": [{"wrench": [0, 0, 0.98, 0, 0, 0], "gravity": [0, 0, -9.8]}]}},
         "search": {"palms": [PALMS[p].tolist() for p in palms]},
         "solver": {"cone_sides": 4}}
    if obstacles:
        d["obstacles"] = [dict(o) for o in obstacles]
    return d


def table(z: float, frame: str = "world") -> dict:
    return {"shape": "plane", "point": [0.0, 0.0, z], "normal": [0.0, 0.0, 1.0], "frame": frame}


def point_index(scenario, p) -> int:
    """The candidate point at p (Σ_O): the file's input, found by position."""
    pts = np.array([c.point for c in scenario.object.candidates])
    i = int(np.argmin(np.linalg.norm(pts - np.asarray(p), axis=1)))
    assert np.linalg.norm(pts[i] - p) < 1e-12
    return i


# --------------------------------------------------------------------------------- independent kinematics
def finger_points(palm: np.ndarray, finger: int, target_world, required: bool = True):
    """Joint 1, the elbow and the fingertip (world) of `finger` reaching `target_world` from `palm`: the
    elbow where circles of radius L about joint 1 and about the target meet (palm frame, xz plane), the one
    whose joint angles lie within the limits (a link direction at angle q is (cos q, 0, −sin q)); None
    when neither does, unless `required`."""
    m = np.array([0.0, 0.0, MOUNT_Z if finger == 0 else -MOUNT_Z])
    t = palm[:3, :3].T @ (np.asarray(target_world, float) - palm[:3, 3])
    assert abs(t[1]) < 1e-12  # in the finger's plane
    a, b = m[[0, 2]], t[[0, 2]]
    d = np.linalg.norm(b - a)
    assert d < 2 * L
    mid, h = (a + b) / 2, math.sqrt(L * L - d * d / 4)
    u = (b - a) / d
    found = []
    for sign in (1.0, -1.0):
        e = mid + sign * h * np.array([-u[1], u[0]])
        q1 = math.atan2(-(e - a)[1], (e - a)[0])
        q2 = (math.atan2(-(b - e)[1], (b - e)[0]) - q1 + math.pi) % (2 * math.pi) - math.pi
        (lo1, hi1), (lo2, hi2) = LIMITS[finger]
        if lo1 <= q1 <= hi1 and lo2 <= q2 <= hi2:
            found.append(np.array([e[0], 0.0, e[1]]))
    assert len(found) == 1 or (not required and not found)
    if not found:
        return None
    return np.array([palm[:3, :3] @ p + palm[:3, 3] for p in (m, found[0], t)])


def side_grasp_points(lift: float):
    """The side pinch's two fingers (finger 1 on the top face's centre, finger 2 on the bottom's) at the
    object lifted by `lift`: three points each."""
    return (finger_points(PALMS["side"], 0, (0.0, 0.0, HALF + lift)),
            finger_points(PALMS["side"], 1, (0.0, 0.0, -HALF + lift)))


def lowest_z(points) -> float:
    return float(min(p[2] for p in points))


# --------------------------------------------------------------------------------- the threshold
def side_candidate(scenario):
    return go.Candidate(PALMS["side"][:3, 3], [point_index(scenario, (0, 0, HALF)), point_index(scenario, (0, 0, -HALF))],
                        PALMS["side"][:3, :3])


def evaluate_with(obstacles):
    sc = go.build(description(obstacles, palms=("side",)))
    return go.evaluate(sc, side_candidate(sc))


def test_the_table_rejects_from_the_height_the_lowest_link_reaches():
    """Finger 2 reaches from (−0.07, 0, −0.03) to the bottom face's centre (0, 0, −0.02), 0.0707 away with
    two 4 cm links: its elbow lies √(0.04² − 0.0354²) = 0.0187 from the midpoint (−0.035, −0.025) across
    that line, so at z = −0.025 − 0.0187 · 0.07/0.0707 = −0.0435 (below the palm's lowest
    point, −0.03); at the lifted pose it is higher (−0.0359). So a table rejects the grasp (`obstacle`,
    finger 2) once its top rises to that elbow, and the palm once it rises to −0.03."""
    f1, f2 = side_grasp_points(0.0)
    g1, g2 = side_grasp_points(LIFT)
    elbow = f2[1][2]
    d = math.hypot(0.07, 0.01)  # joint 1 to the target
    assert elbow == pytest.approx(-0.025 - math.sqrt(L ** 2 - d ** 2 / 4) * 0.07 / d, abs=1e-12)
    assert elbow == pytest.approx(-0.04352, abs=1e-5)
    assert lowest_z(np.vstack([f1, f2, g1, g2])) == elbow  # B_r's elbow is the lowest link point anywhere
    assert evaluate_with([]).feasible

    below = evaluate_with([table(elbow - 1e-6)])
    assert below.feasible, below.reason
    at = evaluate_with([table(elbow + 1e-6)])
    assert at.rejection == "obstacle"
    assert "finger 2" in at.reason and "B_r" in at.reason
    assert evaluate_with([table(-MOUNT_Z - 1e-6)]).rejection == "obstacle"  # still the elbow: the palm is above
    palm = evaluate_with([table(-MOUNT_Z + 1e-6)])
    assert palm.rejection == "obstacle" and "the palm" in palm.reason
    # Within the touch tolerance is touching: a table 0.5 × tolerance below the elbow rejects it.
    assert evaluate_with([table(elbow - TOUCH / 2)]).rejection == "obstacle"


def test_an_object_frame_table_moves_with_the_object():
    """The same plane given in Σ_O rises with the object: at the lifted pose (1 cm up) finger 2's elbow is
    at −0.0359, only 0.76 cm higher than at B_r, so relative to the object it is lowest there: a plane at
    z_O in Σ_O first touches it at z_O = −0.0359 − 0.01 = −0.0459, at pose 1. Fixed in the world, the same
    plane (under the elbow's lowest, −0.0435, at B_r) clears."""
    _, g2 = side_grasp_points(LIFT)
    start = g2[1][2] - LIFT  # in Σ_O: where the plane touches the lifted elbow
    assert start == pytest.approx(-0.0459, abs=1e-4)
    t = start + 1e-6
    assert evaluate_with([table(t)]).feasible  # world: the elbow at B_r (−0.0435) is above it
    moving = evaluate_with([table(t, frame="object")])
    assert moving.rejection == "obstacle" and "at pose 1" in moving.reason
    assert evaluate_with([table(start - 1e-6, frame="object")]).feasible


def test_a_box_obstacle_under_the_elbow():
    """A 2 cm box centred 1.5 cm under finger 2's elbow at B_r touches it (its top 0.5 cm above the elbow);
    moved 2 cm along −y (its near side 1 cm from the finger's plane y = 0) it does not."""
    _, f2 = side_grasp_points(0.0)
    e = f2[1]
    box = {"shape": "box", "size": [0.02, 0.02, 0.02], "pose": pose(t=e - (0, 0, 0.005)).tolist()}
    assert evaluate_with([box]).rejection == "obstacle"
    box["pose"] = pose(t=e - (0, 0.02, 0.005)).tolist()
    assert evaluate_with([box]).feasible


# --------------------------------------------------------------------------------- the optimum moves
@pytest.fixture(scope="module")
def solved():
    out = {}
    for name, obstacles in (("free", []), ("table", [table(-HALF)])):
        sc = go.build(description(obstacles))
        out[name] = (sc, go.solve(sc, threads=2))
    return out


def palm_name(candidate) -> str:
    for name, P in PALMS.items():
        if np.allclose(candidate.base, P[:3, 3]) and np.allclose(candidate.rotation, P[:3, :3]):
            return name
    raise AssertionError(candidate.base)


def test_the_table_moves_the_optimum_from_below_to_above(solved):
    """Without the table the best grasp pushes up on the bottom face from below (each fingertip carries
    about half the 0.98 N weight with a 2–4 cm lever: ~0.02 N·m; from above or from the side the fingers
    squeeze or lever the whole weight through friction: ~0.07 N·m). With the table under the cube (its top
    at z = −0.02, the cube resting on it) the palm from below (z = −0.07) and the side palm (its segment
    down to z = −0.03) are under the table, and every finger reaching the bottom face touches it: only the
    palm above remains, and the optimum is the best of the search over that palm alone without a table."""
    sc, free = solved["free"]
    _, with_table = solved["table"]
    assert free.status == "optimal" and with_table.status == "optimal"
    assert palm_name(free.optimum.candidate) == "below"
    assert free.rho < 0.03
    assert palm_name(with_table.optimum.candidate) == "above"
    only_above = go.solve(go.build(description(palms=("above",))), threads=2)
    assert with_table.rho == pytest.approx(only_above.rho, abs=1e-12)
    assert list(with_table.optimum.candidate.points) == list(only_above.optimum.candidate.points)
    st = with_table.stats
    assert st["rejected"].get("obstacle", 0) > 0
    per_palm = (len(sc.object.candidates) * (len(sc.object.candidates) - 1))
    # the two palms under the table are rejected whole, by the palm's own check
    assert st["rejected"]["obstacle"] >= 2 * per_palm - st["rejected"].get("base_object", 0)
    assert "obstacle" not in free.stats["rejected"]


def test_the_optimum_stays_above_the_table_by_more_than_the_tolerance(solved):
    """Every link of the optimum, from numpy's forward kinematics of its joint angles, and the palm
    segment lie above the table top at B_r and every pose."""
    sc, r = solved["table"]
    ev = r.optimum
    palm = np.asarray(ev.candidate.palm)
    palm_z = [(palm @ np.array([0, 0, z, 1.0]))[2] for z in (MOUNT_Z, -MOUNT_Z)]
    assert min(palm_z) > -HALF + TOUCH
    for i, track in enumerate(ev.fingers):
        for fp in [track.reference] + list(track.poses):
            q = np.asarray(fp.q)
            m = palm @ np.array([0, 0, MOUNT_Z if i == 0 else -MOUNT_Z, 1.0])
            e = m[:3] + palm[:3, :3] @ (L * np.array([math.cos(q[0]), 0, -math.sin(q[0])]))
            tip = e + palm[:3, :3] @ (L * np.array([math.cos(q[0] + q[1]), 0, -math.sin(q[0] + q[1])]))
            np.testing.assert_allclose(np.asarray(fp.points), [m[:3], e, tip], atol=1e-9)
            assert min(m[2], e[2], tip[2]) > -HALF + TOUCH


# --------------------------------------------------------------------------------- output
def test_result_json_and_figures_show_the_table(tmp_path, capsys):
    path = tmp_path / "cube.toml"
    path.write_text(go.dump(description([table(-HALF), {"shape": "box", "size": [0.03, 0.1, 0.04],
                                                         "pose": pose(t=(0.09, 0.0, 0.0)).tolist()}])))
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet", "--no-bracket"]) == 0
    assert cli.main(["validate", str(path)]) == 0
    assert "2 obstacles" in capsys.readouterr().out
    data = json.loads((out / "result.json").read_text())
    validate(data)
    assert data["obstacles"] == [
        {"shape": "plane", "frame": "world", "point": [0.0, 0.0, -HALF], "normal": [0.0, 0.0, 1.0]},
        {"shape": "box", "frame": "world", "size": [0.03, 0.1, 0.04], "pose": pose(t=(0.09, 0.0, 0.0)).tolist()}]
    assert data["stats"]["rejected"]["obstacle"] > 0
    html = (out / "grasp.html").read_text()
    assert "table (plane)" in html and "obstacle (box)" in html
    assert (out / "grasp.png").stat().st_size > 10000


def test_no_obstacles_no_field_and_the_same_counts():
    """A scene without obstacles writes no `obstacles` and no `obstacle` count; an obstacle far away
    changes no count and no answer."""
    from graspopt.result_json import result_dict
    sc = go.build(description())
    r = go.solve(sc, threads=1)
    assert "obstacles" not in result_dict(sc, r)
    far = go.build(description([table(-1.0), {"shape": "box", "size": [0.1, 0.1, 0.1],
                                              "pose": pose(t=(1.0, 1.0, 1.0)).tolist()}]))
    r2 = go.solve(far, threads=1)
    assert r2.rho == r.rho and r2.optimum_index == r.optimum_index and r2.stats["rejected"] == r.stats["rejected"]


# --------------------------------------------------------------------------------- the file
@pytest.mark.parametrize("obstacle, field, words", [
    ({"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 0]}, "obstacles[1].normal", "non-zero"),
    ({"shape": "plane", "point": [0, 0], "normal": [0, 0, 1]}, "obstacles[1].point", "3 numbers"),
    ({"shape": "plane", "normal": [0, 0, 1]}, "obstacles[1].point", "missing"),
    ({"shape": "sphere"}, "obstacles[1].shape", "expected one of"),
    ({"shape": "box", "size": [0.1, -0.1, 0.1]}, "obstacles[1].size", "positive"),
    ({"shape": "box", "size": [0.1, 0.1, 0.1], "normal": [0, 0, 1]}, "obstacles[1].normal", "not a key of shape"),
    ({"shape": "box", "size": [0.1, 0.1, 0.1], "frame": "palm"}, "obstacles[1].frame", "expected one of"),
    ({"shape": "box", "size": [0.1, 0.1, 0.1], "pose": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},
     "obstacles[1].pose", "rotation"),
    ({"shape": "mesh", "file": "no-such.obj"}, "obstacles[1].file", ""),
    ({"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "colour": "red"}, "obstacles[1].colour", "unknown field"),
])
def test_bad_obstacles_are_refused_naming_the_field(obstacle, field, words):
    d = description([table(-HALF), obstacle])
    with pytest.raises(go.ScenarioError) as e:
        go.build(d)
    assert e.value.field == field, str(e.value)
    assert words in e.value.detail


def test_round_trip_through_dump_and_loads(tmp_path):
    mesh = tmp_path / "wedge.obj"
    # a closed tetrahedron, outward
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    d = description([table(-HALF), {"shape": "box", "size": [0.02, 0.03, 0.04], "frame": "object",
                                    "pose": pose(rot_y(0.3), (0.0, 0.05, 0.0)).tolist()},
                     {"shape": "mesh", "file": str(mesh), "scale": [0.1, 0.1, 0.1],
                      "pose": pose(t=(0.0, -0.2, 0.0)).tolist()}])
    from test_scenario_file import assert_same_scenario
    a, b = go.build(d), go.loads(go.dump(d))
    assert len(a.obstacles) == len(b.obstacles) == 3
    assert tomllib.loads(go.dump(d))["obstacles"] == d["obstacles"]
    assert_same_scenario(a, b)  # the obstacles' shape, frame, file, point, normal, size and pose among all else
    assert [o.shape for o in a.obstacles] == ["plane", "box", "mesh"]
    assert a.obstacles[1].frame == "object"
    np.testing.assert_allclose(a.obstacles[2].surface[0].max(axis=0), [0.1, 0.1, 0.1])
    assert go.solve(a, threads=1).rho == go.solve(b, threads=1).rho


def test_a_planar_table():
    """The paper's small Case I with a half-plane y ≥ t under its bases (fingers from below, bases at
    y = −0.07 … −0.06): a table through the bases rejects them all, one 1 cm under them none, and the
    planar file refuses a mesh."""
    from test_scenario_file import small_description
    d = small_description()
    base_y = -0.07
    d["obstacles"] = [{"shape": "plane", "point": [0.0, base_y - 0.01], "normal": [0.0, 1.0]}]
    sc = go.build(d)
    free = go.solve(go.build(small_description()), threads=1)
    r = go.solve(sc, threads=1)
    lowest = min(min(p[1] for p in fp.points) for t in r.optimum.fingers for fp in [t.reference] + list(t.poses))
    assert lowest > base_y - 0.01
    assert r.stats["candidates"] == free.stats["candidates"]
    d["obstacles"] = [{"shape": "plane", "point": [0.0, -0.05], "normal": [0.0, 1.0]}]
    blocked = go.solve(go.build(d), threads=1)
    assert blocked.status == "infeasible" and blocked.stats["rejected"] == {"obstacle": blocked.stats["candidates"]}
    assert "obstacles" in blocked.reason
    d["obstacles"] = [{"shape": "mesh", "file": "x.obj"}]
    with pytest.raises(go.ScenarioError) as e:
        go.build(d)
    assert e.value.field == "obstacles[0].shape"


def test_diagnose_counts_the_palms_on_the_table(capsys):
    """The table under the cube: the palms from below and from the side (its segment down to z = −0.03)
    are blocked, every candidate of theirs counted under `obstacle`, as the search counts them."""
    sc = go.build(description([table(-HALF)]))
    d = go.diagnose(sc)
    assert d["bases_blocked"] == 2 and d["bases_touching"] == 0
    assert d["candidates"]["obstacle"] == go.solve(sc, threads=1).stats["rejected"]["obstacle"]
    assert {x["rule"] for x in d["examples"]} >= {"obstacle"}
    lines = "\n".join(cli.diagnosis_lines(sc, d))
    assert "2 the palm on an obstacle (obstacle)" in lines


# --------------------------------------------------------------------------------- a URDF hand
def test_the_allegro_palm_and_links_against_a_table_and_a_box():
    """The Allegro example's optimum (examples/allegro-box.toml) against a table and a small box. Its
    collision shapes (boxes and spheres only) placed by Pinocchio's own reading of the URDF at graspopt's
    joint angles give each shape's lowest point in numpy (a box: centre − Σ|R_zi| h_i; a sphere: centre − r):
    the palm's box is lowest. A table just under it leaves the grasp feasible with the same ρ, one just
    over it rejects the palm; a 2 mm box 0.1 mm into the thumb's link_13.0 at its lowest corner rejects
    the finger, the same box 0.1 mm below that corner does not (FCL's GJK: ±1e-6 m)."""
    from test_allegro_box import EXAMPLE
    from test_contact_shape import OPTIMUM, RHO, PinocchioHand, finger_pose
    from test_urdf import allegro_path  # skips without example-robot-data

    urdf = allegro_path()
    d = tomllib.loads(EXAMPLE.read_text())
    sc = go.load_file(str(EXAMPLE)).scenario
    candidate = sc.candidate_at(OPTIMUM)
    ev = go.evaluate(sc, candidate)
    assert ev.feasible and ev.rho == pytest.approx(RHO, rel=1e-12)
    pin_hand = PinocchioHand(urdf)
    P = np.asarray(candidate.palm)
    lowest = {}  # shape name -> (z, its lowest point) over B_r and every pose
    for k in range(len(sc.poses) + 1):
        pin_hand.place(sc.hand.urdf, [np.asarray(finger_pose(t, k).q) for t in ev.fingers])
        ours = np.linalg.inv(pin_hand.world_from_ours(P))
        for g, obj in enumerate(pin_hand.geom.geometryObjects):
            M = ours @ pin_hand.gdata.oMg[g].homogeneous
            geo, kind = obj.geometry, type(obj.geometry).__name__
            if kind == "Box":
                h = np.asarray(geo.halfSide)
                corner = M[:3, 3] - M[:3, :3] @ (np.sign(M[2, :3]) * h)
            else:
                assert kind == "Sphere"
                corner = M[:3, 3] - np.array([0.0, 0.0, geo.radius])
            if obj.name not in lowest or corner[2] < lowest[obj.name][0]:
                lowest[obj.name] = (corner[2], corner)
    order = sorted(lowest, key=lambda n: lowest[n][0])
    assert order[0].startswith("palm_link") and order[1].startswith("link_13.0")
    palm_z, thumb = lowest[order[0]][0], lowest[order[1]][1]
    assert palm_z == pytest.approx(-0.1126, abs=1e-4)

    def evaluated(obstacles):
        d["obstacles"] = obstacles
        return go.evaluate(go.build(d, base_dir=EXAMPLE.parent), candidate)

    clear = evaluated([table(palm_z - 1e-6)])
    assert clear.feasible and clear.rho == ev.rho
    palm = evaluated([table(palm_z + 1e-6)])
    assert palm.rejection == "obstacle" and "the palm" in palm.reason
    box = lambda top: {"shape": "box", "size": [0.002, 0.002, 0.002],  # noqa: E731
                       "pose": pose(t=(thumb[0], thumb[1], top - 0.001)).tolist()}
    into = evaluated([box(thumb[2] + 1e-4)])
    assert into.rejection == "obstacle" and "finger 4" in into.reason  # the thumb: link_13.0 is its second link
    assert evaluated([box(thumb[2] - 1e-4)]).feasible


# --------------------------------------------------------------------------------- sweeps
def point_box_distance(p, centre, half):
    """Distance from each point p (..., 3) to an axis-aligned solid box (0 inside)."""
    return np.linalg.norm(np.maximum(np.abs(np.asarray(p) - centre) - half, 0.0), axis=-1)


def segments_box_distance(points, centre, half, samples: int = 2001) -> float:
    """The least distance from the polyline's points, sampled every 1/2000 of each segment, to the box:
    within 1/4000 of a link (10 µm here) of the exact distance."""
    ts = np.linspace(0.0, 1.0, samples)[:, None]
    return min(float(point_box_distance(a + ts * (b - a), centre, half).min()) for a, b in zip(points[:-1], points[1:]))


@pytest.mark.parametrize("seed", range(4))
def test_random_palms_and_tables_agree_with_numpy(seed):
    """The side pinch from palms moved at random (x in −0.075 … −0.065, z in −0.005 … 0.005), a table
    at random within 1 mm of the lowest point numpy finds (links, palm segment, at B_r and lifted):
    rejected exactly when the table's top is within the touch tolerance of that point or above it."""
    rng = np.random.default_rng(seed)
    told = 0
    for _ in range(8):
        base = np.array([rng.uniform(-0.075, -0.065), 0.0, rng.uniform(-0.005, 0.005)])
        palm = pose(t=base)
        pts = [finger_points(palm, i, (0.0, 0.0, (HALF if i == 0 else -HALF) + lift), required=False)
               for i in range(2) for lift in (0.0, LIFT)]
        if any(p is None for p in pts):
            continue  # outside the joint limits somewhere: not this test's rule
        low = min(lowest_z(np.vstack(pts)), base[2] - MOUNT_Z)
        t = low + rng.uniform(-1e-3, 1e-3)
        d = description([table(t)], palms=("side",))
        d["search"]["palms"] = [palm.tolist()]
        sc = go.build(d)
        ev = go.evaluate(sc, go.Candidate(base, side_candidate(sc).points, np.eye(3)))
        assert (ev.rejection == "obstacle") == (low <= t + TOUCH), (base, t, low, ev.reason)
        assert ev.rejection in ("obstacle", "none"), ev.reason
        told += 1
    assert told >= 3


@pytest.mark.parametrize("seed", range(3))
def test_random_boxes_agree_with_sampled_distances(seed):
    """Small boxes (1–2 cm) at random about finger 2 of the side pinch: rejected when numpy's sampled
    distance from the links (at B_r or lifted) is below 1e-5 m, accepted when it is above 2e-5 m
    (between the two the sampling cannot tell)."""
    rng = np.random.default_rng(100 + seed)
    f, g = side_grasp_points(0.0)[1], side_grasp_points(LIFT)[1]
    palm_segment = np.array([[-0.07, 0.0, MOUNT_Z], [-0.07, 0.0, -MOUNT_Z]])
    told = 0
    for _ in range(25):
        half = rng.uniform(0.005, 0.01, 3)
        centre = f[1] + rng.uniform(-0.02, 0.02, 3)
        dist = min(segments_box_distance(p, centre, half) for p in (f, g, palm_segment))
        if 1e-5 <= dist <= 2e-5 or point_box_distance(np.zeros(3), centre, half + HALF) == 0.0:
            continue  # undecidable by sampling, or the box overlaps the cube (then finger 1 may touch it too)
        box = {"shape": "box", "size": list(2 * half), "pose": pose(t=centre).tolist()}
        ev = evaluate_with([box])
        assert (ev.rejection == "obstacle") == (dist < 1e-5), (centre, half, dist, ev.reason)
        told += 1
    assert told >= 10
