"""Step 1 of the search (paper §4.1): which candidate grasps are feasible.

Every rule of shared/design/paper-examples.md ("Candidate grasps C_r") on a
tiny purpose-built scenario, evaluated with ``graspopt.evaluate``. Each
configuration is derived here by plane geometry: the finger is designed
backwards from its fingertip (absolute link angles a1, a2 give the joint
position), so we know exactly where every link lies, and the premises (which
point a link passes through, how far a vertex is from it) are asserted with
geometry written here before the verdict is checked.

The rules under test:
- inverse kinematics must exist (unreachable) within the joint limits
  (joint_limits);
- link 1 meets the object only at an enveloping vertex: the vertex within
  δ = 0.001 of link 1, at most one such vertex, link 1 no deeper than δ in
  the object (link_object otherwise);
- link 2 meets the object only at its fingertip; lying along a side is
  interference (link_object);
- the fingers do not touch each other (finger_finger), the base does not
  touch the object (base_object); touching is distance ≤ 1e-9;
- every finger keeps the same contacts at every pose (contact_change);
- an enveloping contact's point is the vertex, its normal link 1's unit
  normal toward the object's centre, its Jacobian [ẑ × (v − joint 1), 0].
"""

import math
import re

import numpy as np
import pytest

import graspopt as go

PI = math.pi
DELTA = 0.001
TOUCH = 1e-9
W, H = 0.05, 0.10  # the paper's object, centred on Σ_O
MASS = 4.0 / 9.8


# ------------------------------------------------------------------ geometry


def e(a):
    return np.array([math.cos(a), math.sin(a)])


def point_segment_distance(p, a, b):
    p, a, b = (np.asarray(x, float)[:2] for x in (p, a, b))
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def rect_vertices(w=W, h=H, pose=None):
    v = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    if pose is None:
        return v
    return (pose[:2, :2] @ v.T).T + pose[:2, 3]


def inside_depth(x, verts):
    """Signed depth of x in the convex ccw polygon (positive inside)."""
    n = len(verts)
    d = math.inf
    for i in range(n):
        a, b = verts[i], verts[(i + 1) % n]
        t = (b - a) / np.linalg.norm(b - a)
        out = np.array([t[1], -t[0]])
        d = min(d, -float(np.dot(out, np.asarray(x)[:2] - a)))
    return d


def segment_depth(a, b, verts, samples=200001):
    """Largest depth of a point of segment ab inside the polygon (sampled)."""
    a, b = np.asarray(a, float)[:2], np.asarray(b, float)[:2]
    x = a + np.linspace(0.0, 1.0, samples)[:, None] * (b - a)
    n = len(verts)
    d = np.full(samples, np.inf)
    for i in range(n):
        p, q = verts[i], verts[(i + 1) % n]
        t = (q - p) / np.linalg.norm(q - p)
        d = np.minimum(d, (x - p) @ np.array([-t[1], t[0]]))  # left of a ccw edge: inside
    return float(d.max())


def segment_polygon_distance(a, b, verts):
    """Distance between segment ab and the polygon, for segments outside it."""
    n = len(verts)
    best = math.inf
    for i in range(n):
        p, q = verts[i], verts[(i + 1) % n]
        best = min(best, point_segment_distance(p, a, b), point_segment_distance(a, p, q),
                   point_segment_distance(b, p, q))
    return best


def segments_cross(a, b, c, d):
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return orient(a, b, c) * orient(a, b, d) < 0 and orient(c, d, a) * orient(c, d, b) < 0


# ------------------------------------------------------------------ builders


def limits_for(q1, q2, q1_range=None):
    """Joint limits with q1 inside and q2 on its side of the elbow, so that
    the other elbow solution (q2 of opposite sign) is excluded."""
    lo1, hi1 = q1_range if q1_range else (q1 - 0.5, q1 + 0.5)
    assert 1e-3 < abs(q2) < PI - 1e-3
    lo2, hi2 = (0.0, PI) if q2 > 0 else (-PI, 0.0)
    return (lo1, hi1), (lo2, hi2)


class Design:
    """A two-link finger designed backwards from its fingertip P with
    absolute link angles a1, a2: joint 1 = P − l2 e(a2) − l1 e(a1)."""

    def __init__(self, tip, a1, a2, l1=0.05, l2=0.05, q1_range=None):
        self.tip = np.asarray(tip, float)
        self.l1, self.l2 = l1, l2
        self.a1, self.a2 = a1, a2
        self.q = np.array([a1, math.remainder(a2 - a1, 2 * PI)])
        self.elbow = self.tip - l2 * e(a2)
        self.joint = self.elbow - l1 * e(a1)
        self.limits = limits_for(self.q[0], self.q[1], q1_range)

    @staticmethod
    def from_joint(joint, a1, a2, l1=0.05, l2=0.05, q1_range=None):
        joint = np.asarray(joint, float)
        tip = joint + l1 * e(a1) + l2 * e(a2)
        return Design(tip, a1, a2, l1, l2, q1_range)

    def finger(self, mount=(0.0, 0.0), limits=None, name=""):
        (lo1, hi1), (lo2, hi2) = limits if limits else self.limits
        return go.Finger([go.rod_link(self.l1, 0.025, lo1, hi1), go.rod_link(self.l2, 0.025, lo2, hi2)],
                         go.planar_pose(mount[0], mount[1], 0.0), name)


def side_point(p, w=W):
    """Candidate point p on a vertical side of the rectangle, inward normal."""
    p = np.asarray(p, float)
    if abs(p[0] + w / 2) < 1e-12:
        n = [1.0, 0.0]
    elif abs(p[0] - w / 2) < 1e-12:
        n = [-1.0, 0.0]
    elif abs(p[1] + H / 2) < 1e-12:
        n = [0.0, 1.0]
    else:
        raise AssertionError(f"{p} is not on a side")
    return go.CandidatePoint(p, np.array(n))


def tip_on_side(elbow, x, l2, up=True):
    """The point on the vertical line x at distance l2 from the elbow."""
    dx = x - elbow[0]
    dy = math.sqrt(l2 * l2 - dx * dx)
    return np.array([x, elbow[1] + (dy if up else -dy)])


def scenario(fingers, points, poses=None, base_segments=(), w=W, h=H, mu=0.5, reference_pose=None, sets=None):
    obj = go.rectangle_object(w, h, MASS, mu, points)
    poses = [np.eye(4)] if poses is None else poses
    if sets is None:
        wv = np.array([0.0, MASS * 9.8, 0.0])
        sets = go.RequiredSets([[np.zeros(3)] for _ in poses], [[go.WrenchVertex(wv, -wv[:2] / MASS)] for _ in poses])
    hand = go.Hand(fingers, [(np.asarray(a, float), np.asarray(b, float)) for a, b in base_segments])
    space = go.SearchSpace(np.array([[0.0, 0.0]]), 1, 1, DELTA, TOUCH)
    kw = {} if reference_pose is None else {"reference_pose": reference_pose}
    return go.Scenario("step1", go.Space.PLANAR, hand, obj, poses, sets, space, **kw)


def one_finger(design, points, limits=None, **kw):
    """A one-finger hand mounted at the base point; the base is at joint 1."""
    s = scenario([design.finger(limits=limits)], points, **kw)
    return s, go.Candidate(design.joint, [0])


def verdict(s, c):
    return go.evaluate(s, c).rejection


def rotation_about(point, theta):
    c, s_ = math.cos(theta), math.sin(theta)
    o = np.asarray(point, float) + np.array([[c, -s_], [s_, c]]) @ (-np.asarray(point, float))
    return go.planar_pose(o[0], o[1], theta)


# ------------------------------------------------------------------ baseline


def fingertip_design():
    """A plain fingertip grasp of the right side: link 1 below-right of the
    object (elbow at (0.06, -0.02)), link 2 arriving at (0.025, 0.0157)."""
    elbow = np.array([0.06, -0.02])
    tip = tip_on_side(elbow, W / 2, 0.05)
    a2 = math.atan2(*(tip - elbow)[::-1])
    return Design.from_joint(elbow - 0.05 * e(PI / 3), PI / 3, a2)


def test_plain_fingertip_is_accepted_and_matches_its_design():
    d = fingertip_design()
    verts = rect_vertices()
    assert d.elbow[0] > W / 2  # joint 2 outside the side line
    assert segment_polygon_distance(d.joint, d.elbow, verts) > 0.01
    s, c = one_finger(d, [side_point(d.tip)])
    ev = go.evaluate(s, c)
    assert ev.rejection == "none"
    fp = ev.fingers[0].reference
    np.testing.assert_allclose(fp.q, d.q, atol=1e-12)
    np.testing.assert_allclose(fp.points[:, :2], [d.joint, d.elbow, d.tip], atol=1e-12)
    assert fp.enveloping == [-1, -1]
    assert len(fp.contacts) == 1 and fp.contacts[0].kind == go.ContactKind.FINGERTIP
    np.testing.assert_allclose(fp.contacts[0].point[:2], d.tip, atol=1e-15)


# ------------------------------------------------------------------ reachability


def test_unreachable_tip():
    d = fingertip_design()
    wide = ((-PI, PI), (-PI, PI))
    s = scenario([d.finger(limits=wide)], [side_point(d.tip)])
    # Too far: 1e-7 beyond full extension (l1 + l2 = 0.1) from joint 1; 1e-7 short of it is reachable.
    u = (d.tip - d.joint) / np.linalg.norm(d.tip - d.joint)
    assert verdict(s, go.Candidate(d.tip - (0.1 + 1e-7) * u, [0])) == "unreachable"
    assert verdict(s, go.Candidate(d.tip - (0.1 - 1e-7) * u, [0])) != "unreachable"
    # Too near for unequal links: |l1 - l2| = 0.03 > 0.02.
    short = go.Finger([go.rod_link(0.05, 0.025, -PI, PI), go.rod_link(0.02, 0.025, -PI, PI)],
                      go.planar_pose(0.0, 0.0, 0.0), "short")
    s = scenario([short], [side_point(d.tip)])
    assert verdict(s, go.Candidate(d.tip + np.array([0.02, 0.0]), [0])) == "unreachable"
    assert verdict(s, go.Candidate(d.tip + np.array([0.031, 0.0]), [0])) != "unreachable"


def test_tip_reachable_only_outside_the_joint_limits():
    d = fingertip_design()  # q1 = 60°, q2 > 0
    assert d.q[1] > 0
    s, c = one_finger(d, [side_point(d.tip)], limits=((0.0, PI / 2), (0.0, PI)))
    assert verdict(s, c) == "none"
    # q1 only up to 55°: this elbow is out, and the other elbow has q2 < 0.
    s, c = one_finger(d, [side_point(d.tip)], limits=((0.0, math.radians(55)), (0.0, PI)))
    assert verdict(s, c) == "joint_limits"
    # q2 only negative: the other elbow solution then needs q1 outside [0, π/2].
    other_q1 = d.q[0] + d.q[1]  # mirror elbow: q1' = q1 + q2 (equal links)
    assert not 0.0 <= other_q1 <= PI / 2
    s, c = one_finger(d, [side_point(d.tip)], limits=((0.0, PI / 2), (-PI, 0.0)))
    assert verdict(s, c) == "joint_limits"
    # At a limit exactly: accepted.
    s, c = one_finger(d, [side_point(d.tip)], limits=((0.0, d.q[0]), (d.q[1], PI)))
    assert verdict(s, c) == "none"


@pytest.mark.parametrize("limits", [((0.0, math.radians(55)), (0.0, PI)), ((0.0, PI / 2), (-PI, 0.0))])
def test_evaluate_names_the_joint_outside_its_limits_and_by_how_much(limits):
    """evaluate's reason: the joint, its angle and its excess, of the elbow solution least outside the
    limits. Both elbows by hand (equal links: the mirror elbow is q1' = q1 + q2, q2' = −q2)."""
    d = fingertip_design()
    s, c = one_finger(d, [side_point(d.tip)], limits=limits)
    ev = go.evaluate(s, c)
    assert ev.rejection == "joint_limits"
    best = None
    for q in ((d.q[0], d.q[1]), (d.q[0] + d.q[1], -d.q[1])):
        excess = [max(lo - x, x - hi, 0.0) for x, (lo, hi) in zip(q, limits)]
        k = int(np.argmax(excess))
        if best is None or excess[k] < best[2]:
            best = (k, q[k], excess[k])
    k, q, by = best
    m = re.search(r"finger 1 on point 0, at the reference pose B_r\): joint (\d) would need q = (\S+) rad, (\S+) rad "
                  r"(above its upper|below its lower) limit", ev.reason)
    assert m, ev.reason
    assert int(m.group(1)) == k + 1
    assert float(m.group(2)) == pytest.approx(q, abs=1e-5)
    assert float(m.group(3)) == pytest.approx(by, abs=1e-5)
    assert m.group(4) == ("above its upper" if q > limits[k][1] else "below its lower")


# ------------------------------------------------------------------ link 1 and the object


def test_link1_through_the_object():
    # Link 1 at 60° through X = (0.015, -0.04), 0.01 inside the bottom and
    # the right side; then out through the right side; link 2 to that side.
    X = np.array([0.015, -0.04])
    a1 = PI / 3
    joint = X - 0.02 * e(a1)
    elbow = joint + 0.05 * e(a1)
    tip = tip_on_side(elbow, W / 2, 0.05)
    d = Design(tip, a1, math.atan2(*(tip - elbow)[::-1]))
    np.testing.assert_allclose(d.joint, joint, atol=1e-15)
    verts = rect_vertices()
    assert inside_depth(X, verts) == pytest.approx(0.01)
    assert point_segment_distance(X, d.joint, d.elbow) < 1e-15
    assert min(point_segment_distance(v, d.joint, d.elbow) for v in verts) > 5 * DELTA
    assert d.elbow[0] > W / 2
    s, c = one_finger(d, [side_point(tip)])
    assert verdict(s, c) == "link_object"


def test_link1_joint_touching_a_side():
    # Joint 1 a gap g below the middle of the bottom side, link 1 going
    # down-right (away), link 2 up to the right side.
    for gap, expected in ((0.0, "link_object"), (0.5e-9, "link_object"), (0.9e-9, "link_object"),
                          (2e-9, "none"), (1e-6, "none")):
        joint = np.array([0.0, -H / 2 - gap])
        d0 = Design.from_joint(joint, -PI / 6, PI / 2)
        tip = tip_on_side(d0.elbow, W / 2, 0.05)
        d = Design(tip, -PI / 6, math.atan2(*(tip - d0.elbow)[::-1]))
        np.testing.assert_allclose(d.joint, joint, atol=1e-16)
        verts = rect_vertices()
        assert min(point_segment_distance(v, d.joint, d.elbow) for v in verts) > 10 * DELTA
        assert segment_polygon_distance(d.elbow, d.tip, verts) < 1e-15  # only at the tip
        assert d.elbow[0] > W / 2 + 0.01
        s, c = one_finger(d, [side_point(tip)])
        assert verdict(s, c) == expected, gap


def corner_chord(alpha, l1=0.07, w=W):
    """Link 1 through the bottom-left vertex A at angle alpha (into the
    object), long enough to leave through the right side; link 2 up to the
    right side. Returns the design and the vertices' distances to link 1."""
    A = np.array([-w / 2, -H / 2])
    joint = A - 0.005 * e(alpha)
    elbow = joint + l1 * e(alpha)
    tip = tip_on_side(elbow, w / 2, 0.05)
    d = Design(tip, alpha, math.atan2(*(tip - elbow)[::-1]), l1=l1)
    return d, A


def test_link1_at_a_vertex_but_deeper_than_delta():
    # Through vertex A at 30° into a 0.02-wide object: depth ≈ 0.0073 > δ.
    w = 0.02
    d, A = corner_chord(PI / 6, l1=0.05, w=w)
    verts = rect_vertices(w=w)
    assert point_segment_distance(A, d.joint, d.elbow) < 1e-15
    others = [point_segment_distance(v, d.joint, d.elbow) for v in verts[1:]]
    assert min(others) > 5 * DELTA  # exactly one vertex within δ
    depth = segment_depth(d.joint, d.elbow, verts)
    assert depth == pytest.approx(w * math.sin(PI / 6) / (math.sin(PI / 6) + math.cos(PI / 6)), rel=1e-3)
    assert depth > 5 * DELTA
    assert d.elbow[0] > w / 2
    s, c = one_finger(d, [side_point(d.tip, w=w)], w=w)
    assert verdict(s, c) == "link_object"


def test_link1_depth_rule_and_two_vertices_within_delta():
    # A chord through vertex A at angle α across the whole bottom of the
    # object: depth = W sin α / (sin α + cos α), vertex B = (W/2, -H/2) at
    # W sin α from link 1. sin α = 0.0202: B beyond δ, depth ≤ δ: an
    # enveloping contact at A (the spec's rule, by its definition of depth).
    # sin α = 0.0198: B within δ too: two vertices, interference.
    verts = rect_vertices()
    for sin_a, expected in ((0.0202, "none"), (0.0198, "link_object")):
        alpha = math.asin(sin_a)
        d, A = corner_chord(alpha)
        dist_B = point_segment_distance(verts[1], d.joint, d.elbow)
        assert dist_B == pytest.approx(W * sin_a, rel=1e-9)
        depth = segment_depth(d.joint, d.elbow, verts)
        assert depth == pytest.approx(W * math.sin(alpha) / (math.sin(alpha) + math.cos(alpha)), rel=1e-3)
        assert depth < DELTA * 0.995
        s, c = one_finger(d, [side_point(d.tip)])
        ev = go.evaluate(s, c)
        assert ev.rejection == expected, sin_a
        if expected == "none":
            assert ev.fingers[0].reference.enveloping == [0, -1]  # vertex A is vertex 0


def test_link1_parallel_below_two_vertices_within_delta():
    # Link 1 horizontal, 0.0005 below the bottom side and spanning both
    # bottom vertices of a 0.03-wide object: two vertices within δ.
    w = 0.03
    for y_gap, x0, expected in ((0.0005, -w / 2 - 0.01, "link_object"),
                                (0.0005, -w / 2 + 0.008, "none")):  # control: only one vertex under it
        joint = np.array([x0, -H / 2 - y_gap])
        elbow = joint + np.array([0.05, 0.0])
        tip = tip_on_side(elbow, w / 2, 0.05)
        d = Design(tip, 0.0, math.atan2(*(tip - elbow)[::-1]), q1_range=(-0.5, 0.5))
        verts = rect_vertices(w=w)
        near = [point_segment_distance(v, d.joint, d.elbow) <= DELTA for v in verts]
        assert sum(near) == (2 if expected == "link_object" else 1)
        assert segment_polygon_distance(d.joint, d.elbow, verts) == pytest.approx(y_gap)
        s, c = one_finger(d, [side_point(tip, w=w)], w=w)
        ev = go.evaluate(s, c)
        assert ev.rejection == expected
        if expected == "none":
            fp = ev.fingers[0].reference
            assert fp.enveloping == [1, -1]  # the bottom-right vertex
            env = [k for k in fp.contacts if k.kind == go.ContactKind.ENVELOPING]
            assert len(env) == 1
            np.testing.assert_allclose(env[0].point[:2], verts[1], atol=1e-15)
            np.testing.assert_allclose(env[0].normal[:2], [0.0, 1.0], atol=1e-15)


# ------------------------------------------------------------------ link 2 and the object


def test_link2_through_the_object():
    # Elbow below the object, link 2 up-right to the right side: it crosses
    # the object's interior near the bottom-right corner.
    elbow = np.array([0.0, -0.07])
    tip = tip_on_side(elbow, W / 2, 0.05)
    d = Design(tip, PI / 2, math.atan2(*(tip - elbow)[::-1]))
    verts = rect_vertices()
    assert segment_depth(d.elbow, d.tip, verts) > 0.005
    assert segment_polygon_distance(d.joint, d.elbow, verts) > 0.01
    s, c = one_finger(d, [side_point(tip)])
    assert verdict(s, c) == "link_object"


def test_link2_along_a_side():
    # Joint 2 on the right side's line below the object (gap 0): link 2
    # lies along the side from its corner up to the fingertip. With the joint
    # a gap g outside the side's line: touching for g ≤ 1e-9, clear at 2e-9.
    for gap, expected in ((0.0, "link_object"), (0.5e-9, "link_object"), (2e-9, "none"), (1e-4, "none")):
        elbow = np.array([W / 2 + gap, -0.07])
        tip = tip_on_side(elbow, W / 2, 0.05)
        d = Design(tip, PI / 4, math.atan2(*(tip - elbow)[::-1]))
        assert -H / 2 < tip[1] < H / 2
        verts = rect_vertices()
        assert segment_polygon_distance(d.joint, d.elbow, verts) > 0.01
        s, c = one_finger(d, [side_point(tip)])
        assert verdict(s, c) == expected, gap


# ------------------------------------------------------------------ fingers and base


def crossed_hand(spread=0.01):
    """Finger 1 mounted right of finger 2, each reaching the far side from
    below: their first links cross under the object."""
    j1, j2 = np.array([spread, -0.08]), np.array([-spread, -0.08])
    e1 = j1 + 0.05 * e(5 * PI / 6)
    t1 = tip_on_side(e1, -W / 2, 0.05)
    d1 = Design(t1, 5 * PI / 6, math.atan2(*(t1 - e1)[::-1]))
    e2 = j2 + 0.05 * e(PI / 6)
    t2 = tip_on_side(e2, W / 2, 0.05)
    d2 = Design(t2, PI / 6, math.atan2(*(t2 - e2)[::-1]))
    return d1, d2


def test_crossed_fingers():
    d1, d2 = crossed_hand()
    verts = rect_vertices()
    assert segments_cross(d1.joint, d1.elbow, d2.joint, d2.elbow)
    for d in (d1, d2):
        assert segment_polygon_distance(d.joint, d.elbow, verts) > 0.004
        assert abs(d.elbow[0]) > W / 2
    base = np.array([0.0, -0.08])
    fingers = [d1.finger(mount=d1.joint - base, name="f1"), d2.finger(mount=d2.joint - base, name="f2")]
    s = scenario(fingers, [side_point(d1.tip), side_point(d2.tip)], base_segments=[(d2.joint - base, d1.joint - base)])
    ev = go.evaluate(s, go.Candidate(base, [0, 1]))
    assert [f.rejection for f in ev.fingers] == ["none", "none"]  # each finger alone is fine
    assert ev.rejection == "finger_finger"


def touching_hand(gap):
    """Finger 1's link 2 horizontal along y = 0 to the right side; finger
    2's elbow a gap below it: the fingers are `gap` apart, nowhere nearer."""
    t1 = np.array([W / 2, 0.0])
    d1 = Design(t1, 2 * PI / 3, PI, q1_range=(0.0, PI))
    elbow2 = np.array([0.07, -gap])
    t2 = tip_on_side(elbow2, W / 2, 0.05, up=False)
    d2 = Design(t2, PI / 3, math.atan2(*(t2 - elbow2)[::-1]) % (2 * PI), q1_range=(0.0, PI))
    return d1, d2


def test_fingers_touching():
    for gap, expected in ((0.0, "finger_finger"), (0.5e-9, "finger_finger"), (2e-9, "none"), (1e-5, "none")):
        d1, d2 = touching_hand(gap)
        assert d1.q[1] > 0 and d2.q[1] > 0
        assert point_segment_distance(d2.elbow, d1.elbow, d1.tip) == pytest.approx(gap, abs=1e-17)
        segs1 = [(d1.joint, d1.elbow), (d1.elbow, d1.tip)]
        segs2 = [(d2.joint, d2.elbow), (d2.elbow, d2.tip)]
        # sampled nearest approach of the fingers: not below the gap
        for a, b in segs1:
            for c, d in segs2:
                assert not segments_cross(a, b, c, d)
                for t in np.linspace(0, 1, 201):
                    assert point_segment_distance(c + t * (d - c), a, b) >= gap - 1e-16
        base = np.zeros(2)
        fingers = [d1.finger(mount=d1.joint, name="f1"), d2.finger(mount=d2.joint, name="f2")]
        s = scenario(fingers, [side_point(d1.tip), side_point(d2.tip)])
        ev = go.evaluate(s, go.Candidate(base, [0, 1]))
        assert [f.rejection for f in ev.fingers] == ["none", "none"], gap
        assert ev.rejection == expected, gap


PIVOT = np.array([-0.005, -0.065])


def enveloping_design():
    """The paper's hand at base (0.01, -0.065): finger 1's joint at the
    pivot, link 1 through the bottom-left vertex (-0.025, -0.05), link 2 up
    to the left side; finger 2 to (0.025, 0)."""
    A = np.array([-W / 2, -H / 2])
    a1 = math.atan2(*(A - PIVOT)[::-1])
    elbow = PIVOT + 0.05 * e(a1)
    t1 = tip_on_side(elbow, -W / 2, 0.05)
    d1 = Design(t1, a1, math.atan2(*(t1 - elbow)[::-1]))
    j2 = PIVOT + np.array([0.03, 0.0])
    t2 = np.array([W / 2, 0.0])
    r = np.linalg.norm(t2 - j2)
    c = math.acos((r * r - 0.0025 - 0.0025) / (2 * 0.0025))  # elbow angle, q22 > 0
    a21 = math.atan2(*(t2 - j2)[::-1]) - math.atan2(0.05 * math.sin(c), 0.05 + 0.05 * math.cos(c))
    d2 = Design(t2, a21, a21 + c)
    np.testing.assert_allclose(d1.joint, PIVOT, atol=1e-16)
    np.testing.assert_allclose(d2.joint, j2, atol=1e-15)
    return d1, d2, A


def paper_hand():
    from graspopt import paper
    return paper.hand()


def case1_sets(poses, wrenches=None):
    from graspopt import paper
    acc = []
    for pose in poses:
        r = pose[:2, 3] - PIVOT
        acc.append([np.array([-a * r[1], a * r[0], a]) for a in (0.5, -0.5)])
    w = paper.refs_vertices() if wrenches is None else wrenches
    return go.RequiredSets(acc, [list(w) for _ in poses])


def test_base_touching_the_object():
    d1, d2, _ = enveloping_design()
    base = np.array([0.01, -0.065])
    hand = paper_hand()
    pts = [side_point(d1.tip), side_point(d2.tip)]
    # An extra base segment from x = 0 to 0.01, a gap below the bottom side.
    for gap, expected in ((-0.002, "base_object"), (0.0, "base_object"), (0.5e-9, "base_object"),
                          (2e-9, "none"), (1e-4, "none")):
        y = -H / 2 - gap - base[1]
        segs = [(np.array([-0.015, 0.0]), np.array([0.015, 0.0])), (np.array([-0.01, y]), np.array([0.0, y]))]
        s = scenario(list(hand.fingers), pts, base_segments=segs)
        ev = go.evaluate(s, go.Candidate(base, [0, 1]))
        assert ev.rejection == expected, gap
    # Clear at B_r, hit at a pose: the object rotated about the pivot by
    # -0.2 lowers its bottom-right vertex to y ≈ -0.0563.
    pose = rotation_about(PIVOT, -0.2)
    low = rect_vertices(pose=pose)[1]
    assert low[1] < -0.056
    y = -0.0562 - base[1]
    segs = [(np.array([-0.015, 0.0]), np.array([0.015, 0.0])),
            (np.array([low[0] - 0.005 - base[0], y]), np.array([low[0] + 0.005 - base[0], y]))]
    s0 = scenario(list(hand.fingers), pts, base_segments=segs)
    assert go.evaluate(s0, go.Candidate(base, [0, 1])).rejection == "none"
    s1 = scenario(list(hand.fingers), pts, poses=[np.eye(4), pose], base_segments=segs)
    assert go.evaluate(s1, go.Candidate(base, [0, 1])).rejection == "base_object"


# ------------------------------------------------------------------ enveloping contacts across poses


def test_enveloping_contact_kept_across_poses():
    d1, d2, A = enveloping_design()
    thetas = [-0.2, -0.1, 0.0, 0.1, 0.2]
    poses = [rotation_about(PIVOT, t) for t in thetas]
    s = scenario(list(paper_hand().fingers), [side_point(d1.tip), side_point(d2.tip)], poses=poses,
                 sets=case1_sets(poses))
    base = np.array([0.01, -0.065])
    ev = go.evaluate(s, go.Candidate(base, [0, 1]))
    assert ev.rejection == "none"
    assert ev.feasible, ev.reason
    assert ev.enveloping and ev.fingers[0].enveloping and not ev.fingers[1].enveloping
    assert ev.rho > 0
    vertex_index = int(np.argmin(np.linalg.norm(s.object.vertices[:, :2] - A, axis=1)))
    f1 = ev.fingers[0]
    for fp, pose, theta in zip([f1.reference] + list(f1.poses), [np.eye(4)] + poses, [0.0] + thetas):
        assert fp.enveloping == [vertex_index, -1]
        np.testing.assert_allclose(fp.q, d1.q + [theta, 0.0], atol=1e-12)  # rigid with the object
        v = pose[:2, :2] @ A + pose[:2, 3]
        j1, j2 = fp.points[0, :2], fp.points[1, :2]
        np.testing.assert_allclose(j1, PIVOT, atol=1e-15)
        assert point_segment_distance(v, j1, j2) < 1e-12
        assert len(fp.contacts) == 2
        tip, env = fp.contacts
        assert tip.kind == go.ContactKind.FINGERTIP and tip.link == 1
        assert env.kind == go.ContactKind.ENVELOPING and env.link == 0
        np.testing.assert_allclose(env.point[:2], v, atol=1e-15)  # the vertex itself
        u = (j2 - j1) / np.linalg.norm(j2 - j1)
        n = np.array([-u[1], u[0]])
        if np.dot(n, pose[:2, 3] - v) < 0:
            n = -n
        np.testing.assert_allclose(env.normal[:2], n, atol=1e-12)  # link 1's normal, toward the centre
        np.testing.assert_allclose(env.normal[:2], pose[:2, :2] @ [0.6, 0.8], atol=1e-12)
        assert env.friction == 0.5
        J = fp.state.jacobian
        assert J.shape == (4, 2)
        np.testing.assert_allclose(J[2:4, 0], [-(v[1] - j1[1]), v[0] - j1[0]], atol=1e-15)  # ẑ × (v − joint 1)
        np.testing.assert_allclose(J[2:4, 1], 0.0, atol=1e-15)
        t = fp.points[2, :2]
        np.testing.assert_allclose(J[0:2, 0], [-(t[1] - j1[1]), t[0] - j1[0]], atol=1e-15)
        np.testing.assert_allclose(J[0:2, 1], [-(t[1] - j2[1]), t[0] - j2[0]], atol=1e-15)


def test_enveloping_contact_lost_or_gained_at_a_pose():
    """Rotating the object about finger 1's fingertip leaves that finger's
    configuration unchanged and moves the vertex perpendicular to the left
    side, by R θ (R = distance from the tip to the vertex): to the right it
    leaves link 1 (contact lost); to the left, into link 1 (interference);
    a tiny rotation keeps it within δ."""
    d1, d2, A = enveloping_design()
    base = np.array([0.01, -0.065])
    pts = [side_point(d1.tip), side_point(d2.tip)]
    fingers = list(paper_hand().fingers)
    R = np.linalg.norm(d1.tip - A)

    def at(theta):
        return rotation_about(d1.tip, theta)

    # Lost: the vertex 0.6 R θ ≈ 1.8 δ off link 1 and link 1 clear.
    theta = 0.05
    moved = rect_vertices(pose=at(theta))
    u = (d1.elbow - d1.joint) / 0.05
    n = np.array([u[1], -u[0]])  # link 1's normal toward the object
    np.testing.assert_allclose(n, [0.6, 0.8], atol=1e-12)
    shift = R * np.array([math.sin(theta), 1 - math.cos(theta)])  # the vertex's displacement
    assert point_segment_distance(moved[0], d1.joint, d1.elbow) == pytest.approx(float(n @ shift), rel=1e-9)
    assert point_segment_distance(moved[0], d1.joint, d1.elbow) > 1.5 * DELTA
    assert segment_polygon_distance(d1.joint, d1.elbow, moved) > 1.5 * DELTA
    for poses, failed in (([at(theta)], 0), ([np.eye(4), at(theta)], 1), ([at(0.0), at(0.02), at(theta)], 2)):
        s = scenario(fingers, pts, poses=poses)
        ev = go.evaluate(s, go.Candidate(base, [0, 1]))
        assert ev.rejection == "contact_change"
        assert ev.fingers[0].rejection == "contact_change" and ev.fingers[0].failed_pose == failed
        assert ev.fingers[1].rejection == "none"
    # Gained: B_r is the rotated object (no vertex near link 1), a pose has it back.
    s = scenario(fingers, pts, poses=[np.eye(4)], reference_pose=at(theta))
    ev = go.evaluate(s, go.Candidate(base, [0, 1]))
    assert ev.fingers[0].reference.enveloping == [-1, -1]
    assert ev.rejection == "contact_change"
    # Into link 1: the vertex 1.8 δ beyond the link, no vertex within δ: interference.
    moved = rect_vertices(pose=at(-theta))
    assert segment_depth(d1.joint, d1.elbow, moved) > 0.5 * DELTA
    assert min(point_segment_distance(v, d1.joint, d1.elbow) for v in moved) > 1.5 * DELTA
    s = scenario(fingers, pts, poses=[at(-theta)])
    ev = go.evaluate(s, go.Candidate(base, [0, 1]))
    assert ev.rejection == "link_object" and ev.fingers[0].failed_pose == 0
    # Tiny rotations either way: the vertex stays within δ (overlap ≤ δ), kept.
    for small in (1e-3, -1e-3):
        moved = rect_vertices(pose=at(small))
        assert point_segment_distance(moved[0], d1.joint, d1.elbow) < 0.1 * DELTA
        assert segment_depth(d1.joint, d1.elbow, moved) < 0.1 * DELTA
        s = scenario(fingers, pts, poses=[at(small)])
        ev = go.evaluate(s, go.Candidate(base, [0, 1]))
        assert ev.rejection == "none", small
        assert ev.fingers[0].poses[0].enveloping == [0, -1]
        np.testing.assert_allclose(ev.fingers[0].poses[0].contacts[1].point[:2], moved[0], atol=1e-15)


def test_fingertip_contact_moves_with_the_object():
    # A translated pose: the contact point is the candidate point carried by
    # the pose, its normal rotated with the object.
    d = fingertip_design()
    pose = rotation_about(np.array([0.0, -0.05]), 0.05)
    pose[:2, 3] += [0.002, -0.001]
    s, c = one_finger(d, [side_point(d.tip)], poses=[np.eye(4), pose])
    ev = go.evaluate(s, c)
    assert ev.rejection == "none"
    fp = ev.fingers[0].poses[1]
    np.testing.assert_allclose(fp.points[2, :2], pose[:2, :2] @ d.tip + pose[:2, 3], atol=1e-14)
    np.testing.assert_allclose(fp.contacts[0].point[:2], pose[:2, :2] @ d.tip + pose[:2, 3], atol=1e-15)
    np.testing.assert_allclose(fp.contacts[0].normal[:2], pose[:2, :2] @ [-1.0, 0.0], atol=1e-15)


def test_the_fingers_must_take_different_points():
    d = fingertip_design()
    s = scenario([d.finger(), d.finger()], [side_point(d.tip), side_point(d.tip - [0, 0.01])])
    with pytest.raises(ValueError):
        go.evaluate(s, go.Candidate(d.joint, [0, 0]))


# ------------------------------------------------------------------ rules at the poses of S_B, not only B_r


def ik(joint, tip, l1, l2, sign):
    """Absolute link angles putting the tip of a two-link finger at `tip`
    (elbow sign: q2 = sign · acos(...))."""
    d = np.asarray(tip, float) - joint
    c = sign * math.acos((d @ d - l1 * l1 - l2 * l2) / (2 * l1 * l2))
    a1 = math.atan2(d[1], d[0]) - math.atan2(l2 * math.sin(c), l1 + l2 * math.cos(c))
    return a1, a1 + c


def test_fingers_touching_only_at_a_pose():
    d1, d2 = touching_hand(1e-4)
    fingers = [d1.finger(mount=d1.joint, name="f1"), d2.finger(mount=d2.joint, name="f2")]
    pts = [side_point(d1.tip), side_point(d2.tip)]
    for dy, expected in ((0.001, "none"), (-0.001, "finger_finger")):
        T = go.planar_pose(0.0, dy, 0.0)
        moved = [Design(d.tip + [0, dy], *ik(d.joint, d.tip + [0, dy], 0.05, 0.05, 1)) for d in (d1, d2)]
        for m, d in zip(moved, (d1, d2)):
            np.testing.assert_allclose(m.joint, d.joint, atol=1e-15)
        crossing = any(segments_cross(a, b, c, dd)
                       for a, b in ((moved[0].joint, moved[0].elbow), (moved[0].elbow, moved[0].tip))
                       for c, dd in ((moved[1].joint, moved[1].elbow), (moved[1].elbow, moved[1].tip)))
        assert crossing == (expected == "finger_finger")
        s = scenario(fingers, pts, poses=[np.eye(4), T])
        ev = go.evaluate(s, go.Candidate(np.zeros(2), [0, 1]))
        assert [f.rejection for f in ev.fingers] == ["none", "none"]
        assert ev.rejection == expected
        if expected == "none":
            for f, m in zip(ev.fingers, moved):
                np.testing.assert_allclose(f.poses[1].points[:, :2], [m.joint, m.elbow, m.tip], atol=1e-14)


def test_unreachable_or_outside_limits_only_at_a_pose():
    d = fingertip_design()
    # A pose carrying the tip 0.1 further from joint 1: unreachable there.
    u = (d.tip - d.joint) / np.linalg.norm(d.tip - d.joint)
    far = go.planar_pose(*(0.1 * u), 0.0)
    s, c = one_finger(d, [side_point(d.tip)], poses=[np.eye(4), np.eye(4), far])
    ev = go.evaluate(s, c)
    assert ev.rejection == "unreachable" and ev.fingers[0].failed_pose == 2
    # Limits tight at B_r's q1: a pose lifting the tip raises q1 beyond them.
    up = go.planar_pose(0.0, 0.002, 0.0)
    a1_up, _ = ik(d.joint, d.tip + [0, 0.002], 0.05, 0.05, 1)
    assert a1_up > d.q[0] + 1e-3
    limits = ((0.0, d.q[0] + 1e-6), (0.0, PI))
    s, c = one_finger(d, [side_point(d.tip)], limits=limits, poses=[up])
    ev = go.evaluate(s, c)
    assert ev.rejection == "joint_limits" and ev.fingers[0].failed_pose == 0
    s, c = one_finger(d, [side_point(d.tip)], limits=limits, poses=[go.planar_pose(0.0, -0.002, 0.0)])
    assert verdict(s, c) == "none"


def test_step1_refuses_fingers_it_cannot_place():
    """Step 1 keeps a finger's geometry inline for at most 4 links (fingers of
    1, 3 or 4 links go through the general IK, tests/test_urdf.py): longer
    fingers are refused with a message that says so, by solve() and
    evaluate() alike, before anything is computed."""
    d = fingertip_design()
    rods = lambda n: [go.rod_link(0.1 / n, 0.025, -PI, PI) for _ in range(n)]  # noqa: E731
    for n, message in ((5, "at most 4 links"),):
        finger = go.Finger(rods(n), go.planar_pose(0.0, 0.0, 0.0), f"{n} links")
        s = scenario([finger], [side_point(d.tip)])
        with pytest.raises(ValueError, match=message):
            go.solve(s, threads=1)
        with pytest.raises(ValueError, match=message):
            go.evaluate(s, go.Candidate(d.joint, [0]))
