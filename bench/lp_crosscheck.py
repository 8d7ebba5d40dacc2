#!/usr/bin/env python3
"""graspopt's dense simplex (the vertex LP's solver, cpp/src/lp.cpp) against
HiGHS on many random LPs: feasible, degenerate, redundant (consistent and
inconsistent), infeasible, unbounded and badly scaled (rows times 1e-6 ... 1e6),
of the sizes the grasp search meets and a few of about 60 x 60.

For each LP: the same status as HiGHS, and when optimal the same objective to
--rtol relative (|ours - HiGHS| <= rtol * max(1, |HiGHS|)) and our x within
the constraints (1e-7 of each row's scale). The generators and the checks are
tests/test_lp_highs.py's (tests/test_lp_crosscheck.py runs a small sample of
this in pytest).

    python3 bench/lp_crosscheck.py --count 100000 [--seed S] [--jobs 2]

Prints the instances by kind and status, the mismatches (each with its kind,
seed and index, so it can be replayed: --replay KIND SEED INDEX) and the time;
exit status 1 when any LP mismatches.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from graspopt import _core  # noqa: E402
from highs_reference import solve_lp  # noqa: E402
from test_lp_highs import KINDS, check_feasible, random_case  # noqa: E402

# HiGHS at 1e-10 feasibility: at its default 1e-7 its objective may be 1e-8 off (one LP in 100,000 was).
HIGHS_TOLERANCE = 1e-10

LARGE_EVERY = 50  # one LP in this many is of the large size


def one(kind: str, seed: int, index: int, rtol: float):
    """(status, None) when ours agrees with HiGHS, else (status, what differs)."""
    rng = np.random.default_rng([seed, KINDS.index(kind), index])
    size = "large" if index % LARGE_EVERY == LARGE_EVERY - 1 else "small"
    lp, ref = random_case(rng, kind, size)
    ours = _core.lp_solve(*lp)
    try:
        status, objective, _ = solve_lp(*ref, tolerance=HIGHS_TOLERANCE)
    except AssertionError as e:  # HiGHS itself ends without a verdict ("Unknown"): nothing to compare with
        return "undecided by HiGHS", f"HiGHS: {e} (ours: {ours['status']})"
    if ours["status"] != status:
        return status, f"status: ours {ours['status']}, HiGHS {status}"
    if status == "optimal":
        if not abs(ours["objective"] - objective) <= rtol * max(1.0, abs(objective)):
            return status, f"objective: ours {ours['objective']!r}, HiGHS {objective!r}"
        try:
            check_feasible(ours["x"], *lp[1:])
        except AssertionError as e:
            return status, f"x infeasible: {e}"
    return status, None


def _chunk(job):
    kind, seed, start, stop, rtol = job
    seen, bad = Counter(), []
    for i in range(start, stop):
        status, problem = one(kind, seed, i, rtol)
        seen[status] += 1
        if problem:
            bad.append((kind, seed, i, problem))
    return kind, seen, bad


def crosscheck(count: int, seed: int = 0, rtol: float = 1e-9, jobs: int = 1, chunk: int = 500, log=None):
    """Run `count` LPs spread evenly over the kinds; returns (per kind Counter of statuses, mismatches).
    `log`: a file told, after each chunk, how many LPs are done and how many mismatched so far."""
    per_kind = [count // len(KINDS) + (k < count % len(KINDS)) for k in range(len(KINDS))]
    # Chunks of every kind in turn, so that a run cut short has covered every kind alike.
    work = sorted([(kind, seed, s, min(s + chunk, n), rtol)
                   for kind, n in zip(KINDS, per_kind) for s in range(0, n, chunk)], key=lambda w: (w[2], KINDS.index(w[0])))
    seen = {kind: Counter() for kind in KINDS}
    bad = []
    if jobs > 1:
        with multiprocessing.get_context("spawn").Pool(jobs) as pool:
            results = pool.imap_unordered(_chunk, work)
            for kind, s, b in results:
                seen[kind].update(s)
                bad.extend(b)
                if log:
                    done = sum(sum(c.values()) for c in seen.values())
                    log.write(f"{time.strftime('%H:%M:%S')} {done} LPs done, {len(bad)} listed\n")
                    log.flush()
    else:
        for job in work:
            kind, s, b = _chunk(job)
            seen[kind].update(s)
            bad.extend(b)
    return seen, sorted(bad)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--count", type=int, default=100_000, help="LPs in all (default 100000)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--rtol", type=float, default=1e-9, help="objective tolerance, relative (default 1e-9)")
    p.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    p.add_argument("--log", metavar="FILE", help="append progress after each chunk of 500 LPs")
    p.add_argument("--replay", nargs=3, metavar=("KIND", "SEED", "INDEX"), help="run one LP and print the verdict")
    a = p.parse_args(argv)
    if a.replay:
        kind, seed, index = a.replay[0], int(a.replay[1]), int(a.replay[2])
        print(one(kind, seed, index, a.rtol))
        return 0
    t0 = time.monotonic()
    with open(a.log, "a") if a.log else open(os.devnull, "w") as log:
        seen, bad = crosscheck(a.count, a.seed, a.rtol, a.jobs, log=log)
    seconds = time.monotonic() - t0
    total = sum(sum(c.values()) for c in seen.values())
    print(f"graspopt dense simplex vs HiGHS: {total:,} random LPs, seed {a.seed}, objective rtol {a.rtol:g}")
    for kind in KINDS:
        statuses = ", ".join(f"{s} {n:,}" for s, n in sorted(seen[kind].items()))
        print(f"  {kind:24s} {sum(seen[kind].values()):>8,}  ({statuses})")
    undecided = [b for b in bad if b[3].startswith("HiGHS:")]
    bad = [b for b in bad if not b[3].startswith("HiGHS:")]
    print(f"  mismatches: {len(bad)}; HiGHS without a verdict (not compared): {len(undecided)}")
    for kind, seed, i, problem in undecided[:20] + bad[:50]:
        print(f"    --replay {kind} {seed} {i}: {problem}")
    print(f"  {seconds:.1f} s ({a.jobs} process{'es' if a.jobs != 1 else ''})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
