#!/usr/bin/env python3
"""Vertex LP: the paper's Case I LPs, solved by our simplex cold, warm-started
and by highspy (model built once per matrix, only the right-hand side changed).

Which LPs.  Every candidate index k = 0, 37, 74, ... (a deterministic stride
through the whole candidate order, so every base position and point pair is
represented) is evaluated; the feasible ones (185 of the 18,594 visited) are
kept.  For each kept candidate and each of the 5 poses, the grasp instance is
assembled and its LP prepared (one matrix); the right-hand sides are those of
all 2 x 33 = 66 RAS x REFS vertices at that pose, in (j, xi) order — exactly
the LPs Subproblem 1 solves for that candidate (the search solves a subset of
them, some with a cut-off).  Full: 185 x 5 = 925 matrices, 61,050 LPs.

The timing is bench_lp.time_cases: per LP, ours timed in C++ inside
LpWorkspace.solve_batch, highspy timed in Python around changeRowsBounds + run;
a warm solve starts from the previous vertex's basis (the first LP of each
matrix is left out of the warm and highspy figures).  One repeat = one
time_cases(..., repeat=1) over all cases; the report gives the median over
repeats of the per-repeat medians.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE1, Table, retry_import, spread, verdict  # noqa: E402

STRIDE = 37


def feasible_sample(scenario, stride=STRIDE, limit=None):
    g = retry_import()
    out = []
    for k in range(0, scenario.candidate_count, stride):
        e = g.evaluate(scenario, scenario.candidate_at(k))
        if e.feasible:
            out.append((k, e))
            if limit and len(out) >= limit:
                break
    return out


def collect_cases(scenario, sample):
    """[(matrices, rhs_list)] for bench_lp.time_cases: one per candidate x pose."""
    g = retry_import()
    cases = []
    for _, e in sample:
        for p, pose in enumerate(scenario.poses):
            states = [f.poses[p].state for f in e.fingers]
            inst = g.assemble_grasp(scenario.space, states, scenario.object, pose)
            lp = g.VertexLp()
            lp.prepare(inst, scenario.cones)
            mats, rhs = None, []
            for a in scenario.sets.accelerations[p]:
                for w in scenario.sets.wrenches[p]:
                    lp.solve(a, w.wrench, w.gravity)
                    P = lp.problem
                    if mats is None:
                        mats = {k: np.array(P[k]) for k in ("c", "A_eq", "A_ub", "lower", "upper")}
                    else:  # only the right-hand side changes between vertices
                        assert np.array_equal(mats["A_eq"], P["A_eq"]) and np.array_equal(mats["A_ub"], P["A_ub"])
                    rhs.append((np.array(P["b_eq"]), np.array(P["b_ub"])))
            cases.append((mats, rhs))
    return cases


def quiet_highs_banner():
    """HiGHS prints its banner on stdout when the first Highs() is made: make it here, stdout muted."""
    import os

    import highspy

    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def run(quick=False):
    g = retry_import()
    import bench_lp

    s = g.load(str(CASE1))
    t0 = time.perf_counter()
    sample = feasible_sample(s, limit=20 if quick else None)
    cases = collect_cases(s, sample)
    t_collect = time.perf_counter() - t0
    repeats = 2 if quick else 5
    quiet_highs_banner()
    runs = [bench_lp.time_cases(cases, repeat=1) for _ in range(repeats)]
    cold, warm, highs = ([r[k] for r in runs] for k in ("cold_us", "warm_us", "highs_us"))
    r_cold = [h / c for h, c in zip(highs, cold)]
    r_warm = [h / w for h, w in zip(highs, warm)]

    # The same LPs inside the search: search_seconds / lp_solves of a 1-thread solve
    # (includes preparing matrices and the branch and bound's bookkeeping).
    in_search = []
    for _ in range(3 if quick else 7):
        st = g.solve(s, threads=1).stats
        in_search.append(st["search_seconds"] / st["lp_solves"] * 1e6)

    t = Table("Vertex LP: Case I's LPs (one core)")
    m = spread(cold)
    t.row("ours cold, per LP", *m, "us")
    m = spread(warm)
    t.row("ours warm-started, per LP", *m, "us")
    m = spread(highs)
    t.row("highspy (model once, rhs changed), per LP", *m, "us")
    m = spread(r_cold)
    t.row("ratio highspy / ours cold", *m, "x")
    m = spread(r_warm)
    t.row("ratio highspy / ours warm", *m, "x", ">= 50x", verdict(m[0], 50, smaller_is_better=False))
    m = spread(in_search)
    t.row("in the search: search_seconds / lp_solves", *m, "us")
    pivots_c = runs[0]["cold_pivots"]
    pivots_w = runs[0]["warm_pivots"]
    t.note(
        f"LPs: {len(sample)} feasible Case I candidates (every {STRIDE}th candidate index, "
        f"{'first 20 only, ' if quick else ''}feasible ones kept) x {len(s.poses)} poses = {len(cases)} matrices "
        f"({len(cases[0][0]['c'])} variables, {len(cases[0][0]['A_eq'])} equality + "
        f"{len(cases[0][0]['A_ub'])} inequality rows) x {len(cases[0][1])} vertices = {runs[0]['lps']:,} LPs; "
        f"{repeats} repeats; collected in {t_collect:.1f} s."
    )
    t.note(f"mean pivots per LP: cold {pivots_c:.2f}, warm {pivots_w:.2f}; "
           f"objective mismatches vs highspy: {max(r['mismatches'] for r in runs)}.")
    t.note("ours: timed in C++ per LP (solve_batch); highspy: timed in Python around "
           "changeRowsBounds + run (so it includes the Python call overhead).")
    return t, dict(cold=cold, warm=warm, highs=highs, in_search=in_search)


if __name__ == "__main__":
    print(run("--quick" in sys.argv)[0].render())
