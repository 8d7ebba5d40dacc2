"""Tests of graspopt's mechanics model through the Python bindings.

Joint-space inertia and gravity are checked against Pinocchio on the same
chains built independently; Jacobians against finite differences of a forward
kinematics written here; the paper's two-rod finger against closed forms.
"""

import math

import numpy as np
import pinocchio as pin
import pytest

import graspopt as go
from test_subproblem2 import unit_orthogonal

PI = math.pi
TOL = 1e-10


# ---------------------------------------------------------------- helpers


def rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def random_pose(rng, planar):
    if planar:
        return go.planar_pose(*rng.uniform(-0.1, 0.1, 2), rng.uniform(-PI, PI))
    T = np.eye(4)
    T[:3, :3] = rotation(rng)
    T[:3, 3] = rng.uniform(-0.1, 0.1, 3)
    return T


def random_link(rng, planar):
    tip = rng.uniform(-0.06, 0.06, 3)
    com = rng.uniform(-0.04, 0.04, 3)
    if planar:
        tip[2] = com[2] = 0.0
        axis = np.array([0.0, 0.0, 1.0])
    else:
        axis = rng.normal(size=3)
        axis *= rng.uniform(0.5, 2.0) / np.linalg.norm(axis)  # the finger normalises it
    if np.linalg.norm(tip) < 0.005:
        tip[0] += 0.01
    a = rng.uniform(-1e-3, 1e-3, (3, 3))
    inertia = a @ a.T + 1e-7 * np.eye(3)
    return go.Link(tip, rng.uniform(0.01, 0.1), com, inertia, -PI, PI, axis)


def random_finger(rng, planar, n=None, mounted=True):
    n = int(rng.integers(1, 7)) if n is None else n
    links = [random_link(rng, planar) for _ in range(n)]
    mount = random_pose(rng, planar) if mounted else np.eye(4)
    return go.Finger(links, mount)


def axis_rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def forward(finger, q, base=np.eye(4)):
    """Link frames (4x4, hand frame) and joint origins + fingertip, by hand."""
    T = base @ finger.mount
    frames, points = [], [T[:3, 3].copy()]
    for link, qk in zip(finger.links, q):
        F = T.copy()
        F[:3, :3] = T[:3, :3] @ axis_rotation(link.axis, qk)
        frames.append(F)
        T = F.copy()
        T[:3, 3] = F[:3, :3] @ link.tip + F[:3, 3]
        points.append(T[:3, 3].copy())
    return frames, np.array(points)


def apply(T, p):
    return T[:3, :3] @ p + T[:3, 3]


def pinocchio_model(finger, base=np.eye(4), gravity=(0.0, 0.0, -9.81)):
    """The same chain in Pinocchio: joint k sits at the end of link k-1 (no
    rotation), rotates about axis k; the body is given in that joint frame."""
    model = pin.Model()
    parent = 0
    placement = pin.SE3(base @ finger.mount)
    for k, link in enumerate(finger.links):
        jid = model.addJoint(parent, pin.JointModelRevoluteUnaligned(np.asarray(link.axis)), placement, f"j{k}")
        model.appendBodyToJoint(jid, pin.Inertia(link.mass, np.asarray(link.com), np.asarray(link.inertia)),
                                pin.SE3.Identity())
        parent = jid
        placement = pin.SE3(np.eye(3), np.asarray(link.tip))
    model.gravity.linear = np.asarray(gravity, float)
    return model


def symmetrised_crba(model, data, q):
    M = pin.crba(model, data, q).copy()
    return np.triu(M) + np.triu(M, 1).T


def paper_finger(which):
    l, m = 0.05, 0.025
    if which == 1:
        return go.Finger([go.rod_link(l, m, PI / 2, PI), go.rod_link(l, m, -PI, 0.0)], go.planar_pose(-0.015, 0, 0))
    return go.Finger([go.rod_link(l, m, 0.0, PI / 2), go.rod_link(l, m, 0.0, PI)], go.planar_pose(0.015, 0, 0))


# ------------------------------------------------- against Pinocchio


@pytest.mark.parametrize("planar", [True, False])
def test_link_points_match_pinocchio_and_by_hand(planar):
    rng = np.random.default_rng(1)
    for _ in range(20):
        f = random_finger(rng, planar)
        base = random_pose(rng, planar)
        q = rng.uniform(-PI, PI, f.joints)
        pts = f.link_points(q, base)
        assert pts.shape == (f.joints + 1, 3)
        _, by_hand = forward(f, q, base)
        np.testing.assert_allclose(pts, by_hand, atol=1e-14)
        model = pinocchio_model(f, base)
        data = model.createData()
        pin.forwardKinematics(model, data, q)
        for k in range(f.joints):
            np.testing.assert_allclose(pts[k], data.oMi[k + 1].translation, atol=1e-14)
        np.testing.assert_allclose(pts[-1], data.oMi[f.joints].act(np.asarray(f.links[-1].tip)), atol=1e-14)
        if planar:
            assert np.all(pts[:, 2] == pytest.approx(0.0, abs=1e-15))


@pytest.mark.parametrize("planar", [True, False])
def test_joint_inertia_matches_pinocchio(planar):
    rng = np.random.default_rng(2)
    for _ in range(30):
        f = random_finger(rng, planar)
        model = pinocchio_model(f)
        data = model.createData()
        q = rng.uniform(-PI, PI, f.joints)
        M = f.joint_inertia(q)
        M_pin = symmetrised_crba(model, data, q)
        np.testing.assert_allclose(M, M_pin, rtol=0, atol=TOL * max(1.0, np.abs(M_pin).max()))
        np.testing.assert_allclose(M, M.T, atol=1e-16)
        assert np.linalg.eigvalsh(M).min() > 0.0


@pytest.mark.parametrize("planar", [True, False])
def test_gravity_matches_pinocchio(planar):
    rng = np.random.default_rng(3)
    for _ in range(30):
        f = random_finger(rng, planar)
        base = random_pose(rng, planar)
        g = rng.uniform(-10, 10, 3)
        if planar:
            g[2] = 0.0
        model = pinocchio_model(f, base, g)
        data = model.createData()
        q = rng.uniform(-PI, PI, f.joints)
        tau = f.gravity_torques(q, g, base)
        np.testing.assert_allclose(tau, pin.computeGeneralizedGravity(model, data, q), rtol=0, atol=TOL)
        np.testing.assert_allclose(f.gravity_basis(q, base) @ g, tau, rtol=0, atol=1e-14)


@pytest.mark.parametrize("planar", [True, False])
def test_static_torque_with_contact_force_matches_pinocchio(planar):
    """g(q) − Jᵀ f for a force f (hand frame) at a point of the last link.

    Pinocchio's fext are spatial forces in each joint's local frame, the
    moment taken about the joint origin: with oMi = (R, o) of the last joint,
    linear = Rᵀ f and angular = Rᵀ ((p − o) × f).
    """
    rng = np.random.default_rng(4)
    for _ in range(30):
        f = random_finger(rng, planar)
        base = random_pose(rng, planar)
        g = np.array([0.0, -9.8, 0.0]) if planar else rng.uniform(-10, 10, 3)
        model = pinocchio_model(f, base, g)
        data = model.createData()
        q = rng.uniform(-PI, PI, f.joints)
        frames, _ = forward(f, q, base)
        p = apply(frames[-1], rng.uniform(-0.05, 0.05, 3))
        force = rng.uniform(-5, 5, 3)
        if planar:
            p[2] = force[2] = 0.0
        ours = f.gravity_torques(q, g, base) - f.point_jacobian(q, f.joints - 1, p, base).T @ force

        pin.forwardKinematics(model, data, q)
        oMi = data.oMi[f.joints]
        R, o = oMi.rotation, oMi.translation
        fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            fext.append(pin.Force.Zero())
        fext[f.joints] = pin.Force(R.T @ force, R.T @ np.cross(p - o, force))
        theirs = pin.computeStaticTorque(model, data, q, fext)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOL)


@pytest.mark.parametrize("planar", [True, False])
def test_point_jacobian_matches_pinocchio(planar):
    rng = np.random.default_rng(5)
    for _ in range(20):
        f = random_finger(rng, planar)
        base = random_pose(rng, planar)
        model = pinocchio_model(f, base)
        data = model.createData()
        q = rng.uniform(-PI, PI, f.joints)
        link = int(rng.integers(0, f.joints))
        p = rng.uniform(-0.1, 0.1, 3)
        if planar:
            p[2] = 0.0
        pin.computeJointJacobians(model, data, q)
        J6 = pin.getJointJacobian(model, data, link + 1, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).reshape(6, model.nv)
        o = data.oMi[link + 1].translation
        # v_p = v_o + ω × (p − o) = v_o − [(p − o)×] ω
        d = p - o
        skew = np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
        expected = J6[:3] - skew @ J6[3:]
        np.testing.assert_allclose(f.point_jacobian(q, link, p, base), expected, rtol=0, atol=1e-13)


# ------------------------------------------------- finite differences


@pytest.mark.parametrize("planar", [True, False])
def test_point_jacobian_finite_differences(planar):
    rng = np.random.default_rng(6)
    h = 1e-6
    for _ in range(30):
        f = random_finger(rng, planar)
        base = random_pose(rng, planar)
        q = rng.uniform(-PI, PI, f.joints)
        link = int(rng.integers(0, f.joints))
        frames, points = forward(f, q, base)
        p = points[link] + rng.uniform(-0.05, 0.05, 3)
        if planar:
            p[2] = 0.0
        local = np.linalg.solve(frames[link][:3, :3], p - frames[link][:3, 3])
        J = f.point_jacobian(q, link, p[:2] if planar else p, base)
        assert J.shape == (3, f.joints)
        fd = np.zeros((3, f.joints))
        for j in range(f.joints):
            dq = np.zeros(f.joints)
            dq[j] = h
            fp, _ = forward(f, q + dq, base)
            fm, _ = forward(f, q - dq, base)
            fd[:, j] = (apply(fp[link], local) - apply(fm[link], local)) / (2 * h)
        np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8)
        assert np.all(J[:, link + 1:] == 0.0)


def test_mounted_finger_consistent():
    rng = np.random.default_rng(7)
    for planar in (True, False):
        for _ in range(10):
            bare = random_finger(rng, planar, mounted=False)
            mount, base = random_pose(rng, planar), random_pose(rng, planar)
            mounted = go.Finger(bare.links, mount)
            np.testing.assert_allclose(mounted.mount, mount, atol=0)
            T = base @ mount
            q = rng.uniform(-PI, PI, bare.joints)
            pb = bare.link_points(q)
            np.testing.assert_allclose(mounted.link_points(q, base), pb @ T[:3, :3].T + T[:3, 3], atol=1e-14)
            link = int(rng.integers(0, bare.joints))
            p = rng.uniform(-0.1, 0.1, 3)
            Jb = bare.point_jacobian(q, link, p)
            Jm = mounted.point_jacobian(q, link, apply(T, p), base)
            np.testing.assert_allclose(Jm, T[:3, :3] @ Jb, atol=1e-14)
            g = rng.uniform(-10, 10, 3)
            np.testing.assert_allclose(mounted.gravity_torques(q, g, base),
                                       bare.gravity_torques(q, T[:3, :3].T @ g), atol=1e-14)
            np.testing.assert_allclose(mounted.joint_inertia(q), bare.joint_inertia(q), atol=1e-16)


# ------------------------------------------------- the paper's finger


def test_paper_finger_closed_forms():
    l, m, g = 0.05, 0.025, 9.8
    inertia = m * l * l / 12
    f = go.Finger([go.rod_link(l, m, -PI, PI), go.rod_link(l, m, -PI, PI)])
    assert f.planar and f.joints == 2
    rng = np.random.default_rng(8)
    for q1, q2 in rng.uniform(-PI, PI, (25, 2)):
        c2 = math.cos(q2)
        M = f.joint_inertia([q1, q2])
        expected = np.array(
            [
                [2 * inertia + m * l * l / 4 + m * (l * l + l * l / 4 + l * l * c2), inertia + m * (l * l / 4 + l * l / 2 * c2)],
                [inertia + m * (l * l / 4 + l * l / 2 * c2), inertia + m * l * l / 4],
            ]
        )
        np.testing.assert_allclose(M, expected, rtol=0, atol=1e-16)
        tau = f.gravity_torques([q1, q2], [0.0, -g])
        np.testing.assert_allclose(
            tau,
            [m * g * (1.5 * l * math.cos(q1) + 0.5 * l * math.cos(q1 + q2)), 0.5 * m * g * l * math.cos(q1 + q2)],
            rtol=0,
            atol=1e-15,
        )


def test_within_limits():
    f = paper_finger(1)
    assert f.within_limits([2.0, -1.0])
    assert f.within_limits([PI / 2 - 1e-10, -1.0])  # default tolerance 1e-9
    assert not f.within_limits([PI / 2 - 1e-8, -1.0])
    assert not f.within_limits([2.0, 0.1])
    assert not f.within_limits([2.0, -1.0, 0.0])
    assert not f.within_limits([float("nan"), -1.0])
    assert not f.within_limits([2.0, float("nan")])
    np.testing.assert_array_equal(f.lower_limits, [PI / 2, -PI])
    np.testing.assert_array_equal(f.upper_limits, [PI, 0.0])


def test_rod_link_fields():
    rod = go.rod_link(0.05, 0.025, -1.0, 2.0)
    np.testing.assert_array_equal(rod.tip, [0.05, 0, 0])
    np.testing.assert_array_equal(rod.com, [0.025, 0, 0])
    np.testing.assert_array_equal(rod.axis, [0, 0, 1])
    assert rod.inertia[2, 2] == pytest.approx(0.025 * 0.05**2 / 12, rel=1e-15)
    assert (rod.mass, rod.lower, rod.upper) == (0.025, -1.0, 2.0)


# ------------------------------------------------- inverse kinematics


@pytest.mark.parametrize("which", [1, 2])
def test_ik_round_trip(which):
    f = paper_finger(which)
    rng = np.random.default_rng(10 + which)
    lo, hi = f.lower_limits, f.upper_limits
    for trial in range(100):
        base = np.eye(4) if trial < 50 else random_pose(rng, True)
        q = rng.uniform(lo, hi)
        x = f.link_points(q, base)[-1]
        r = go.inverse_kinematics_planar(f, x[:2] if trial % 2 else x, base)
        assert r.status == go.IkStatus.OK and r
        assert f.within_limits(r.q)
        np.testing.assert_allclose(f.link_points(r.q, base)[-1], x, atol=1e-12)
        assert 1 <= len(r.solutions) <= 2
        assert any(np.linalg.norm(s - q) < 1e-7 for s in r.solutions)
        for s in r.solutions:
            assert f.within_limits(s)
            np.testing.assert_allclose(f.link_points(s, base)[-1], x, atol=1e-12)


def test_ik_unreachable_and_outside_limits():
    f1, f2 = paper_finger(1), paper_finger(2)
    for f, x in [(f1, [-0.015 - 0.1001, 0.0]), (f2, [0.015, 0.2]), (f1, [1.0, 1.0])]:
        r = go.inverse_kinematics_planar(f, x)
        assert r.status == go.IkStatus.UNREACHABLE and not r
        assert len(r.solutions) == 0
    uneq = go.Finger([go.rod_link(0.05, 0.02, -PI, PI), go.rod_link(0.03, 0.01, -PI, PI)])
    assert go.inverse_kinematics_planar(uneq, [0.01, 0.005]).status == go.IkStatus.UNREACHABLE
    assert go.inverse_kinematics_planar(uneq, [0.0, 0.0]).status == go.IkStatus.UNREACHABLE
    assert go.inverse_kinematics_planar(uneq, [0.0, 0.021]).status == go.IkStatus.OK
    assert go.inverse_kinematics_planar(f1, [-0.015 + 0.07, 0.0]).status == go.IkStatus.OUTSIDE_LIMITS
    assert go.inverse_kinematics_planar(f2, [0.015 - 0.07, 0.0]).status == go.IkStatus.OUTSIDE_LIMITS
    assert "outside_limits" in repr(go.inverse_kinematics_planar(f2, [0.015, -0.07]))


# ------------------------------------------------- grasp matrix, Jacobian


def test_grasp_matrix_hand_computation():
    rng = np.random.default_rng(20)
    for _ in range(10):
        p, o = rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.1, 0.1, 3)
        c = go.Contact(0, 0, p, [1.0, 0, 0], 0.5)
        Gp = go.grasp_matrix(go.Space.PLANAR, [c], o)
        np.testing.assert_allclose(Gp, [[1, 0], [0, 1], [-(p[1] - o[1]), p[0] - o[0]]], atol=1e-16)
        r = p - o
        Gs = go.grasp_matrix(go.Space.SPATIAL, [c], o)
        expected = np.vstack([np.eye(3), [[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]]])
        np.testing.assert_allclose(Gs, expected, atol=1e-16)


@pytest.mark.parametrize("space", [go.Space.PLANAR, go.Space.SPATIAL])
def test_grasp_matrix_gives_resultant_wrench(space):
    rng = np.random.default_rng(21)
    planar = space == go.Space.PLANAR
    d = go.point_dim(space)
    for _ in range(20):
        L = int(rng.integers(1, 6))
        o = rng.uniform(-0.1, 0.1, 3)
        pts = rng.uniform(-0.1, 0.1, (L, 3))
        forces = rng.uniform(-5, 5, (L, 3))
        if planar:
            o[2] = 0.0
            pts[:, 2] = forces[:, 2] = 0.0
        contacts = [go.Contact(0, 0, p[:d], [0.0, 1.0, 0.0][:d], 0.3) for p in pts]
        G = go.grasp_matrix(space, contacts, o[:d])
        assert G.shape == (go.wrench_dim(space), L * d)
        w = G @ forces[:, :d].reshape(-1)
        force = forces.sum(axis=0)
        moment = np.cross(pts - o, forces).sum(axis=0)
        expected = np.r_[force[:2], moment[2]] if planar else np.r_[force, moment]
        np.testing.assert_allclose(w, expected, atol=1e-13)


@pytest.mark.parametrize("space", [go.Space.PLANAR, go.Space.SPATIAL])
def test_contact_jacobian_block_diagonal(space):
    rng = np.random.default_rng(22)
    planar = space == go.Space.PLANAR
    d = go.point_dim(space)
    for _ in range(5):
        fingers = [random_finger(rng, planar, int(rng.integers(1, 5))) for _ in range(3)]
        qs = [rng.uniform(-PI, PI, f.joints) for f in fingers]
        base = random_pose(rng, planar)
        contacts = []
        for i, f in enumerate(fingers):
            for _ in range(i + 1):  # 1, 2, 3 contacts
                p = rng.uniform(-0.1, 0.1, 3)
                if planar:
                    p[2] = 0.0
                contacts.append(go.Contact(i, int(rng.integers(0, f.joints)), p, [1.0, 0, 0], 0.5))
        J = go.contact_jacobian(space, fingers, qs, contacts, base)
        cols = np.cumsum([0] + [f.joints for f in fingers])
        assert J.shape == (len(contacts) * d, cols[-1])
        for j, c in enumerate(contacts):
            rows = J[j * d:(j + 1) * d]
            for i, f in enumerate(fingers):
                block = rows[:, cols[i]:cols[i + 1]]
                if i == c.finger:
                    np.testing.assert_allclose(block, f.point_jacobian(qs[i], c.link, c.point, base)[:d], atol=1e-15)
                else:
                    assert np.all(block == 0.0)


# ------------------------------------------------- friction cones


def angle(a, b):
    return math.atan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


def test_friction_cone_planar():
    rng = np.random.default_rng(30)
    for _ in range(20):
        mu, th = rng.uniform(0.01, 1.5), rng.uniform(-PI, PI)
        n = np.array([math.cos(th), math.sin(th), 0.0])
        E = go.friction_cone_generators(go.Space.PLANAR, 2.0 * n[:2], mu)
        assert E.shape == (2, 2)
        e0, e1 = np.r_[E[:, 0], 0.0], np.r_[E[:, 1], 0.0]
        assert angle(e0, n) == pytest.approx(math.atan(mu), abs=1e-14)
        assert angle(e1, n) == pytest.approx(math.atan(mu), abs=1e-14)
        assert np.cross(n, e0)[2] * np.cross(n, e1)[2] < 0.0


def test_friction_cone_spatial_inscribed_and_circumscribed():
    rng = np.random.default_rng(31)
    for _ in range(20):
        mu = rng.uniform(0.05, 1.5)
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        m = int(rng.integers(3, 13))
        Ei = go.friction_cone_generators(go.Space.SPATIAL, 3.0 * n, mu, m, go.ConeApproximation.INSCRIBED)
        Ec = go.friction_cone_generators(go.Space.SPATIAL, 3.0 * n, mu, m, go.ConeApproximation.CIRCUMSCRIBED)
        assert Ei.shape == Ec.shape == (3, m)
        for k in range(m):
            assert angle(Ei[:, k], n) == pytest.approx(math.atan(mu), abs=1e-13)
            a = Ec[:, k] / (Ec[:, k] @ n)
            b = Ec[:, (k + 1) % m] / (Ec[:, (k + 1) % m] @ n)
            u = (b - a) / np.linalg.norm(b - a)
            off = (n - a) - ((n - a) @ u) * u
            assert np.linalg.norm(off) == pytest.approx(mu, abs=1e-13)  # face tangent to the cone
            # ... where the cone's edge at 2π(k+1)/m is (so pyramids of m, 2m, 4m … are nested)
            t1 = unit_orthogonal(n)
            touch = -off / mu
            want = math.cos(2 * math.pi * (k + 1) / m) * t1 + math.sin(2 * math.pi * (k + 1) / m) * np.cross(n, t1)
            np.testing.assert_allclose(touch, want, atol=1e-12)


# ------------------------------------------------- the object


def test_object_mass_matrix_and_candidates():
    o = go.rectangle_object(0.04, 0.02, 0.1, 0.6, [go.CandidatePoint([0.02, 0.0], [-2.0, 0.0])])
    np.testing.assert_allclose(o.mass_matrix(go.Space.PLANAR), np.diag([0.1, 0.1, 0.1 * (0.04**2 + 0.02**2) / 12]),
                               atol=1e-18)
    Ms = o.mass_matrix(go.Space.SPATIAL)
    np.testing.assert_allclose(np.diag(Ms), [0.1, 0.1, 0.1, 0.1 * 0.02**2 / 12, 0.1 * 0.04**2 / 12,
                                             0.1 * (0.04**2 + 0.02**2) / 12], atol=1e-18)
    np.testing.assert_allclose(o.candidates[0].normal, [-1.0, 0.0, 0.0], atol=1e-16)
    assert o.vertices.shape == (4, 3) and o.friction == 0.6
    placed = o.placed_vertices(go.planar_pose(0.1, 0.2, PI / 2))
    np.testing.assert_allclose(placed[1], [0.11, 0.22, 0.0], atol=1e-15)
    c = go.Contact(0, 1, [0.0, 0.0], [0.0, -5.0], 0.5)
    np.testing.assert_allclose(c.normal, [0.0, -1.0, 0.0])


# ------------------------------------------------- bad input


def _rods(k=None, field=None, value=None):
    """The paper's two rods, with `field` of link `k` set to `value`."""
    links = [go.rod_link(0.05, 0.025, -1.0, 1.0), go.rod_link(0.05, 0.025, -1.0, 1.0)]
    if k is not None:
        setattr(links[k], field, value)
    return links


_F = go.Finger(_rods())
_NAN = float("nan")

BAD = [
    ("length", lambda: go.rod_link(0.0, 0.025, -1, 1)),
    ("length", lambda: go.rod_link(-0.05, 0.025, -1, 1)),
    ("mass", lambda: go.rod_link(0.05, -1.0, -1, 1)),
    (r"links\[1\]\.mass", lambda: go.Finger(_rods(1, "mass", 0.0))),
    (r"links\[0\]\.mass", lambda: go.Finger(_rods(0, "mass", -0.1))),
    (r"links\[0\]\.lower", lambda: go.Finger(_rods(0, "lower", 2.0))),
    (r"links\[1\]\.tip", lambda: go.Finger(_rods(1, "tip", np.array([_NAN, 0, 0])))),
    (r"links\[1\]\.tip", lambda: go.Finger(_rods(1, "tip", np.zeros(3)))),
    (r"links\[0\]\.com", lambda: go.Finger(_rods(0, "com", np.array([0, _NAN, 0])))),
    (r"links\[0\]\.axis", lambda: go.Finger(_rods(0, "axis", np.zeros(3)))),
    (r"links\[1\]\.inertia", lambda: go.Finger(_rods(1, "inertia", -np.eye(3)))),
    ("links", lambda: go.Finger([])),
    ("pose", lambda: go.Finger(_rods(), np.diag([2.0, 1.0, 1.0, 1.0]))),
    ("q:", lambda: _F.link_points([0.0, 0.0, 0.0])),
    ("q:", lambda: _F.joint_inertia([0.0])),
    ("q:", lambda: _F.gravity_torques([0.0], [0.0, -9.8])),
    ("q:", lambda: _F.point_jacobian([0.0, _NAN], 0, [0.0, 0.0])),
    ("link:", lambda: _F.point_jacobian([0.0, 0.0], 2, [0.0, 0.0])),
    ("link:", lambda: _F.point_jacobian([0.0, 0.0], -1, [0.0, 0.0])),
    ("point", lambda: _F.point_jacobian([0.0, 0.0], 0, [0.0, 0.0, 0.0, 0.0])),
    ("gravity", lambda: _F.gravity_torques([0.0, 0.0], [_NAN, 0.0])),
    ("target", lambda: go.inverse_kinematics_planar(_F, [_NAN, 0.0])),
    ("finger", lambda: go.inverse_kinematics_planar(go.Finger(_rods()[:1]), [0.01, 0.0])),
    ("normal", lambda: go.friction_cone_generators(go.Space.PLANAR, [0.0, 0.0], 0.5)),
    ("normal", lambda: go.friction_cone_generators(go.Space.SPATIAL, [0.0, 0.0, 0.0], 0.5)),
    ("friction", lambda: go.friction_cone_generators(go.Space.SPATIAL, [0.0, 0.0, 1.0], -0.2)),
    ("sides", lambda: go.friction_cone_generators(go.Space.SPATIAL, [0.0, 0.0, 1.0], 0.5, 2)),
    ("normal", lambda: go.Contact(0, 0, [0.0, 0.0], [0.0, 0.0], 0.5)),
    ("friction", lambda: go.Contact(0, 0, [0.0, 0.0], [1.0, 0.0], -0.5)),
    ("link:", lambda: go.contact_jacobian(go.Space.PLANAR, [_F], [np.zeros(2)],
                                          [go.Contact(0, 7, [0.0, 0.0], [1.0, 0.0], 0.5)])),
    ("q:", lambda: go.contact_jacobian(go.Space.PLANAR, [_F], [],
                                       [go.Contact(0, 0, [0.0, 0.0], [1.0, 0.0], 0.5)])),
    ("contacts", lambda: go.contact_jacobian(go.Space.PLANAR, [_F], [np.zeros(2)],
                                             [go.Contact(3, 0, [0.0, 0.0], [1.0, 0.0], 0.5)])),
    ("width", lambda: go.rectangle_object(-0.04, 0.02, 0.1, 0.5)),
    ("mass", lambda: go.rectangle_object(0.04, 0.02, 0.0, 0.5)),
    ("friction", lambda: go.rectangle_object(0.04, 0.02, 0.1, -0.5)),
    ("object.vertices", lambda: go.Object(np.array([[0, 0], [0, 1.0], [1.0, 0]]), 0.1, np.eye(3), 0.5)),
    ("pose x", lambda: go.planar_pose(_NAN, 0.0, 0.0)),
]


@pytest.mark.parametrize("needle, call", BAD, ids=[f"{i}-{n}" for i, (n, _) in enumerate(BAD)])
def test_bad_input_raises_value_error_naming_argument(needle, call):
    with pytest.raises(ValueError, match=needle):
        call()


def test_planar_rotation_about_keeps_the_point_and_turns_by_theta():
    for point, theta in (((-0.005, -0.065), 0.2), ((0.3, -1.0), -2.5), ((0.0, 0.0), 1.0)):
        m = np.asarray(go.planar_rotation_about(np.array(point), theta))
        p = np.array([*point, 0.0, 1.0])
        np.testing.assert_allclose(m @ p, p, atol=1e-15)  # the point stays
        np.testing.assert_allclose(m[:2, :2], [[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]],
                                   atol=1e-15)
        assert m[2, 3] == 0.0 and m[2, 2] == 1.0
