#!/usr/bin/env python3
"""Benchmark the continuous refinement of the grid optimum (issue 16).

Not a test.  For each paper case: solve on the grid, then refine with
LD_SLSQP (the default), LD_MMA and LN_COBYLA from the same start, and print
evaluations, time, ρ_grid, ρ_refined and ρ_grid / ρ_refined.  Then the
gradient's cost: the median time of RefineProblem.value(θ, gradient=True)
against value(θ, gradient=False) at the grid optimum (target ≤ 2×).

The spatial line ("case1-3d"): the paper's Case I as a spatial file on the
3 × 3 bases around its optimum (tests/test_spatial_results.py's
small_spatial, the aligned 4-sided pyramid), refined with SLSQP only: its
out-of-plane parameters are pinned, so it must reach the planar Case I's
refined ρ.

Usage:  python3 bench/bench_refine.py [--repeats R] [--algorithms slsqp mma cobyla]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE1, CASE2, retry_import  # noqa: E402

graspopt = retry_import()


def timed(fn, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="repeats of each value timing (median quoted)")
    ap.add_argument("--algorithms", nargs="+", default=["slsqp", "mma", "cobyla"], help="optimisers to run")
    args = ap.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from test_spatial_results import small_spatial  # noqa: E402  (the spatial Case I's description)
    import tempfile
    spatial_path = Path(tempfile.mkdtemp(prefix="bench_refine_")) / "case1-3d.toml"
    spatial_path.write_text(graspopt.dump(small_spatial(4)))
    print(f"{'case':8} {'algorithm':9} {'evals':>5} {'infeas':>6} {'seconds':>8} {'rho_grid':>10} {'rho_refined':>11}"
          f" {'grid/refined':>12}  stop")
    ratios = []
    for name, path in (("case1", CASE1), ("case2", CASE2), ("case1-3d", spatial_path)):
        sc = graspopt.load_file(str(path)).scenario
        result = graspopt.solve(sc)
        for algorithm in args.algorithms if name != "case1-3d" else ["slsqp"]:
            r = graspopt.refine(sc, result, algorithm=algorithm)
            print(f"{name:8} {algorithm:9} {r.evaluations:5d} {r.infeasible_evaluations:6d} {r.seconds:8.3f}"
                  f" {r.grid_rho:10.6f} {r.rho:11.6f} {r.grid_rho / r.rho:12.6f}  {r.stop_reason}"
                  + ("" if r.refined else f"  (not refined: {r.reason})"))
            if algorithm == "slsqp" and r.refined:
                g = r.grasp
                d = 3 if name == "case1-3d" else 2
                print(f"{'':8} refined base ({', '.join(f'{x:.6f}' for x in g.base[:d])}), contacts "
                      + ", ".join("(" + ", ".join(f"{x:.6f}" for x in c.point[:d]) + ")" for c in g.contacts)
                      + (f"; fixed: {', '.join(r.fixed)}" if r.fixed else ""))
        problem = graspopt.RefineProblem(sc, result.optimum)
        pinned = problem.value(problem.start, True)["pinned"]
        for k in reversed(pinned):  # as refine() holds them: the gradient's cost over the moving parameters
            problem.fix(k)
        theta = problem.start
        t_value, _ = timed(lambda: problem.value(theta, False), args.repeats)
        t_grad, _ = timed(lambda: problem.value(theta, True), args.repeats)
        ratios.append((name, t_value, t_grad))
    print()
    print(f"{'case':8} {'value s':>9} {'value+grad s':>12} {'ratio':>6}  target <= 2x")
    for name, tv, tg in ratios:
        print(f"{name:8} {tv:9.4f} {tg:12.4f} {tg / tv:6.2f}  {'met' if tg / tv <= 2.0 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
