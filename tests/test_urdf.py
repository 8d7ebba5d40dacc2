"""URDF hands and the general inverse kinematics against Pinocchio loading the
same URDF (positions, point Jacobians, M_r, g_r), on every finger of the
Allegro hand (example-robot-data, a test dependency) and of graspopt's own
test hand (tests/data/three_finger_hand.urdf); the paper cases unchanged."""

import importlib.metadata
import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import graspopt
from conftest import tier_budget

pin = pytest.importorskip("pinocchio")

DATA = pathlib.Path(__file__).parent / "data"
ROOT = pathlib.Path(__file__).parent.parent


def allegro_path():
    """The Allegro hand's URDF, found through the installed example-robot-data
    distribution (it ships data only, no Python module)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (a test dependency: scripts/setup.sh --test)")
    for f in dist.files or []:
        if str(f).endswith("allegro_hand_description/urdf/allegro_right_hand.urdf"):
            return pathlib.Path(dist.locate_file(f))
    pytest.skip("example-robot-data has no Allegro hand here")


HANDS = {
    "own": (lambda: DATA / "three_finger_hand.urdf", "palm", ["a_tip", "b3_link", "c3_link"]),
    "allegro": (allegro_path, "palm_link", ["link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"]),
}


class Reference:
    """Pinocchio's full model of the hand; one finger's joints set, the rest at random."""

    def __init__(self, path, palm):
        self.model = pin.buildModelFromUrdf(str(path))
        self.data = self.model.createData()
        self.palm = self.model.getFrameId(palm)
        self.rng = np.random.default_rng(7)

    def configuration(self, finger, q):
        full = pin.randomConfiguration(self.model)  # the other fingers anywhere
        v_index = []
        for name, qk in zip(finger.joint_names, q):
            j = self.model.joints[self.model.getJointId(name)]
            if j.nq == 2:  # continuous: (cos, sin)
                full[j.idx_q:j.idx_q + 2] = [math.cos(qk), math.sin(qk)]
            else:
                full[j.idx_q] = qk
            v_index.append(j.idx_v)
        return full, v_index

    def evaluate(self, finger, q, point=np.zeros(3)):
        m, d = self.model, self.data
        full, iv = self.configuration(finger, q)
        pin.forwardKinematics(m, d, full)
        pin.updateFramePlacements(m, d)
        tip = m.getFrameId(finger.name)
        palm = d.oMf[self.palm]
        X = palm.inverse() * d.oMf[tip]  # the tip frame in the palm frame
        p = X.translation + X.rotation @ point
        J6 = pin.computeFrameJacobian(m, d, full, tip, pin.LOCAL_WORLD_ALIGNED)
        # Move the reference point to `point` and express in palm axes.
        r_world = d.oMf[tip].rotation @ point
        Jv = J6[:3] + np.cross(J6[3:].T, r_world).T  # ṗ = v + ω × r
        J = palm.rotation.T @ Jv[:, iv]
        M = pin.crba(m, d, full)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(m, d, full)
        gravity_palm = palm.rotation.T @ m.gravity.linear
        return p, J, M[np.ix_(iv, iv)], g[iv], gravity_palm


def random_q(finger, rng):
    lo = np.where(np.isfinite(finger.lower_limits), finger.lower_limits, -math.pi)
    hi = np.where(np.isfinite(finger.upper_limits), finger.upper_limits, math.pi)
    return rng.uniform(lo, hi)


def close(a, b, rel=1e-9):
    a, b = np.asarray(a), np.asarray(b)
    return np.linalg.norm(a - b) <= rel * max(np.linalg.norm(b), 1e-300) + 1e-15


@pytest.fixture(params=sorted(HANDS), scope="module")
def hand(request):
    get_path, palm, tips = HANDS[request.param]
    path = get_path()
    return graspopt.load_urdf_fingers(str(path), palm, tips), Reference(path, palm)


def test_fingers_carry_limits(hand):
    fingers, ref = hand
    for f in fingers:
        assert f.joints == len(f.joint_names) >= 3
        for k, name in enumerate(f.joint_names):
            j = ref.model.joints[ref.model.getJointId(name)]
            if j.nq == 1:
                assert f.lower_limits[k] == ref.model.lowerPositionLimit[j.idx_q]
                assert f.upper_limits[k] == ref.model.upperPositionLimit[j.idx_q]
            else:
                assert np.isinf(f.lower_limits[k]) and np.isinf(f.upper_limits[k])
            assert f.effort_limits[k] == ref.model.effortLimit[j.idx_v]


def test_kinematics_and_dynamics_match_pinocchio(hand):
    fingers, ref = hand
    rng = np.random.default_rng(3)
    for f in fingers:
        n = f.joints
        for _ in range(200):
            q = random_q(f, rng)
            p_ref, J_ref, M_ref, g_ref, gravity = ref.evaluate(f, q)
            p = f.link_points(q)[-1]
            assert close(p, p_ref), (f.name, p, p_ref)
            J = f.point_jacobian(q, n - 1, p)
            assert close(J, J_ref), (f.name, J, J_ref)
            assert close(f.joint_inertia(q), M_ref), f.name
            assert close(f.gravity_torques(q, gravity), g_ref), f.name
            # The Jacobian against central differences too.
            h = 1e-6
            D = np.column_stack([(f.link_points(q + h * e)[-1] - f.link_points(q - h * e)[-1]) / (2 * h)
                                 for e in np.eye(n)])
            assert np.linalg.norm(J - D) <= 1e-8


@pytest.mark.budget
def test_ik_reaches_random_targets(hand):
    fingers, ref = hand
    rng = np.random.default_rng(11)
    point = np.array([0.001, -0.002, 0.003])  # fixed in the tip link
    for f in fingers:
        ik = graspopt.GeneralIk(f)
        ok, n = 0, tier_budget(250, 1000)
        worst = 0.0
        for _ in range(n):
            target = ref.evaluate(f, random_q(f, rng), point)[0]
            r = ik.solve(np.eye(4), point, target)
            assert r.status == graspopt.IkStatus.OK, (f.name, target, r.reason)
            assert f.within_limits(r.q, 0.0)
            reached = ref.evaluate(f, r.q, point)[0]  # checked by Pinocchio
            worst = max(worst, np.linalg.norm(reached - target))
            ok += 1
        print(f"IK {f.name}: {ok}/{n} reached, worst error {worst:.2e} m")
        assert worst <= 1e-9
        far = ik.solve(np.eye(4), point, np.array([2.0, 0.0, 0.0]))
        assert far.status == graspopt.IkStatus.UNREACHABLE and "reach" in far.reason
        assert not far


def test_ik_function_and_rest_posture():
    f = graspopt.load_urdf_fingers(str(DATA / "three_finger_hand.urdf"), "palm", ["a_tip"])[0]
    q = np.array([0.2, 0.7, 0.5])
    target = f.link_points(q)[-1]
    r = graspopt.inverse_kinematics(f, np.eye(4), np.zeros(3), target, q_rest=q)
    assert r and np.linalg.norm(f.link_points(r.q)[-1] - target) <= 1e-10
    with pytest.raises(ValueError, match="q_rest"):
        graspopt.inverse_kinematics(f, np.eye(4), np.zeros(3), target, q_rest=np.zeros(2))


def test_errors_are_clear(tmp_path):
    with pytest.raises(ValueError, match="cannot open"):
        graspopt.load_urdf_fingers(str(tmp_path / "none.urdf"), "palm", ["tip"])
    with pytest.raises(ValueError, match="no link 'nope'"):
        graspopt.load_urdf_fingers(str(DATA / "three_finger_hand.urdf"), "palm", ["nope"])
    with pytest.raises(ValueError, match="not an ancestor"):
        graspopt.load_urdf_fingers(str(DATA / "three_finger_hand.urdf"), "a1_link", ["b3_link"])


def test_planar_three_link_fingers_solve():
    """Planar step 1 takes three-link fingers through the general IK."""
    text = (ROOT / "examples/paper-case1.toml").read_text()
    link = '[[hand.fingers.links]]\nlength = 0.035\nmass = 0.02\ninertia = "rod"\nlower = {lo}\nupper = {hi}\n'
    fingers = ""
    for name, limits in (("finger 1", [("0.5", "pi"), ("-1.6", "0.0"), ("-1.6", "0.0")]),
                         ("finger 2", [("0.0", "2.6"), ("0.0", "1.6"), ("0.0", "1.6")])):
        fingers += f'[[hand.fingers]]\nname = "{name}"\n' + "".join(
            link.format(lo=lo if lo[0].isdigit() or lo[0] == "-" else f'"{lo}"',
                        hi=hi if hi[0].isdigit() or hi[0] == "-" else f'"{hi}"') for lo, hi in limits)
    start, end = text.index("[[hand.fingers]]"), text.index("# A 0.05 x 0.10")
    text = text[:start] + fingers + "\n" + text[end:]
    text = text.replace("step = 0.005 }", "step = 0.02 }")
    scenario = graspopt.loads(text)
    result = graspopt.solve(scenario)
    assert result is not None


@pytest.mark.skipif(not os.environ.get("GRASPOPT_MAIN_RESULT"),
                    reason="set GRASPOPT_MAIN_RESULT to main's result.json of paper-case1 to compare")
def test_paper_case1_unchanged(tmp_path):
    subprocess.run([sys.executable, "-m", "graspopt", "solve", str(ROOT / "examples/paper-case1.toml"),
                    "--out", str(tmp_path), "--no-figures"], check=True)
    ours = json.loads((tmp_path / "result.json").read_text())
    main = json.loads(pathlib.Path(os.environ["GRASPOPT_MAIN_RESULT"]).read_text())

    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if "time" not in k and "seconds" not in k}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x

    assert strip(ours) == strip(main)


# ---------------------------------------------------------------------------------------- the hand as one thing
SPHERE_TIPS = {
    "own": [{"tip": "a_tip", "contact": {"centre": [0.002, 0.001, 0.0], "radius": 0.008}},
            {"tip": "b3_link", "contact": {"centre": [0.03, 0.0, 0.0], "radius": 0.0}},
            {"tip": "c3_link", "contact": {"centre": [0.0, 0.0, 0.028], "radius": 0.005}}],
    "allegro": [{"tip": t, "contact": {"centre": [0.0, 0.0, 0.0], "radius": 0.012}} for t in HANDS["allegro"][2]],
}


@pytest.fixture(params=sorted(HANDS), scope="module")
def whole_hand(request):
    get_path, palm, _ = HANDS[request.param]
    path = get_path()
    return graspopt.load_hand(str(path), palm=palm, fingers=SPHERE_TIPS[request.param]), Reference(path, palm)


def test_load_hand_equals_the_finger_functions_and_pinocchio(whole_hand):
    hand, ref = whole_hand
    rng = np.random.default_rng(21)
    base = np.eye(4)
    base[:3, :3] = pin.rpy.rpyToMatrix(0.3, -0.2, 0.9)
    base[:3, 3] = [0.1, -0.05, 0.2]
    for i, f in enumerate(hand.fingers):
        centre = np.array(hand.contacts[i]["centre"])
        for _ in range(50):
            q = random_q(f, rng)
            p_ref, J_ref, M_ref, g_ref, gravity = ref.evaluate(f, q, centre)  # palm frame
            # The same as the Finger functions (identity base) ...
            assert np.array_equal(hand.joint_points(i, q), f.link_points(q))
            c = hand.contact_centre(i, q)
            assert close(c, p_ref), (f.name, c, p_ref)
            assert close(hand.contact_jacobian(i, q), J_ref)
            assert close(hand.contact_jacobian(i, q), f.point_jacobian(q, f.joints - 1, c), 1e-12)
            assert np.array_equal(hand.joint_inertia(i, q), f.joint_inertia(q))
            assert close(hand.joint_inertia(i, q), M_ref)
            assert close(hand.gravity_torques(i, q, gravity), g_ref)
            # ... and carried by a palm pose: points move with it, torques stay.
            assert close(hand.contact_centre(i, q, base), base[:3, :3] @ p_ref + base[:3, 3])
            assert close(hand.contact_jacobian(i, q, base), base[:3, :3] @ J_ref)
            assert close(hand.gravity_torques(i, q, base[:3, :3] @ gravity, base), g_ref)
            T = hand.tip_frame(i, q, base)
            assert close(T[:3, :3] @ centre + T[:3, 3], hand.contact_centre(i, q, base))


def test_sphere_tip_ik_puts_the_centre_at_target_minus_r_n(whole_hand):
    hand, ref = whole_hand
    rng = np.random.default_rng(5)
    for i, f in enumerate(hand.fingers):
        r = hand.contacts[i]["radius"]
        solved = 0
        for _ in range(40):
            q = random_q(f, rng)
            n = rng.normal(size=3)
            n /= np.linalg.norm(n)
            target = hand.contact_centre(i, q) + r * n  # reachable: the sphere touches there at q
            res = hand.inverse_kinematics(i, target, n)
            assert res, (f.name, res)
            solved += 1
            centre = ref.evaluate(f, res.q, np.array(hand.contacts[i]["centre"]))[0]  # by Pinocchio
            assert np.linalg.norm(centre - (target - r * n)) <= 1e-9
            assert np.linalg.norm(hand.contact_point(i, res.q, n) - target) <= 1e-9
        assert solved == 40


def test_hand_rest_posture_and_spec_errors():
    # The planar 2R left finger reaches a target with either elbow; the rest picks one.
    planar = str(DATA / "planar_two_finger_hand.urdf")
    q = np.array([0.3, 0.8])
    elbow_up = graspopt.load_hand(planar, palm="palm", fingers=[{"tip": "l_tip", "rest": q}])
    target = elbow_up.contact_centre(0, q)
    assert np.allclose(elbow_up.inverse_kinematics(0, target, [0, 0, 1]).q, q, atol=1e-9)
    elbow_down = graspopt.load_hand(planar, palm="palm", fingers=[{"tip": "l_tip", "rest": [1.0, -0.8]}])
    other = elbow_down.inverse_kinematics(0, target, [0, 0, 1]).q
    assert other[1] == pytest.approx(-0.8, abs=1e-9)  # the mirror elbow: q2 -> -q2
    assert np.linalg.norm(elbow_down.contact_centre(0, other) - target) <= 1e-10
    path = str(DATA / "three_finger_hand.urdf")
    with pytest.raises(ValueError, match=r"fingers\[0\].rest"):
        graspopt.load_hand(path, palm="palm", fingers=[{"tip": "a_tip", "rest": [0.0]}])
    with pytest.raises(ValueError, match=r"fingers\[0\].contact.radius"):
        graspopt.load_hand(path, palm="palm", fingers=[{"tip": "a_tip", "contact": {"radius": -1}}])
    with pytest.raises(ValueError, match=r"fingers\[0\].centre: unknown key"):
        graspopt.load_hand(path, palm="palm", fingers=[{"tip": "a_tip", "centre": [0, 0, 0]}])
    with pytest.raises(ValueError, match="no link 'nope'"):
        graspopt.load_hand(path, palm="palm", fingers=["nope"])


def test_hand_collision_queries_by_hand():
    """tests/data/planar_two_finger_hand.urdf: spheres at link middles (r 0.008, 0.006), palm box top at z = -0.01."""
    hand = graspopt.load_hand(str(DATA / "planar_two_finger_hand.urdf"), palm="palm", fingers=["l_tip", "r_tip"])
    ql, qr = np.array([0.0, 0.0]), np.array([math.pi, 0.0])
    # Left link 0 at (-0.01, 0, 0), link 1 at (0.025, 0, 0); right link 0 at (0.01, 0, 0), link 1 at (-0.025, 0, 0).
    c = hand.finger_finger([ql, qr])
    assert abs(c.distance - (0.015 - 0.014)) <= 1e-9 and not c.colliding
    assert abs(hand.finger_palm([ql, qr]).distance - 0.004) <= 1e-6
    ball = graspopt.Shape.sphere(0.01)
    at = np.eye(4)
    at[:3, 3] = [0.0, 0.05, 0.0]
    per_link = hand.finger_object(0, ql, ball, at)
    assert abs(per_link[0].distance - (math.hypot(0.01, 0.05) - 0.018)) <= 1e-9
    assert abs(per_link[1].distance - (math.hypot(0.025, 0.05) - 0.016)) <= 1e-9
    assert per_link[1].first == "l_tip/l2_link" and per_link[1].second == "object"
    at[:3, 3] = [0.0, 0.0, -0.05]
    assert abs(hand.palm_object([ball], at).distance - (0.05 - 0.02 - 0.01)) <= 1e-6
    at[:3, 3] = [0.02, 0.0, 0.0]
    assert hand.finger_object(0, ql, ball, at)[1].colliding


def test_collision_queries_refuse_non_finite_joint_angles():
    """NaN joint angles reached FCL, which aborted the process (SIGABRT, issue 24): now a ValueError."""
    hand = graspopt.load_hand(str(DATA / "planar_two_finger_hand.urdf"), palm="palm", fingers=["l_tip", "r_tip"])
    nan = np.array([math.nan, 0.0])
    ok = np.array([0.0, 0.0])
    at = np.eye(4)
    at[:3, 3] = [0.0, 0.05, 0.0]
    ball = graspopt.Shape.sphere(0.01)
    for query in (lambda: hand.finger_palm([nan, ok]), lambda: hand.finger_finger([ok, nan]),
                  lambda: hand.finger_object(0, nan, ball, at), lambda: hand.finger_object(1, np.array([0.0, math.inf]), ball, at)):
        with pytest.raises(ValueError, match="q is not finite"):
            query()


def test_load_mesh(tmp_path):
    obj = tmp_path / "quad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    v, t = graspopt.load_mesh(str(obj), [2.0, 3.0, 1.0])
    assert t.shape == (2, 3) and v.shape == (4, 3)
    assert np.allclose(v.max(axis=0), [2.0, 3.0, 0.0])
    with pytest.raises(ValueError, match="nothere.stl"):
        graspopt.load_mesh(str(tmp_path / "nothere.stl"))
    empty = tmp_path / "empty.obj"
    empty.write_text("v 0 0 0\n")
    with pytest.raises(ValueError, match="empty.obj"):
        graspopt.load_mesh(str(empty))


def test_load_mesh_on_an_allegro_mesh():
    meshes = allegro_path().parent.parent / "meshes"
    stl = meshes / "link_3.0_tip.STL"
    if not stl.exists():
        pytest.skip("this example-robot-data has no Allegro meshes")
    v, t = graspopt.load_mesh(str(stl))
    assert len(t) > 10 and t.max() < len(v)
    # The fingertip mesh lies within a few centimetres of its link's origin.
    assert 0.005 < np.abs(v).max() < 0.06
    shape = graspopt.Shape.mesh(v, t)
    far = np.eye(4)
    far[:3, 3] = [1.0, 0.0, 0.0]
    d = graspopt.shape_clearance(shape, np.eye(4), graspopt.Shape.sphere(0.01), far).distance
    assert 1.0 - np.linalg.norm(v, axis=1).max() - 0.01 - 1e-9 <= d <= 1.0 - v[:, 0].max() - 0.01 + 1e-9


# ---------------------------------------------------------------------------------------- scenario files
def urdf_case(hand_text: str) -> str:
    text = (ROOT / "examples/paper-case1.toml").read_text()
    start, end = text.index("[hand.base]"), text.index("# A 0.05 x 0.10")
    return text[:start] + hand_text + "\n" + text[end:]


PLANAR_HAND = ('[hand]\nurdf = "planar_two_finger_hand.urdf"\npalm = "palm"\n'
               '[[hand.fingers]]\ntip = "l_tip"\n[[hand.fingers]]\ntip = "r_tip"\n')


def test_scenario_with_a_urdf_hand_loads_and_solves(tmp_path):
    (tmp_path / "hand.urdf").write_text((DATA / "planar_two_finger_hand.urdf").read_text())
    path = tmp_path / "case.toml"
    path.write_text(urdf_case(PLANAR_HAND.replace("planar_two_finger_hand.urdf", "hand.urdf")))
    s = graspopt.load(path)
    assert [f.name for f in s.hand.fingers] == ["l_tip", "r_tip"]
    assert s.hand.urdf is not None and s.hand.urdf.palm == "palm"
    # The planar search runs the chain-built fingers (segments between link points).
    result = graspopt.solve(s, threads=1)
    assert result.status == "optimal", result.reason
    assert len(result.optimum.candidate.points) == 2 and result.rho > 0
    # loads: relative to base_dir.
    assert len(graspopt.loads(urdf_case(PLANAR_HAND), base_dir=DATA).hand.fingers) == 2


@pytest.mark.parametrize("change, field", [
    (("planar_two_finger_hand.urdf", "missing.urdf"), "hand.urdf"),
    (('tip = "r_tip"', 'tip = "r_nope"'), r"hand.fingers\[1\].tip"),
    (('palm = "palm"', 'palm = "paw"'), "hand.palm"),
    (('tip = "r_tip"', 'tip = "r_tip"\nlinks = []'), r"hand.fingers\[1\].links"),
    (('tip = "r_tip"', 'tip = "r_tip"\ncontact = { radius = 0.01 }'), r"hand.fingers\[1\].contact"),
])
def test_scenario_urdf_field_errors(change, field):
    with pytest.raises(graspopt.ScenarioError, match=field) as e:
        graspopt.loads(urdf_case(PLANAR_HAND.replace(*change)), base_dir=DATA)
    assert e.value.field == field.replace("\\", "")


def test_scenario_spatial_urdf_hand_is_refused():
    text = urdf_case('[hand]\nurdf = "three_finger_hand.urdf"\npalm = "palm"\n'
                     '[[hand.fingers]]\ntip = "a_tip"\n[[hand.fingers]]\ntip = "b3_link"\n')
    with pytest.raises(graspopt.ScenarioError, match="spatial problem") as e:
        graspopt.loads(text, base_dir=DATA)
    assert e.value.field == "hand.fingers[0].tip"
