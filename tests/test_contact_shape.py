"""Issue 25, first part: the whole fingertip link checked. A URDF finger's
every collision shape, the tip link's included, must stay clear of the object
but the shape that carries the contact (docs/decisions.md, "The contact's
shape, and the whole finger checked").

- A two-link finger written here: its tip link holds the contact sphere and a
  box along the link that reaches 2 mm into the box object when the link lies
  along the face; the finger is rejected (link_object) with the box and
  accepted with the sphere alone; the contact's shape by default, by index
  and by name; the errors of a shape that is not there.
- Finger against palm and against its own links with the URDF shapes
  (finger_palm), finger against finger (finger_finger), on the same finger.
- The Allegro example's optimum (examples/allegro-box.toml) checked
  independently: at its joint angles at B_r and every pose, every collision
  shape of every link clear of the box but the four fingertip spheres —
  through graspopt's FCL queries and through Pinocchio's own URDF reader
  and hpp-fcl/coal (pin.buildGeomFromUrdf), which share no code with ours.
"""

from __future__ import annotations

import copy
import math
import textwrap

import numpy as np
import pytest

import graspopt

# ------------------------------------------------------------------------------------------ a finger of ours
# Σ_O: a 0.2 x 0.1 x 0.02 box about the origin, top face z = 0.01. The palm
# at (-0.02, 0, 0.07): joint j1 (about y) there, link l1 (0.05 along its x)
# straight down at q1 = pi/2, joint j2 at (-0.02, 0, 0.02), link l2 (the tip
# link, 0.04 along its x) level at q2 = -pi/2, the contact sphere (r = 0.01)
# centred at (0.02, 0, 0.02) on the candidate point (0.02, 0, 0.01). j2's
# limits leave out the other elbow, so the IK has that one answer.
R = 0.01
PALM = [-0.02, 0.0, 0.07]
POINT = [0.02, 0.0, 0.01]


def finger_urdf(tip_shapes: str, l1_shapes: str = "", palm_shapes: str = "") -> str:
    inertial = ('<inertial><mass value="0.02"/><origin xyz="0.02 0 0"/>'
                '<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>')
    return textwrap.dedent(f"""\
        <?xml version="1.0"?>
        <robot name="one_finger">
          <link name="palm">{palm_shapes}</link>
          <link name="l1">{inertial}{l1_shapes}</link>
          <link name="l2">{inertial}{tip_shapes}</link>
          <link name="l2_tip"/>
          <joint name="j1" type="revolute">
            <parent link="palm"/><child link="l1"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
            <limit lower="0.0" upper="2.0" effort="1" velocity="1"/>
          </joint>
          <joint name="j2" type="revolute">
            <parent link="l1"/><child link="l2"/><origin xyz="0.05 0 0"/><axis xyz="0 1 0"/>
            <limit lower="-2.5" upper="-0.05" effort="1" velocity="1"/>
          </joint>
          <joint name="j2_tip" type="fixed">
            <parent link="l2"/><child link="l2_tip"/><origin xyz="0.04 0 0"/>
          </joint>
        </robot>
        """)


SPHERE = f'<collision name="pad"><origin xyz="0.04 0 0"/><geometry><sphere radius="{R}"/></geometry></collision>'
# Along the link, 24 mm thick: 2 mm below the sphere's lowest point when the link lies level.
BOX = '<collision name="phalanx"><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.01 0.024"/></geometry></collision>'


def scenario(tmp_path, urdf_text: str, contact: dict | None = None, name="finger.urdf"):
    path = tmp_path / name
    path.write_text(urdf_text)
    contact = contact if contact is not None else {"centre": [0.04, 0.0, 0.0], "radius": R}
    return graspopt.build({
        "format": "graspopt-scenario/1", "name": "one-finger", "space": "spatial",
        "hand": {"urdf": str(path), "palm": "palm",
                 "fingers": [{"tip": "l2", "contact": contact}]},
        "object": {"shape": "box", "size": [0.2, 0.1, 0.02], "mass": 0.1, "friction": 0.5,
                   "candidates": [{"point": POINT, "normal": [0.0, 0.0, -1.0]},
                                  {"point": [-0.05, 0.0, 0.01], "normal": [0.0, 0.0, -1.0]}]},
        "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0]}},
        "required": {"accelerations": {"vertices": [[0.0] * 6]},
                     "wrenches": {"vertices": [[0.0, 0.0, -0.98, 0.0, 0.0, 0.0]]}},
        "search": {"bases": [PALM], "touch_tolerance": 1e-9, "enveloping_tolerance": 0.001},
    })


def evaluate(s, points=(0,)):
    return graspopt.evaluate(s, graspopt.Candidate(np.array(PALM), list(points), np.eye(3)))


def test_the_finger_is_where_the_test_says(tmp_path):
    s = scenario(tmp_path, finger_urdf(SPHERE))
    ev = evaluate(s)
    assert ev.rejection == "none", ev.reason  # step 1 passes (one finger cannot hold the box: the LP says so)
    q = np.asarray(ev.fingers[0].reference.q)
    assert q == pytest.approx([math.pi / 2, -math.pi / 2], abs=1e-6)
    hand = s.hand.urdf
    centre = hand.contact_centre(0, q, np.asarray(ev.candidate.palm))
    assert centre == pytest.approx([0.02, 0.0, 0.02], abs=1e-7)


def test_a_tip_link_box_that_reaches_into_the_object_is_link_object(tmp_path):
    accepted = scenario(tmp_path, finger_urdf(SPHERE), name="sphere.urdf")
    rejected = scenario(tmp_path, finger_urdf(SPHERE + BOX), name="both.urdf")
    assert evaluate(accepted).rejection == "none"
    ev = evaluate(rejected)
    assert ev.rejection == "link_object"
    assert ev.fingers[0].failed_pose == -1  # at B_r already
    # What step 1 saw, through the same API: the box 2 mm deep, the sphere exempt.
    hand = rejected.hand.urdf
    shapes = hand.link_shapes(0)[-1]
    assert [(sh.link, sh.collision_index, sh.collision_name) for sh in shapes] == [("l2", 0, "pad"), ("l2", 1, "phalanx")]
    assert hand.contact_shape(0) == 0
    q = np.array([math.pi / 2, -math.pi / 2])
    box = graspopt.Shape.box([0.2, 0.1, 0.02])
    palm = np.eye(4)
    palm[:3, 3] = PALM
    every = hand.finger_object(0, q, box, base=palm)
    beside = hand.finger_object_except_contact(0, q, box, base=palm)
    assert every[1].colliding and beside[1].colliding  # the box: whichever way
    assert not every[0].colliding and not beside[0].colliding  # l1: clear
    # With the sphere alone the tip link has nothing but its contact's shape: nothing left to check.
    only_sphere = scenario(tmp_path, finger_urdf(SPHERE), name="sphere2.urdf").hand.urdf
    assert math.isinf(only_sphere.finger_object_except_contact(0, q, box, base=palm)[1].distance)
    assert only_sphere.finger_object(0, q, box, base=palm)[1].distance < 1e-6  # the sphere itself touches


THIN = BOX.replace("0.024", "0.018").replace("phalanx", "nail")  # 1 mm above the face when level


@pytest.mark.parametrize("shape, expected", [(None, "none"), (0, "none"), ("pad", "none"), (1, "link_object"),
                                             ("nail", "link_object")])
def test_the_contact_shape_named_in_the_contact_block(tmp_path, shape, expected):
    """The sphere and a box that stays clear: the sphere as the contact's shape (by default, by
    index, by name) is accepted; naming the box instead exempts the box and checks the sphere, which
    touches the face at the contact: link_object."""
    contact = {"centre": [0.04, 0.0, 0.0], "radius": R}
    if shape is not None:
        contact["shape"] = shape
    s = scenario(tmp_path, finger_urdf(SPHERE + THIN), contact)
    assert s.hand.urdf.contact_shape(0) == (0 if shape in (None, 0, "pad") else 1)
    assert evaluate(s).rejection == expected


def test_the_default_contact_shape(tmp_path):
    # The centre lies deepest in the sphere (on the box's end face): the sphere, whatever the order.
    s = scenario(tmp_path, finger_urdf(BOX + SPHERE))
    assert s.hand.urdf.contact_shape(0) == 1
    assert evaluate(s).rejection == "link_object"
    # A point contact on the box's end (radius 0), no sphere: the box, the shape nearest it.
    s = scenario(tmp_path, finger_urdf(BOX), {"centre": [0.04, 0.0, 0.0], "radius": 0.0}, name="box.urdf")
    assert s.hand.urdf.contact_shape(0) == 0
    # The tip link without shapes of its own: the last link's shapes (l2's) are looked at.
    hand = graspopt.load_hand(str(tmp_path / "box.urdf"), palm="palm", fingers=[{"tip": "l2_tip"}])
    assert hand.contact_shape(0) == 0
    # No shapes at all on the last link: none.
    (tmp_path / "bare.urdf").write_text(finger_urdf(""))
    hand = graspopt.load_hand(str(tmp_path / "bare.urdf"), palm="palm", fingers=["l2"])
    assert hand.contact_shape(0) == -1


@pytest.mark.parametrize("shape, message", [
    (2, "has no <collision> element 2"),
    ("nail", "no <collision name='nail'>"),
    ("", "empty string"),
])
def test_a_contact_shape_that_is_not_there(tmp_path, shape, message):
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.contact\.shape") as e:
        scenario(tmp_path, finger_urdf(SPHERE + BOX), {"centre": [0.04, 0.0, 0.0], "radius": R, "shape": shape})
    assert message in str(e.value)


def test_a_contact_shape_of_the_wrong_type(tmp_path):
    with pytest.raises(graspopt.ScenarioError, match=r"contact\.shape: expected the tip link's <collision> index"):
        scenario(tmp_path, finger_urdf(SPHERE), {"centre": [0.04, 0.0, 0.0], "radius": R, "shape": 1.5})
    with pytest.raises(TypeError, match=r"contact\.shape"):
        graspopt.load_hand(str(tmp_path / "finger.urdf"), palm="palm",
                           fingers=[{"tip": "l2", "contact": {"shape": 1.5}}])


def test_finger_against_palm_and_against_itself(tmp_path):
    """A palm shape where the tip link's clear box passes (palm frame (0.02, 0, -0.05)):
    finger_palm. Shapes that overlap where a link meets its parent are not checked: l1's
    box against the palm (the first link sits on it), l1's against l2's (one joint apart)."""
    palm_box = '<collision><origin xyz="0.02 0 -0.05"/><geometry><box size="0.006 0.006 0.006"/></geometry></collision>'
    ev = evaluate(scenario(tmp_path, finger_urdf(SPHERE + THIN, palm_shapes=palm_box)))
    assert ev.rejection == "finger_palm"
    assert ev.fingers[0].failed_pose == -1
    assert "finger 1 on point 0" in ev.reason
    around_l1 = '<collision><origin xyz="0.0 0 0.0"/><geometry><box size="0.012 0.012 0.012"/></geometry></collision>'
    l1_box = '<collision><origin xyz="0.026 0 0"/><geometry><box size="0.056 0.008 0.008"/></geometry></collision>'
    s = scenario(tmp_path, finger_urdf(SPHERE + THIN, l1_box, around_l1), name="b.urdf")
    hand = s.hand.urdf
    q = [np.array([math.pi / 2, -math.pi / 2])]
    assert hand.finger_palm(q).distance > 0  # the API's pairs too: the palm against l2 only
    assert evaluate(s).rejection == "none"


def test_an_srdf_disables_a_pair(tmp_path):
    """hand.srdf: MoveIt's <disable_collisions> pairs are not checked (finger-palm here); the object
    checks ignore it. A missing SRDF is an error of hand.srdf."""
    palm_box = '<collision><origin xyz="0.02 0 -0.05"/><geometry><box size="0.006 0.006 0.006"/></geometry></collision>'
    (tmp_path / "hand.srdf").write_text('<robot name="one_finger">\n  <!-- <disable_collisions link1="l1" link2="l2"/> -->\n'
                                        '  <disable_collisions link1="l2" link2="palm" reason="Never"/>\n</robot>\n')
    path = tmp_path / "finger.urdf"
    path.write_text(finger_urdf(SPHERE + THIN, palm_shapes=palm_box))
    def with_srdf(srdf):
        d = {"format": "graspopt-scenario/1", "name": "one-finger", "space": "spatial",
             "hand": {"urdf": str(path), "palm": "palm", "srdf": srdf,
                      "fingers": [{"tip": "l2", "contact": {"centre": [0.04, 0.0, 0.0], "radius": R}}]},
             "object": {"shape": "box", "size": [0.2, 0.1, 0.02], "mass": 0.1, "friction": 0.5,
                        "candidates": [{"point": POINT, "normal": [0.0, 0.0, -1.0]}]},
             "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0]}},
             "required": {"accelerations": {"vertices": [[0.0] * 6]},
                          "wrenches": {"vertices": [[0.0, 0.0, -0.98, 0.0, 0.0, 0.0]]}},
             "search": {"bases": [PALM], "touch_tolerance": 1e-9, "enveloping_tolerance": 0.001}}
        return graspopt.build(d, base_dir=str(tmp_path))

    assert evaluate(scenario(tmp_path, finger_urdf(SPHERE + THIN, palm_shapes=palm_box))).rejection == "finger_palm"

    s = with_srdf("hand.srdf")  # relative to base_dir, like hand.urdf
    hand = s.hand.urdf
    assert hand.disabled_pairs == 1 and hand.pair_disabled("palm", "l2") and not hand.pair_disabled("l1", "l2")
    assert evaluate(s).rejection == "none"
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.srdf: srdf: cannot open file"):
        with_srdf("missing.srdf")
    direct = graspopt.load_hand(str(path), palm="palm", fingers=["l2"], srdf=str(tmp_path / "hand.srdf"))
    assert direct.disabled_pairs == 1


def test_the_planar_search_refuses_what_it_would_ignore():
    """The planar step 1 does not use a URDF hand's shapes: contact.shape and hand.srdf are errors there."""
    import pathlib
    import tomllib

    root = pathlib.Path(__file__).resolve().parents[1]
    d = tomllib.loads((root / "examples" / "paper-case1.toml").read_text())
    urdf = str(root / "tests" / "data" / "planar_two_finger_hand.urdf")
    d["hand"] = {"urdf": urdf, "palm": "palm", "fingers": [{"tip": "l_tip"}, {"tip": "r_tip"}]}
    graspopt.build(copy.deepcopy(d))  # as it is: fine
    d1 = copy.deepcopy(d)
    d1["hand"]["fingers"][0]["contact"] = {"shape": 0}
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.fingers\[0\]\.contact\.shape: the planar step 1 does not use"):
        graspopt.build(d1)
    d2 = copy.deepcopy(d)
    d2["hand"]["srdf"] = urdf  # any file: refused before it is read
    with pytest.raises(graspopt.ScenarioError, match=r"hand\.srdf"):
        graspopt.build(d2)


def two_finger_urdf(b_tip_shapes: str) -> str:
    """finger_urdf's finger (a) and a copy of it (b) mounted 3 cm along y."""
    one = finger_urdf(SPHERE + THIN)
    body = one[one.index('<link name="l1">'):one.index("</robot>")]
    copy_b = body.replace('"l1"', '"b1"').replace('"l2"', '"b2"').replace('"l2_tip"', '"b2_tip"')
    copy_b = copy_b.replace('"j1"', '"k1"').replace('"j2"', '"k2"').replace('"j2_tip"', '"k2_tip"')
    copy_b = copy_b.replace('<parent link="palm"/><child link="b1"/><origin xyz="0 0 0"/>',
                            '<parent link="palm"/><child link="b1"/><origin xyz="0 0.03 0"/>')
    copy_b = copy_b.replace(SPHERE + THIN, SPHERE + b_tip_shapes)
    return one.replace("</robot>", copy_b + "</robot>")


def test_finger_against_finger_with_the_urdf_shapes(tmp_path):
    """Two level fingers 3 cm apart: their segments pass the segment test, but a box on b's tip
    link 6 cm wide reaches a's tip link box: finger_finger; 3 cm wide (5 mm short of a's sphere): clear."""
    def two(width, name):
        wide = THIN.replace("0.04 0.01 0.018", f"0.04 {width} 0.018").replace("nail", "plate")
        path = tmp_path / name
        path.write_text(two_finger_urdf(THIN + wide))
        s = graspopt.build({
            "format": "graspopt-scenario/1", "name": "two-fingers", "space": "spatial",
            "hand": {"urdf": str(path), "palm": "palm",
                     "fingers": [{"tip": t, "contact": {"centre": [0.04, 0.0, 0.0], "radius": R}} for t in ("l2", "b2")]},
            "object": {"shape": "box", "size": [0.2, 0.1, 0.02], "mass": 0.1, "friction": 0.5,
                       "candidates": [{"point": POINT, "normal": [0.0, 0.0, -1.0]},
                                      {"point": [0.02, 0.03, 0.01], "normal": [0.0, 0.0, -1.0]}]},
            "workspace": {"translation": {"x": [0.0], "y": [0.0], "z": [0.0]}},
            "required": {"accelerations": {"vertices": [[0.0] * 6]},
                         "wrenches": {"vertices": [[0.0, 0.0, -0.98, 0.0, 0.0, 0.0]]}},
            "search": {"bases": [PALM], "touch_tolerance": 1e-9, "enveloping_tolerance": 0.001},
        })
        return s, evaluate(s, (0, 1))

    s, ev = two(0.03, "narrow.urdf")
    assert [t.rejection for t in ev.fingers] == ["none", "none"]
    assert ev.rejection == "none"
    s, ev = two(0.06, "wide.urdf")
    assert [t.rejection for t in ev.fingers] == ["none", "none"]  # each finger alone is fine
    assert ev.rejection == "finger_finger"
    q = [np.asarray(t.reference.q) for t in ev.fingers]
    palm = np.asarray(ev.candidate.palm)
    assert s.hand.urdf.finger_finger(q, palm).colliding  # the API agrees


# ------------------------------------------------------------------------------------------------ Allegro
# The example's optimum after issue 25 (README, docs): its candidate index and ρ (inscribed); before
# issue 25 it was candidate 18663805 at 0.070122 N·m, two distal phalanx boxes inside the box; the
# same candidate gave 0.131119 N·m until the fingers followed the object from B_r (issue 26).
OPTIMUM = 28224466
RHO = 0.1278412347126564
OLD_OPTIMUM = 18663805
BOX_SIZE = np.array([0.06, 0.12, 0.03])
TOUCH = 1e-9


@pytest.fixture(scope="module")
def allegro():
    from test_allegro_box import EXAMPLE
    from test_urdf import allegro_path  # skips without example-robot-data

    return allegro_path(), graspopt.load_file(str(EXAMPLE)).scenario


def finger_pose(track, k):
    """B_r (k = 0), then pose k - 1 of S_B."""
    return track.reference if k == 0 else track.poses[k - 1]


class PinocchioHand:
    """Pinocchio's own reading of the URDF (its collision objects named <link>_<index>) placed at
    graspopt's joint angles, and coal/hpp-fcl distances."""

    def __init__(self, urdf):
        self.pin = pin = pytest.importorskip("pinocchio")
        self.fcl = pin.hppfcl if hasattr(pin, "hppfcl") else __import__("coal")
        self.Transform = getattr(self.fcl, "Transform3s", None) or self.fcl.Transform3f  # coal 3 / hpp-fcl 2
        self.model = pin.buildModelFromUrdf(str(urdf))
        self.geom = pin.buildGeomFromUrdf(self.model, str(urdf), pin.GeometryType.COLLISION,
                                          package_dirs=[str(urdf.parents[2])])
        self.data, self.gdata = self.model.createData(), pin.GeometryData(self.geom)

    def place(self, hand, q_per_finger):
        pin, m = self.pin, self.model
        q = pin.neutral(m)
        for i, qi in enumerate(q_per_finger):
            for name, angle in zip(hand.fingers[i].joint_names, np.asarray(qi)):
                q[m.joints[m.getJointId(name)].idx_q] = angle
        pin.forwardKinematics(m, self.data, q)
        pin.updateFramePlacements(m, self.data)
        pin.updateGeometryPlacements(m, self.data, self.geom, self.gdata)

    def world_from_ours(self, palm):
        """Our frame (Σ_O at B_r, the palm at `palm`) in Pinocchio's world (the URDF root's)."""
        return self.data.oMf[self.model.getFrameId("palm_link")].homogeneous @ np.linalg.inv(palm)

    def tf(self, M):
        return self.Transform(M[:3, :3], M[:3, 3]) if isinstance(M, np.ndarray) else self.Transform(M.rotation, M.translation)

    def distance(self, a, Ma, b, Mb):
        return self.fcl.distance(a, self.tf(Ma), b, self.tf(Mb), self.fcl.DistanceRequest(), self.fcl.DistanceResult())

    def to_box(self, box_in_world):
        """Each collision object's distance to the object box (negative: a depth)."""
        box = self.fcl.Box(*BOX_SIZE)
        return {go.name: self.distance(go.geometry, self.gdata.oMg[g], box, box_in_world)
                for g, go in enumerate(self.geom.geometryObjects)}


def test_the_allegro_optimum_is_clear_of_the_box_but_its_contact_spheres(allegro):
    urdf, sc = allegro
    ev = graspopt.evaluate(sc, sc.candidate_at(OPTIMUM))
    assert ev.feasible
    assert ev.rho == pytest.approx(RHO, rel=1e-9)
    hand = sc.hand.urdf
    P = np.asarray(ev.candidate.palm)
    tips = hand.tips
    poses = [np.asarray(sc.reference_pose)] + [np.asarray(p) for p in sc.poses]
    assert [hand.contact_shape(i) for i in range(4)] == [1, 1, 1, 1]  # after link_k.0's phalanx box

    # Ours: every shape of every link (and the palm's) at each pose, FCL against the box as a
    # primitive (not the mesh step 1 uses), the contact's shape alone left out.
    box = graspopt.Shape.box(BOX_SIZE)
    for k, X in enumerate(poses):
        c = graspopt.shape_clearance(hand.palm_shapes[0], P, box, X)
        assert not c.colliding and c.distance > TOUCH
        for i, track in enumerate(ev.fingers):
            frames = hand.link_frames(i, np.asarray(finger_pose(track, k).q), P)
            for link, shapes in enumerate(hand.link_shapes(i)):
                for m, sh in enumerate(shapes):
                    c = graspopt.shape_clearance(sh, frames[link], box, X)
                    if link == len(frames) - 2 and m == hand.contact_shape(i):
                        assert sh.link == tips[i] and sh.kind == graspopt.Shape.Kind.SPHERE
                        assert c.distance < 1e-6  # it touches (FCL's GJK: 1e-6)
                    else:
                        assert not c.colliding and c.distance > TOUCH, (k, i, link, sh, c)

    # Pinocchio's, on the same URDF: no code of ours but the joint angles and the palm pose.
    ph = PinocchioHand(urdf)
    contacts = {f"{t}_0" for t in tips}
    for k, X in enumerate(poses):
        ph.place(hand, [finger_pose(t, k).q for t in ev.fingers])
        d = ph.to_box(ph.world_from_ours(P) @ X)
        assert len(d) == 1 + 16 + 4  # the palm's box, 16 phalanx boxes, 4 fingertip spheres
        for name, dist in d.items():
            if name in contacts:
                # On the face at B_r; at a pose of S_B the contact point fixed in the tip link
                # (paper, assumption 3) is carried to the moved candidate point and the sphere turns
                # about it a little: Pinocchio finds it up to 0.13 mm in (the contact's shape may).
                assert (abs(dist) < 1e-9) if k == 0 else (-2e-4 < dist < 1e-9), (k, name, dist)
            else:
                assert dist > TOUCH, (k, name, dist)


def test_the_allegro_optimum_keeps_its_fingers_apart_by_pinocchio(allegro):
    """Every pair of collision objects on joints neither equal nor parent and child (Pinocchio's
    joint tree; the palm on the universe joint) is apart at B_r and every pose: 5.1 mm at least."""
    urdf, sc = allegro
    ev = graspopt.evaluate(sc, sc.candidate_at(OPTIMUM))
    hand = sc.hand.urdf
    ph = PinocchioHand(urdf)
    G, parents = ph.geom.geometryObjects, ph.model.parents
    nearest = math.inf
    for k in range(1 + len(sc.poses)):
        ph.place(hand, [finger_pose(t, k).q for t in ev.fingers])
        for a in range(len(G)):
            for b in range(a + 1, len(G)):
                ja, jb = G[a].parentJoint, G[b].parentJoint
                if ja == jb or parents[ja] == jb or parents[jb] == ja:
                    continue
                nearest = min(nearest, ph.distance(G[a].geometry, ph.gdata.oMg[a], G[b].geometry, ph.gdata.oMg[b]))
    assert nearest > 0.004
    # and ours agrees at B_r
    q = [np.asarray(t.reference.q) for t in ev.fingers]
    P = np.asarray(ev.candidate.palm)
    assert hand.finger_finger(q, P).distance > 0.004 and hand.finger_palm(q, P).distance > 0.004


def test_the_old_allegro_optimum_is_rejected_its_distal_boxes_inside_the_box(allegro):
    """Before issue 25 the example's optimum was candidate 18663805 (ρ = 0.070122 N·m): at B_r the
    index's and the ring's distal phalanx boxes (link_3.0, link_11.0) lie 4.63 mm inside the box by
    Pinocchio and coal; step 1 now rejects it there (link_object, fingers 1 and 3)."""
    urdf, sc = allegro
    ev = graspopt.evaluate(sc, sc.candidate_at(OLD_OPTIMUM))
    assert ev.rejection == "link_object"
    assert [t.rejection for t in ev.fingers] == ["link_object", "none", "link_object", "none"]
    assert [t.failed_pose for t in ev.fingers] == [-1, -1, -1, -1]
    ph = PinocchioHand(urdf)
    ph.place(sc.hand.urdf, [t.reference.q for t in ev.fingers])
    d = ph.to_box(ph.world_from_ours(np.asarray(ev.candidate.palm)) @ np.asarray(sc.reference_pose))
    inside = {name: dist for name, dist in d.items() if dist < -1e-9}
    assert set(inside) == {"link_3.0_0", "link_11.0_0"}
    assert all(-0.0047 < dist < -0.0046 for dist in inside.values())


def test_the_allegro_fingers_follow_the_object_from_their_configuration_at_b_r(allegro):
    """One configuration at B_r and at the poses (issue 26; docs/decisions.md, "One configuration at B_r and
    at the poses"): a redundant finger takes, at each pose of S_B, the configuration nearest its own at B_r
    that puts the point fixed in its tip link on the moved candidate point. So at the pose equal to B_r it is
    B_r's configuration exactly, and at every pose q_p − q_Br is orthogonal to the null space of that point's
    Jacobian (the first-order condition of min ‖q − q_Br‖ on the target), with the Jacobian and the point's
    place from Pinocchio's model of the URDF, not ours."""
    urdf, sc = allegro
    ev = graspopt.evaluate(sc, sc.candidate_at(OPTIMUM))
    hand = sc.hand.urdf
    P = np.asarray(ev.candidate.palm)
    ph = PinocchioHand(urdf)
    pin, m, d = ph.pin, ph.model, ph.data
    identity = [k for k, X in enumerate(sc.poses) if np.allclose(np.asarray(X), np.eye(4), atol=0.0)]
    assert identity == [2]  # x = 0, z = 0 (examples/allegro-box.toml, x outer)
    q_br = [np.asarray(t.reference.q) for t in ev.fingers]
    for i, t in enumerate(ev.fingers):
        assert np.array_equal(np.asarray(t.poses[2].q), q_br[i])
    worst = 0.0
    for i, t in enumerate(ev.fingers):
        names = hand.fingers[i].joint_names
        cols = [m.joints[m.getJointId(n)].idx_v for n in names]
        frame = m.getFrameId(hand.tips[i])
        ph.place(hand, q_br)
        W = ph.world_from_ours(P)  # our frame in Pinocchio's world
        contact = W @ np.append(np.asarray(t.reference.points)[-1], 1.0)
        local = d.oMf[frame].actInv(contact[:3])  # the contact point, fixed in the tip link
        lo, hi = hand.fingers[i].lower_limits, hand.fingers[i].upper_limits
        for k, fp in enumerate(t.poses):
            q = np.asarray(fp.q)
            qq = [np.asarray(x.poses[k].q) for x in ev.fingers]
            ph.place(hand, qq)
            pin.computeJointJacobians(m, d)
            J6 = pin.getFrameJacobian(m, d, frame, pin.ReferenceFrame.LOCAL)[:, cols]
            J = J6[:3] - pin.skew(local) @ J6[3:]  # v_point = v + ω × p, in the tip frame
            assert np.linalg.matrix_rank(J, 1e-6) == 3
            free = (q > np.asarray(lo) + 1e-9) & (q < np.asarray(hi) - 1e-9)
            if free.all():
                N = np.eye(len(q)) - np.linalg.pinv(J) @ J
                worst = max(worst, np.linalg.norm(N @ (q - q_br[i])))
    assert worst < 1e-5, worst


def test_the_old_optimum_s_reason_names_the_distal_link_inside_the_box(allegro):
    """evaluate's reason says which shape meets the object (issue 26): the index finger's distal phalanx
    box on link_3.0, which Pinocchio and coal find 4.63 mm inside the box (the test above)."""
    urdf, sc = allegro
    ev = graspopt.evaluate(sc, sc.candidate_at(OLD_OPTIMUM))
    assert "(finger 1 on point" in ev.reason and "at the reference pose B_r" in ev.reason
    assert "the collision shape of link 'link_3.0' overlaps the object" in ev.reason, ev.reason
