"""Friction in 3-D, checked at the vertex-LP level.

* The spatial vertex LP with m-sided pyramids (inscribed, circumscribed)
  against the paper's (τ, f, φ) form solved by HiGHS (test_subproblem2's
  independent model), each status told apart: KINEMATICALLY_INCOMPATIBLE is
  eq. (8) alone infeasible (a second HiGHS LP), NO_EQUILIBRIUM the rest.
* The bracket: an inscribed pyramid lies inside the cone, a circumscribed one
  contains it, so φ_in ≥ φ_exact ≥ φ_out for any two m; inscribed pyramids of
  m = 4, 8, 16, 64, 256 are nested (edges at 2πk/m), so φ_in falls with m;
  the circumscribed ones (faces tangent at 2πk/m) are nested the other way,
  so φ_out rises with m.
* The planar problem embedded in 3-D: the paper's fingers (z joint axes), the
  paper's rectangle given depth as a box, contacts at z = 0, in-plane
  vertices: the spatial LP with the aligned 4-sided inscribed pyramid
  (n ± μ t, n ± μ z) has exactly the planar LP's φ, and the 8-sided bracket
  holds the planar value.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from highs_reference import solve_lp
from test_subproblem2 import (ENV_BASE_INDEX, assert_same_phi, check_solution, grasp_matrix, instance_model,
                              paper_form, spatial_finger)

import graspopt
from graspopt import paper

S = graspopt.VertexStatus
A = graspopt.ConeApproximation
PLANAR = graspopt.Space.PLANAR
SPATIAL = graspopt.Space.SPATIAL
INF = math.inf


# ------------------------------------------------------------------ helpers
def box_object(width, height, depth, mass, mu):
    """The paper's rectangle given `depth` (z) as a uniform box: its 3-D inertia."""
    props = graspopt.box_mass_properties(np.array([width, height, depth]) / 2, 1.0).with_mass(mass)
    w, h = width / 2, height / 2
    return graspopt.Object(np.array([[-w, -h], [w, -h], [w, h], [-w, h]]), mass, np.asarray(props.inertia), mu)


def kinematically_compatible(model, acc):
    """Eq. (8) alone, over free (τ, f): J M⁻¹ τ − J M⁻¹ Jᵀ f = Gᵀ r̈ + J M⁻¹ g_r (HiGHS)."""
    J, M = model["J"], model["M"]
    nj, nf = M.shape[0], J.shape[0]
    G = grasp_matrix(model["points"], model["origin"], model["space"])
    Minv = np.linalg.inv(M)
    A_eq = np.hstack([J @ Minv, -J @ Minv @ J.T])
    b_eq = G.T @ acc  # g_r shifts τ only: it cannot make eq. (8) feasible or not
    st, _, _ = solve_lp(np.zeros(nj + nf), A_eq, b_eq, np.zeros((0, nj + nf)), np.zeros(0),
                        np.full(nj + nf, -INF), np.full(nj + nf, INF))
    return st == "optimal"


def random_spatial_grasp(rng, n_fingers, mu, low_contact):
    """Fingertip grasps of 3-joint spatial fingers (axes z, y, y) on a box; with
    `low_contact` finger 0 touches at the end of its second link (two joints
    carry a 3-D point: most accelerations are kinematically incompatible)."""
    fingers = [spatial_finger(2 * math.pi * i / n_fingers + rng.uniform(-0.2, 0.2)) for i in range(n_fingers)]
    qs, points, links = [], [], []
    for i, f in enumerate(fingers):
        q = np.array([rng.uniform(-0.2, 0.2), -0.6 + rng.uniform(-0.2, 0.2), 1.2 + rng.uniform(-0.2, 0.2)])
        pts = np.asarray(f.link_points(q))
        link = 1 if (low_contact and i == 0) else 2
        qs.append(q)
        points.append(pts[link + 1])
        links.append(link)
    origin = np.mean(points, axis=0) + rng.uniform(-0.005, 0.005, 3)
    states = []
    for i, (f, q, p, link) in enumerate(zip(fingers, qs, points, links)):
        n = origin - p
        n = n / np.linalg.norm(n) + rng.uniform(-0.2, 0.2, 3)
        states.append(graspopt.finger_state(SPATIAL, f, q, [graspopt.Contact(i, link, p, n, mu)]))
    pose = np.eye(4)
    pose[:3, 3] = origin
    return graspopt.assemble_grasp(SPATIAL, states, box_object(0.05, 0.08, 0.04, 0.3, mu), pose)


def random_vertex(rng, model, zero_acc):
    acc = np.zeros(6) if zero_acc else np.concatenate([rng.uniform(-0.5, 0.5, 3), rng.uniform(-2, 2, 3)])
    w = np.concatenate([rng.uniform(-3, 3, 3), rng.uniform(-0.01, 0.01, 3)])
    if len(model["points"]) == 2 and rng.uniform() < 0.7:
        # two point contacts make no moment about their line: remove that part of M_B r̈ + w
        p1, p2 = model["points"]
        u = (p2 - p1) / np.linalg.norm(p2 - p1)
        total = model["MB"] @ acc + w
        w[3:] -= (u @ (total[3:] - np.cross(p1 - model["origin"], total[:3]))) * u
    return acc, w, -w[:3] / 0.3


def phi_of(r):
    return r.phi if r.status == S.OPTIMAL else INF


# ----------------------------------------------- (a) each status against HiGHS
def test_spatial_statuses_against_paper_form():
    rng = np.random.default_rng(20260)
    models = [(a, m) for a in (A.INSCRIBED, A.CIRCUMSCRIBED) for m in (4, 8, 16)]
    counts = {}
    for trial in range(12):
        n_fingers = 2 if trial % 3 == 0 else 3
        inst = random_spatial_grasp(rng, n_fingers, rng.uniform(0.2, 0.8), low_contact=trial % 2 == 1)
        model = instance_model(inst)
        for v in range(6):
            acc, w, g = random_vertex(rng, model, zero_acc=v % 3 == 0)
            compatible = kinematically_compatible(model, acc)
            for approx, sides in models:
                st, phi, _, _ = paper_form(model, acc, w, g, sides, approx)
                r = graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(sides, approx))
                what = f"trial {trial} vertex {v} {approx} {sides}"
                if st == "optimal":
                    assert_same_phi(r, st, phi, what)
                    check_solution(model, r, acc, w, g, sides, approx)
                elif not compatible:
                    assert r.status == S.KINEMATICALLY_INCOMPATIBLE, what
                else:
                    assert r.status == S.NO_EQUILIBRIUM, what
                counts[r.status] = counts.get(r.status, 0) + 1
    for status in (S.OPTIMAL, S.KINEMATICALLY_INCOMPATIBLE, S.NO_EQUILIBRIUM):
        assert counts.get(status, 0) >= 20, counts


# ------------------------------------------------------------- (b) the bracket
BRACKET_SIDES = (4, 8, 16, 64)
SANDWICH = 256


def test_bracket_narrows_with_more_sides(capsys):
    rng = np.random.default_rng(77)
    checked = 0
    gaps = {m: [] for m in BRACKET_SIDES + (SANDWICH,)}
    for trial in range(15):
        inst = random_spatial_grasp(rng, 3, rng.uniform(0.3, 0.8), low_contact=False)
        model = instance_model(inst)
        for _ in range(4):
            acc, w, g = random_vertex(rng, model, zero_acc=False)
            phi_in = {m: phi_of(graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(m, A.INSCRIBED)))
                      for m in BRACKET_SIDES + (SANDWICH,)}
            phi_out = {m: phi_of(graspopt.solve_vertex(inst, acc, w, g, graspopt.ConeModel(m, A.CIRCUMSCRIBED)))
                       for m in BRACKET_SIDES + (SANDWICH,)}
            if not math.isfinite(phi_in[4]):
                continue
            checked += 1
            ms = BRACKET_SIDES + (SANDWICH,)
            # nested pyramids: φ_in never rises with m, φ_out never falls
            for a, b in zip(ms, ms[1:]):
                assert phi_in[b] <= phi_in[a] * (1 + 1e-9) + 1e-12
                assert phi_out[b] >= phi_out[a] * (1 - 1e-9) - 1e-12
            # any inscribed above any circumscribed; the 256-sided pair sandwiches the exact cone
            for m in ms:
                for k in ms:
                    assert phi_in[m] >= phi_out[k] * (1 - 1e-9) - 1e-12
                gaps[m].append(phi_in[m] / phi_out[m] - 1)
            assert phi_in[SANDWICH] / phi_out[SANDWICH] - 1 < 1e-3
    assert checked >= 30
    # the bracket shrinks: its widest at m = 64 is narrower than its median at m = 4
    assert max(gaps[64]) < np.median(gaps[4])
    with capsys.disabled():
        print(f"\nbracket over {checked} vertices: median relative gap "
              + ", ".join(f"m={m}: {np.median(gaps[m]):.2e}" for m in gaps))


# --------------------------------------------- (c) the planar problem in 3-D
@pytest.mark.parametrize("normal", [(1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 2.0, 0.0), (-0.6, 0.8, 0.0),
                                    (0.3, -0.2, 0.0)])
def test_four_sided_spatial_pyramid_is_aligned_for_in_plane_normals(normal):
    """Its edges are n + μ t, n + μ z, n − μ t, n − μ z with t = z × n (by hand)."""
    n = np.asarray(normal) / np.linalg.norm(normal)
    t = np.array([-n[1], n[0], 0.0])
    z = np.array([0.0, 0.0, 1.0])
    mu = 0.5
    E = np.asarray(graspopt.friction_cone_generators(SPATIAL, np.asarray(normal), mu, 4, A.INSCRIBED))
    expected = np.column_stack([n + mu * t, n + mu * z, n - mu * t, n - mu * z])
    assert np.abs(E - expected).max() < 1e-15
    # the planar cone's two edges are the in-plane pair
    P = np.asarray(graspopt.friction_cone_generators(PLANAR, np.asarray(normal), mu))
    assert np.abs(P - expected[:2, [0, 2]]).max() < 1e-15


def enveloping_candidates(scenario, count):
    """The first `count` feasible enveloping candidates at test_subproblem2's enveloping base."""
    out = []
    for k in range(ENV_BASE_INDEX * 1560, (ENV_BASE_INDEX + 1) * 1560):
        e = graspopt.evaluate(scenario, scenario.candidate_at(k))
        if e.feasible and e.enveloping:
            out.append(k)
            if len(out) == count:
                break
    return out


def embedded_instances(scenario, count, seed, extra=(), mu=None):
    """(planar instance, spatial instance, pose index, enveloping) of feasible
    candidates (`extra` ones first, then `count` random ones): the same
    fingers, joint angles and contacts (friction `mu` if given), the planar
    rectangle and, in 3-D, the rectangle as a box of depth 0.03 m."""
    rng = np.random.default_rng(seed)
    obj = scenario.object
    mu = obj.friction if mu is None else mu
    box = box_object(paper.WIDTH, paper.HEIGHT, 0.03, obj.mass, mu)
    assert np.asarray(box.inertia)[2, 2] == pytest.approx(np.asarray(obj.inertia)[2, 2], rel=1e-14)
    ks, tried = list(extra), 0
    while len(ks) < len(extra) + count and tried < 20000:
        tried += 1
        k = int(rng.integers(0, scenario.candidate_count))
        if graspopt.evaluate(scenario, scenario.candidate_at(k)).feasible:
            ks.append(k)
    assert len(ks) == len(extra) + count
    out = []
    for k in ks:
        e = graspopt.evaluate(scenario, scenario.candidate_at(k))
        b = np.asarray(e.candidate.base)
        base = graspopt.planar_pose(float(b[0]), float(b[1]), 0.0)
        p = int(rng.integers(0, len(scenario.poses)))
        pose = np.asarray(scenario.poses[p])
        states = {PLANAR: [], SPATIAL: []}
        for f, fp in zip(scenario.hand.fingers, (f.poses[p] for f in e.fingers)):
            cs = [graspopt.Contact(c.finger, c.link, np.asarray(c.point), np.asarray(c.normal), mu, c.kind)
                  for c in fp.contacts]
            for space in states:
                states[space].append(graspopt.finger_state(space, f, np.asarray(fp.q), cs, base=base))
        planar = graspopt.assemble_grasp(PLANAR, states[PLANAR], obj, pose)
        spatial = graspopt.assemble_grasp(SPATIAL, states[SPATIAL], box, pose)
        out.append((planar, spatial, p, bool(e.enveloping)))
    return out


def lift_wrench(v):
    v = np.asarray(v, dtype=float)
    return np.array([v[0], v[1], 0.0, 0.0, 0.0, v[2]])


@pytest.mark.parametrize("case,mu", [("case1", None), ("case1", 0.05), ("case2", None)])
def test_planar_problem_embedded_in_3d(case, mu, request, capsys):
    """Same status and φ (to 1e-9) as the planar LP at every vertex tried:
    fingertip and enveloping grasps, the paper's μ and a low one (some
    vertices then lose equilibrium), the paper's RAS plus a translation
    (which enveloping grasps cannot follow)."""
    scenario = request.getfixturevalue(case)
    statuses, checked, any_enveloping, worst = {}, 0, False, 0.0
    extra = enveloping_candidates(scenario, 2) if case == "case1" else ()
    for planar, spatial, p, env in embedded_instances(scenario, 5, 2003 if case == "case1" else 2004, extra, mu):
        any_enveloping = any_enveloping or env
        wrenches = scenario.sets.wrenches[p][::4]
        accs = list(scenario.sets.accelerations[p])
        if case == "case1":
            accs += [np.array([0.2, -0.1, 0.0])]  # a translation: incompatible for enveloping grasps
        for acc in accs:
            for v in wrenches:
                w, g = np.asarray(v.wrench), np.asarray(v.gravity)
                ref = graspopt.solve_vertex(planar, np.asarray(acc), w, g)
                a6, w6 = lift_wrench(acc), lift_wrench(w)
                aligned = graspopt.solve_vertex(spatial, a6, w6, g, graspopt.ConeModel(4, A.INSCRIBED))
                assert aligned.status == ref.status, (case, p, acc, w)
                statuses[ref.status] = statuses.get(ref.status, 0) + 1
                if ref.status != S.OPTIMAL:
                    continue
                checked += 1
                assert abs(aligned.phi - ref.phi) <= 1e-9 * max(1.0, ref.phi), (aligned.phi, ref.phi)
                worst = max(worst, abs(aligned.phi - ref.phi) / max(1.0, ref.phi))
                inner = graspopt.solve_vertex(spatial, a6, w6, g, graspopt.ConeModel(8, A.INSCRIBED))
                outer = graspopt.solve_vertex(spatial, a6, w6, g, graspopt.ConeModel(8, A.CIRCUMSCRIBED))
                assert outer.phi * (1 - 1e-9) - 1e-12 <= ref.phi <= phi_of(inner) * (1 + 1e-9) + 1e-12
    assert checked >= 40
    with capsys.disabled():
        print(f"\n{case} embedded: {checked} optimal vertices, worst |Δφ| {worst:.1e}, statuses "
              + ", ".join(f"{k}: {v}" for k, v in statuses.items()) + f", enveloping grasps: {any_enveloping}")
    if case == "case1":
        assert any_enveloping and statuses.get(S.KINEMATICALLY_INCOMPATIBLE, 0) > 0, statuses
    if mu is not None:
        assert statuses.get(S.NO_EQUILIBRIUM, 0) > 0, statuses
