"""The search of eq. (13): step 1, Subproblem 1 and the branch and bound of
Watanabe & Yoshikawa 2003, §4.1.

- The branch and bound gives what the exhaustive search gives (status, ρ,
  the optimal candidate's index) on many random small scenarios and on random
  subsamples of the paper's two cases, for several tie tolerances ε.
- The thread count changes nothing; two runs give the same answer.
- Subproblem 1 of a candidate is the largest of its vertex LPs, each solved
  here independently with HiGHS in the paper's own form (τ, f, φ; eq. (8)-(10)
  with M_r⁻¹), from G and J built here from the contact points.
- Case I's enveloping candidates and optima have the structure
  shared/design/paper-examples.md describes.
- The statistics add up; brute force through ``evaluate`` agrees with the
  search's own step 1 and exhaustive search.
"""

import math

import numpy as np
import pytest
from highs_reference import highs_model

import graspopt as go
from conftest import tier_budget
from graspopt import paper

import highspy  # noqa: E402

PI = math.pi
INF = math.inf
TIMING = ("seconds", "step1_seconds", "search_seconds", "refine_seconds")


def same_answer(a, b):
    assert a.status == b.status
    if a.status == "optimal":
        assert abs(a.rho - b.rho) <= 1e-12
        assert a.optimum_index == b.optimum_index
    else:
        assert a.rho is None and b.rho is None and a.optimum_index == b.optimum_index == -1


def same_step1(a, b):
    for k in ("candidates", "feasible", "enveloping", "rejected"):
        assert a.stats[k] == b.stats[k], k


def check_stats(r, scenario=None, subsample=0):
    st = r.stats
    assert st["candidates"] == st["feasible"] + sum(st["rejected"].values())
    assert set(st["rejected"]) <= {"base_object", "unreachable", "joint_limits", "link_object", "contact_change",
                                   "finger_palm", "obstacle", "finger_finger"}
    assert all(v > 0 for v in st["rejected"].values())
    assert 0 <= st["enveloping"] <= st["feasible"]
    assert st["eliminated"] >= 0 and st["lp_infeasible"] >= 0
    settled = st["eliminated"] + st["lp_infeasible"]
    if r.status == "optimal":
        assert settled <= st["feasible"] - 1
        assert r.optimum.feasible and r.optimum.rho == r.rho
    else:
        assert r.status == "infeasible"
        assert settled == st["feasible"]  # nothing survives
    # Times: the parts lie within the whole; the refinement is part of the search.
    assert 0 <= st["refine_seconds"] <= st["search_seconds"]
    assert st["step1_seconds"] + st["search_seconds"] <= st["seconds"]
    if st["method"] == "exhaustive":
        assert st["eliminated"] == 0
        assert st["refine_seconds"] == 0
    elif st["feasible"] > 1 and r.status == "optimal":
        assert st["refine_seconds"] > 0
    if scenario is not None:
        n = scenario.candidate_count
        assert st["candidates"] == (min(subsample, n) if subsample else n)


# ---------------------------------------------------------------- random scenarios


def random_scenario(seed):
    """A random small two-finger scenario around a rectangle: random size,
    μ, links, base grid (3×3 to 5×5 below the object, where the fingers
    reach), 4-8 candidate points per vertical side, 1-3 poses (rotations
    about random points, translations), RAS of 1-4 random vertices, REFS a
    random subset (3-9) of the upward half circle of radius m g with
    g̃ = -w/m."""
    rng = np.random.default_rng(1000 + seed)
    w, h = rng.uniform(0.03, 0.07), rng.uniform(0.06, 0.12)
    mu, mass = rng.uniform(0.2, 1.0), rng.uniform(0.2, 0.6)

    def side(x, normal):
        ys = np.sort(rng.uniform(-0.45 * h, 0.45 * h, int(rng.integers(4, 9))))
        return [go.CandidatePoint(np.array([x, y]), np.array(normal)) for y in ys]

    obj = go.rectangle_object(w, h, mass, mu, side(-w / 2, [1.0, 0.0]) + side(w / 2, [-1.0, 0.0]))
    half = rng.uniform(0.01, 0.025)
    l, m = rng.uniform(0.035, 0.06, 4), rng.uniform(0.01, 0.04, 4)
    f1 = go.Finger([go.rod_link(l[0], m[0], PI / 2, PI), go.rod_link(l[1], m[1], -PI, 0.0)],
                   go.planar_pose(-half, 0.0, 0.0), "finger 1")
    f2 = go.Finger([go.rod_link(l[2], m[2], 0.0, PI / 2), go.rod_link(l[3], m[3], 0.0, PI)],
                   go.planar_pose(half, 0.0, 0.0), "finger 2")
    hand = go.Hand([f1, f2], [(np.array([-half, 0.0]), np.array([half, 0.0]))])
    nx, ny = int(rng.integers(3, 6)), int(rng.integers(3, 6))
    step = rng.uniform(0.004, 0.008)
    cx, cy = rng.uniform(-0.005, 0.005), -h / 2 - rng.uniform(0.012, 0.03)
    bx = cx + step * (np.arange(nx) - (nx - 1) / 2)
    by = cy + step * (np.arange(ny) - (ny - 1) / 2)
    space = go.SearchSpace(np.array([[x, y] for x in bx for y in by]), nx, ny, 0.001, 1e-9)
    poses = []
    for i in range(int(rng.integers(1, 4))):
        u = rng.random()
        if i == 0 and u < 0.4:
            poses.append(np.eye(4))
        elif u < 0.7:
            c = np.array([rng.uniform(-w / 2, w / 2), rng.uniform(-h / 2 - 0.02, -h / 2)])
            poses.append(paper.rotation_about(c, rng.uniform(-0.1, 0.1)))
        else:
            d = rng.uniform(-0.005, 0.005, 2)
            poses.append(go.planar_pose(d[0], d[1], 0.0))
    weight = mass * 9.8
    acc, wr = [], []
    for _ in poses:
        acc.append([np.concatenate([rng.uniform(-0.5, 0.5, 2), rng.uniform(-1.0, 1.0, 1)])
                    for _ in range(int(rng.integers(1, 5)))])
        verts = []
        for a in np.sort(rng.uniform(0.0, PI, int(rng.integers(3, 10)))):
            wv = np.array([weight * math.cos(a), weight * math.sin(a), 0.0])
            verts.append(go.WrenchVertex(wv, -wv[:2] / mass))
        wr.append(verts)
    return go.Scenario(f"random-{seed}", go.Space.PLANAR, hand, obj, poses, go.RequiredSets(acc, wr), space)


N_RANDOM = 40
# The default run's sample of the random family (the first seeds); the long tier adds the rest.
N_SAMPLE = tier_budget(12, N_RANDOM)
RANDOM_SEEDS = [k if k < 12 else pytest.param(k, marks=pytest.mark.long) for k in range(N_RANDOM)]


@pytest.fixture(scope="module")
def random_results():
    out = {}
    for k in range(N_SAMPLE):
        s = random_scenario(k)
        out[k] = (s, go.solve(s, threads=2), go.solve(s, threads=2, exhaustive=True))
    return out


@pytest.mark.parametrize("seed", RANDOM_SEEDS)
def test_branch_and_bound_equals_exhaustive_random(random_results, seed):
    s, bb, ex = random_results[seed]
    same_answer(bb, ex)
    same_step1(bb, ex)
    check_stats(bb, s)
    check_stats(ex, s)
    assert bb.stats["method"] == "branch-and-bound" and ex.stats["method"] == "exhaustive"
    assert bb.stats["lp_infeasible"] <= ex.stats["lp_infeasible"]
    if bb.status == "optimal":
        # The optimum is the candidate at its index, evaluated afresh.
        e = go.evaluate(s, s.candidate_at(bb.optimum_index))
        assert e.feasible and e.rho == bb.rho
        assert list(bb.optimum.candidate.points) == list(e.candidate.points)


@pytest.mark.long  # a property of the whole family of 40, not of the default run's sample
def test_random_scenarios_are_mostly_solvable(random_results):
    results = list(random_results.values())
    optimal = sum(bb.status == "optimal" for _, bb, _ in results)
    assert optimal > 0.7 * len(results)
    # ... and the branch and bound has something to do: many feasible
    # candidates, most eliminated without a full Subproblem 1.
    assert np.median([bb.stats["feasible"] for _, bb, _ in results]) >= 50
    assert sum(bb.stats["eliminated"] for _, bb, _ in results) > 0.4 * sum(bb.stats["feasible"] for _, bb, _ in results)
    assert sum(bb.stats["lp_solves"] for _, bb, _ in results) < 0.5 * sum(ex.stats["lp_solves"] for _, _, ex in results)
    assert any(bb.stats["enveloping"] > 0 for _, bb, _ in results)


@pytest.mark.budget
@pytest.mark.parametrize("epsilon", [0.0, 1e-3, 0.05])
def test_branch_and_bound_tie_rule_equals_exhaustive(epsilon):
    # ε decides ties (the lowest index within ε of the best): the branch and
    # bound must pick what the exhaustive search picks, for any ε.
    for k in range(0, N_SAMPLE, 2):
        s = random_scenario(k)
        bb = go.solve(s, threads=2, epsilon=epsilon)
        ex = go.solve(s, threads=2, exhaustive=True, epsilon=epsilon)
        same_answer(bb, ex)
        if ex.status == "optimal":
            best = go.solve(s, threads=2, exhaustive=True, epsilon=0.0)
            assert ex.rho <= best.rho + epsilon + 1e-12
            assert ex.optimum_index <= best.optimum_index


@pytest.mark.parametrize("seed", [0, 3, 7, 11])
def test_search_equals_brute_force_through_evaluate(seed):
    """Every candidate through ``evaluate``: the same step-1 verdicts as the
    search's batched step 1, and the optimum is the lowest-index candidate
    within ε of the least ρ."""
    s = random_scenario(seed)
    r = go.solve(s, threads=2, exhaustive=True)
    rejected, feasible, enveloping, infeasible, best = {}, 0, 0, 0, []
    for k in range(s.candidate_count):
        e = go.evaluate(s, s.candidate_at(k))
        if e.rejection != "none":
            assert not e.feasible and e.reason.startswith("step 1: " + e.rejection)
            failing = [t for t in e.fingers if not t.feasible]
            if e.rejection in ("base_object", "finger_finger"):  # not one finger's rule
                assert e.reason == "step 1: " + e.rejection
            else:  # the first failing finger, its point and where it fails are named
                t = failing[0]
                where = "the reference pose B_r" if t.failed_pose < 0 else f"pose {t.failed_pose}"
                assert f"(finger {e.fingers.index(t) + 1} on point {e.candidate.points[e.fingers.index(t)]}, at {where})" in e.reason
            rejected[e.rejection] = rejected.get(e.rejection, 0) + 1
            continue
        feasible += 1
        enveloping += e.enveloping
        if e.feasible:
            best.append((e.rho, k))
        else:
            infeasible += 1
            assert e.reason.startswith("vertex LP: ")
    assert r.stats["rejected"] == rejected
    assert r.stats["feasible"] == feasible and r.stats["enveloping"] == enveloping
    assert r.stats["lp_infeasible"] == infeasible
    if best:
        rho = min(v for v, _ in best)
        index = min(k for v, k in best if v <= rho + 1e-9)
        assert r.status == "optimal" and r.optimum_index == index and r.rho == pytest.approx(rho, abs=1e-12)
    else:
        assert r.status == "infeasible"


@pytest.mark.budget
def test_threads_change_nothing_random():
    for k in range(0, N_SAMPLE, 4):
        s = random_scenario(k)
        one, two = go.solve(s, threads=1), go.solve(s, threads=2)
        same_answer(one, two)
        same_step1(one, two)
        assert one.stats["threads"] == 1 and two.stats["threads"] == 2
        e1, e2 = go.solve(s, threads=1, exhaustive=True), go.solve(s, threads=2, exhaustive=True)
        same_answer(e1, e2)
        assert e1.stats["lp_solves"] == e2.stats["lp_solves"]
        assert e1.stats["lp_infeasible"] == e2.stats["lp_infeasible"]


# ---------------------------------------------------------------- the paper's cases



@pytest.fixture(scope="module")
def full1(case1):
    return go.solve(case1, threads=2)


@pytest.fixture(scope="module")
def full2(case2):
    return go.solve(case2, threads=2)


@pytest.mark.parametrize("case, seed, n", [("case1", 0, 3000), ("case1", 1, 3000), ("case1", 2, 3000),
                                           ("case1", 5, 60000), ("case2", 0, 3000), ("case2", 1, 3000),
                                           ("case2", 2, 3000), ("case2", 5, 20000)])
def test_branch_and_bound_equals_exhaustive_paper_subsamples(request, case, seed, n):
    s = request.getfixturevalue(case)
    full = request.getfixturevalue("full1" if case == "case1" else "full2")
    bb = go.solve(s, threads=2, subsample=n, seed=seed)
    ex = go.solve(s, threads=2, subsample=n, seed=seed, exhaustive=True)
    same_answer(bb, ex)
    same_step1(bb, ex)
    check_stats(bb, s, n)
    check_stats(ex, s, n)
    assert bb.status == "optimal"
    assert bb.rho >= full.rho  # a subsample cannot beat the whole set
    assert bb.stats["feasible"] < full.stats["feasible"]
    # The same subsample again, and another seed gives another sample.
    again = go.solve(s, threads=1, subsample=n, seed=seed)
    same_answer(bb, again)
    same_step1(bb, again)
    other = go.solve(s, threads=2, subsample=n, seed=seed + 100)
    assert other.stats["rejected"] != bb.stats["rejected"] or other.optimum_index != bb.optimum_index


def test_subsample_of_everything_is_the_full_search(case2, full2):
    r = go.solve(case2, threads=2, subsample=case2.candidate_count + 5, seed=3)
    same_answer(r, full2)
    same_step1(r, full2)


def same_to_the_bit(a, b):
    """The whole answer, bit for bit: who computed what must not show."""
    assert a.rho == b.rho and a.optimum_index == b.optimum_index
    assert a.stats["lp_solves"] == b.stats["lp_solves"]
    np.testing.assert_array_equal(a.optimum.values, b.optimum.values)
    np.testing.assert_array_equal(a.optimum.torques, b.optimum.torques)
    np.testing.assert_array_equal(a.optimum.forces, b.optimum.forces)
    assert a.optimum.worst == b.optimum.worst


def test_threads_change_nothing_paper(case1, case2, full1, full2):
    # With 2 threads or more a helper makes LP blocks ahead of the refinement
    # and both sweep the optimum in full; 3 threads add a thread to
    # the loops beside that helper.
    for s, two in ((case1, full1), (case2, full2)):
        one = go.solve(s, threads=1)
        same_answer(one, two)
        same_step1(one, two)
        same_to_the_bit(one, two)
        same_to_the_bit(one, go.solve(s, threads=3))
    # The search's sweep of the optimum (on every thread) is the one evaluate() makes on one.
    for s, r in ((case1, full1), (case2, full2)):
        alone = go.evaluate(s, s.candidate_at(r.optimum_index), threads=1)
        np.testing.assert_array_equal(alone.values, r.optimum.values)
        np.testing.assert_array_equal(alone.torques, r.optimum.torques)
        assert alone.rho == r.rho


def test_determinism(case1, full1):
    again = go.solve(case1, threads=2)
    assert again.status == full1.status and again.rho == full1.rho
    assert again.optimum_index == full1.optimum_index
    a = {k: v for k, v in full1.stats.items() if k not in TIMING}
    b = {k: v for k, v in again.stats.items() if k not in TIMING}
    assert a == b
    np.testing.assert_array_equal(again.optimum.torques, full1.optimum.torques)
    np.testing.assert_array_equal(again.optimum.forces, full1.optimum.forces)
    assert again.optimum.worst == full1.optimum.worst
    s = random_scenario(5)
    r1, r2 = go.solve(s, threads=2), go.solve(s, threads=2)
    assert r1.rho == r2.rho and r1.optimum_index == r2.optimum_index
    assert {k: v for k, v in r1.stats.items() if k not in TIMING} == {k: v for k, v in r2.stats.items()
                                                                       if k not in TIMING}


def test_paper_stats(case1, case2, full1, full2):
    assert case1.candidate_count == 441 * 40 * 39 == 687960
    assert case2.candidate_count == 687960
    for s, r in ((case1, full1), (case2, full2)):
        check_stats(r, s)
        assert r.status == "optimal"
        assert r.stats["method"] == "branch-and-bound"
        assert r.stats["lp_solves"] > 0
    assert full1.stats["enveloping"] > 0
    assert full2.stats["feasible"] > 0


# ---------------------------------------------------------------- enveloping structure of Case I


PIVOT = paper.PIVOT


def joint_at_pivot(finger_track):
    return all(np.abs(fp.points[0, :2] - PIVOT).max() <= 1e-12
               for fp in [finger_track.reference] + list(finger_track.poses))


def test_case1_optimum_is_enveloping_case2_is_not(full1, full2):
    e = full1.optimum
    assert e.feasible and e.enveloping
    np.testing.assert_allclose(e.candidate.base[:2], [0.01, -0.065], atol=1e-12)
    env = [f for f in e.fingers if f.enveloping]
    assert len(env) == 1 and joint_at_pivot(env[0])
    for f in env:
        for fp in [f.reference] + list(f.poses):
            kinds = [c.kind for c in fp.contacts]
            assert kinds == [go.ContactKind.FINGERTIP, go.ContactKind.ENVELOPING]
    e2 = full2.optimum
    assert e2.feasible and not e2.enveloping
    for f in e2.fingers:
        for fp in [f.reference] + list(f.poses):
            assert len(fp.contacts) == 1 and fp.contacts[0].kind == go.ContactKind.FINGERTIP
            assert fp.enveloping == [-1, -1]


PIVOT_BASES = {(0.01, -0.065): 0, (-0.02, -0.065): 1}  # base → the finger whose joint is at the pivot


def enveloping_tallies(s, base_indices):
    """Per base (indices into s.search.bases): its candidates with an enveloping contact that pass step 1,
    counted by the search's own step 1 on that base alone, and the same found one by one with ``evaluate``,
    each checked: the enveloping finger's first joint is at the pivot exactly at that finger's pivot base,
    a solvable one is at the pivot, one elsewhere is kinematically incompatible. Returns (searched counts,
    found counts, at-pivot counts per finger, solvable counts per finger)."""
    bases = s.search.bases[:, :2]
    light = go.RequiredSets([[np.zeros(3)] for _ in s.poses], [[s.sets.wrenches[0][16]] for _ in s.poses])
    per_base = 40 * 39
    searched, found = [], []
    solvable_enveloping = {0: 0, 1: 0}
    at_pivot_bases = {0: 0, 1: 0}
    for ib in base_indices:
        one = go.Scenario("base", s.space, s.hand, s.object, s.poses, light,
                          go.SearchSpace(np.array([bases[ib]]), 0, 0, s.search.enveloping_tolerance,
                                         s.search.touch_tolerance))
        searched.append(go.solve(one, threads=2).stats["enveloping"])
        here = 0
        for k in range(per_base if searched[-1] else 0):
            e = go.evaluate(s, s.candidate_at(int(ib) * per_base + k))
            if e.rejection != "none" or not e.enveloping:
                continue
            here += 1
            env = [i for i, f in enumerate(e.fingers) if f.enveloping]
            at_pivot = all(joint_at_pivot(e.fingers[i]) for i in env)
            key = (round(float(bases[ib][0]), 6), round(float(bases[ib][1]), 6))
            assert at_pivot == (key in PIVOT_BASES and env == [PIVOT_BASES[key]])
            if at_pivot:
                at_pivot_bases[env[0]] += 1
            if e.feasible:
                assert at_pivot
                solvable_enveloping[env[0]] += 1
            elif not at_pivot:
                assert e.reason.startswith("vertex LP: kinematically_incompatible"), e.reason
        found.append(here)
    return searched, found, at_pivot_bases, solvable_enveloping


@pytest.mark.long
def test_case1_enveloping_candidates(case1, full1):
    """Which Case I candidates pass step 1 with an enveloping contact, found
    base by base with the search's own step 1 and then one by one with
    ``evaluate``, over every base (the default run checks the pivot bases
    and one other: the next test).

    A finger whose link 1 exactly touches a vertex at every rotation about
    the pivot must have its first joint on the pivot: base (0.01, -0.065) for
    finger 1, (-0.02, -0.065) for finger 2. With the spec's tolerance δ a
    finger elsewhere can keep its vertex within δ of link 1 at all five
    poses while it reconfigures; such a candidate passes step 1, but its two
    contacts cannot both follow the rotation, so its vertex LPs are
    kinematically incompatible. Hence: every candidate whose Subproblem 1 is
    solvable and that has an enveloping contact has the enveloping finger's
    first joint at the pivot, and there are such candidates."""
    searched, found, at_pivot_bases, solvable_enveloping = enveloping_tallies(case1, range(len(case1.search.bases)))
    assert searched == found
    assert sum(found) == full1.stats["enveloping"] > 0
    # Finger 1 at the pivot (base (0.01, -0.065)) has solvable enveloping
    # candidates, the optimum among them. (Finger 2 at the pivot, base
    # (-0.02, -0.065), has none: no candidate point puts its link 1 within δ
    # of the bottom-right vertex.)
    assert at_pivot_bases[0] > 0 and solvable_enveloping[0] > 0
    assert at_pivot_bases[1] == solvable_enveloping[1] == 0


def test_case1_enveloping_candidates_at_the_pivot_bases_and_one_other(case1):
    """The test above on the default run's sample of the bases: the two pivot bases and the first other base
    with enveloping candidates (the same checks on each; the whole family's count is the long tier's)."""
    bases = [(round(float(b[0]), 6), round(float(b[1]), 6)) for b in case1.search.bases[:, :2]]
    pivots = [bases.index(key) for key in PIVOT_BASES]
    searched, found, at_pivot_bases, solvable_enveloping = enveloping_tallies(case1, pivots)
    assert searched == found and found[0] > 0
    assert at_pivot_bases[0] > 0 and solvable_enveloping[0] > 0
    assert at_pivot_bases[1] == solvable_enveloping[1] == 0
    for ib in range(len(bases)):  # the first other base whose step 1 finds enveloping candidates: none at the pivot
        if ib in pivots:
            continue
        searched, found, at_pivot, solvable = enveloping_tallies(case1, [ib])
        if searched[0]:
            assert found == searched and at_pivot == {0: 0, 1: 0} and solvable == {0: 0, 1: 0}
            break
    else:
        pytest.fail("no base but the pivots has enveloping candidates: the sample checks nothing else")


# ---------------------------------------------------------------- Subproblem 1 against HiGHS


def zcross(p):
    return np.array([-p[1], p[0]])


def grasp_matrices(scenario, ev, pose):
    """G, J, M_r, B and the contacts at one pose, G and J built here from
    the contact points and the link points."""
    T = scenario.poses[pose]
    origin = T[:2, 3]
    contacts, J_blocks, M_blocks, B_rows, states = [], [], [], [], []
    for f in ev.fingers:
        fp = f.poses[pose]
        joints = fp.points[:, :2]
        rows = []
        for c in fp.contacts:
            row = np.zeros((2, len(fp.q)))
            for k in range(c.link + 1):
                row[:, k] = zcross(c.point[:2] - joints[k])
            rows.append(row)
        J_i = np.vstack(rows)
        np.testing.assert_allclose(fp.state.jacobian, J_i, atol=1e-14)
        J_blocks.append(J_i)
        M_blocks.append(fp.state.inertia)
        B_rows.append(fp.state.gravity_basis)
        contacts += list(fp.contacts)
        states.append(fp.state)
    G = np.hstack([np.array([[1.0, 0.0], [0.0, 1.0], [-(c.point[1] - origin[1]), c.point[0] - origin[0]]])
                   for c in contacts])
    nr, nq = sum(b.shape[0] for b in J_blocks), sum(b.shape[1] for b in J_blocks)
    J, M = np.zeros((nr, nq)), np.zeros((nq, nq))
    r = q = 0
    for Jb, Mb in zip(J_blocks, M_blocks):
        J[r:r + Jb.shape[0], q:q + Jb.shape[1]] = Jb
        M[q:q + Mb.shape[0], q:q + Mb.shape[1]] = Mb
        r, q = r + Jb.shape[0], q + Jb.shape[1]
    inst = go.assemble_grasp(go.Space.PLANAR, states, scenario.object, T)
    np.testing.assert_allclose(inst.G, G, atol=1e-14)
    np.testing.assert_allclose(inst.J, J, atol=1e-14)
    return G, J, M, np.vstack(B_rows), contacts


class PaperFormLp:
    """Subproblem 2 in the paper's form, solved by HiGHS:
    min φ over τ (free), f (free), φ ≥ 0 subject to
      (8) J M⁻¹ τ − J M⁻¹ Jᵀ f = Gᵀ r̈ + J M⁻¹ g_r,
      (9) G f = M_B r̈ + w,
      (10) n·f ≥ 0, μ n·f ± t·f ≥ 0 at every contact,
      −φ ≤ τ_k ≤ φ."""

    def __init__(self, G, J, M, B, contacts, MB):
        self.G, self.J, self.B, self.MB = G, J, B, MB
        nq, nf = J.shape[1], J.shape[0]
        self.A1 = J @ np.linalg.inv(M)
        A2 = -self.A1 @ J.T
        n = nq + nf + 1
        rows, lo, hi = [], [], []
        for i in range(nf):
            rows.append(np.concatenate([self.A1[i], A2[i], [0.0]]))
        for i in range(3):
            rows.append(np.concatenate([np.zeros(nq), G[i], [0.0]]))
        lo += [0.0] * (nf + 3)
        hi += [0.0] * (nf + 3)
        for i, c in enumerate(contacts):
            nn = c.normal[:2]
            t = np.array([-nn[1], nn[0]])
            for v in (nn, c.friction * nn - t, c.friction * nn + t):
                row = np.zeros(n)
                row[nq + 2 * i:nq + 2 * i + 2] = v
                rows.append(row)
                lo.append(0.0)
                hi.append(INF)
        for k in range(nq):
            for sign in (1.0, -1.0):
                row = np.zeros(n)
                row[k], row[-1] = sign, -1.0
                rows.append(row)
                lo.append(-INF)
                hi.append(0.0)
        A = np.array(rows)
        cost = np.zeros(n)
        cost[-1] = 1.0
        col_lo = np.full(n, -INF)
        col_lo[-1] = 0.0
        self.h = highs_model(cost, A, np.array(lo), np.array(hi), col_lo, np.full(n, INF))
        self.eq = np.arange(nf + 3, dtype=np.int32)
        self.nq, self.nf = nq, nf

    def rhs(self, acc, wrench, gravity):
        g_r = self.B @ np.asarray(gravity)
        return np.concatenate([self.G.T @ acc + self.A1 @ g_r, self.MB @ acc + wrench])

    def solve(self, acc, wrench, gravity):
        """φ, or None when the LP has no solution."""
        b = self.rhs(acc, wrench, gravity)
        self.h.changeRowsBounds(len(b), self.eq, b, b)
        self.h.clearSolver()  # every vertex cold: independent solves
        self.h.run()
        status = self.h.getModelStatus()
        if status == highspy.HighsModelStatus.kOptimal:
            return self.h.getInfo().objective_function_value
        assert status == highspy.HighsModelStatus.kInfeasible, self.h.modelStatusToString(status)
        return None


def highs_values(scenario, ev, upto=None):
    """φ of every [pose][j][ξ] by HiGHS, flattened like Evaluation.values."""
    out, MB = [], scenario.object.mass_matrix(go.Space.PLANAR)
    lps = []
    for p in range(len(scenario.poses)):
        lp = PaperFormLp(*grasp_matrices(scenario, ev, p), MB)
        lps.append(lp)
        for a in scenario.sets.accelerations[p]:
            for w in scenario.sets.wrenches[p]:
                out.append(lp.solve(a, w.wrench, w.gravity))
                if upto is not None and len(out) > upto:
                    return out, lps
    return out, lps


def flat_index(scenario, worst):
    p, j, xi = worst
    offset = sum(len(scenario.sets.accelerations[q]) * len(scenario.sets.wrenches[q]) for q in range(p))
    return offset + j * len(scenario.sets.wrenches[p]) + xi


def check_against_highs(scenario, ev):
    assert ev.feasible, ev.reason
    ours = np.array(ev.values)
    ref, lps = highs_values(scenario, ev)
    assert all(v is not None for v in ref)
    ref = np.array(ref, float)
    assert ours.shape == ref.shape
    np.testing.assert_allclose(ours, ref, atol=1e-7, rtol=1e-7)
    assert ev.rho == pytest.approx(ref.max(), abs=1e-7)
    assert ev.rho == ours.max()
    i = flat_index(scenario, ev.worst)
    assert ours[i] == ev.rho and ref[i] == pytest.approx(ref.max(), abs=1e-7)
    assert i == int(np.argmax(ours))  # the first vertex attaining the maximum
    # τ and f at the worst vertex satisfy the paper's constraints.
    p, j, xi = ev.worst
    lp = lps[p]
    a = scenario.sets.accelerations[p][j]
    w = scenario.sets.wrenches[p][xi]
    tau, f = np.asarray(ev.torques), np.asarray(ev.forces)
    assert np.abs(tau).max() == pytest.approx(ev.rho, abs=1e-9)
    b = lp.rhs(a, w.wrench, w.gravity)
    lhs = np.concatenate([lp.A1 @ tau - lp.A1 @ lp.J.T @ f, lp.G @ f])
    np.testing.assert_allclose(lhs, b, atol=1e-7)
    contacts = [c for fi in ev.fingers for c in fi.poses[p].contacts]
    for k, c in enumerate(contacts):
        fk, n = f[2 * k:2 * k + 2], c.normal[:2]
        t = np.array([-n[1], n[0]])
        assert n @ fk >= -1e-9 and abs(t @ fk) <= c.friction * (n @ fk) + 1e-9


def feasible_candidates(s, rng, count, base=None, want=None):
    per_base = 40 * 39
    out, tried = [], 0
    while len(out) < count and tried < 200000:
        tried += 1
        if base is None:
            k = int(rng.integers(s.candidate_count))
        else:
            ib = int(np.argmin(np.linalg.norm(s.search.bases[:, :2] - base, axis=1)))
            k = ib * per_base + int(rng.integers(per_base))
        e = go.evaluate(s, s.candidate_at(k))
        if e.feasible and (want is None or e.enveloping == want) and k not in [i for i, _ in out]:
            out.append((k, e))
    assert len(out) == count
    return out


def test_subproblem1_equals_highs_case1(case1, full1):
    rng = np.random.default_rng(7)
    chosen = [(full1.optimum_index, full1.optimum)]
    chosen += feasible_candidates(case1, rng, 6, base=[0.01, -0.065], want=True)  # finger 1 envelops
    chosen += feasible_candidates(case1, rng, 2, base=[0.01, -0.065], want=False)
    chosen += feasible_candidates(case1, rng, 4)
    chosen.append((None, go.evaluate(case1, paper.reference_grasp())))
    assert len(chosen) >= 13 and sum(e.enveloping for _, e in chosen) >= 7
    for _, e in chosen:
        check_against_highs(case1, e)


def test_subproblem1_equals_highs_case2(case2, full2):
    rng = np.random.default_rng(8)
    chosen = [(full2.optimum_index, full2.optimum), (None, go.evaluate(case2, paper.reference_grasp()))]
    chosen += feasible_candidates(case2, rng, 1)
    for _, e in chosen:
        check_against_highs(case2, e)


def test_subproblem1_equals_highs_random():
    rng = np.random.default_rng(9)
    checked = 0
    for k in range(8):
        s = random_scenario(k)
        for _ in range(400):
            e = go.evaluate(s, s.candidate_at(int(rng.integers(s.candidate_count))))
            if e.feasible:
                check_against_highs(s, e)
                checked += 1
                break
    assert checked >= 6


def test_infeasible_subproblem1_agrees_with_highs(case1, case2):
    """A candidate that passes step 1 but whose vertex LP has no solution:
    HiGHS has no solution at the vertex reported, and agrees on every vertex
    solved before it. Enveloping ones off the pivot are kinematically
    incompatible; plain fingertip grasps without force closure have no
    equilibrium."""
    seen = {}
    for s, bases in ((case1, [[-0.03, -0.07], [0.01, -0.065]]), (case2, [[0.01, -0.065], [0.0, -0.08]])):
        for b in bases:
            ib = int(np.argmin(np.linalg.norm(s.search.bases[:, :2] - b, axis=1)))
            taken = {True: 0, False: 0}
            for k in range(40 * 39):
                e = go.evaluate(s, s.candidate_at(ib * 40 * 39 + k))
                if e.rejection != "none" or e.feasible or taken[e.enveloping] >= 2:
                    continue
                taken[e.enveloping] += 1
                i = flat_index(s, e.worst)
                ref, _ = highs_values(s, e, upto=i)
                assert ref[i] is None, (s.name, k, e.reason)
                ours = np.array(e.values[:i], float)
                assert not np.isnan(ours).any()
                np.testing.assert_allclose(ours, np.array(ref[:i], float), atol=1e-7, rtol=1e-7)
                assert np.isnan(np.array(e.values[i:], float)).all()
                reason = e.reason.split(" at ")[0]
                seen[reason] = seen.get(reason, 0) + 1
    assert seen.get("vertex LP: kinematically_incompatible", 0) >= 2
    assert seen.get("vertex LP: no_equilibrium", 0) >= 2


def test_evaluate_sweeps_poses_in_parallel_with_the_same_result(case1, case2, full1, full2):
    for s, full in ((case1, full1), (case2, full2)):
        c = s.candidate_at(full.optimum_index)
        one, two = go.evaluate(s, c, threads=1), go.evaluate(s, c, threads=2)
        assert one.rho == two.rho and one.worst == two.worst
        np.testing.assert_array_equal(np.array(one.values), np.array(two.values))
        np.testing.assert_array_equal(one.torques, two.torques)
        assert one.lp_solves == two.lp_solves == len(one.values)
