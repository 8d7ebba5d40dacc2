"""The k best grasps (``solve(..., top=K)``) and every feasible candidate's
value or bound (``keep_values=True``), checked against Subproblem 1 of every
candidate one by one (``evaluate``): the brute force the search must equal."""

import math

import numpy as np
import pytest
from test_search import random_scenario

import graspopt as go


def brute_force(s):
    """(ρ_C, index) of every candidate whose Subproblem 1 has a value, by evaluate()."""
    out = []
    for k in range(s.candidate_count):
        e = go.evaluate(s, s.candidate_at(k))
        if e.feasible:
            out.append((e.rho, k))
    return out


def k_best(values, k, eps):
    """The tie rule written out: each time, the lowest index within eps of the least value left."""
    left, ranked = list(values), []
    while left and len(ranked) < k:
        least = min(v for v, _ in left)
        pick = min(i for v, i in left if v <= least + eps)
        ranked.append(pick)
        left = [(v, i) for v, i in left if i != pick]
    return ranked


@pytest.mark.parametrize("seed", [0, 3, 7])
@pytest.mark.parametrize("k", [1, 3, 10])
def test_top_k_equals_brute_force(seed, k):
    s = random_scenario(seed)
    brute = brute_force(s)
    if not brute:
        pytest.skip("no feasible candidate in this random scenario")
    expected = k_best(brute, k, 1e-9)
    value_of = dict((i, v) for v, i in brute)
    for exhaustive in (False, True):
        r = go.solve(s, threads=2, exhaustive=exhaustive, top=k)
        assert r.status == "optimal"
        assert list(r.top_index) == expected, (exhaustive, r.top_index, expected)
        assert len(r.top) == len(expected)
        assert r.top[0].candidate.points == r.optimum.candidate.points and r.top_index[0] == r.optimum_index
        for ev, i in zip(r.top, expected):
            assert ev.rho == pytest.approx(value_of[i], abs=1e-12)
            assert list(ev.candidate.points) == list(s.candidate_at(i).points)
        rhos = [ev.rho for ev in r.top]
        assert all(a <= b + 1e-9 for a, b in zip(rhos, rhos[1:]))  # best first


def test_top_one_is_the_plain_solve():
    s = random_scenario(3)
    plain, top1 = go.solve(s, threads=1), go.solve(s, threads=1, top=1)
    assert plain.optimum_index == top1.optimum_index and plain.rho == top1.rho
    assert plain.stats["lp_solves"] == top1.stats["lp_solves"]


@pytest.mark.parametrize("seed", [0, 7])
def test_values_equal_subproblem1(seed):
    """Exhaustive: every value is ρ_C by Subproblem 1; branch and bound: exact
    ones equal ρ_C, bounds never exceed it, and each bound rules its candidate
    out (it lies above the optimum)."""
    s = random_scenario(seed)
    brute = dict((i, v) for v, i in brute_force(s))
    ex = go.solve(s, threads=2, exhaustive=True, keep_values=True)
    bb = go.solve(s, threads=2, keep_values=True)
    if ex.status != "optimal":
        pytest.skip("no feasible candidate in this random scenario")
    assert ex.values["index"].dtype == np.int64 and len(ex.values["index"]) == ex.stats["feasible"]
    for i, v, kind in zip(ex.values["index"], ex.values["value"], ex.values["kind"]):
        if int(i) in brute:
            assert kind == "exact" and v == pytest.approx(brute[int(i)], abs=1e-12)
        else:
            assert kind == "infeasible" and math.isnan(v)
    kinds = set(bb.values["kind"])
    assert "lower_bound" in kinds and "exact" in kinds
    for i, v, kind in zip(bb.values["index"], bb.values["value"], bb.values["kind"]):
        if kind == "exact":
            assert v == pytest.approx(brute[int(i)], abs=1e-12)
        elif kind == "lower_bound":
            assert v <= brute[int(i)] + 1e-12 and v > bb.rho
        elif kind == "infeasible":
            assert int(i) not in brute
    assert go.solve(s, threads=1).values is None  # only when asked


def test_top_must_be_positive():
    with pytest.raises(ValueError, match="top"):
        go.solve(random_scenario(0), top=0)


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_base_best_equals_the_least_value_on_each_base(seed):
    """per_base=True: each base's best ρ_C equals the least of Subproblem 1
    over that base's candidates (evaluate, candidate by candidate), NaN where
    none has a value; the main answer and its statistics stay as without it."""
    s = random_scenario(seed)
    per_base = len(s.search.bases)
    tuples = s.candidate_count // per_base
    expected = [math.nan] * per_base
    for rho, k in brute_force(s):
        b = k // tuples
        expected[b] = rho if math.isnan(expected[b]) else min(expected[b], rho)
    plain = go.solve(s, threads=2)
    r = go.solve(s, threads=2, per_base=True)
    assert plain.base_best is None
    np.testing.assert_allclose(np.asarray(r.base_best, float), expected, rtol=0, atol=1e-12, equal_nan=True)
    assert r.optimum_index == plain.optimum_index and r.stats["lp_solves"] == plain.stats["lp_solves"]
    if r.status == "optimal":
        assert np.nanmin(r.base_best) == pytest.approx(r.rho, abs=1e-12)
