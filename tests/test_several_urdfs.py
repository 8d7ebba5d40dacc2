"""A hand of several URDF files (docs/scenario-format.md, "A hand of several URDFs"),
and the TriFinger example (examples/trifinger-cube.toml): three copies of
example-robot-data's FingerEdu at 0°, 120° and 240° around a stage.

- The three fingers against Pinocchio's own model of the same three (the URDF read
  three times by pin.buildModelFromUrdf, each placed by the file's mount): fingertip
  positions, point Jacobians, M_r and g_r at random configurations.
- A hand of two different files loads (each finger where its own file and mount put
  it, the palm both files' palms) and solves; one file given finger by finger is the
  single-URDF hand (same ρ); a mix of the two forms and a missing file are refused
  by field.
- The example's optimum checked independently with Pinocchio + coal on the same
  URDF: every collision shape clear of the cube (but the contact's, the lower
  link's hemispherical end, which only touches), of the stage and of the other
  fingers; the contact points on the cube's side faces.
- Round trip through graspopt.dump / loads.
"""

from __future__ import annotations

import copy
import importlib.metadata
import math
import pathlib
import struct
import tomllib

import numpy as np
import pytest

import graspopt

REPO = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "trifinger-cube.toml"
DATA = REPO / "tests" / "data"
HALF = 0.0325  # the cube's half side
RADIUS = 0.0095  # the contact sphere: the lower link's hemispherical end
TOUCH = 1e-9

pin = pytest.importorskip("pinocchio")


def finger_edu_path() -> pathlib.Path:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (a test dependency: scripts/setup.sh --test)")
    for f in dist.files or []:
        if str(f).endswith("finger_edu_description/robots/finger_edu.urdf"):
            return pathlib.Path(dist.locate_file(f))
    pytest.skip("example-robot-data has no FingerEdu here")


def description() -> dict:
    return tomllib.loads(EXAMPLE.read_text())


def mounts(d: dict) -> list:
    return [np.array(f["mount"], dtype=float) for f in d["hand"]["fingers"]]


@pytest.fixture(scope="module")
def trifinger():
    urdf = finger_edu_path()
    return urdf, graspopt.load_file(str(EXAMPLE)).scenario


def se3(M: np.ndarray):
    return pin.SE3(M[:3, :3].copy(), M[:3, 3].copy())


# ------------------------------------------------------------------------------------ kinematics, dynamics
def test_the_mounts_are_the_trifinger_geometry():
    """Written from robot_properties_fingers' trifingeredu xacro, restated here: finger k's base_link
    at Rz(θ_k) (-0.0455, 0, 0) on the stage, turned by θ_k = 0°, 120°, 240°."""
    for M, theta in zip(mounts(description()), (0.0, 2 * math.pi / 3, 4 * math.pi / 3)):
        c, s = math.cos(theta), math.sin(theta)
        expected = np.array([[c, -s, 0, -0.0455 * c], [s, c, 0, -0.0455 * s], [0, 0, 1, 0], [0, 0, 0, 1]])
        assert np.allclose(M, expected, atol=1e-15)


def test_the_three_fingers_against_pinocchio(trifinger):
    urdf, sc = trifinger
    hand = sc.hand.urdf
    assert len(hand) == 3 and [f.name for f in hand.fingers] == ["finger_0", "finger_120", "finger_240"]
    model = pin.buildModelFromUrdf(str(urdf))  # one copy; each finger is it at its mount
    data = model.createData()
    tip = model.getFrameId("finger_tip_link")
    rng = np.random.default_rng(7)
    base = np.eye(4)
    base[:3, :3] = pin.rpy.rpyToMatrix(0.2, -0.1, 0.7)
    base[:3, 3] = [0.05, -0.02, 0.1]
    for i, M in enumerate(mounts(description())):
        f = hand.fingers[i]
        assert list(f.joint_names) == [model.names[j] for j in range(1, model.njoints)]
        R = M[:3, :3]
        for _ in range(20):
            q = rng.uniform(f.lower_limits, f.upper_limits)
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            X = se3(M) * data.oMf[tip]  # the tip frame in the hand frame
            assert np.allclose(hand.tip_frame(i, q), X.homogeneous, atol=1e-12)
            assert np.allclose(hand.contact_centre(i, q), X.translation, atol=1e-12)
            J = R @ pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)[:3]
            assert np.allclose(hand.contact_jacobian(i, q), J, atol=1e-12)
            Mq = pin.crba(model, data, q)
            Mq = np.triu(Mq) + np.triu(Mq, 1).T
            assert np.allclose(hand.joint_inertia(i, q), Mq, rtol=1e-9, atol=1e-14)
            # Gravity in the hand frame; Pinocchio's in the URDF's root frame (its default, -9.81 z).
            gravity = R @ model.gravity.linear
            g = pin.computeGeneralizedGravity(model, data, q)
            assert np.allclose(hand.gravity_torques(i, q, gravity), g, rtol=1e-9, atol=1e-12)
            # Carried by a palm pose: points move with it, torques stay.
            assert np.allclose(hand.contact_centre(i, q, base), base[:3, :3] @ X.translation + base[:3, 3], atol=1e-12)
            assert np.allclose(hand.gravity_torques(i, q, base[:3, :3] @ gravity, base), g, rtol=1e-9, atol=1e-12)


def test_the_palm_is_the_three_housings(trifinger):
    """Each copy's base_link and the links fixed to it (finger_base_link's four meshes), placed by its mount:
    twelve shapes; the links' shapes are one mesh per moving link."""
    _, sc = trifinger
    hand = sc.hand.urdf
    palm = hand.palm_shapes
    assert len(palm) == 12 and {sh.link for sh in palm} == {"finger_base_link"}
    for i in range(3):
        assert [[sh.link for sh in link] for link in hand.link_shapes(i)] == [
            ["finger_upper_link"], ["finger_middle_link"], ["finger_lower_link"]]
        assert hand.contact_shape(i) == 0  # the lower link's mesh: the tip link has none
    # The housings' poses: copy k's are copy 0's turned by θ_k about the stage's vertical.
    Ms = mounts(description())
    for k in (1, 2):
        turn = Ms[k] @ np.linalg.inv(Ms[0])
        for a, b in zip(palm[0:4], palm[4 * k:4 * k + 4]):
            assert np.allclose(turn @ np.asarray(a.pose), np.asarray(b.pose), atol=1e-12)


# ---------------------------------------------------------------------------------- two files, and refusals
def spatial_two_files() -> dict:
    """Finger l of the planar test hand and finger a of the three-finger one, a's palm turned and moved."""
    fingers = [
        {"urdf": str(DATA / "planar_two_finger_hand.urdf"), "palm": "palm", "tip": "l_tip"},
        {"urdf": str(DATA / "three_finger_hand.urdf"), "palm": "palm", "tip": "a_tip",
         "mount": TWO_FILE_MOUNT.tolist()},
    ]
    return {
        "format": "graspopt-scenario/1", "name": "two-files", "space": "spatial",
        "hand": {"fingers": fingers},
        "object": {"shape": "box", "size": [0.02, 0.02, 0.02], "mass": 0.01, "friction": 0.8,
                   "candidates": {"per_side": 2}},
        "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0]}},
        "required": {"accelerations": {"vertices": [[0.0] * 6]},
                     "wrenches": {"vertices": [[0.0, 0.0, 0.098, 0.0, 0.0, 0.0]]}},
        "search": {"bases": [[x, y, -0.005] for x in (0.0, 0.01, 0.02) for y in (0.03, 0.04, 0.05)],
                   "touch_tolerance": 1e-9, "enveloping_tolerance": 0.001},
    }


# Finger a's palm turned by π about z and put 4 cm along x, 1 cm down: the two fingers face each other.
TWO_FILE_MOUNT = np.array([[-1.0, 0.0, 0.0, 0.04], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -0.01], [0.0, 0.0, 0.0, 1.0]])


def test_a_hand_of_two_files_loads_and_solves():
    s = graspopt.build(spatial_two_files())
    hand = s.hand.urdf
    planar = graspopt.load_hand(str(DATA / "planar_two_finger_hand.urdf"), palm="palm", fingers=["l_tip"])
    three = graspopt.load_hand(str(DATA / "three_finger_hand.urdf"), palm="palm", fingers=["a_tip"])
    rng = np.random.default_rng(3)
    for _ in range(10):
        ql = rng.uniform(-1.0, 1.0, 2)
        qa = rng.uniform(-0.7, 1.1, 3)
        # Each finger where its own file puts it, the second carried by its mount.
        assert np.allclose(hand.tip_frame(0, ql), planar.tip_frame(0, ql), atol=1e-14)
        assert np.allclose(hand.tip_frame(1, qa), TWO_FILE_MOUNT @ three.tip_frame(0, qa), atol=1e-14)
        assert np.allclose(hand.joint_inertia(1, qa), three.joint_inertia(0, qa), rtol=1e-12)
        assert np.allclose(hand.contact_jacobian(1, qa), TWO_FILE_MOUNT[:3, :3] @ three.contact_jacobian(0, qa),
                           atol=1e-14)
    # The palm: both files' palm boxes, the second placed by the mount.
    assert len(hand.palm_shapes) == len(planar.palm_shapes) + len(three.palm_shapes) == 2
    assert np.allclose(np.asarray(hand.palm_shapes[1].pose), TWO_FILE_MOUNT @ np.asarray(three.palm_shapes[0].pose))
    assert [list(f.joint_names) for f in s.hand.fingers] == [["l1", "l2"], ["a1", "a2", "a3"]]
    # Solved: branch and bound and the exhaustive search agree, and the optimum's contacts are on their points.
    r, every = graspopt.solve(s), graspopt.solve(s, exhaustive=True)
    assert r.status == every.status == "optimal" and r.stats["feasible"] > 0
    assert r.rho == every.rho and r.optimum_index == every.optimum_index
    ev = r.optimum
    for i, track in enumerate(ev.fingers):
        point = np.asarray(s.object.candidates[ev.candidate.points[i]].point)
        assert np.allclose(hand.contact_centre(i, np.asarray(track.reference.q), np.asarray(ev.candidate.palm)), point,
                           atol=1e-9)


def test_one_file_finger_by_finger_is_the_single_urdf_hand():
    """The planar test hand given as two fingers of one file each (identity mounts) is the same hand as
    [hand] urdf = ...: the paper's Case I with it gives the same ρ and optimum."""
    d = tomllib.loads((REPO / "examples" / "paper-case1.toml").read_text())
    urdf = str(DATA / "planar_two_finger_hand.urdf")
    single = copy.deepcopy(d)
    single["hand"] = {"urdf": urdf, "palm": "palm", "fingers": [{"tip": "l_tip"}, {"tip": "r_tip"}]}
    several = copy.deepcopy(d)
    several["hand"] = {"fingers": [{"urdf": urdf, "palm": "palm", "tip": t} for t in ("l_tip", "r_tip")]}
    a, b = graspopt.solve(graspopt.build(single)), graspopt.solve(graspopt.build(several))
    assert a.status == b.status == "optimal"
    assert a.rho == b.rho and a.optimum_index == b.optimum_index


def test_the_two_forms_do_not_mix():
    d = spatial_two_files()
    mixed = copy.deepcopy(d)
    mixed["hand"]["urdf"] = str(DATA / "three_finger_hand.urdf")
    mixed["hand"]["palm"] = "palm"
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.urdf: not allowed here: conflicts with 'hand\.urdf'"):
        graspopt.build(mixed)
    missing = copy.deepcopy(d)
    del missing["hand"]["fingers"][0]["urdf"]
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.urdf: missing field .*hand\.fingers\[1\]\.urdf names a URDF"):
        graspopt.build(missing)
    links = copy.deepcopy(d)
    links["hand"]["fingers"][0] = {"links": [{"length": 0.03, "mass": 0.01}]}
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.links: not allowed here"):
        graspopt.build(links)
    for key, value in (("palm", "palm"), ("srdf", "x.srdf")):
        extra = copy.deepcopy(d)
        extra["hand"][key] = value
        with pytest.raises(graspopt.ScenarioError, match=rf"hand\.{key}: not allowed here"):
            graspopt.build(extra)
    no_palm = copy.deepcopy(d)
    del no_palm["hand"]["fingers"][1]["palm"]
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[1\]\.palm: missing field"):
        graspopt.build(no_palm)


def test_errors_name_the_finger_that_asked(tmp_path):
    d = spatial_two_files()
    gone = copy.deepcopy(d)
    gone["hand"]["fingers"][1]["urdf"] = str(tmp_path / "nowhere.urdf")
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[1\]\.urdf: urdf: cannot open file .*nowhere\.urdf"):
        graspopt.build(gone)
    palm = copy.deepcopy(d)
    palm["hand"]["fingers"][1]["palm"] = "hand"
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[1\]\.palm: urdf: palm: no link 'hand'"):
        graspopt.build(palm)
    tip = copy.deepcopy(d)
    tip["hand"]["fingers"][0]["tip"] = "r_tip_nope"
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.tip: urdf: tip: no link 'r_tip_nope'"):
        graspopt.build(tip)
    # Two copies of one file share their tip link's name: they must be named apart.
    same = copy.deepcopy(d)
    same["hand"]["fingers"][1] = dict(same["hand"]["fingers"][0], mount=TWO_FILE_MOUNT.tolist())
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[1\]\.name: finger 1 is named 'l_tip' too"):
        graspopt.build(same)
    same["hand"]["fingers"][1]["name"] = "l_copy"
    assert [f.name for f in graspopt.build(same).hand.fingers] == ["l_tip", "l_copy"]


# ----------------------------------------------------------------------------------- the example's optimum
def stl_vertices(path: str) -> np.ndarray:
    data = pathlib.Path(path).read_bytes()
    if data[:5] == b"solid" and b"facet" in data[:400]:
        return np.array([[float(x) for x in line.split()[1:4]] for line in data.decode().splitlines()
                         if line.strip().startswith("vertex")])
    n = struct.unpack("<I", data[80:84])[0]
    rec = np.frombuffer(data[84:84 + 50 * n], dtype=np.dtype([("n", "<3f4"), ("v", "<9f4"), ("a", "<u2")]))
    return rec["v"].reshape(-1, 3).astype(float)


class PinocchioFinger:
    """One copy of the FingerEdu in Pinocchio, its collision geometry read by pin.buildGeomFromUrdf."""

    def __init__(self, urdf: pathlib.Path):
        self.fcl = pin.hppfcl if hasattr(pin, "hppfcl") else __import__("coal")
        self.Transform = getattr(self.fcl, "Transform3s", None) or self.fcl.Transform3f
        self.model = pin.buildModelFromUrdf(str(urdf))
        robots = urdf.parents[2]  # .../robots: holds finger_edu_description
        self.geom = pin.buildGeomFromUrdf(self.model, str(urdf), pin.GeometryType.COLLISION,
                                          package_dirs=[str(robots.parents[1]), str(robots)])
        self.data, self.gdata = self.model.createData(), pin.GeometryData(self.geom)

    def placed(self, q, world_from_root):
        """Each collision object: (its parent link, its geometry, its pose in the world)."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q))
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata)
        out = []
        for g, go in enumerate(self.geom.geometryObjects):
            link = self.model.frames[go.parentFrame].name
            out.append((link, go, world_from_root @ self.gdata.oMg[g].homogeneous))
        return out

    def tip(self, q):
        """The tip link's frame in the URDF's root frame."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q))
        pin.updateFramePlacements(self.model, self.data)
        return self.data.oMf[self.model.getFrameId("finger_tip_link")].homogeneous

    def tf(self, M):
        return self.Transform(M[:3, :3].copy(), M[:3, 3].copy())

    def distance(self, a, Ma, b, Mb) -> float:
        return self.fcl.distance(a, self.tf(Ma), b, self.tf(Mb), self.fcl.DistanceRequest(), self.fcl.DistanceResult())


@pytest.fixture(scope="module")
def optimum(trifinger):
    """The full example solved (both searches of the command line: ~25 s; one search ~11 s here)."""
    _, sc = trifinger
    r = graspopt.solve(sc)
    assert r.status == "optimal", r.reason
    return r


def one_turn() -> graspopt.Scenario:
    """The example with its platform at one yaw (15°: its second orientation), 12,144 candidates: quick."""
    d = description()
    d["search"]["orientations"] = d["search"]["orientations"][1:2]
    return graspopt.build(d, base_dir=str(EXAMPLE.parent))


def test_one_turns_optimum_is_clear_of_the_cube_the_stage_and_the_other_fingers(trifinger):
    urdf, _ = trifinger
    sc = one_turn()
    r = graspopt.solve(sc)
    assert r.status == "optimal", r.reason
    check_clear(urdf, sc, r)


@pytest.mark.long
def test_the_optimum_is_clear_of_the_cube_the_stage_and_the_other_fingers(trifinger, optimum):
    urdf, sc = trifinger
    check_clear(urdf, sc, optimum)


def check_clear(urdf, sc, optimum):
    """Pinocchio + coal on the same URDF, graspopt's joint angles and palm pose only: every collision shape
    clear of the cube (the contact's shape: touching only), of the stage and of the other fingers."""
    hand = sc.hand.urdf
    ev = optimum.optimum
    assert ev.feasible and ev.rho == optimum.rho
    P = np.asarray(ev.candidate.palm)
    Ms = mounts(description())
    poses = [np.asarray(sc.reference_pose)] + [np.asarray(p) for p in sc.poses]
    pf = PinocchioFinger(urdf)
    cube = pf.fcl.Box(2 * HALF, 2 * HALF, 2 * HALF)
    points = [sc.object.candidates[k] for k in ev.candidate.points]

    # The contact points on the cube's side faces (Σ_O), the normal the face's inward one.
    for c in points:
        p, n = np.asarray(c.point), np.asarray(c.normal)
        side = int(np.argmax(np.abs(p[:2])))
        assert abs(abs(p[side]) - HALF) <= 1e-12 and np.all(np.abs(p) <= HALF + 1e-12)
        assert np.allclose(n, -np.sign(p[side]) * np.eye(3)[side])

    tip_points = []  # each contact point fixed in its tip link (where the sphere touched at B_r)
    for i, t in enumerate(ev.fingers):
        T0 = hand.tip_frame(i, np.asarray(t.reference.q), P)
        tip_points.append(np.linalg.inv(T0) @ np.append(np.asarray(points[i].point), 1.0))
    for k, X in enumerate(poses):
        qs = [np.asarray(t.reference.q if k == 0 else t.poses[k - 1].q) for t in ev.fingers]
        placed = [pf.placed(q, P @ M) for q, M in zip(qs, Ms)]  # Σ_O from each copy's URDF root
        for i, objects in enumerate(placed):
            T = P @ Ms[i] @ pf.tip(qs[i])  # Pinocchio's tip frame
            assert np.allclose(hand.tip_frame(i, qs[i], P), T, atol=1e-9)
            p, n = np.asarray(points[i].point), np.asarray(points[i].normal)
            # The point fixed in the tip link on the candidate point, carried with the cube (paper, assumption
            # 3); at B_r the sphere's centre r off the face, at a pose it turns a little about that point.
            assert np.allclose(T @ tip_points[i], X @ np.append(p, 1.0), atol=1e-9)
            centre = np.linalg.inv(X)[:3] @ np.append(T[:3, 3], 1.0)
            assert np.allclose(centre, p - RADIUS * n, atol=1e-9 if k == 0 else 5e-4), (k, i)
            for link, go, W in objects:
                d_cube = pf.distance(go.geometry, W, cube, X)
                V = stl_vertices(go.meshPath) * np.asarray(go.meshScale)
                world = (W[:3, :3] @ V.T).T + W[:3, 3]
                # The stage (z = -HALF in Σ_O): every vertex of every shape above it.
                assert world[:, 2].min() > -HALF + TOUCH, (k, i, link)
                if link == "finger_lower_link":
                    # The contact's shape: only its hemispherical end may touch the cube. At B_r no vertex is
                    # inside; at a pose those inside (the sphere turned) are on the cap, a fraction of a mm in.
                    in_cube = (np.linalg.inv(X)[:3, :3] @ (world - X[:3, 3]).T).T
                    depth = HALF - np.abs(in_cube).max(axis=1)
                    inside = depth > 1e-6
                    if k == 0:
                        assert not inside.any(), (k, i, int(inside.sum()))
                    else:
                        assert np.all(depth[inside] < 2e-4), (k, i, depth.max())
                        assert np.all(np.linalg.norm(in_cube[inside] - centre, axis=1) < RADIUS + 1e-3)
                    assert d_cube > (-1e-6 if k == 0 else -2e-4), (k, i, d_cube)
                else:
                    assert d_cube > TOUCH, (k, i, link, d_cube)
        # The fingers against each other: every link and housing of one copy against every one of another's.
        for i in range(3):
            for j in range(i + 1, 3):
                for li, gi, Wi in placed[i]:
                    for lj, gj, Wj in placed[j]:
                        assert pf.distance(gi.geometry, Wi, gj.geometry, Wj) > TOUCH, (k, i, li, j, lj)


@pytest.mark.long
def test_the_example_s_numbers_are_the_readme_s(trifinger, optimum):
    """The README quotes the example's ρ and candidate count: they are these (the count from the file:
    palm placements × ordered triples of distinct points)."""
    _, sc = trifinger
    d = description()
    n = len(d["object"]["candidates"])
    placements = len(d["search"]["bases"]) * len(d["search"]["orientations"])
    count = placements * n * (n - 1) * (n - 2)
    assert optimum.stats["candidates"] == count
    readme = (REPO / "README.md").read_text()
    assert f"trifinger-cube: ρ = {optimum.rho:.6f} N·m" in readme
    assert f"{count} candidates" in readme


def test_round_trip_through_dump_and_loads(trifinger):
    _, sc = trifinger
    d = description()
    for f in d["hand"]["fingers"]:  # package:// is looked up, not relative: dump writes it as it is
        assert f["urdf"].startswith("package://")
    again = graspopt.loads(graspopt.dump(d), base_dir=str(EXAMPLE.parent))
    a, b = sc.hand.urdf, again.hand.urdf
    assert [f.name for f in again.hand.fingers] == [f.name for f in sc.hand.fingers]
    rng = np.random.default_rng(11)
    for i, f in enumerate(sc.hand.fingers):
        q = rng.uniform(f.lower_limits, f.upper_limits)
        assert np.array_equal(a.tip_frame(i, q), b.tip_frame(i, q))
        assert np.array_equal(np.asarray(f.mount), np.asarray(again.hand.fingers[i].mount))
    assert len(a.palm_shapes) == len(b.palm_shapes)
    assert len(again.object.candidates) == len(sc.object.candidates)
