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


def test_ik_reaches_random_targets(hand):
    fingers, ref = hand
    rng = np.random.default_rng(11)
    point = np.array([0.001, -0.002, 0.003])  # fixed in the tip link
    for f in fingers:
        ik = graspopt.GeneralIk(f)
        ok, n = 0, 1000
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
