#!/usr/bin/env python3
"""Benchmark graspopt's dense simplex against HiGHS on Subproblem-2-sized LPs.

Not a test.  Each case is one constraint matrix with many right-hand sides
(the search solves 66 rhs per matrix).  Three timings per LP:

  ours cold  -- LpWorkspace.solve_batch(warm_start=False), timed in C++;
  ours warm  -- LpWorkspace.solve_batch(warm_start=True), timed in C++
                (each solve starts from the previous basis);
  highspy    -- model passed once per matrix, then per rhs only
                changeRowsBounds + run (HiGHS keeps its basis: a hot start),
                timed around those two calls in Python.

Usage:  python bench/bench_lp.py [--quick] [--matrices K] [--rhs R] [--seed S]

The timing code is `time_cases(cases)`, where a case is (matrices, rhs_list):
matrices = dict(c, A_eq, A_ub, lower, upper) and rhs_list = list of
(b_eq, b_ub).  To time real LPs, build such cases and call it.
"""

import argparse
import math
import statistics
import sys
import time

from pathlib import Path

import numpy as np

from graspopt import _core

INF = math.inf


# ------------------------------------------------------------ random cases
def subproblem2_case(rng, n_rhs):
    """11 variables (q: 4 free, lambda: 6 >= 0, phi >= 0), 9 equality rows
    (J q = a, G E lambda = w), 8 inequality rows
    (+-(M q + J^T E lambda) - phi <= -+g); min phi."""
    nq, nl = 4, 6
    n = nq + nl + 1
    J = rng.normal(size=(3, nq))
    GE = rng.normal(size=(6, nl))
    M = rng.normal(size=(nq, nq))
    JtE = rng.normal(size=(nq, nl))
    A_eq = np.zeros((9, n))
    A_eq[:3, :nq] = J
    A_eq[3:, nq : nq + nl] = GE
    H = np.hstack([M, JtE])
    A_ub = np.zeros((8, n))
    A_ub[0::2, : nq + nl] = H
    A_ub[1::2, : nq + nl] = -H
    A_ub[:, n - 1] = -1.0
    c = np.zeros(n)
    c[n - 1] = 1.0
    lower = np.zeros(n)
    lower[:nq] = -INF
    upper = np.full(n, INF)
    rhs = []
    for _ in range(n_rhs):
        a = rng.normal(size=3)
        w = GE @ np.abs(rng.normal(size=nl))
        g = rng.normal(size=nq)
        b_ub = np.empty(8)
        b_ub[0::2] = -g
        b_ub[1::2] = g
        rhs.append((np.concatenate([a, w]), b_ub))
    return dict(c=c, A_eq=A_eq, A_ub=A_ub, lower=lower, upper=upper), rhs


# ----------------------------------------------------------------- timing
def _highs_model(mat):
    """HiGHS holding the case's matrix (row bounds set per right-hand side later)."""
    import highspy

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from highs_reference import highs_model  # the tests' one way of building a HiGHS model

    A = np.vstack([mat["A_eq"], mat["A_ub"]])
    zeros = np.zeros(A.shape[0])
    return highs_model(mat["c"], A, zeros, zeros, mat["lower"], mat["upper"]), highspy


def time_highs(mat, rhs_list):
    """Per-LP seconds and objectives (NaN unless optimal) of HiGHS."""
    h, highspy = _highs_model(mat)
    me, mu = len(mat["A_eq"]), len(mat["A_ub"])
    rows = np.arange(me + mu, dtype=np.int32)
    seconds, objectives = [], []
    for b_eq, b_ub in rhs_list:
        lo = np.concatenate([b_eq, np.full(mu, -INF)])
        hi = np.concatenate([b_eq, b_ub])
        t0 = time.perf_counter()
        h.changeRowsBounds(me + mu, rows, lo, hi)
        h.run()
        t1 = time.perf_counter()
        seconds.append(t1 - t0)
        ok = h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        objectives.append(h.getInfo().objective_function_value if ok else math.nan)
    return np.array(seconds), np.array(objectives)


def time_ours(mat, rhs_list, warm):
    ws = _core.LpWorkspace()
    B_eq = np.array([r[0] for r in rhs_list])
    B_ub = np.array([r[1] for r in rhs_list])
    out = ws.solve_batch(
        mat["c"], mat["A_eq"], B_eq, mat["A_ub"], B_ub, mat["lower"], mat["upper"], warm_start=warm
    )
    obj = np.where(np.array(out["status"]) == "optimal", out["objective"], math.nan)
    return out["seconds"], obj, out["iterations"]


def time_cases(cases, repeat=3, highs=True):
    """Time each case with ours cold, ours warm and HiGHS; best of `repeat`
    per LP.  Returns a dict of median microseconds per LP and checks that the
    three agree on the objective."""
    cold_t, warm_t, highs_t = [], [], []
    cold_it, warm_it = [], []
    mismatches = 0
    for mat, rhs_list in cases:
        best_cold = best_warm = best_highs = None
        for _ in range(repeat):
            tc, oc, ic = time_ours(mat, rhs_list, warm=False)
            tw, ow, iw = time_ours(mat, rhs_list, warm=True)
            best_cold = tc if best_cold is None else np.minimum(best_cold, tc)
            best_warm = tw if best_warm is None else np.minimum(best_warm, tw)
            if highs:
                th, oh = time_highs(mat, rhs_list)
                best_highs = th if best_highs is None else np.minimum(best_highs, th)
        cold_t.extend(best_cold)
        warm_t.extend(best_warm[1:])  # the first solve of a matrix is cold
        cold_it.extend(ic)
        warm_it.extend(iw[1:])
        ref = oh if highs else oc
        for a, b in ((oc, ref), (ow, ref)):
            both = np.isfinite(a) & np.isfinite(b)
            mismatches += int(np.sum(np.abs(a[both] - b[both]) > 1e-7 * np.maximum(1, np.abs(b[both]))))
            mismatches += int(np.sum(np.isfinite(a) != np.isfinite(b)))
        if highs:
            highs_t.extend(best_highs[1:])
    us = 1e6
    result = dict(
        lps=len(cold_t),
        cold_us=statistics.median(cold_t) * us,
        warm_us=statistics.median(warm_t) * us,
        cold_pivots=float(np.mean(cold_it)),
        warm_pivots=float(np.mean(warm_it)),
        mismatches=mismatches,
    )
    if highs:
        result["highs_us"] = statistics.median(highs_t) * us
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="a short run (5 matrices)")
    ap.add_argument("--matrices", type=int, default=None, help="number of matrices (default 60)")
    ap.add_argument("--rhs", type=int, default=66, help="right-hand sides per matrix")
    ap.add_argument("--seed", type=int, default=2003)
    args = ap.parse_args()
    k = args.matrices or (5 if args.quick else 60)
    rng = np.random.default_rng(args.seed)
    cases = [subproblem2_case(rng, args.rhs) for _ in range(k)]
    r = time_cases(cases, repeat=1 if args.quick else 3)
    print(f"{r['lps']} LPs (11 variables, 9 equality + 8 inequality rows), {k} matrices x {args.rhs} rhs")
    print(f"  ours cold : {r['cold_us']:8.2f} us/LP  ({r['cold_pivots']:.1f} pivots)")
    print(f"  ours warm : {r['warm_us']:8.2f} us/LP  ({r['warm_pivots']:.1f} pivots)")
    print(f"  highspy   : {r['highs_us']:8.2f} us/LP  (model built once, rhs changed)")
    print(f"  highspy/ours cold = {r['highs_us'] / r['cold_us']:.1f}x, highspy/ours warm = {r['highs_us'] / r['warm_us']:.1f}x")
    print(f"  objective mismatches vs highspy: {r['mismatches']}")


if __name__ == "__main__":
    main()
