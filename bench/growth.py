#!/usr/bin/env python3
"""Growth: Case II with the base grid and the candidate contact points refined.

Sizes (base grid step, candidate points per vertical side):
  (0.005,  20)   441 bases x 40 x 39 point pairs   =    687,960 candidates (the paper's)
  (0.005,  28)   441 x 56 x 55                     =  1,358,280  (~2x)
  (0.0025, 20)  1681 x 40 x 39                     =  2,622,360  (~3.8x)
  (0.0025, 28)  1681 x 56 x 55                     =  5,177,480  (~7.5x)
  (0.0025, 40)  1681 x 80 x 79                     = 10,623,920  (~15.4x)
Each is Case II's file (tomllib) with `search.base_x/base_y.step` and
`object.candidates.vertical_sides` changed, built with graspopt.build.
Solved with 1 thread; the growth exponent is the least-squares slope of
log(figure) against log(candidates).
"""

from __future__ import annotations

import copy
import math
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE2, OUT, Table, retry_import, spread  # noqa: E402

SIZES = [(0.005, 20), (0.005, 28), (0.0025, 20), (0.0025, 28), (0.0025, 40)]


def scenario(base_step, per_side):
    g = retry_import()
    with open(CASE2, "rb") as f:
        d = tomllib.load(f)
    d = copy.deepcopy(d)
    d["search"]["base_x"]["step"] = base_step
    d["search"]["base_y"]["step"] = base_step
    d["object"]["candidates"] = {"vertical_sides": per_side}
    d["name"] = f"paper-case2-grid{base_step}-pts{per_side}"
    return g.build(d)


def slope(x, y):
    lx, ly = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    return float(np.polyfit(lx, ly, 1)[0])


def run(quick=False):
    g = retry_import()
    sizes = SIZES[:3] if quick else SIZES
    repeats = 1 if quick else 3
    rows = []
    for step, n in sizes:
        s = scenario(step, n)
        sec, s1, lp = [], [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = g.solve(s, threads=1)
            sec.append(time.perf_counter() - t0)
            s1.append(r.stats["step1_seconds"])
            lp.append(r.stats["search_seconds"])
        st = r.stats
        V = sum(len(s.sets.accelerations[p]) * len(s.sets.wrenches[p]) for p in range(len(s.poses)))
        rows.append(dict(step=step, n=n, V=V, candidates=st["candidates"], feasible=st["feasible"], lps=st["lp_solves"],
                         seconds=spread(sec), step1=spread(s1), search=spread(lp), rho=r.rho))

    cand = [r["candidates"] for r in rows]
    t_med = [r["seconds"][0] for r in rows]
    k_time = slope(cand, t_med)
    k_step1 = slope(cand, [r["step1"][0] for r in rows])
    k_search = slope(cand, [r["search"][0] for r in rows])
    k_lps = slope(cand, [r["lps"] for r in rows])
    k_feas = slope(cand, [r["feasible"] for r in rows])
    k_lps_f = slope([r["feasible"] for r in rows], [r["lps"] for r in rows])

    t = Table("Growth: Case II refined (1 thread)")
    for r in rows:
        tag = f"grid {r['step']}, {r['n']}/side: {r['candidates']:,} cand ({r['candidates'] / cand[0]:.1f}x)"
        t.row(f"{tag}: solve", *(x * 1e3 for x in r["seconds"]), "ms")
        t.row(f"  step 1 / LP work", f"{r['step1'][0] * 1e3:.0f} / {r['search'][0] * 1e3:.0f}", unit="ms")
        t.row(f"  feasible F / LPs / LPs per F", f"{r['feasible']:,} / {r['lps']:,} / {r['lps'] / r['feasible']:.2f}")
        t.row(f"  time per candidate", r["seconds"][0] / r["candidates"] * 1e9, unit="ns")
    lin = "met" if k_time <= 1.1 else "MISSED"
    t.row("growth exponent: solve time vs candidates", k_time, unit="", target="~1 (linear)",
          verdict=f"{lin} (slope {k_time:.2f})")
    t.row("growth exponent: step 1 time vs candidates", k_step1)
    t.row("growth exponent: LP work time vs candidates", k_search)
    t.row("growth exponent: LPs vs candidates", k_lps)
    t.row("growth exponent: feasible vs candidates", k_feas)
    t.row("growth exponent: LPs vs feasible", k_lps_f)
    t.note(f"{repeats} repeat(s) per size; exponent k in figure ~ candidates^k, a least-squares fit of the "
           f"log-log points (medians); {'first 3 sizes only (--quick); ' if quick else ''}figure: bench/out/growth.png.")
    t.note("optimum rho per size: " + ", ".join(f"{r['rho']:.4f}" if r["rho"] is not None else "-" for r in rows))
    ns = [r["seconds"][0] / r["candidates"] * 1e9 for r in rows]
    t.note(f"How the cost grows: time ~ candidates^{k_time:.2f} (step 1 ^{k_step1:.2f}, LP work ^{k_search:.2f}); "
           f"time per candidate {ns[0]:.0f} ns at 1x, {ns[-1]:.0f} ns at {cand[-1] / cand[0]:.1f}x. "
           f"F grows ^{k_feas:.2f} (in proportion), LPs only ^{k_lps:.2f}: LPs per feasible candidate fall from "
           f"{rows[0]['lps'] / rows[0]['feasible']:.2f} to {rows[-1]['lps'] / rows[-1]['feasible']:.2f} as the fixed "
           f"V = {rows[0]['V']:,} vertex LPs of the optimum are spread over more candidates; "
           f"LPs / (F + V) = {rows[0]['lps'] / (rows[0]['feasible'] + rows[0]['V']):.2f} ... "
           f"{rows[-1]['lps'] / (rows[-1]['feasible'] + rows[-1]['V']):.2f}.")
    png = plot(rows, k_time, k_lps)
    t.note(f"wrote {png}")
    return t, dict(rows=rows, k_time=k_time, k_lps=k_lps)


def plot(rows, k_time, k_lps):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    OUT.mkdir(parents=True, exist_ok=True)
    cand = np.array([r["candidates"] for r in rows], float)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    med = np.array([r["seconds"][0] for r in rows])
    lo = med - np.array([r["seconds"][1] for r in rows])
    hi = np.array([r["seconds"][2] for r in rows]) - med
    ax[0].errorbar(cand, med, yerr=[lo, hi], fmt="o-", label=f"solve (slope {k_time:.2f})")
    ax[0].plot(cand, [r["step1"][0] for r in rows], "s--", label="step 1")
    ax[0].plot(cand, [r["search"][0] for r in rows], "^--", label="LP work")
    ax[0].plot(cand, med[0] * cand / cand[0], "k:", label="linear from the first size")
    ax[0].set(xscale="log", yscale="log", xlabel="candidates", ylabel="seconds (median, 1 thread)",
              title="Case II refined: time")
    ax[1].plot(cand, [r["lps"] for r in rows], "o-", label=f"LPs solved (slope {k_lps:.2f})")
    ax[1].plot(cand, [r["feasible"] for r in rows], "s--", label="feasible candidates F")
    ax[1].plot(cand, [r["feasible"] + r["V"] for r in rows], "k:", label="floor F + V")
    ax[1].set(xscale="log", yscale="log", xlabel="candidates", ylabel="count", title="Case II refined: LPs")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    path = OUT / "growth.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(run("--quick" in sys.argv)[0].render())
