"""Prismatic and coupled (<mimic>) joints in a URDF finger (docs/decisions.md, "Prismatic and coupled joints").

- A hand written here: finger a mixes revolute and prismatic joints; finger b has a revolute joint that
  mimics another (multiplier 0.7, offset 0.1); finger c a prismatic joint that mimics a prismatic one with a
  negative multiplier across a revolute joint. Their tip positions, point Jacobians, M_r and g_r against
  Pinocchio's model of the same text read with every joint independent, mapped through the coupling
  q_full = C q + c0 that this test writes down from the URDF's numbers (J = J_full C, M_r = Cᵀ M C,
  g_r = Cᵀ g); the Jacobian against central differences too.
- The Panda hand's left finger (example-robot-data), one prismatic joint, against Pinocchio.
- The limits a coupled joint puts on its leader, intersected, derived here.
- Two spatial pinches solved end to end whose ρ is derived by hand below (a prismatic finger's "torque"
  is a force: τ = aᵀ f + g_r, a the joint axis): one with two prismatic fingers, one with a telescoping
  finger of two prismatic joints coupled 1:1 (τ = τ_1 + τ_2 through the multiplier: virtual work).
- A <mimic> whose leader is on another listed finger (the Panda hand's two fingers) is a coupling of the hand
  (tests/test_franka_pinch.py solves with it); refused on no listed finger or across the files of a hand of
  several URDFs.
- Refusals: a planar scenario with a prismatic finger; a prismatic joint without <limit>; coupled limits that
  leave nothing.
"""

from __future__ import annotations

import importlib.metadata
import json
import math
import pathlib

import numpy as np
import pytest

import graspopt
from graspopt import cli
from test_cli import validate

pin = pytest.importorskip("pinocchio")


def inertial(mass, com, diag, off=(0.0, 0.0, 0.0), rpy="0.1 -0.2 0.3"):
    return (f'<inertial><origin xyz="{com}" rpy="{rpy}"/><mass value="{mass}"/>'
            f'<inertia ixx="{diag[0]}" iyy="{diag[1]}" izz="{diag[2]}" ixy="{off[0]}" ixz="{off[1]}" iyz="{off[2]}"/>'
            '</inertial>')


def link(name, mass=0.03, com="0.01 0.002 -0.001"):
    return f'<link name="{name}">{inertial(mass, com, (2e-5, 3e-5, 2.5e-5), (1e-6, -2e-6, 5e-7))}</link>'


def joint(name, kind, parent, child, xyz, axis, rpy="0 0 0", limit=None, mimic=""):
    lim = "" if limit is None else f'<limit lower="{limit[0]}" upper="{limit[1]}" effort="{limit[2]}" velocity="1"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{lim}{mimic}</joint>')


def fixed(name, parent, child, xyz):
    return f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/><origin xyz="{xyz}"/></joint>'


B_MIMIC = (0.7, 0.1)     # b3 = 0.7 b2 + 0.1
C_MIMIC = (-0.5, 0.01)   # c3 = -0.5 c1 + 0.01
HAND = "\n".join([
    '<?xml version="1.0"?>', '<robot name="joints">', link("palm", 0.2, "0 0 0"),
    # finger a: revolute, prismatic, revolute
    link("a1"), link("a2", 0.02), link("a3", 0.015), '<link name="a_tip"/>',
    joint("a1", "revolute", "palm", "a1", "0.02 0.01 0", "0 0 1", "0.2 0 0.1", (-1.5, 1.5, 2.0)),
    joint("a2", "prismatic", "a1", "a2", "0.04 0 0.005", "1 0.2 0", "0 0.3 0", (0.0, 0.03, 20.0)),
    joint("a3", "revolute", "a2", "a3", "0.03 0 0", "0 1 0", limit=(-1.0, 1.2, 1.5)),
    fixed("a_tip_joint", "a3", "a_tip", "0.025 0 0"),
    # finger b: b3 mimics b2
    link("b1"), link("b2", 0.02), link("b3", 0.01), '<link name="b_tip"/>',
    joint("b1", "revolute", "palm", "b1", "-0.02 0 0", "0 0 1", "0 0 3.0", (-1.0, 1.0, 2.0)),
    joint("b2", "revolute", "b1", "b2", "0.04 0 0", "0 1 0", limit=(-1.0, 1.5, 1.0)),
    joint("b3", "revolute", "b2", "b3", "0.03 0 0", "0 1 0", limit=(-0.5, 0.9, 0.5),
          mimic=f'<mimic joint="b2" multiplier="{B_MIMIC[0]}" offset="{B_MIMIC[1]}"/>'),
    fixed("b_tip_joint", "b3", "b_tip", "0.02 0 0"),
    # finger c: prismatic c1, revolute c2, prismatic c3 mimicking c1
    link("c1"), link("c2", 0.02), link("c3", 0.01), '<link name="c_tip"/>',
    joint("c1", "prismatic", "palm", "c1", "0 -0.03 0", "0 0 1", "0.3 0 0", (-0.02, 0.03, 15.0)),
    joint("c2", "revolute", "c1", "c2", "0 0 0.02", "1 0 0", limit=(-1.0, 1.0, 1.0)),
    joint("c3", "prismatic", "c2", "c3", "0 0.01 0.02", "0 0.6 0.8", limit=(0.0, 0.02, 8.0),
          mimic=f'<mimic joint="c1" multiplier="{C_MIMIC[0]}" offset="{C_MIMIC[1]}"/>'),
    fixed("c_tip_joint", "c3", "c_tip", "0 0 0.015"),
    '</robot>'])
TIPS = ["a_tip", "b_tip", "c_tip"]

# The coupling, from the URDF's numbers: per finger, its chain's joints, and q_full = C q + c0.
COUPLING = {
    "a_tip": (["a1", "a2", "a3"], np.eye(3), np.zeros(3)),
    "b_tip": (["b1", "b2", "b3"], np.array([[1.0, 0.0], [0.0, 1.0], [0.0, B_MIMIC[0]]]), np.array([0, 0, B_MIMIC[1]])),
    "c_tip": (["c1", "c2", "c3"], np.array([[1.0, 0.0], [0.0, 1.0], [C_MIMIC[0], 0.0]]), np.array([0, 0, C_MIMIC[1]])),
}


@pytest.fixture(scope="module")
def fingers():
    return graspopt.urdf_fingers_from_string(HAND, "palm", TIPS)


def test_kinds_names_and_counts(fingers):
    a, b, c = fingers
    assert a.joint_kinds == ["revolute", "prismatic", "revolute"] and not a.coupled
    assert (b.joints, b.segments, b.joint_names, b.joint_kinds) == (2, 3, ["b1", "b2"], ["revolute", "revolute"])
    assert (c.joints, c.segments, c.joint_names, c.joint_kinds) == (2, 3, ["c1", "c2"], ["prismatic", "revolute"])
    for f in fingers:
        _, C, c0 = COUPLING[f.name]
        assert np.array_equal(np.asarray(f.coupling), C) and np.array_equal(np.asarray(f.coupling_offset), c0)
        assert not f.planar
        assert len(f.link_points(np.zeros(f.joints))) == f.segments + 1


def test_coupled_limits_are_intersected_and_efforts_are_the_leaders(fingers):
    a, b, c = fingers
    assert list(a.lower_limits) == [-1.5, 0.0, -1.0] and list(a.upper_limits) == [1.5, 0.03, 1.2]
    # b3 = 0.7 q + 0.1 within [-0.5, 0.9]: q within [(-0.5 - 0.1) / 0.7, (0.9 - 0.1) / 0.7]; b2's own [-1, 1.5]
    assert b.lower_limits[1] == pytest.approx(-0.6 / 0.7, abs=1e-15)
    assert b.upper_limits[1] == pytest.approx(0.8 / 0.7, abs=1e-15)
    # c3 = -0.5 q + 0.01 within [0, 0.02]: q within [(0.02 - 0.01) / -0.5, (0 - 0.01) / -0.5] = [-0.02, 0.02]
    assert c.lower_limits[0] == pytest.approx(-0.02, abs=1e-15) and c.upper_limits[0] == pytest.approx(0.02, abs=1e-15)
    assert list(b.effort_limits) == [2.0, 1.0] and list(c.effort_limits) == [15.0, 1.0]
    assert list(a.effort_limits) == [2.0, 20.0, 1.5]


def test_reach_counts_the_prismatic_travel(fingers):
    a, _, c = fingers
    # a: the origins 0.02 0.01 0 (mount, not counted), then 0.04 0 0.005, 0.03 0 0, 0.025 0 0; a2 slides up to 0.03
    assert a.reach == pytest.approx(math.hypot(0.04, 0.005) + 0.03 + 0.025 + 0.03, abs=1e-15)
    # c: 0 0 0.02, 0 0.01 0.02, 0 0 0.015; c1 travels up to 0.02 (its limits intersected), c3 = -0.5 c1 + 0.01
    # up to 0.01 + 0.5 · 0.02
    assert c.reach == pytest.approx(0.02 + math.hypot(0.01, 0.02) + 0.015 + 0.02 + (0.01 + 0.5 * 0.02), abs=1e-15)


class Reference:
    """Pinocchio's model of a URDF with every joint independent; a finger's joints set, the rest at zero."""

    def __init__(self, model, palm):
        self.model, self.data = model, model.createData()
        self.palm = model.getFrameId(palm)

    def evaluate(self, tip, names, q_full, point=np.zeros(3)):
        m, d = self.model, self.data
        full = pin.neutral(m)
        iv = []
        for name, qk in zip(names, q_full):
            j = m.joints[m.getJointId(name)]
            full[j.idx_q] = qk
            iv.append(j.idx_v)
        pin.forwardKinematics(m, d, full)
        pin.updateFramePlacements(m, d)
        f = m.getFrameId(tip)
        palm = d.oMf[self.palm]
        X = palm.inverse() * d.oMf[f]
        p = X.translation + X.rotation @ point
        J6 = pin.computeFrameJacobian(m, d, full, f, pin.LOCAL_WORLD_ALIGNED)
        Jv = J6[:3] + np.cross(J6[3:].T, d.oMf[f].rotation @ point).T  # ṗ = v + ω × r
        M = pin.crba(m, d, full)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(m, d, full)
        return p, palm.rotation.T @ Jv[:, iv], M[np.ix_(iv, iv)], g[iv], palm.rotation.T @ m.gravity.linear


def close(a, b, rel=1e-9):
    a, b = np.asarray(a), np.asarray(b)
    return np.linalg.norm(a - b) <= rel * max(np.linalg.norm(b), 1e-300) + 1e-15


def check_against(ref, f, names, C, c0, rng, count=100):
    for _ in range(count):
        q = rng.uniform(f.lower_limits, f.upper_limits)
        q_full = C @ q + c0
        assert np.allclose(f.full_configuration(q), q_full, rtol=0, atol=1e-15)
        p_ref, J_full, M_full, g_full, gravity = ref.evaluate(f.name, names, q_full)
        p = f.link_points(q)[-1]
        assert close(p, p_ref), (f.name, p, p_ref)
        J = f.point_jacobian(q, f.segments - 1, p)
        assert close(J, J_full @ C), (f.name, J, J_full @ C)
        assert close(f.joint_inertia(q), C.T @ M_full @ C), f.name
        assert close(f.gravity_torques(q, gravity), C.T @ g_full), f.name
        h = 1e-6
        D = np.column_stack([(f.link_points(q + h * e)[-1] - f.link_points(q - h * e)[-1]) / (2 * h)
                             for e in np.eye(f.joints)])
        assert np.linalg.norm(J - D) <= 1e-8, f.name


def test_kinematics_and_dynamics_match_pinocchio_through_the_coupling(fingers):
    ref = Reference(pin.buildModelFromXML(HAND, mimic=False), "palm")
    rng = np.random.default_rng(11)
    for f in fingers:
        names, C, c0 = COUPLING[f.name]
        check_against(ref, f, names, C, c0, rng)


def panda_urdf() -> pathlib.Path:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed")
    path = pathlib.Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"))
    if not path.exists():
        pytest.skip(f"no {path}")
    return path


def test_the_panda_hands_left_finger_matches_pinocchio():
    path = panda_urdf()
    (f,) = graspopt.load_urdf_fingers(str(path), "panda_hand", ["panda_leftfinger"])
    assert f.joint_kinds == ["prismatic"] and f.joint_names == ["panda_finger_joint1"]
    assert (f.lower_limits[0], f.upper_limits[0], f.effort_limits[0]) == (0.0, 0.04, 100.0)
    ref = Reference(pin.buildModelFromUrdf(str(path)), "panda_hand")
    check_against(ref, f, ["panda_finger_joint1"], np.eye(1), np.zeros(1), np.random.default_rng(5), count=20)
    # By hand: the finger slides along the hand's y; M_r is its mass, g_r = -m g·y.
    mass = ref.model.inertias[ref.model.getJointId("panda_finger_joint1")].mass
    assert f.joint_inertia(np.array([0.01]))[0, 0] == pytest.approx(mass, rel=1e-12)
    assert f.gravity_torques(np.array([0.01]), np.array([0.0, -9.81, 0.0]))[0] == pytest.approx(9.81 * mass, rel=1e-12)


# ------------------------------------------------------------------------------------- the pinches, end to end
# Σ_O: a 4 cm cube about the origin; candidate 0 at (0, 0.02, 0) (inward normal -y), 1 at (0, -0.02, 0).
# The palm at (0, 0, 0.1); finger L's joint at (0, 0.08, 0) sliding along -y, finger R's at (0, -0.08, 0)
# sliding along +y; each touches with its tip link's origin. The wrench vertices ±(0, F, 0, 0, 0, 0), each
# with gravity (0, -g0, 0) for the fingers (along their axes: g_r ≠ 0), no acceleration.
#
# A prismatic joint of axis a moving a link of mass m holds it against gravity g with τ_g = -m g·a, and
# pushes the object with force f (on the object) at τ = aᵀ f. L: a = -y, f = (·, -n_L, ·): τ_L = n_L - m_L g0.
# R: a = +y: τ_R = n_R + m_R g0. The object's y balance: n_L - n_R = ±F (the sign of the vertex); the
# tangential forces do not enter τ (J's columns are along y) and need not balance anything: zero.
#   vertex n_L = n_R + F: τ_L = n_R + F - m_L g0, τ_R = n_R + m_R g0, best at n_R = 0: max(F - m_L g0, m_R g0)
#   vertex n_R = n_L + F: τ_L = n_L - m_L g0, τ_R = n_L + F + m_R g0, best at n_L = 0: F + m_R g0 (≥ m_L g0)
# With m_L = m_R = m: ρ = F + m g0.
#
# The telescoping finger L: two prismatic joints along -y, the second at the first's link origin and
# mimicking it 1:1, so the tip is at 0.08 - 2q and q_full = (q, q). Virtual work: τ = τ_1 + τ_2 (Cᵀ τ_full).
# Contact: both joints' columns are a, so τ_full = (n_L, n_L): τ = 2 n_L. Gravity: joint 1 holds both links,
# joint 2 the outer one: τ_full = (-(m1 + m2) g·a, -m2 g·a), g·a = g0: τ_g = -(m1 + 2 m2) g0 = -G1.
#   vertex n_L = n_R + F: τ_L = 2 n_R + 2F - G1, τ_R = n_R + G2, at n_R = 0: max(2F - G1, G2)
#   vertex n_R = n_L + F: τ_L = 2 n_L - G1, τ_R = n_L + F + G2, at n_L = 0: max(G1, F + G2)
# (G2 = m_R g0; both grow with the free normal force past those values.)
F, G0 = 1.0, 9.81


def pinch_urdf(telescoping: bool, m=0.05, m1=0.02, m2=0.01, m_r=0.03) -> str:
    left = ([link("l1", m1, "0 0 0"), link("l2", m2, "0 0 0"),
             joint("j1", "prismatic", "palm", "l1", "0 0.08 -0.1", "0 -1 0", limit=(0.0, 0.05, 10.0)),
             joint("j2", "prismatic", "l1", "l2", "0 0 0", "0 -1 0", limit=(0.0, 0.04, 10.0),
                   mimic='<mimic joint="j1"/>')] if telescoping else
            [link("l2", m, "0 0 0"),
             joint("j1", "prismatic", "palm", "l2", "0 0.08 -0.1", "0 -1 0", limit=(0.0, 0.07, 10.0))])
    right = [link("r1", m_r if telescoping else m, "0 0 0"),
             joint("k1", "prismatic", "palm", "r1", "0 -0.08 -0.1", "0 1 0", limit=(0.0, 0.07, 10.0))]
    return "\n".join(['<?xml version="1.0"?>', '<robot name="pinch">', link("palm", 0.2, "0 0 0"), *left, *right,
                      '</robot>'])


def pinch_scenario(path: pathlib.Path, telescoping: bool, space="spatial") -> dict:
    path.write_text(pinch_urdf(telescoping))
    wrench = lambda s: {"wrench": [0.0, s * F, 0.0, 0.0, 0.0, 0.0], "gravity": [0.0, -G0, 0.0]}  # noqa: E731
    return {
        "format": "graspopt-scenario/1", "name": "pinch", "space": space,
        "hand": {"urdf": str(path), "palm": "palm", "fingers": [{"tip": "l2"}, {"tip": "r1"}]},
        "object": {"shape": "box", "size": [0.04, 0.04, 0.04], "mass": 0.1, "friction": 0.5,
                   "candidates": [{"point": [0.0, 0.02, 0.0], "normal": [0.0, -1.0, 0.0]},
                                  {"point": [0.0, -0.02, 0.0], "normal": [0.0, 1.0, 0.0]}]},
        "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0]}},
        "required": {"accelerations": {"vertices": [[0.0] * 6]},
                     "wrenches": {"vertices": [wrench(1.0), wrench(-1.0)]}},
        "search": {"bases": [[0.0, 0.0, 0.1]]},
    }


def test_a_pinch_of_two_prismatic_fingers_solves_to_the_hand_derived_rho(tmp_path):
    s = graspopt.build(pinch_scenario(tmp_path / "pinch.urdf", telescoping=False))
    result = graspopt.solve(s)
    assert result.status == "optimal"
    assert list(result.optimum.candidate.points) == [0, 1]
    q = [np.asarray(t.reference.q) for t in result.optimum.fingers]
    assert q[0] == pytest.approx([0.06], abs=1e-9) and q[1] == pytest.approx([0.06], abs=1e-9)
    assert result.rho == pytest.approx(F + 0.05 * G0, rel=1e-9)


def test_a_telescoping_mimic_finger_solves_to_the_hand_derived_rho(tmp_path):
    s = graspopt.build(pinch_scenario(tmp_path / "tele.urdf", telescoping=True))
    left = s.hand.fingers[0]
    assert (left.joints, left.segments, left.upper_limits[0]) == (1, 2, 0.04)  # j2's limit, intersected
    result = graspopt.solve(s)
    assert result.status == "optimal"
    assert np.asarray(result.optimum.fingers[0].reference.q) == pytest.approx([0.03], abs=1e-9)
    G1, G2 = (0.02 + 2 * 0.01) * G0, 0.03 * G0
    assert F + G2 >= G1
    assert result.rho == pytest.approx(max(2 * F - G1, G2, F + G2), rel=1e-9)
    # The joint torques at the worst case by hand: τ_L = 2F - G1 (n_R = 0), τ_R = G2.
    tau = np.asarray(result.optimum.torques)
    assert tau == pytest.approx([2 * F - G1, G2], rel=1e-7, abs=1e-9)


def test_result_json_and_the_summary_say_prismatic_and_newtons(tmp_path, capsys):
    path = tmp_path / "pinch.toml"
    path.write_text(graspopt.dump(pinch_scenario(tmp_path / "pinch.urdf", telescoping=False)))
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--no-figures", "--no-bracket"]) == 0
    text = capsys.readouterr().out
    data = json.loads((out / "result.json").read_text())
    validate(data)  # the result.json schema's joint_kinds enum
    assert data["optimum"]["joint_kinds"] == [["prismatic"], ["prismatic"]]
    assert data["optimum"]["joint_names"] == [["j1"], ["k1"]]
    assert f"ρ = {F + 0.05 * G0:.6f} N," in text
    assert "torques there: " in text and " N" in text.split("torques there: ")[1].splitlines()[0]
    assert "N·m" not in text.split("torques there: ")[1].splitlines()[0]


def test_the_figures_label_a_prismatic_joints_value_in_newtons(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from graspopt import figures, figures3d

    s = graspopt.build(pinch_scenario(tmp_path / "pinch.urdf", telescoping=False))
    scene = figures3d.scene_from_evaluation(s, graspopt.solve(s).optimum)
    assert scene.rho_unit == "N" and scene.torque_units == [["N"], ["N"]]
    fig = figures3d.draw_grasp(scene)
    bars = [ax for ax in fig.axes if ax.get_ylabel()][-1]
    assert bars.get_ylabel() == "joint force τ [N] (prismatic joints)"
    assert all(t.get_text().endswith("[N]") for t in bars.get_xticklabels())
    assert bars.get_legend().get_texts()[0].get_text().endswith(" N")
    assert "ρ = 1.49 N" in fig._suptitle.get_text()
    plt.close(fig)
    # A hand of both: each bar its unit, ρ in "N or N·m".
    fig, ax = plt.subplots()
    figures.torque_bars(ax, ["a", "b"], [[0.1, 2.0], [-0.3]], 2.0, "ρ", "B_r", units=[["N·m", "N"], ["N·m"]])
    assert [t.get_text() for t in ax.get_xticklabels()] == ["a\njoint 1 [N·m]", "a\njoint 2 [N]", "b\njoint 1 [N·m]"]
    assert ax.get_legend().get_texts()[0].get_text() == "±ρ = ±2.0000 N or N·m"
    plt.close(fig)


def test_unit_slip_warnings_leave_a_prismatic_joints_limits_alone(tmp_path):
    """Limits beyond ±2π are a slip of degrees for a revolute joint, a length for a prismatic one."""
    from graspopt.scale_check import _finger_reach, scale_warnings

    d = pinch_scenario(tmp_path / "pinch.urdf", telescoping=False)
    (tmp_path / "pinch.urdf").write_text(pinch_urdf(False).replace('upper="0.07"', 'upper="7.0"'))
    s = graspopt.build(d)
    assert s.hand.fingers[0].upper_limits[0] == 7.0
    assert not [w for w in scale_warnings(s) if "degrees" in w]
    # The reach counts the travel: the tip link is the sliding link itself, 7 m out at its limit (0 at q = 0).
    assert _finger_reach(s.hand.fingers[0]) == pytest.approx(7.0, abs=1e-12)


@pytest.mark.parametrize("limits, rejection, reason", [
    ((0.0, 0.05), "unreachable", "the point is 0.06 m from the finger's first joint, 0.01 m beyond its links' reach "
                                 "of 0.05 m"),
    ((0.065, 0.07), "joint_limits", "joint 1 would need q = 0.06 m, 0.005 m below its lower limit 0.065")])
def test_a_slide_that_misses_its_target_is_told_in_metres(tmp_path, limits, rejection, reason):
    """Finger L's slide needs q = 0.06 m for candidate 0: beyond a travel of 0.05 m it is out of reach (the
    travel is the reach); from a lower limit of 0.065 m it is outside the limits, by 0.005 m."""
    d = pinch_scenario(tmp_path / "pinch.urdf", telescoping=False)
    (tmp_path / "pinch.urdf").write_text(pinch_urdf(False).replace(
        '<limit lower="0.0" upper="0.07" effort="10.0" velocity="1"/></joint>\n<link name="r1"',
        f'<limit lower="{limits[0]}" upper="{limits[1]}" effort="10.0" velocity="1"/></joint>\n<link name="r1"'))
    s = graspopt.build(d)
    assert (s.hand.fingers[0].lower_limits[0], s.hand.fingers[0].upper_limits[0]) == limits
    ev = graspopt.evaluate(s, graspopt.Candidate(np.array([0.0, 0.0, 0.1]), [0, 1], np.eye(3)))
    assert ev.rejection == rejection
    assert reason in ev.reason, ev.reason


# ---------------------------------------------------------------------------------------------- refusals
def test_a_planar_scenario_refuses_a_prismatic_finger(tmp_path):
    """A finger in the plane (z axes, links at z = 0) whose second joint slides along its link: not planar."""
    from test_urdf import urdf_case

    (tmp_path / "p.urdf").write_text("\n".join([
        '<?xml version="1.0"?>', '<robot name="p">', link("palm"), link("s1"), link("s2"),
        joint("p1", "revolute", "palm", "s1", "0 0 0", "0 0 1", limit=(-1.0, 1.0, 1.0)),
        joint("p2", "prismatic", "s1", "s2", "0.05 0 0", "1 0 0", limit=(0.0, 0.02, 1.0)), '</robot>']))
    path = tmp_path / "case.toml"
    path.write_text(urdf_case('[hand]\nurdf = "p.urdf"\npalm = "palm"\n[[hand.fingers]]\ntip = "s2"\n'))
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.tip.*not planar \(every joint revolute"):
        graspopt.load_file(str(path))


def test_a_mimic_across_fingers_is_a_coupling_of_the_hand_and_refused_across_files(tmp_path):
    """The Panda hand's two fingers from one URDF: joint 2 follows joint 1 as a coupling of the hand (the
    follower a variable of its own finger); a finger whose leader is in no listed finger, or a hand of several
    URDFs (each file its own robot), is refused naming both joints."""
    path = panda_urdf()
    fingers = graspopt.load_urdf_fingers(str(path), "panda_hand", ["panda_leftfinger", "panda_rightfinger"])
    assert [f.joint_names for f in fingers] == [["panda_finger_joint1"], ["panda_finger_joint2"]]
    hand = graspopt.load_hand(str(path), palm="panda_hand", fingers=[{"tip": "panda_leftfinger"},
                                                                       {"tip": "panda_rightfinger"}])
    assert hand.couplings == [{"follower_finger": 1, "follower_joint": 0, "leader_finger": 0, "leader_joint": 0,
                               "multiplier": 1.0, "offset": 0.0}]
    with pytest.raises(ValueError, match=r"panda_finger_joint2.*mimics joint 'panda_finger_joint1'.*neither this "
                                         r"finger's palm-to-tip path nor another listed finger's"):
        graspopt.load_urdf_fingers(str(path), "panda_hand", ["panda_rightfinger"])
    d = pinch_scenario(tmp_path / "pinch.urdf", telescoping=False)
    d["hand"] = {"fingers": [{"urdf": str(path), "palm": "panda_hand", "tip": "panda_leftfinger"},
                             {"urdf": str(path), "palm": "panda_hand", "tip": "panda_rightfinger"}]}
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[1\].*panda_finger_joint2.*panda_finger_joint1.*"
                                                     r"several URDFs a <mimic> ties joints of one finger only"):
        graspopt.build(d)


def test_a_mimic_of_a_joint_off_the_finger_is_refused_or_ties_the_finger_that_has_it(tmp_path):
    text = HAND.replace('<mimic joint="b2"', '<mimic joint="a1"')  # b3 follows finger a's first joint
    with pytest.raises(ValueError, match=r"joint 'b3' mimics joint 'a1', which is on neither this finger's "
                                         r"palm-to-tip path nor another listed finger's"):
        graspopt.urdf_fingers_from_string(text, "palm", ["b_tip"])
    # With finger a listed, b3 is a variable of finger b (its third) tied to a1 (finger a's first).
    b = graspopt.urdf_fingers_from_string(text, "palm", ["a_tip", "b_tip"])[1]
    assert b.joint_names == ["b1", "b2", "b3"]
    (tmp_path / "joints.urdf").write_text(text)
    hand = graspopt.load_hand(str(tmp_path / "joints.urdf"), palm="palm", fingers=[{"tip": "a_tip"}, {"tip": "b_tip"}])
    assert hand.couplings == [{"follower_finger": 1, "follower_joint": 2, "leader_finger": 0, "leader_joint": 0,
                               "multiplier": B_MIMIC[0], "offset": B_MIMIC[1]}]


def test_a_prismatic_joint_without_limits_is_refused():
    text = HAND.replace('<limit lower="0.0" upper="0.03" effort="20.0" velocity="1"/>', "")
    with pytest.raises(ValueError, match=r"joint 'a2'.*is prismatic and has no <limit>"):
        graspopt.urdf_fingers_from_string(text, "palm", ["a_tip"])


def test_coupled_limits_that_leave_nothing_are_refused():
    # b3 = 0.7 q + 0.1 within [0.95, 1.0] needs q ≥ (0.95 - 0.1) / 0.7 = 1.214..., beyond b2's own [-1, 1]
    text = HAND.replace('<limit lower="-1.0" upper="1.5" effort="1.0"', '<limit lower="-1.0" upper="1.0" effort="1.0"')
    text = text.replace('<limit lower="-0.5" upper="0.9" effort="0.5"', '<limit lower="0.95" upper="1.0" effort="0.5"')
    with pytest.raises(ValueError, match=r"'b3'.*mimics.*'b2'.*leave the leader no value"):
        graspopt.urdf_fingers_from_string(text, "palm", ["b_tip"])
