"""Subproblem 2 (Watanabe & Yoshikawa 2003, eq. (8)-(10), §4): the vertex LP.

graspopt holds the LP in the form without M_r⁻¹ (q̈ free, f = E λ with cone
generators, J q̈ = Gᵀ r̈, τ = M_r q̈ + g_r + Jᵀ f).  These tests check it against

* hand derivations written out below (a symmetric two-fingertip grasp, where φ
  is a 1-D piecewise-linear minimisation over the squeeze force; friction
  deciding feasibility; an enveloping finger that can follow a rotation about
  its first joint but no translation);
* the paper's own form, formulated here independently and solved by HiGHS:
  variables (τ, f, φ), eq. (8) J M_r⁻¹ τ − J M_r⁻¹ Jᵀ f = Gᵀ r̈ + J M_r⁻¹ g_r,
  eq. (9) G f = M_B r̈ + w, eq. (10) as facet inequalities written from the
  contact normals (planar: n·f ≥ 0, |t·f| ≤ μ n·f), −φ ≤ τ_k ≤ φ; G, J, M_r
  and g_r of the planar fingers recomputed here in closed form;
* spatial grasps with m-sided pyramids (inscribed / circumscribed, facets);
* warm starts, the cut-off and the returned (τ, f, q̈).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from highs_reference import solve_lp

import graspopt  # noqa: E402
from graspopt import paper  # noqa: E402

S = graspopt.VertexStatus
PLANAR = graspopt.Space.PLANAR
SPATIAL = graspopt.Space.SPATIAL
INF = math.inf
PHI_RTOL = 1e-7
L = paper.LINK_LENGTH  # 0.05
M_LINK = paper.LINK_MASS  # 0.025
G_ACC = paper.G  # 9.8


# ===================================================================== HiGHS
def highs_solve(c, A_eq, b_eq, A_ub, b_ub, lower, upper):
    """("optimal", objective, x) or ("infeasible", None, None) from HiGHS
    (φ ≥ 0 bounds the objective, so it is never unbounded)."""
    status, objective, x = solve_lp(c, A_eq, b_eq, A_ub, b_ub, lower, upper)
    assert status != "unbounded"
    return status, objective, x


# ============================================== independent model of eq. (8)-(10)
def grasp_matrix(points, origin, space):
    """G: planar rows (f_x, f_y, m_z), moment row (−(p_y − o_y), p_x − o_x);
    spatial G_ij = [I; [(p − o)×]]."""
    blocks = []
    for p in points:
        r = np.zeros(3)
        r[: len(p)] += np.asarray(p, dtype=float)
        r[: len(origin)] -= np.asarray(origin, dtype=float)
        if space == PLANAR:
            blocks.append(np.array([[1.0, 0.0], [0.0, 1.0], [-r[1], r[0]]]))
        else:
            skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
            blocks.append(np.vstack([np.eye(3), skew]))
    return np.hstack(blocks)


def unit_orthogonal(n):
    """Eigen's unitOrthogonal of a 3-vector: the library's first tangent t1 of
    a spatial pyramid (the pyramid's orientation about n is a convention)."""
    x, y, z = n
    much_smaller = lambda a, b: abs(a) <= abs(b) * 1e-12  # noqa: E731  Eigen: dummy_precision
    if not (much_smaller(x, z) and much_smaller(y, z)):
        k = 1.0 / math.hypot(x, y)
        return np.array([-y * k, x * k, 0.0])
    k = 1.0 / math.hypot(y, z)
    return np.array([0.0, -z * k, y * k])


def cone_rows(space, normal, mu, sides=8, approximation=None):
    """Rows C with f in the (linearised) cone ⇔ C f ≤ 0, written from the normal.

    Planar (exact): −n·f ≤ 0, ±t·f − μ n·f ≤ 0 with t = ẑ × n.
    Spatial m-sided pyramid about n (t1 as the library's, t2 = n × t1), facets
    (cos b t1 + sin b t2)·f ≤ μ' n·f: inscribed, edges on the cone at angles
    2πk/m, facets b = (2k+1)π/m with μ' = μ cos(π/m); circumscribed, facets
    tangent to the cone at b = 2πk/m with μ' = μ.
    """
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    if space == PLANAR:
        n2 = n[:2]
        t2 = np.array([-n2[1], n2[0]])
        return np.array([-n2, t2 - mu * n2, -t2 - mu * n2])
    t1 = unit_orthogonal(n)
    t2 = np.cross(n, t1)
    inscribed = approximation == graspopt.ConeApproximation.INSCRIBED
    eff = mu * math.cos(math.pi / sides) if inscribed else mu
    rows = [-n]
    for k in range(sides):
        b = (2 * k + (1 if inscribed else 0)) * math.pi / sides
        rows.append(math.cos(b) * t1 + math.sin(b) * t2 - eff * n)
    return np.array(rows)


def paper_form(model, acc, wrench, gravity, sides=8, approximation=None, limits=None, shared=()):
    """φ of the paper's LP over (τ, f, φ); returns (status, φ, τ, f).
    With ``limits`` (τ_max per joint) φ is max_k |τ_k| / τ_max,k: −τ_max,k φ ≤ τ_k ≤ τ_max,k φ.
    ``shared``: (leader, follower, m) actuators that drive two joints: |τ_l + m τ_f| ≤ φ (the leader's limit)
    in place of the two joints' bounds, and q̈_f = m q̈_l with q̈ = M⁻¹(τ − Jᵀ f − g_r) (eq. (7)).

    model: dict with space, points, normals, mus, origin, J, M (M_r), B
    (gravity basis, g_r = B g̃), MB (M_B)."""
    space = model["space"]
    d = 2 if space == PLANAR else 3
    J, M, MB = model["J"], model["M"], model["MB"]
    g = np.zeros(3)
    g[: len(gravity)] = gravity
    g_r = model["B"] @ g
    nj = M.shape[0]
    nf = J.shape[0]
    G = grasp_matrix(model["points"], model["origin"], space)
    Minv = np.linalg.inv(M)
    A1 = J @ Minv
    A2 = -J @ Minv @ J.T
    a = J @ Minv @ g_r
    nv = nj + nf + 1
    c = np.zeros(nv)
    c[-1] = 1.0
    # eq. (8) and (9)
    A_eq = np.zeros((nf + G.shape[0] + len(shared), nv))
    A_eq[:nf, :nj] = A1
    A_eq[:nf, nj:nj + nf] = A2
    A_eq[nf:nf + G.shape[0], nj:nj + nf] = G
    b_tie = []
    for t, (lead, follow, m) in enumerate(shared):  # (e_f − m e_l)ᵀ M⁻¹ (τ − Jᵀ f − g_r) = 0
        e = np.zeros(nj)
        e[follow], e[lead] = 1.0, -m
        A_eq[nf + G.shape[0] + t, :nj] = e @ Minv
        A_eq[nf + G.shape[0] + t, nj:nj + nf] = -e @ Minv @ J.T
        b_tie.append(e @ Minv @ g_r)
    b_eq = np.concatenate([G.T @ acc + a, MB @ acc + wrench, b_tie])
    # eq. (10) and −φ ≤ τ ≤ φ
    ub = []
    for i, (nrm, mu) in enumerate(zip(model["normals"], model["mus"])):
        C = cone_rows(space, nrm, mu, sides, approximation)
        rows = np.zeros((C.shape[0], nv))
        rows[:, nj + d * i:nj + d * (i + 1)] = C
        ub.append(rows)
    tau_rows = np.zeros((2 * nj, nv))
    tau_rows[:nj, :nj] = np.eye(nj)
    tau_rows[nj:, :nj] = -np.eye(nj)
    tau_rows[:, -1] = -1.0 if limits is None else -np.concatenate([limits, limits])
    for lead, follow, m in shared:  # the actuator's rows replace the two joints'
        tau_rows[lead, follow], tau_rows[nj + lead, follow] = m, -m
        tau_rows[[follow, nj + follow], :] = 0.0
    ub.append(tau_rows)
    A_ub = np.vstack(ub)
    b_ub = np.zeros(A_ub.shape[0])
    lower = np.full(nv, -INF)
    lower[-1] = 0.0
    upper = np.full(nv, INF)
    status, obj, x = highs_solve(c, A_eq, b_eq, A_ub, b_ub, lower, upper)
    if status != "optimal":
        return status, None, None, None
    return status, obj, x[:nj], x[nj:nj + nf]


# ------------------------------------------- planar two-link rods, closed form
def planar_fk(joint, q):
    """Joint 2 and fingertip of a two-rod finger with first joint at `joint`."""
    a1, a12 = q[0], q[0] + q[1]
    p1 = joint + L * np.array([math.cos(a1), math.sin(a1)])
    return p1, p1 + L * np.array([math.cos(a12), math.sin(a12)])


def planar_tip_jacobian(q):
    a1, a12 = q[0], q[0] + q[1]
    s1, c1, s12, c12 = math.sin(a1), math.cos(a1), math.sin(a12), math.cos(a12)
    return np.array([[-L * s1 - L * s12, -L * s12], [L * c1 + L * c12, L * c12]])


def planar_inertia(q):
    """M_r of two uniform rods (mass m, length l, I = m l²/12 about the centre):
    M11 = 2I + m (l/2)² + m (l² + (l/2)² + l² cos q2), M12 = I + m ((l/2)² + l²/2 cos q2),
    M22 = I + m (l/2)²."""
    m, l, lc = M_LINK, L, L / 2
    inertia = m * l * l / 12
    c2 = math.cos(q[1])
    m11 = 2 * inertia + m * lc**2 + m * (l**2 + lc**2 + 2 * l * lc * c2)
    m12 = inertia + m * (lc**2 + l * lc * c2)
    m22 = inertia + m * lc**2
    return np.array([[m11, m12], [m12, m22]])


def planar_gravity_basis(q):
    """g_r = −Σ m J_cᵀ g̃ (the torque holding the rods against g̃): B = −Σ m J_cᵀ
    (2 × 3, the z column zero), with J_c the centre-of-mass Jacobians."""
    m, l, lc = M_LINK, L, L / 2
    a1, a12 = q[0], q[0] + q[1]
    s1, c1, s12, c12 = math.sin(a1), math.cos(a1), math.sin(a12), math.cos(a12)
    Jc1 = np.array([[-lc * s1, 0.0], [lc * c1, 0.0]])
    Jc2 = np.array([[-l * s1 - lc * s12, -lc * s12], [l * c1 + lc * c12, lc * c12]])
    B = np.zeros((2, 3))
    B[:, :2] = -m * (Jc1.T + Jc2.T)
    return B


def planar_mass_matrix():
    mb = paper.MASS
    return np.diag([mb, mb, mb * (paper.WIDTH**2 + paper.HEIGHT**2) / 12])


def planar_model(joints, qs, contacts_per_finger, origin):
    """The independent planar model of a grasp of the paper's fingers.

    joints: first-joint positions; qs: joint angles; contacts_per_finger:
    lists of graspopt.Contact (only point, normal, friction and link are read)."""
    Js, Ms, Bs, pts, nrms, mus = [], [], [], [], [], []
    for j1, q, contacts in zip(joints, qs, contacts_per_finger):
        rows = []
        for c in contacts:
            p = np.asarray(c.point)[:2]
            if c.link == 1:
                # a point of link 2: the fingertip (touching at the contact point)
                _, tip = planar_fk(j1, q)
                assert np.linalg.norm(tip - p) < 1e-9
                rows.append(planar_tip_jacobian(q))
            else:
                # a point v of link 1: J = [ẑ × (v − joint 1), 0]
                r = p - j1
                rows.append(np.array([[-r[1], 0.0], [r[0], 0.0]]))
            pts.append(np.asarray(c.point))
            nrms.append(np.asarray(c.normal))
            mus.append(c.friction)
        Js.append(np.vstack(rows))
        Ms.append(planar_inertia(q))
        Bs.append(planar_gravity_basis(q))
    nj = sum(m.shape[0] for m in Ms)
    J = np.zeros((sum(j.shape[0] for j in Js), nj))
    M = np.zeros((nj, nj))
    r = c0 = 0
    for Ji, Mi in zip(Js, Ms):
        J[r:r + Ji.shape[0], c0:c0 + Ji.shape[1]] = Ji
        M[c0:c0 + Mi.shape[0], c0:c0 + Mi.shape[0]] = Mi
        r += Ji.shape[0]
        c0 += Ji.shape[1]
    return dict(space=PLANAR, points=pts, normals=nrms, mus=mus, origin=np.asarray(origin, dtype=float),
                J=J, M=M, B=np.vstack(Bs), MB=planar_mass_matrix())


def instance_model(inst, mus=None):
    """The model read from a GraspInstance (for the spatial cases)."""
    cs = list(inst.contacts)
    return dict(space=inst.space, points=[np.asarray(c.point) for c in cs],
                normals=[np.asarray(c.normal) for c in cs],
                mus=[c.friction for c in cs] if mus is None else mus,
                origin=np.asarray(inst.object_origin), J=np.asarray(inst.J), M=np.asarray(inst.inertia),
                B=np.asarray(inst.gravity_basis), MB=np.asarray(inst.object_inertia))


def assert_same_phi(ours, ref_status, ref_phi, what):
    if ref_status == "optimal":
        assert ours.status == S.OPTIMAL, f"{what}: HiGHS φ={ref_phi}, ours {ours}"
        assert ours.phi == pytest.approx(ref_phi, rel=PHI_RTOL, abs=1e-12), what
    else:
        assert ours.status in (S.KINEMATICALLY_INCOMPATIBLE, S.NO_EQUILIBRIUM), f"{what}: HiGHS infeasible, ours {ours}"


def check_solution(model, r, acc, wrench, gravity, sides=8, approximation=None, tol=1e-7):
    """τ, f, q̈ returned satisfy eq. (8)-(10) (paper form) and max |τ| = φ."""
    space = model["space"]
    d = 2 if space == PLANAR else 3
    tau, f, qdd = np.asarray(r.tau), np.asarray(r.force), np.asarray(r.qdd)
    J, M = model["J"], model["M"]
    g = np.zeros(3)
    g[: len(gravity)] = gravity
    g_r = model["B"] @ g
    G = grasp_matrix(model["points"], model["origin"], space)
    Minv = np.linalg.inv(M)
    # eq. (7) with h_r = 0, and eq. (8) in the paper's form
    assert np.allclose(M @ qdd + g_r + J.T @ f, tau, rtol=0, atol=1e-9 * (1 + np.abs(tau).max()))
    lhs = J @ Minv @ tau - J @ Minv @ J.T @ f
    rhs = G.T @ acc + J @ Minv @ g_r
    assert np.abs(lhs - rhs).max() <= tol * (1 + np.abs(rhs).max() + np.abs(J @ Minv @ tau).max())
    # eq. (9)
    b9 = model["MB"] @ acc + wrench
    assert np.abs(G @ f - b9).max() <= tol * (1 + np.abs(b9).max())
    # eq. (10)
    fscale = 1 + np.abs(f).max()
    for i, (nrm, mu) in enumerate(zip(model["normals"], model["mus"])):
        C = cone_rows(space, nrm, mu, sides, approximation)
        assert (C @ f[d * i:d * (i + 1)]).max() <= tol * fscale
    assert np.abs(tau).max() == pytest.approx(r.phi, rel=1e-9, abs=1e-12)


# ================================================================ helpers
def paper_fingers():
    return list(paper.hand().fingers)


def joint_positions(base):
    half = paper.JOINT_SPACING / 2
    b = np.asarray(base, dtype=float)[:2]
    return [b + np.array([-half, 0.0]), b + np.array([half, 0.0])]


def base_pose(base):
    return graspopt.planar_pose(float(base[0]), float(base[1]), 0.0)


def ik(finger, target, base):
    r = graspopt.inverse_kinematics_planar(finger, np.asarray(target, dtype=float), base_pose(base))
    assert r, f"IK failed for {target}"
    return np.asarray(r.q)


def build_instance(base, qs, contacts_per_finger, pose=None):
    fingers = paper_fingers()
    states = [graspopt.finger_state(PLANAR, f, q, cs, base=base_pose(base))
              for f, q, cs in zip(fingers, qs, contacts_per_finger)]
    pose = graspopt.planar_pose(0.0, 0.0, 0.0) if pose is None else pose
    return graspopt.assemble_grasp(PLANAR, states, paper.rectangle(), pose), states


def minimax_1d(a, b, n_min):
    """min over n ≥ n_min of max_k |a_k n + b_k|: a convex piecewise-linear
    function, least at n_min or at a breakpoint (one term's zero, or where two
    terms' magnitudes cross)."""
    cands = [n_min]
    K = len(a)
    for i in range(K):
        if a[i] != 0:
            cands.append(-b[i] / a[i])
        for j in range(i + 1, K):
            if a[i] != a[j]:
                cands.append((b[j] - b[i]) / (a[i] - a[j]))
            if a[i] != -a[j]:
                cands.append(-(b[i] + b[j]) / (a[i] + a[j]))
    phi = lambda n: max(abs(a[k] * n + b[k]) for k in range(K))  # noqa: E731
    return min(phi(n) for n in cands if n >= n_min)


# ========================================= (a) symmetric fingertip grasp by hand
SYMMETRIC = [((0.0, -0.08), 0.0025), ((0.0, -0.1), -0.0175), ((0.0, -0.07), 0.0225), ((0.0, -0.12), -0.0375)]


def symmetric_grasp(base, y0, mu=paper.FRICTION):
    fingers = paper_fingers()
    p1, p2 = np.array([-paper.WIDTH / 2, y0]), np.array([paper.WIDTH / 2, y0])
    q1, q2 = ik(fingers[0], p1, base), ik(fingers[1], p2, base)
    c1 = graspopt.Contact(0, 1, p1, np.array([1.0, 0.0]), mu)
    c2 = graspopt.Contact(1, 1, p2, np.array([-1.0, 0.0]), mu)
    inst, _ = build_instance(base, [q1, q2], [[c1], [c2]])
    return inst, (q1, q2), (p1, p2)


def symmetric_phi_by_hand(qs, mu, with_gravity):
    """φ of the symmetric grasp asked for w_d = (0, W, 0), r̈ = 0 (W = 4 N).

    Contacts p_1 = (−w/2, y0), normal +x; p_2 = (w/2, y0), normal −x; object
    origin (0, 0).  Forces f_1 = (n_1, t_1), f_2 = (−n_2, t_2).  Eq. (9):
      x:  n_1 − n_2 = 0                        → n_1 = n_2 = n
      y:  t_1 + t_2 = W
      m:  −y0 n_1 − (w/2) t_1 + y0 n_2 + (w/2) t_2 = 0 → t_1 = t_2 = W/2 = 2
    Eq. (10): |t_i| ≤ μ n → n ≥ W/(2μ) = 4 N for μ = 0.5; the squeeze n is free
    above that.  Eq. (8) with r̈ = 0: J M_r⁻¹(τ − Jᵀ f − g_r) = 0, J (2 × 2 per
    finger) nonsingular → q̈ = 0 and τ_i = J_iᵀ f_i + g_r,i, so
      τ_1 = n J_1ᵀ e_x + (2 J_1ᵀ e_y + g_r,1),  τ_2 = −n J_2ᵀ e_x + (2 J_2ᵀ e_y + g_r,2)
    with J_i the fingertip Jacobian [[−l s1 − l s12, −l s12], [l c1 + l c12, l c12]]
    and g_r = m g [l c1 + (l/2)(c1 + c12), (l/2) c12] for g̃ = (0, −g) (two rods
    of mass m), g_r = 0 for the massless-gravity variant (g̃ = 0).
    φ = min over n ≥ W/(2μ) of max_k |a_k n + b_k|: minimax_1d.
    """
    W = paper.WEIGHT
    a, b = [], []
    for q, sign in zip(qs, (1.0, -1.0)):
        Jt = planar_tip_jacobian(q)
        a1, a12 = q[0], q[0] + q[1]
        g_r = np.zeros(2)
        if with_gravity:
            g_r = M_LINK * G_ACC * np.array([L * math.cos(a1) + L / 2 * (math.cos(a1) + math.cos(a12)),
                                             L / 2 * math.cos(a12)])
        a.extend(sign * Jt[0, :])
        b.extend(W / 2 * Jt[1, :] + g_r)
    return minimax_1d(a, b, W / (2 * mu))


@pytest.mark.parametrize("base,y0", SYMMETRIC)
@pytest.mark.parametrize("with_gravity", [False, True], ids=["massless", "finger-gravity"])
def test_symmetric_fingertip_grasp_by_hand(base, y0, with_gravity):
    inst, qs, _ = symmetric_grasp(base, y0)
    # the mirror image: finger 2's angles are (π − q11, −q12)
    assert qs[1] == pytest.approx([math.pi - qs[0][0], -qs[0][1]], abs=1e-9)
    w = np.array([0.0, paper.WEIGHT, 0.0])
    g = np.array([0.0, -G_ACC]) if with_gravity else np.zeros(2)
    expected = symmetric_phi_by_hand(qs, paper.FRICTION, with_gravity)
    r = graspopt.solve_vertex(inst, np.zeros(3), w, g)
    assert r.status == S.OPTIMAL
    assert r.phi == pytest.approx(expected, rel=1e-9)
    f = np.asarray(r.force)
    # tangential components forced to W/2 each, squeeze at least W/(2μ)
    assert f[1] == pytest.approx(2.0, abs=1e-9) and f[3] == pytest.approx(2.0, abs=1e-9)
    assert f[0] == pytest.approx(-f[2], abs=1e-9) and f[0] >= 4.0 - 1e-9
    assert np.allclose(r.qdd, 0.0, atol=1e-9)
    # the same through the paper form
    model = planar_model(joint_positions(base), qs, [[c] for c in inst.contacts], (0.0, 0.0))
    st, phi, _, _ = paper_form(model, np.zeros(3), w, g)
    assert st == "optimal" and phi == pytest.approx(expected, rel=1e-7)
    check_solution(model, r, np.zeros(3), w, g)


def test_symmetric_reference_grasp_values():
    """The reference grasp (base (0, −0.08), tips at y = 0.0025), numbers
    written out: with the minimal squeeze n = 4 N, finger 1's torques."""
    inst, qs, _ = symmetric_grasp((0.0, -0.08), 0.0025)
    q = qs[0]
    Jt = planar_tip_jacobian(q)
    tau_min_squeeze = Jt.T @ np.array([4.0, 2.0])
    phi_hand = symmetric_phi_by_hand(qs, 0.5, False)
    assert phi_hand <= np.abs(tau_min_squeeze).max() + 1e-15
    r = graspopt.solve_vertex(inst, np.zeros(3), np.array([0.0, 4.0, 0.0]), np.zeros(2))
    assert r.phi == pytest.approx(phi_hand, rel=1e-9)


@pytest.mark.parametrize("mu", [0.1, 0.25, 0.5, 1.0, 2.0])
def test_symmetric_phi_follows_friction(mu):
    """n ≥ W/(2μ): the lower bound of the squeeze moves with μ."""
    base, y0 = (0.0, -0.1), -0.0175
    inst, qs, _ = symmetric_grasp(base, y0, mu)
    r = graspopt.solve_vertex(inst, np.zeros(3), np.array([0.0, 4.0, 0.0]), np.array([0.0, -G_ACC]))
    assert r.status == S.OPTIMAL
    assert r.phi == pytest.approx(symmetric_phi_by_hand(qs, mu, True), rel=1e-9)


# ========================================= (b) friction alone decides feasibility
@pytest.mark.parametrize("base,y0", SYMMETRIC[:2])
def test_friction_decides_feasibility(base, y0):
    """Two fingertips on the two vertical sides, normals ±x, r̈ = 0 (eq. (8)
    compatible: q̈ = 0).  With μ = 0 every contact force is horizontal,
    f_1 = (n_1, 0), f_2 = (−n_2, 0), n_i ≥ 0:
    * w_d = (0, W, 0): eq. (9)'s y row reads 0 = W → NO_EQUILIBRIUM;
    * w_d = (W, 0, 0): n_1 − n_2 = W and the moment −y0 n_1 + y0 n_2 = −y0 W = 0
      → NO_EQUILIBRIUM at y0 ≠ 0;
    * w_d = 0: feasible with any squeeze n ≥ 0, φ = min over n ≥ 0 of
      max_k |a_k n + g_r,k| (a_k as in the symmetric case).
    Any μ > 0 makes (0, W, 0) feasible (squeeze n ≥ W/(2μ)), with the φ of
    symmetric_phi_by_hand."""
    w = np.array([0.0, paper.WEIGHT, 0.0])
    inst0, qs, _ = symmetric_grasp(base, y0, 0.0)
    r = graspopt.solve_vertex(inst0, np.zeros(3), w, np.zeros(2))
    assert r.status == S.NO_EQUILIBRIUM and not r.feasible
    model0 = planar_model(joint_positions(base), qs, [[c] for c in inst0.contacts], (0.0, 0.0))
    assert paper_form(model0, np.zeros(3), w, np.zeros(2))[0] == "infeasible"
    r = graspopt.solve_vertex(inst0, np.zeros(3), np.array([paper.WEIGHT, 0.0, 0.0]), np.zeros(2))
    assert r.status == S.NO_EQUILIBRIUM
    g = np.array([0.0, -G_ACC])
    r = graspopt.solve_vertex(inst0, np.zeros(3), np.zeros(3), g)
    assert r.status == S.OPTIMAL
    a, b = [], []
    for q, sign in zip(qs, (1.0, -1.0)):
        a.extend(sign * planar_tip_jacobian(q)[0, :])
        b.extend(planar_gravity_basis(q)[:, :2] @ g)
    assert r.phi == pytest.approx(minimax_1d(a, b, 0.0), rel=1e-9)
    for mu in (1e-3, 0.05, 0.5):
        inst, qs, _ = symmetric_grasp(base, y0, mu)
        r = graspopt.solve_vertex(inst, np.zeros(3), w, np.zeros(2))
        assert r.status == S.OPTIMAL
        assert r.phi == pytest.approx(symmetric_phi_by_hand(qs, mu, False), rel=1e-9)


# ============================================ (c) an enveloping finger by hand
PIVOT = np.array([-0.005, -0.065])
ENV_BASE = (0.01, -0.065)  # finger 1's first joint at the pivot
CORNER = np.array([-paper.WIDTH / 2, -paper.HEIGHT / 2])


def enveloping_grasp(mu=paper.FRICTION, tip2_y=0.0025):
    """Finger 1: link 1 through the corner v = (−0.025, −0.05) (its joint at the
    pivot (−0.005, −0.065), so q11 = atan2(0.015, −0.02)), fingertip on the
    left side x = −0.025; finger 2: fingertip on the right side."""
    fingers = paper_fingers()
    j1 = PIVOT
    d = CORNER - j1
    q11 = math.atan2(d[1], d[0])
    elbow = j1 + L * np.array([math.cos(q11), math.sin(q11)])
    # link 2 from the elbow to x = −0.025: cos(q11 + q12) = (−0.025 − elbow_x) / l
    a12 = math.acos((-paper.WIDTH / 2 - elbow[0]) / L)
    q1 = np.array([q11, a12 - q11])
    _, tip1 = planar_fk(j1, q1)
    assert abs(tip1[0] + paper.WIDTH / 2) < 1e-12 and -0.05 < tip1[1] < 0.05
    assert fingers[0].within_limits(q1)
    # the link-1 normal towards the object's centre
    u = d / np.linalg.norm(d)
    nrm = np.array([-u[1], u[0]])
    if nrm @ (-CORNER) < 0:
        nrm = -nrm
    tip2 = np.array([paper.WIDTH / 2, tip2_y])
    q2 = ik(fingers[1], tip2, ENV_BASE)
    c_tip1 = graspopt.Contact(0, 1, tip1, np.array([1.0, 0.0]), mu)
    c_env = graspopt.Contact(0, 0, CORNER, nrm, mu, graspopt.ContactKind.ENVELOPING)
    c_tip2 = graspopt.Contact(1, 1, tip2, np.array([-1.0, 0.0]), mu)
    contacts = [[c_tip1, c_env], [c_tip2]]
    inst, states = build_instance(ENV_BASE, [q1, q2], contacts)
    return inst, states, (q1, q2), contacts


def rotation_about(point, alpha, origin=(0.0, 0.0)):
    """r̈ of a rotation with angular acceleration α about `point`: (α ẑ × (o − p), α)."""
    r = np.asarray(origin) - np.asarray(point)
    return np.array([-alpha * r[1], alpha * r[0], alpha])


def test_enveloping_jacobian_row():
    inst, states, qs, _ = enveloping_grasp()
    r = CORNER - PIVOT
    # J row of the link-1 contact: [ẑ × (v − joint 1), 0]
    assert np.allclose(np.asarray(states[0].jacobian)[2:4], [[-r[1], 0.0], [r[0], 0.0]], atol=1e-12)
    assert np.allclose(np.asarray(states[0].jacobian)[0:2], planar_tip_jacobian(qs[0]), atol=1e-12)
    assert np.asarray(inst.J).shape == (6, 4)


@pytest.mark.parametrize("alpha", [0.5, -0.5, 2.0])
def test_enveloping_follows_rotation_about_its_joint(alpha):
    """Rotation about finger 1's first joint: every object point p accelerates
    by α ẑ × (p − j1); finger 1 rotating rigidly, q̈_1 = (α, 0), gives exactly
    that at both of its contacts, and with 4 rows for 2 joints this q̈_1 is the
    only one."""
    inst, _, qs, contacts = enveloping_grasp()
    acc = rotation_about(PIVOT, alpha)
    w = np.array([0.0, paper.WEIGHT, 0.0])
    g = np.array([0.0, -G_ACC])
    r = graspopt.solve_vertex(inst, acc, w, g)
    assert r.status == S.OPTIMAL
    assert np.allclose(np.asarray(r.qdd)[:2], [alpha, 0.0], atol=1e-9)
    model = planar_model(joint_positions(ENV_BASE), qs, contacts, (0.0, 0.0))
    st, phi, _, _ = paper_form(model, acc, w, g)
    assert st == "optimal" and r.phi == pytest.approx(phi, rel=PHI_RTOL)
    check_solution(model, r, acc, w, g)


@pytest.mark.parametrize("acc", [(0.5, 0.0, 0.0), (0.0, 0.5, 0.0), (0.5, -0.5, 0.0), "about-centre", "about-corner"])
def test_enveloping_cannot_follow(acc):
    """Finger 1 has 4 contact rows for 2 joints.  Link 1's point at v can only
    accelerate by q̈_11 ẑ × (v − j1) = q̈_11 (−0.015, −0.02).
    * a translation a: v must accelerate by a, not a multiple of (−0.015, −0.02)
      for a = (0.5, 0), (0, 0.5), (0.5, −0.5);
    * a rotation α about the centre o = (0, 0): v must accelerate by α ẑ × v,
      parallel to ẑ × (v − j1) only if v ∥ v − j1, which it is not;
    * a rotation α about v itself: v is still, so q̈_11 = 0; finger 1's tip then
      moves only by q̈_12 ẑ × (tip − elbow), while it must do α ẑ × (tip − v):
      tip − elbow is not parallel to tip − v.
    All → no q̈ with J q̈ = Gᵀ r̈: KINEMATICALLY_INCOMPATIBLE, and HiGHS finds
    the paper form infeasible."""
    inst, _, qs, contacts = enveloping_grasp()
    if acc == "about-centre":
        acc = rotation_about((0.0, 0.0), 0.5)
    elif acc == "about-corner":
        acc = rotation_about(CORNER, 0.5)
    acc = np.asarray(acc, dtype=float)
    w = np.array([0.0, paper.WEIGHT, 0.0])
    g = np.array([0.0, -G_ACC])
    model = planar_model(joint_positions(ENV_BASE), qs, contacts, (0.0, 0.0))
    # the least-squares residual of finger 1's rows is far from zero
    G = grasp_matrix(model["points"], (0.0, 0.0), PLANAR)
    rhs = (G.T @ acc)[:4]
    J1 = model["J"][:4, :2]
    res = rhs - J1 @ np.linalg.lstsq(J1, rhs, rcond=None)[0]
    assert np.linalg.norm(res) > 1e-3
    assert paper_form(model, acc, w, g)[0] == "infeasible"
    r = graspopt.solve_vertex(inst, acc, w, g)
    assert r.status == S.KINEMATICALLY_INCOMPATIBLE and not r.feasible
    # the same grasp without its enveloping contact follows any acceleration
    inst2, _ = build_instance(ENV_BASE, list(qs), [[contacts[0][0]], contacts[1]])
    assert graspopt.solve_vertex(inst2, acc, w, g).status == S.OPTIMAL


def test_enveloping_friction_decides():
    """With μ = 0 the enveloping grasp (three normals: +x, −x and the link-1
    normal) can still hold some wrenches; compare feasibility with HiGHS over
    the REFS vertices at the rotation vertex."""
    inst, _, qs, contacts = enveloping_grasp(mu=0.0)
    model = planar_model(joint_positions(ENV_BASE), qs, contacts, (0.0, 0.0))
    acc = rotation_about(PIVOT, 0.5)
    seen = set()
    for v in paper.refs_vertices():
        w, g = np.asarray(v.wrench), np.asarray(v.gravity)
        st, phi, _, _ = paper_form(model, acc, w, g)
        r = graspopt.solve_vertex(inst, acc, w, g)
        assert_same_phi(r, st, phi, f"w={w}")
        if st != "optimal":
            assert r.status == S.NO_EQUILIBRIUM
        seen.add(st)
    assert seen == {"optimal", "infeasible"}


# ============================= the paper's Case I / II against the paper's form
def _scenario_instances(scenario, n_random, seed, extra=()):
    """(instance, model, pose index, enveloping) of feasible candidates."""
    rng = np.random.default_rng(seed)
    fingers = paper_fingers()
    out = []
    ks = list(extra)
    tried = 0
    while len([k for k in ks if k not in extra]) < n_random and tried < 100000:
        k = int(rng.integers(0, scenario.candidate_count))
        tried += 1
        e = graspopt.evaluate(scenario, scenario.candidate_at(k))
        if e.feasible:
            ks.append(k)
    for k in ks:
        e = graspopt.evaluate(scenario, scenario.candidate_at(k))
        assert e.feasible
        base = np.asarray(e.candidate.base)[:2]
        pose_ix = int(rng.integers(0, len(scenario.poses)))
        fp = [f.poses[pose_ix] for f in e.fingers]
        pose = np.asarray(scenario.poses[pose_ix])
        inst = graspopt.assemble_grasp(PLANAR, [p.state for p in fp], scenario.object, pose)
        model = planar_model(joint_positions(base), [np.asarray(p.q) for p in fp],
                             [list(p.contacts) for p in fp], pose[:2, 3])
        out.append(dict(k=k, e=e, inst=inst, model=model, pose=pose_ix, base=base, fp=fp,
                        env=bool(e.enveloping), fingers=fingers))
    return out



ENV_BASE_INDEX = 12 * 21 + 18  # b = (0.01, −0.065)


@pytest.fixture(scope="module")
def case1_instances(case1):
    # enveloping candidates at b = (0.01, −0.065): scan that base's 1560 pairs
    env = []
    for k in range(ENV_BASE_INDEX * 1560, (ENV_BASE_INDEX + 1) * 1560):
        e = graspopt.evaluate(case1, case1.candidate_at(k))
        if e.feasible and e.enveloping:
            env.append(k)
    assert len(env) >= 4
    rng = np.random.default_rng(7)
    extra = [int(k) for k in rng.choice(env, 4, replace=False)]
    return _scenario_instances(case1, 8, 11, extra)


@pytest.fixture(scope="module")
def case2_instances(case2):
    return _scenario_instances(case2, 5, 23)


def test_closed_form_mechanics_match_instance(case1_instances, case2_instances):
    """J, M_r, g_r recomputed by hand equal the library's (so the HiGHS
    comparison below is on independently built matrices)."""
    for d in case1_instances + case2_instances:
        inst, m = d["inst"], d["model"]
        assert np.allclose(inst.J, m["J"], rtol=0, atol=1e-12)
        assert np.allclose(inst.inertia, m["M"], rtol=1e-10, atol=1e-14)
        assert np.allclose(inst.gravity_basis, m["B"], rtol=1e-10, atol=1e-14)
        assert np.allclose(inst.object_inertia, m["MB"], rtol=1e-12, atol=0)
        assert np.allclose(inst.G, grasp_matrix(m["points"], m["origin"], PLANAR), atol=1e-14)
    assert any(d["env"] for d in case1_instances)


def _compare_all_vertices(d, accs, wrenches, counts, checked_solutions, stats):
    inst, model = d["inst"], d["model"]
    for acc in accs:
        acc = np.asarray(acc, dtype=float)
        for v in wrenches:
            w, g = np.asarray(v.wrench), np.asarray(v.gravity)
            st, phi, _, _ = paper_form(model, acc, w, g)
            r = graspopt.solve_vertex(inst, acc, w, g)
            assert_same_phi(r, st, phi, f"candidate {d['k']} pose {d['pose']} acc {acc} w {w}")
            counts[(st, d["env"])] = counts.get((st, d["env"]), 0) + 1
            if st == "optimal":
                stats.append(abs(r.phi - phi) / max(phi, 1e-12))
                if checked_solutions[0] < 200:
                    check_solution(model, r, acc, w, g)
                    checked_solutions[0] += 1
            else:
                stats.append(0.0)
                d.setdefault("infeasible", []).append(r.status)


def test_case1_candidates_against_paper_form(case1, case1_instances):
    """Every vertex (2 RAS × 33 REFS) at a random pose of each candidate."""
    counts, checked, stats = {}, [0], []
    for d in case1_instances:
        p = d["pose"]
        _compare_all_vertices(d, case1.sets.accelerations[p], case1.sets.wrenches[p], counts, checked, stats)
        # Subproblem 1's values of the same (pose, vertex) pairs: eq. (13)'s inner min
        vals = np.asarray(d["e"].values).reshape(len(case1.poses), 2, 33)[p]
        m = d["model"]
        for j, acc in enumerate(case1.sets.accelerations[p]):
            for i, v in enumerate(case1.sets.wrenches[p][:: 8]):
                st, phi, _, _ = paper_form(m, np.asarray(acc), np.asarray(v.wrench), np.asarray(v.gravity))
                assert vals[j, 8 * i] == pytest.approx(phi, rel=PHI_RTOL)
    n = sum(counts.values())
    assert n >= 12 * 66
    assert counts.get(("optimal", True), 0) >= 4 * 66  # enveloping ones, all feasible in Case I
    assert max(stats) < PHI_RTOL


def test_case2_vertices_on_enveloping_case1_grasps(case1, case2, case1_instances, case2_instances):
    """Case II's translational RAS on Case I's enveloping grasps: eq. (8) is
    overdetermined and a translation is kinematically incompatible → infeasible
    in both forms; on Case II's own candidates everything is feasible."""
    counts, checked, stats = {}, [0], []
    env = [d for d in case1_instances if d["env"]]
    for d in env:
        _compare_all_vertices(d, case2.sets.accelerations[0], case1.sets.wrenches[d["pose"]][::4], counts, checked, stats)
        assert set(d["infeasible"]) == {S.KINEMATICALLY_INCOMPATIBLE}
    assert counts.get(("infeasible", True), 0) == len(env) * 4 * 9
    for d in case2_instances:
        p = d["pose"]
        _compare_all_vertices(d, case2.sets.accelerations[p], case2.sets.wrenches[p][::2], counts, checked, stats)
    assert counts.get(("optimal", False), 0) == len(case2_instances) * 4 * 17


def _rebuilt_with_friction(d, mu):
    fingers = d["fingers"]
    states, contacts = [], []
    for f, p in zip(fingers, d["fp"]):
        cs = [graspopt.Contact(c.finger, c.link, np.asarray(c.point), np.asarray(c.normal), mu, c.kind)
              for c in p.contacts]
        contacts.append(cs)
        states.append(graspopt.finger_state(PLANAR, f, np.asarray(p.q), cs, base=base_pose(d["base"])))
    inst = graspopt.assemble_grasp(PLANAR, states, paper.rectangle(), d["pose_matrix"])
    return inst, contacts


@pytest.mark.parametrize("mu", [0.0, 0.02, 0.1])
def test_low_friction_grasps_against_paper_form(case1, case1_instances, mu):
    """The same grasps with μ lowered at every contact: some REFS vertices lose
    their equilibrium (NO_EQUILIBRIUM), the rest keep an optimum; both forms
    agree on which and on φ."""
    counts = {}
    for d in case1_instances[::2]:
        d["pose_matrix"] = np.asarray(case1.poses[d["pose"]])
        inst, contacts = _rebuilt_with_friction(d, mu)
        model = dict(d["model"])
        model["mus"] = [mu] * len(model["mus"])
        for acc in case1.sets.accelerations[d["pose"]]:
            acc = np.asarray(acc)
            for v in case1.sets.wrenches[d["pose"]][::2]:
                w, g = np.asarray(v.wrench), np.asarray(v.gravity)
                st, phi, _, _ = paper_form(model, acc, w, g)
                r = graspopt.solve_vertex(inst, acc, w, g)
                assert_same_phi(r, st, phi, f"μ={mu} candidate {d['k']} acc {acc} w {w}")
                if st != "optimal":
                    assert r.status == S.NO_EQUILIBRIUM
                elif mu > 0:
                    check_solution(model, r, acc, w, g)
                counts[st] = counts.get(st, 0) + 1
    assert sum(counts.values()) >= 150
    if mu == 0.0:
        assert counts.get("infeasible", 0) > 0


# ============================================================ spatial grasps
def spatial_finger(angle, radius=0.1, name="", redundant=False):
    """Three links (axes z, y, y), rods of 0.05 along x; mounted on a circle of
    `radius` about the z axis, pointing at the centre. `redundant`: a fourth
    link about x (then J_i, 3 × 4, leaves q̈_i free in the vertex LP)."""
    links = []
    for axis in ([0, 0, 1.0], [0, 1.0, 0], [0, 1.0, 0]) + (([1.0, 0, 0],) if redundant else ()):
        length = 0.02 if axis[2] == 1.0 else 0.05
        m = 0.025
        inertia = np.diag([1e-7, m * length**2 / 12, m * length**2 / 12])
        links.append(graspopt.Link(np.array([length, 0, 0]), m, np.array([length / 2, 0, 0]), inertia,
                                   -math.pi, math.pi, np.array(axis)))
    c, s = math.cos(angle + math.pi), math.sin(angle + math.pi)
    mount = np.eye(4)
    mount[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    mount[:2, 3] = radius * math.cos(angle), radius * math.sin(angle)
    return graspopt.Finger(links, mount, name)


def spatial_grasp(rng, n_fingers, mu=0.5, redundant=()):
    """Fingertips from joint angles near a pose that reaches the centre; the
    object origin at their centroid, each normal towards it (tilted a little).
    Fingers whose index is in `redundant` have a fourth joint."""
    fingers = [spatial_finger(2 * math.pi * i / n_fingers + rng.uniform(-0.2, 0.2), redundant=i in redundant)
               for i in range(n_fingers)]
    qs, tips = [], []
    for f in fingers:
        q = np.array([rng.uniform(-0.2, 0.2), -0.6 + rng.uniform(-0.2, 0.2), 1.2 + rng.uniform(-0.2, 0.2)]
                     + [rng.uniform(-0.3, 0.3)] * (f.joints - 3))
        qs.append(q)
        tips.append(np.asarray(f.link_points(q))[-1])
    origin = np.mean(tips, axis=0) + rng.uniform(-0.005, 0.005, 3)
    states = []
    for i, (f, q, p) in enumerate(zip(fingers, qs, tips)):
        n = origin - p
        n = n / np.linalg.norm(n) + rng.uniform(-0.2, 0.2, 3)
        c = graspopt.Contact(i, 2, p, n, mu)
        states.append(graspopt.finger_state(SPATIAL, f, q, [c]))
    box = graspopt.rectangle_object(0.05, 0.08, 0.3, mu)
    pose = np.eye(4)
    pose[:3, 3] = origin
    return graspopt.assemble_grasp(SPATIAL, states, box, pose)


def test_spatial_against_paper_form():
    """2- and 3-finger spatial grasps, pyramids of 4 and 8 sides, inscribed and
    circumscribed, written as facets here: same φ and feasibility; and since
    inscribed ⊂ cone ⊂ circumscribed, inscribed φ ≥ circumscribed φ."""
    rng = np.random.default_rng(2003)
    A = graspopt.ConeApproximation
    models = [(A.INSCRIBED, 4), (A.INSCRIBED, 8), (A.CIRCUMSCRIBED, 4), (A.CIRCUMSCRIBED, 8)]
    counts = {}
    for trial in range(10):
        inst = spatial_grasp(rng, 2 if trial % 3 == 0 else 3)
        model = instance_model(inst)
        assert np.asarray(inst.object_inertia).shape == (6, 6)
        for _ in range(6):
            acc = np.concatenate([rng.uniform(-0.5, 0.5, 3), rng.uniform(-2, 2, 3)])
            w = np.concatenate([rng.uniform(-3, 3, 3), rng.uniform(-0.01, 0.01, 3)])
            if len(model["points"]) == 2 and rng.uniform() < 0.7:
                # two point contacts make no moment about the line through
                # them: remove that component of M_B r̈ + w (else NO_EQUILIBRIUM)
                p1, p2 = model["points"]
                u = (p2 - p1) / np.linalg.norm(p2 - p1)
                total = model["MB"] @ acc + w
                about_line = u @ (total[3:] - np.cross(p1 - model["origin"], total[:3]))
                w[3:] -= about_line * u
            g = -w[:3] / 0.3
            phis = {}
            for approx, sides in models:
                cones = graspopt.ConeModel(sides, approx)
                st, phi, _, _ = paper_form(model, acc, w, g, sides, approx)
                r = graspopt.solve_vertex(inst, acc, w, g, cones)
                assert_same_phi(r, st, phi, f"trial {trial} {approx} {sides}")
                if st == "optimal":
                    check_solution(model, r, acc, w, g, sides, approx)
                phis[(approx, sides)] = r.phi if r.status == S.OPTIMAL else INF
                counts[st] = counts.get(st, 0) + 1
            for si in (4, 8):
                for sc in (4, 8):
                    assert phis[(A.INSCRIBED, si)] >= phis[(A.CIRCUMSCRIBED, sc)] * (1 - 1e-9)
            assert phis[(A.INSCRIBED, 4)] >= phis[(A.INSCRIBED, 8)] * (1 - 1e-9)
    assert counts.get("optimal", 0) >= 100 and counts.get("infeasible", 0) > 0


def test_a_shared_actuator_against_paper_form():
    """Two fingers' joints on one actuator (a <mimic> across fingers, SharedActuator): φ bounds
    |τ_l + m τ_f| in place of |τ_l| and |τ_f|, and q̈_f = m q̈_l, written here in the paper's (τ, f) form
    and solved by HiGHS: same φ and feasibility on random spatial grasps and vertices (the coupled fingers'
    q̈ fixed by r̈_d, or free in the LP: redundant fingers); ours within φ with the tie kept."""
    rng = np.random.default_rng(25)
    counts = {}
    for trial in range(10):
        # the two coupled fingers' q̈ fixed by r̈_d (trials 0-3), one or both free in the LP (redundant fingers)
        inst = spatial_grasp(rng, 3, redundant=[(), (0,), (1,), (0, 1)][trial % 4] if trial >= 4 else ())
        model = instance_model(inst)
        joints = list(inst.joints)
        lead, follow = rng.integers(0, joints[0]), joints[0] + rng.integers(0, joints[1])
        m = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 1.5))
        inst.shared = [(int(lead), int(follow), m)]
        assert inst.shared == [(int(lead), int(follow), m)]
        for _ in range(5):
            # (each finger's q̈ is fixed by r̈_d here, so an r̈_d ≠ 0 mostly breaks the tie: infeasible)
            acc = np.concatenate([rng.uniform(-0.5, 0.5, 3), rng.uniform(-2, 2, 3)]) * (rng.uniform() < 0.25)
            w = np.concatenate([rng.uniform(-3, 3, 3), rng.uniform(-0.01, 0.01, 3)])
            g = -w[:3] / 0.3
            inscribed = graspopt.ConeApproximation.INSCRIBED
            st, phi, tau, _ = paper_form(model, acc, w, g, 8, inscribed, shared=[(int(lead), int(follow), m)])
            r = graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(8, inscribed))
            assert_same_phi(r, st, phi, f"trial {trial}")
            counts[st] = counts.get(st, 0) + 1
            if st != "optimal":
                continue
            t = np.asarray(r.tau)
            assert abs(t[lead] + m * t[follow]) <= r.phi * (1 + 1e-7) + 1e-9
            others = [k for k in range(len(t)) if k not in (lead, follow)]
            assert np.all(np.abs(t[others]) <= r.phi * (1 + 1e-7) + 1e-9)
            qdd = np.asarray(r.qdd)
            assert qdd[follow] == pytest.approx(m * qdd[lead], abs=1e-7 * (1 + abs(qdd[lead])))
    assert counts.get("optimal", 0) >= 15 and counts.get("infeasible", 0) > 0


def test_spatial_pyramid_generators_are_the_facet_pyramid():
    """The facet form used above describes the library's generator pyramid:
    every generator lies on two facets and inside the rest."""
    A = graspopt.ConeApproximation
    rng = np.random.default_rng(5)
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        mu = rng.uniform(0.1, 1.5)
        for approx in (A.INSCRIBED, A.CIRCUMSCRIBED):
            for sides in (3, 4, 8):
                E = np.asarray(graspopt.friction_cone_generators(SPATIAL, n, mu, sides, approx))
                C = cone_rows(SPATIAL, n, mu, sides, approx)[1:]
                vals = C @ E / np.linalg.norm(E, axis=0)
                assert vals.max() <= 1e-12
                assert ((np.abs(vals) < 1e-12).sum(axis=0) == 2).all()


# ================================================================ warm start
def test_warm_start_equals_cold(case1, case1_instances):
    warm_its, cold_its = [], []
    for d in case1_instances:
        p = d["pose"]
        lp = graspopt.VertexLp()
        lp.prepare(d["inst"])
        n = 0
        for acc in case1.sets.accelerations[p]:
            for v in case1.sets.wrenches[p]:
                w, g = np.asarray(v.wrench), np.asarray(v.gravity)
                rw = lp.solve(acc, w, g)
                rc = graspopt.solve_vertex(d["inst"], acc, w, g)
                assert rw.status == rc.status
                if rc.status == S.OPTIMAL:
                    assert rw.phi == pytest.approx(rc.phi, rel=1e-9, abs=1e-12)
                    assert np.abs(np.asarray(rw.tau)).max() == pytest.approx(rw.phi, rel=1e-9)
                warm_its.append(rw.iterations)
                cold_its.append(rc.iterations)
                n += 1
        assert n == 66
    assert np.mean(warm_its) < np.mean(cold_its)


def test_warm_start_across_feasibility_changes(case1, case1_instances, case2):
    """Warm solves interleaving infeasible (incompatible) and feasible vertices
    give the cold answers."""
    d = next(d for d in case1_instances if d["env"])
    p = d["pose"]
    lp = graspopt.VertexLp()
    lp.prepare(d["inst"])
    rng = np.random.default_rng(3)
    accs = list(case1.sets.accelerations[p]) + list(case2.sets.accelerations[0])
    for _ in range(80):
        acc = np.asarray(accs[rng.integers(len(accs))])
        v = case1.sets.wrenches[p][rng.integers(33)]
        rw = lp.solve(acc, np.asarray(v.wrench), np.asarray(v.gravity))
        rc = graspopt.solve_vertex(d["inst"], acc, np.asarray(v.wrench), np.asarray(v.gravity))
        assert rw.status == rc.status
        if rc.status == S.OPTIMAL:
            assert rw.phi == pytest.approx(rc.phi, rel=1e-9, abs=1e-12)


# ================================================================== cut-off
def test_cutoff(case1, case1_instances):
    n_cut = 0
    for d in case1_instances[:5]:
        p = d["pose"]
        lp = graspopt.VertexLp()
        lp.prepare(d["inst"])
        for acc in case1.sets.accelerations[p]:
            for v in case1.sets.wrenches[p][::4]:
                w, g = np.asarray(v.wrench), np.asarray(v.gravity)
                true = graspopt.solve_vertex(d["inst"], acc, w, g)
                assert true.status == S.OPTIMAL
                for frac in (0.5, 0.9, 0.999):
                    for r in (graspopt.solve_vertex(d["inst"], acc, w, g, cutoff=frac * true.phi),
                              lp.solve(acc, w, g, cutoff=frac * true.phi)):
                        assert r.status == S.CUTOFF and r.feasible
                        assert frac * true.phi < r.phi <= true.phi * (1 + 1e-9)
                        n_cut += 1
                for frac in (1.001, 2.0):
                    for r in (graspopt.solve_vertex(d["inst"], acc, w, g, cutoff=frac * true.phi),
                              lp.solve(acc, w, g, cutoff=frac * true.phi)):
                        assert r.status == S.OPTIMAL
                        assert r.phi == pytest.approx(true.phi, rel=1e-9)
    assert n_cut >= 5 * 2 * 9 * 3 * 2


def test_cutoff_on_infeasible_vertex(case1_instances, case2):
    """An infeasible vertex has φ = +∞: with a cut-off, either the
    infeasibility or the cut-off may be reported, never an optimum."""
    d = next(d for d in case1_instances if d["env"])
    acc = np.asarray(case2.sets.accelerations[0][0])
    r = graspopt.solve_vertex(d["inst"], acc, np.array([0.0, 4.0, 0.0]), np.array([0.0, -G_ACC]), cutoff=0.1)
    assert r.status in (S.CUTOFF, S.KINEMATICALLY_INCOMPATIBLE)


# ============================================================== bad input
def test_bad_input():
    inst, _, _ = symmetric_grasp((0.0, -0.08), 0.0025)
    w = np.array([0.0, 4.0, 0.0])
    with pytest.raises(ValueError, match="acceleration"):
        graspopt.solve_vertex(inst, np.zeros(2), w, np.zeros(2))
    with pytest.raises(ValueError, match="wrench"):
        graspopt.solve_vertex(inst, np.zeros(3), np.zeros(6), np.zeros(2))
    with pytest.raises(ValueError, match="acceleration"):
        graspopt.solve_vertex(inst, np.array([0.0, math.nan, 0.0]), w, np.zeros(2))
    with pytest.raises(ValueError, match="wrench"):
        graspopt.solve_vertex(inst, np.zeros(3), np.array([0.0, math.inf, 0.0]), np.zeros(2))
    with pytest.raises(ValueError, match="gravity"):
        graspopt.solve_vertex(inst, np.zeros(3), w, np.array([0.0, math.nan]))
    with pytest.raises(ValueError, match="gravity"):
        graspopt.solve_vertex(inst, np.zeros(3), w, np.zeros(4))
    lp = graspopt.VertexLp()
    with pytest.raises(ValueError, match="prepare"):
        lp.solve(np.zeros(3), w, np.zeros(2))


# ============================================= redundant fingers (q̈ kept in the LP)
def test_redundant_fingers_against_paper_form():
    """Three-link planar fingers with one fingertip contact each: J_i is 2 × 3,
    so q̈_i is not fixed by the acceleration and stays an LP variable (a
    two-link finger beside it has its q̈ fixed). φ and feasibility against the
    paper's form in HiGHS, on many vertices."""
    rng = np.random.default_rng(11)
    pi = math.pi
    checked = optimal = 0
    for trial in range(6):
        links3 = [graspopt.rod_link(0.04, 0.02, -pi, pi) for _ in range(3)]
        left = graspopt.Finger(links3, graspopt.planar_pose(-0.06, -0.08, 0.0), "three links")
        right_links = links3 if trial % 2 == 0 else [graspopt.rod_link(0.05, 0.025, -pi, pi) for _ in range(2)]
        right = graspopt.Finger(right_links, graspopt.planar_pose(0.06, -0.08, 0.0), "right")
        q_left = np.array([1.2, -0.3, -0.4]) + rng.normal(scale=0.05, size=3)
        q_right = (np.array([1.9, 0.3, 0.4])[: right.joints] + rng.normal(scale=0.05, size=right.joints))
        tip_l = left.link_points(q_left)[-1][:2]
        tip_r = right.link_points(q_right)[-1][:2]
        origin = 0.5 * (tip_l + tip_r)
        axis = (tip_r - tip_l) / np.linalg.norm(tip_r - tip_l)
        contacts = [graspopt.Contact(0, left.joints - 1, tip_l, axis, 0.6),
                    graspopt.Contact(1, right.joints - 1, tip_r, -axis, 0.6)]
        states = [graspopt.finger_state(PLANAR, left, q_left, [contacts[0]]),
                  graspopt.finger_state(PLANAR, right, q_right, [contacts[1]])]
        obj = paper.rectangle()
        inst = graspopt.assemble_grasp(PLANAR, states, obj, graspopt.planar_pose(origin[0], origin[1], 0.0))
        assert np.asarray(inst.J).shape == (4, left.joints + right.joints)
        model = instance_model(inst)
        for _ in range(12):
            acc = rng.normal(scale=0.5, size=3)
            w = np.array([*rng.normal(scale=2.0, size=2), rng.normal(scale=0.02)])
            gravity = -w[:2] / paper.MASS
            ours = graspopt.solve_vertex(inst, acc, w, gravity)
            status, phi, _, _ = paper_form(model, acc, w, gravity)
            assert_same_phi(ours, status, phi, f"trial {trial}")
            if ours.status == S.OPTIMAL:
                check_solution(model, ours, acc, w, gravity)
                optimal += 1
            checked += 1
    assert checked == 72 and optimal >= 20, optimal


def test_spatial_lp_refuses_a_pyramid_of_fewer_than_three_sides():
    """The vertex LP builds its friction pyramids before anything else: a
    side count below 3 is refused, naming it, and nothing is solved."""
    inst = spatial_grasp(np.random.default_rng(7), 2)
    acc, w, g = np.zeros(6), np.array([0.0, 0.0, 2.9, 0.0, 0.0, 0.0]), np.array([0.0, 0.0, -9.8])
    for sides in (2, 0, -3):
        with pytest.raises(ValueError, match="sides"):
            graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(sides, graspopt.ConeApproximation.INSCRIBED))
        with pytest.raises(ValueError, match="sides"):
            graspopt.VertexLp().prepare(inst, graspopt.ConeModel(sides, graspopt.ConeApproximation.INSCRIBED))
    assert graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(3, graspopt.ConeApproximation.INSCRIBED)).status in (
        S.OPTIMAL, S.NO_EQUILIBRIUM, S.KINEMATICALLY_INCOMPATIBLE)


# ================================================ per-joint torque limits in the objective
def test_torque_limits_against_paper_form(case1, case1_instances):
    """φ = max_k |τ_k| / τ_max,k: the vertex LP with per-joint limits equals HiGHS on the paper's
    form with −τ_max,k φ ≤ τ_k ≤ τ_max,k φ, and its τ meet them with φ attained."""
    rng = np.random.default_rng(5)
    compared = 0
    for item in case1_instances:
        inst, model = item["inst"], item["model"]
        limits = rng.uniform(0.2, 3.0, size=inst.inertia.shape[0])
        inst.torque_limits = limits
        lp = graspopt.VertexLp()
        lp.prepare(inst)
        p = item["pose"]
        for acc in case1.sets.accelerations[p]:
            for wv in case1.sets.wrenches[p]:
                r = lp.solve(acc, wv.wrench, wv.gravity)
                status, phi, _, _ = paper_form(model, np.asarray(acc), np.asarray(wv.wrench),
                                               np.asarray(wv.gravity), limits=limits)
                assert_same_phi(r, status, phi, f"candidate {item['k']}")
                if status == "optimal":
                    tau = np.asarray(r.tau)
                    assert np.max(np.abs(tau) / limits) == pytest.approx(r.phi, rel=1e-9, abs=1e-12)
                    compared += 1
        inst.torque_limits = np.zeros(0)  # the fixture's instances are shared: back to the paper's objective
    assert compared >= 50


def test_equal_torque_limits_divide_the_papers_value(case1, case1_instances):
    """All limits equal to c: φ is the paper's φ / c (docs/decisions.md), at every vertex."""
    item = case1_instances[0]
    inst = item["inst"]
    plain = graspopt.VertexLp()
    plain.prepare(inst)
    c = 2.5
    inst.torque_limits = np.full(inst.inertia.shape[0], c)
    scaled = graspopt.VertexLp()
    scaled.prepare(inst)
    inst.torque_limits = np.zeros(0)
    p, optimal = item["pose"], 0
    for acc in case1.sets.accelerations[p]:
        for wv in case1.sets.wrenches[p]:
            a, b = plain.solve(acc, wv.wrench, wv.gravity), scaled.solve(acc, wv.wrench, wv.gravity)
            assert a.status == b.status
            if a.status == S.OPTIMAL:
                assert b.phi == pytest.approx(a.phi / c, rel=1e-12)
                optimal += 1
    assert optimal > 0


@pytest.mark.parametrize("bad", [[1.0, 1.0, 1.0], [1.0, 0.0, 1.0, 1.0], [1.0, float("nan"), 1.0, 1.0],
                                 [1.0, float("inf"), 1.0, 1.0]])
def test_torque_limits_refused(case1_instances, bad):
    inst = case1_instances[0]["inst"]
    inst.torque_limits = np.array(bad)
    try:
        with pytest.raises(ValueError, match="torque_limits"):
            graspopt.VertexLp().prepare(inst)
    finally:
        inst.torque_limits = np.zeros(0)
