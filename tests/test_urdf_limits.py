"""URDF and description inputs that crashed, hung, exhausted memory or were read wrong (issue 24),
each refused now with a message naming what the file or dict says (docs/decisions.md, "URDF
limits"). Every URDF here is generated in the test. Inputs that crashed the process before the fix
run in a child process, so that a regression fails its test instead of ending the session."""

import math
import os
import re
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import graspopt
from conftest import urdf_case1_text
from graspopt import ScenarioError

REPO = Path(__file__).resolve().parents[1]

INERTIAL = ('<inertial>{origin}<mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="1e-6" iyz="0" '
            'izz="1e-6"/></inertial>')


def hand(mass="0.02", ixx="1e-6", inertial_origin="", collision_origin='<origin xyz="0.02 0 0"/>',
         shape='<sphere radius="0.008"/>', joint_origin='xyz="0.04 0 0"', axis="0 0 1", limit='lower="-1" upper="1"',
         effort="1", extra_link="", extra_joints=""):
    """A palm and one 2R finger (links a1, a2, tip link a_tip); each keyword replaces one piece of link a2 or
    joint j2, so that a test changes exactly one number."""
    def link(name, inertial, collision):
        return f'<link name="{name}">{inertial}{collision}</link>'
    plain = INERTIAL.format(origin="", mass="0.02", ixx="1e-6")
    return f"""<?xml version="1.0"?>
<robot name="r">
  <link name="palm"><collision><geometry><box size="0.1 0.04 0.01"/></geometry></collision></link>
  {link("a1", plain, '<collision><origin xyz="0.02 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>')}
  {link("a2", INERTIAL.format(origin=inertial_origin, mass=mass, ixx=ixx) + extra_link,
        f'<collision>{collision_origin}<geometry>{shape}</geometry></collision>')}
  <link name="a_tip"/>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="a1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a1"/><child link="a2"/><origin {joint_origin}/><axis xyz="{axis}"/>
    <limit {limit} effort="{effort}" velocity="1"/></joint>
  <joint name="j_tip" type="fixed"><parent link="a2"/><child link="a_tip"/><origin xyz="0.03 0 0"/></joint>
  {extra_joints}
</robot>
"""


def load_both(text, tmp_path):
    """The text through the mass-only reader and through load_hand (collision geometry too)."""
    fingers = graspopt.urdf_fingers_from_string(text, "palm", ["a_tip"])
    path = tmp_path / "hand.urdf"
    path.write_text(text)
    model = graspopt.load_hand(str(path), palm="palm", fingers=["a_tip"])
    return fingers, model


def run_child(code: str, timeout: float = 120):
    """`code` in a fresh interpreter with graspopt importable, its address space capped at 4 GiB."""
    def cap():
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    here = str(Path(graspopt.__file__).resolve().parents[1])  # the graspopt this test imported, installed or not
    env = dict(os.environ, PYTHONPATH=here + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=timeout,
                          env=env, preexec_fn=cap)


def test_the_generated_hand_loads(tmp_path):
    """The hand of these tests is valid: each refusal below is its one change."""
    fingers, model = load_both(hand(), tmp_path)
    assert fingers[0].joints == 2 and fingers[0].joint_names == ["j1", "j2"]
    assert model.finger_palm([np.zeros(2)]).distance > 0


# ------------------------------------------------------------------------------------------ nesting
def deep_xml(n: int) -> str:
    return "<robot name='r'><link name='palm'/>" + "<a>" * n + "</a>" * n + "</robot>"


def test_deeply_nested_urdf_text_is_refused_not_a_crash():
    """XML nested 200,000 deep crashed urdf_fingers_from_string (TinyXML recursed: SIGSEGV)."""
    r = run_child("""
        import graspopt
        try:
            graspopt.urdf_fingers_from_string("<robot name='r'>" + "<a>" * 200000 + "</a>" * 200000 + "</robot>",
                                              "palm", ["tip"])
        except ValueError as e:
            print(e)
        """)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "line 1: elements nested deeper than 64" in r.stdout


def test_nesting_up_to_the_limit_is_read():
    with pytest.raises(ValueError, match="no link 'tip'"):  # 64 open at once: robot and 63 others
        graspopt.urdf_fingers_from_string(deep_xml(63), "palm", ["tip"])
    with pytest.raises(ValueError, match="nested deeper than 64"):
        graspopt.urdf_fingers_from_string(deep_xml(64), "palm", ["tip"])


def test_comments_cdata_declarations_and_quoted_values_hold_no_elements():
    """The depth scan follows TinyXML: what looks like tags inside these is not nesting."""
    inside = "<a>" * 100
    text = hand().replace('<robot name="r">', f'<robot name="r"><!-- {inside} --><?pi {"<a" * 100} ?>'
                          f'<![CDATA[{inside}]]><x v="{inside}"/>')
    graspopt.urdf_fingers_from_string(text, "palm", ["a_tip"])


def test_validate_refuses_a_deep_urdf_naming_the_file(tmp_path):
    """`graspopt validate` on a scenario whose URDF is nested 60,000 deep died with SIGSEGV."""
    (tmp_path / "deep.urdf").write_text(deep_xml(60000))
    (tmp_path / "s.toml").write_text(urdf_case1_text("deep.urdf"))
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "graspopt", "validate", str(tmp_path / "s.toml")], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, r.stderr[-2000:]
    assert "hand.urdf" in r.stderr and "deep.urdf" in r.stderr and "nested deeper than 64" in r.stderr
    assert time.monotonic() - t0 < 30


def test_many_attributes_on_one_element_are_refused_quickly():
    """TinyXML compares each attribute with every earlier one: 40,000 took 32 s."""
    attributes = " ".join(f'a{i}="1"' for i in range(40000))
    t0 = time.monotonic()
    with pytest.raises(ValueError, match="element <link> has more than 256 attributes"):
        graspopt.urdf_fingers_from_string(f'<robot name="r"><link name="palm" {attributes}/></robot>', "palm", ["x"])
    assert time.monotonic() - t0 < 5


def test_a_million_xml_nodes_are_refused():
    """About 220 bytes each in TinyXML: 64 MiB of <a/> would take 3.5 GB."""
    with pytest.raises(ValueError, match="more than 1000000 XML nodes"):
        graspopt.urdf_fingers_from_string('<robot name="r">' + "<a/>" * 1_000_001 + "</robot>", "palm", ["x"])


# ------------------------------------------------------------------------------------------ numbers
NON_FINITE = [
    # (change to the hand, the words the message must hold)
    (dict(mass="nan"), r"link 'a2' <inertial>: <mass value=\"nan\">: expected a finite number"),
    (dict(mass="inf"), r"link 'a2' <inertial>: <mass value=\"inf\">"),
    (dict(mass="1e400"), r"<mass value=\"1e400\">: expected a finite number"),
    (dict(mass="-0.02"), r"link 'a2' <inertial>: <mass value=\"-0.02\">: expected a number >= 0"),
    (dict(ixx="nan"), r"link 'a2' <inertial>: <inertia ixx=\"nan\">"),
    (dict(inertial_origin='<origin xyz="nan 0 0"/>'), r"link 'a2' <inertial>: <origin xyz=\"nan 0 0\">: expected three"),
    (dict(collision_origin='<origin rpy="0 inf 0"/>'), r"link 'a2' <collision>: <origin rpy=\"0 inf 0\">"),
    (dict(shape='<box size="nan 1 1"/>'), r"link 'a2' <collision>: <box size=\"nan 1 1\">: expected three finite"),
    (dict(shape='<box size="0.01 -0.01 0.01"/>'), r"<box size=\"0.01 -0.01 0.01\">: expected numbers >= 0"),
    (dict(shape='<sphere radius="nan"/>'), r"link 'a2' <collision>: <sphere radius=\"nan\">"),
    (dict(shape='<sphere radius="-1"/>'), r"<sphere radius=\"-1\">: expected a number >= 0"),
    (dict(shape='<cylinder radius="nan" length="0.01"/>'), r"<cylinder radius=\"nan\">"),
    (dict(shape='<cylinder radius="0.01" length="inf"/>'), r"<cylinder length=\"inf\">"),
    (dict(shape='<mesh filename="m.stl" scale="1 nan 1"/>'), r"<mesh scale=\"1 nan 1\">"),
    (dict(shape='<capsule radius="0.01" length="0.01"/>'), r"<capsule> is not a shape urdfdom reads"),
    (dict(joint_origin='xyz="0.04 nan 0"'), r"joint 'j2': <origin xyz=\"0.04 nan 0\">"),
    (dict(joint_origin='rpy="0 0 -inf"'), r"joint 'j2': <origin rpy=\"0 0 -inf\">"),
    (dict(axis="0 0 nan"), r"joint 'j2': <axis xyz=\"0 0 nan\">"),
    (dict(limit='lower="nan" upper="1"'), r"joint 'j2': <limit lower=\"nan\">"),
    (dict(limit='lower="-1" upper="inf"'), r"joint 'j2': <limit upper=\"inf\">"),
    (dict(effort="nan"), r"joint 'j2': <limit effort=\"nan\">"),
]


@pytest.mark.parametrize("change, message", NON_FINITE, ids=[f"{i}-{next(iter(c))}" for i, (c, m) in enumerate(NON_FINITE)])
def test_non_finite_and_negative_numbers_are_refused_by_name(tmp_path, change, message):
    """urdfdom drops a <link>'s inertial or collision it cannot read without a word (a NaN mass loaded as
    mass 0, a NaN box dropped the link's shapes); joints it refused with a message on stderr only."""
    text = hand(**change)
    with pytest.raises(ValueError, match=message):
        graspopt.urdf_fingers_from_string(text, "palm", ["a_tip"])
    path = tmp_path / "hand.urdf"
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(f"file '{path}', line ") + r"\d+: .*" + message):
        graspopt.load_hand(str(path), palm="palm", fingers=["a_tip"])


def test_a_link_off_every_finger_is_checked_too():
    """Every link of the file is read by urdfdom, used or not: a NaN anywhere is a broken file."""
    spare = f'<link name="spare">{INERTIAL.format(origin="", mass="nan", ixx="1e-6")}</link>'
    text = hand(extra_joints=spare)
    with pytest.raises(ValueError, match=r"link 'spare' <inertial>: <mass value=\"nan\">"):
        graspopt.urdf_fingers_from_string(text, "palm", ["a_tip"])


def test_a_visual_urdfdom_cannot_read_does_not_take_the_collisions_with_it(tmp_path):
    """urdfdom stops reading a link at its first bad element, dropping the <collision> shapes after it
    (here behind a <visual> with a shape it does not know): the link loaded with no shapes."""
    bad_visual = '<visual><geometry><capsule radius="0.01" length="0.02"/></geometry></visual>'
    with pytest.raises(ValueError, match=r"link 'a2': urdfdom could not read one of its <visual> or <collision> "
                                         r"elements .* kept 0 of its 1 <collision> shapes"):
        load_both(hand(extra_link=bad_visual), tmp_path)


# ------------------------------------------------------------------------------------------ the tree
def refused_in_child(text: str, tmp_path, tip: str = "a_tip") -> str:
    """The messages of urdf_fingers_from_string(text) and of load_hand, in a child process: before the fix
    these climbed the tree forever (MemoryError under the child's cap, or a hang until the timeout)."""
    path = tmp_path / "hand.urdf"
    path.write_text(text)
    r = run_child(f"""
        import graspopt
        path = {str(path)!r}
        for load in (lambda: graspopt.urdf_fingers_from_string(open(path).read(), "palm", [{tip!r}]),
                     lambda: graspopt.load_hand(path, palm="palm", fingers=[{tip!r}])):
            try:
                load()
                print("loaded")
            except ValueError as e:
                print(e)
        """, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def test_a_joint_from_a_link_to_itself_is_refused(tmp_path):
    """A fixed joint from a2 to a2 made the finger's path climb forever (MemoryError, or a hang)."""
    out = refused_in_child(hand(extra_joints='<joint name="loop" type="fixed"><parent link="a2"/><child link="a2"/></joint>'),
                           tmp_path)
    assert out.count("joint 'loop': link 'a2' is both its parent and its child") == 2, out


def test_joints_forming_a_cycle_are_refused(tmp_path):
    """b1 -> b2 -> b1 beside the hand: urdfdom took it (its root is still the palm); a tip on it looped."""
    extra = ('<link name="b1"/><link name="b2"/>'
             '<joint name="jb1" type="fixed"><parent link="b2"/><child link="b1"/></joint>'
             '<joint name="jb2" type="fixed"><parent link="b1"/><child link="b2"/></joint>')
    out = refused_in_child(hand(extra_joints=extra), tmp_path, tip="b1")
    assert out.count("joints 'jb1', 'jb2' form a cycle (link 'b1' is its own ancestor)") == 2, out


def test_a_link_with_two_parents_is_refused(tmp_path):
    """A second joint into a2 made a diamond: urdfdom kept one parent for the path and both for the
    palm's fixed links, so a2's shapes counted twice (and 60 such levels would take 2^60 steps)."""
    out = refused_in_child(hand(extra_joints='<joint name="again" type="fixed"><parent link="palm"/>'
                                             '<child link="a2"/></joint>'), tmp_path)
    assert out.count("joint 'again': link 'a2' is already the child of joint 'j2'") == 2, out


def test_a_chain_longer_than_1000_joints_is_refused():
    """urdfdom frees a chain's links recursively: 400,000 deep crashed (SIGSEGV) once it was read."""
    n = 1001
    links = "".join(f'<link name="c{i}"/>' for i in range(n))
    joints = '<joint name="c0j" type="fixed"><parent link="palm"/><child link="c0"/></joint>' + "".join(
        f'<joint name="c{i}j" type="fixed"><parent link="c{i - 1}"/><child link="c{i}"/></joint>' for i in range(1, n))
    with pytest.raises(ValueError, match=r"joint 'c1000j': its child link 'c1000' is more than 1000 joints below"):
        graspopt.urdf_fingers_from_string(hand(extra_joints=links + joints), "palm", ["a_tip"])
    graspopt.urdf_fingers_from_string(hand(extra_joints=links[:-len('<link name="c1000"/>')] +
                                           joints[:joints.index('<joint name="c1000j"')]), "palm", ["a_tip"])


def test_hand_urdf_dev_zero_is_refused(tmp_path):
    """`hand.urdf = "/dev/zero"` read until memory ran out: it is not a regular file."""
    (tmp_path / "s.toml").write_text(urdf_case1_text("/dev/zero"))
    t0 = time.monotonic()
    with pytest.raises(ScenarioError, match=r"hand\.urdf.*/dev/zero.*is not a regular file, expected a URDF file"):
        graspopt.load(tmp_path / "s.toml")
    assert time.monotonic() - t0 < 5


# ------------------------------------------------------------------------------------------ descriptions
def test_a_deeply_nested_description_is_refused_naming_the_field():
    """build() of a dict nested 30,000 deep crashed (SIGSEGV): the C++ conversion recursed per level."""
    r = run_child("""
        import graspopt
        d = cur = {}
        for _ in range(30000):
            cur["x"] = {}
            cur = cur["x"]
        try:
            graspopt.scenario_file.build(d)
        except graspopt.ScenarioError as e:
            print(e.field.count("x"), e.detail)
        """)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip() == "200 tables and lists nested deeper than 200"


def test_a_description_that_holds_itself_is_refused_naming_the_field():
    """d["x"] = d crashed build() the same way."""
    r = run_child("""
        import graspopt
        d = {}
        d["x"] = d
        l = []
        l.append(l)
        for description in (d, {"hand": {"base_segments": l}}):
            try:
                graspopt.scenario_file.build(description)
            except graspopt.ScenarioError as e:
                print(e)
        """)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.splitlines() == [
        "<description>: x: the description holds itself here (a table or list inside itself)",
        "<description>: hand.base_segments[0]: the description holds itself here (a table or list inside itself)"]


def test_a_list_shared_by_two_fields_is_not_a_cycle():
    """The same list object under two keys is a plain description (only a container inside itself is refused)."""
    import tomllib
    d = tomllib.loads((REPO / "examples/paper-case1.toml").read_text())
    fingers = d["hand"]["fingers"]
    fingers[1]["links"] = fingers[0]["links"]
    graspopt.build(d)


# ------------------------------------------------------------------------------------------ inverse kinematics
@pytest.mark.parametrize("big", [1e155, 1e300])
def test_ik_never_answers_ok_with_nan_angles(big):
    """A point in the tip link 1e155 m out made every squared distance overflow: "ok" with NaN angles."""
    finger = graspopt.urdf_fingers_from_string(hand(), "palm", ["a_tip"])[0]
    far = np.array([big, 0.0, 0.0])
    for point, target in ((far, far), (far, np.zeros(3)), (np.zeros(3), far), (np.zeros(3), np.array([big, big, 0]))):
        for r in (graspopt.inverse_kinematics(finger, np.eye(4), point, target),
                  graspopt.GeneralIk(finger).solve(np.eye(4), point, target)):
            assert r.status == graspopt.IkStatus.UNREACHABLE, r
            assert not r and np.all(np.isfinite(r.q))
            assert "inf m" not in r.reason  # distances are measured without overflow
    # A finite target that overflows on its way into the finger's frame is unreachable, not a ValueError.
    base = np.eye(4)
    base[:3, 3] = [-1.7e308, 0.0, 0.0]
    r = graspopt.inverse_kinematics(finger, base, np.zeros(3), np.array([1.7e308, 0.0, 0.0]))
    assert r.status == graspopt.IkStatus.UNREACHABLE, r


# ------------------------------------------------------------------------------------------ collision queries
def test_collision_queries_refuse_infinite_joint_angles(tmp_path):
    """NaN joint angles aborted the process in FCL (fixed); ±inf are refused the same way, by every query."""
    _, model = load_both(hand(), tmp_path)
    ball = graspopt.Shape.sphere(0.01)
    at = np.eye(4)
    at[:3, 3] = [0.0, 0.05, 0.0]
    for bad in (math.inf, -math.inf, math.nan):
        q = np.array([0.0, bad])
        for query in (lambda: model.finger_palm([q]), lambda: model.finger_finger([q]),
                      lambda: model.finger_object(0, q, ball, at)):
            with pytest.raises(ValueError, match="q is not finite"):
                query()
