"""Threads on a shared machine: the paper's cases solved on 1 and on 2 threads while 0, 1 or 2 other
processes keep a core busy each (a busy loop in a child process), and `threads = 8` (more threads than
cores) beside them. The figure that matters is the ratio of the 2-thread time to the 1-thread time under
the same load (target: at most 1.1 with competitors; below 1, a speed-up, on an idle machine).

    python3 bench/bench_threads.py [--quick] [--repeats N]

Solves run in this process, one after another, 1 and 2 threads alternating so that both see the same
moments of the machine; each figure is the median over the repeats, with min-max.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE1, CASE2, PYTHON, Table, machine, retry_import, spread  # noqa: E402

BUSY = "while True: pass"


def solve_seconds(graspopt, scenario, threads: int) -> tuple[float, float]:
    t = time.perf_counter()
    r = graspopt.solve(scenario, threads=threads)
    return time.perf_counter() - t, r.rho


def measure(graspopt, scenario, competitors: int, repeats: int, thread_counts) -> dict:
    busy = [subprocess.Popen([PYTHON, "-c", BUSY]) for _ in range(competitors)]
    try:
        time.sleep(0.3 if competitors else 0.0)  # the busy loops running before the first solve
        times = {n: [] for n in thread_counts}
        rhos = set()
        for _ in range(repeats):
            for n in thread_counts:
                seconds, rho = solve_seconds(graspopt, scenario, n)
                times[n].append(seconds)
                rhos.add(rho)
        return {"times": times, "rhos": rhos}
    finally:
        for p in busy:
            p.kill()
            p.wait()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="Case I only, 5 repeats")
    ap.add_argument("--repeats", type=int, default=None, help="solves per thread count and load (default 11)")
    a = ap.parse_args(argv)
    repeats = a.repeats or (5 if a.quick else 11)
    graspopt = retry_import()
    cases = [("Case I", CASE1)] + ([] if a.quick else [("Case II", CASE2)])
    print("\n".join(machine()))
    table = Table("threads on a shared machine: solve time, 1 thread against 2 and 8")
    same = True
    for name, path in cases:
        scenario = graspopt.load(str(path))
        graspopt.solve(scenario, threads=1)  # warm: the first solve pays the allocations
        for competitors in (0, 1, 2):
            m = measure(graspopt, scenario, competitors, repeats, (1, 2, 8))
            same &= len(m["rhos"]) == 1
            t1 = spread(m["times"][1])
            for n in (1, 2, 8):
                med, lo, hi = spread(m["times"][n])
                ratio = f"{med / t1[0]:.2f}x 1 thread" if n > 1 else ""
                target = "" if n == 1 else ("< 1 (speed-up)" if competitors == 0 and n == 2 else "<= 1.1x")
                table.row(f"{name}, {competitors} busy, {n} thread{'s' if n > 1 else ''}", med * 1e3, lo * 1e3,
                          hi * 1e3, "ms", target, ratio)
    table.note(f"{repeats} solves per row; rho identical over every run, load and thread count: {same}")
    print(table.render())
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
