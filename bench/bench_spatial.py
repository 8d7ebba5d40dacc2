#!/usr/bin/env python3
"""The spatial problem at size: examples/allegro-box.toml on one thread
(issue 15's performance target), and its growth in candidates.

    python3 bench/bench_spatial.py           # 3 solves of the example, growth over 2..5 points per face side
    python3 bench/bench_spatial.py --quick   # 1 solve, growth over 2..4

The example is solved by the command line in a child process,
`python -m graspopt solve examples/allegro-box.toml --threads 1 --out TMP
--quiet`, so that its peak memory is that process's (ru_maxrss, through GNU
time when present: bench/common.py's run_child). Its figures come from the
result.json it writes (stats): candidates, feasible F, LPs, the solve's
seconds and step 1's seconds (stats.step1_seconds: every finger track and
the candidates' verdicts, of stats.seconds). V = the vertices of one
candidate, sum over the poses of |RAS| x |REFS| (6 x 6 x 7 = 252): the
target is LPs <= 1.5 (F + V), solve <= 30 s, peak RSS <= 2 GB.

The growth study builds the example with `object.candidates.per_side` =
2, 3, 4, 5 (24, 54, 96, 150 points; the same 4 palms, poses and sets) and
solves each in this process (graspopt.solve, threads=1); the exponent k in
time ~ candidates^k is the least-squares slope of the log-log points
(k <= 1: linear or better, the target). Everything printed is measured in
the one run.
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import PYTHON, ROOT, Table, machine, retry_import, rss_method, run_child, spread, verdict  # noqa: E402

EXAMPLE = ROOT / "examples" / "allegro-box.toml"
TIME_TARGET = 30.0  # s, one thread
RSS_TARGET = 2048.0  # MB
LP_FACTOR = 1.5  # LPs <= 1.5 (F + V)


def vertices(s) -> int:
    return sum(len(s.sets.accelerations[p]) * len(s.sets.wrenches[p]) for p in range(len(s.poses)))


def solve_example(repeats: int) -> dict:
    runs = []
    with tempfile.TemporaryDirectory(prefix="bench-spatial-") as tmp:
        for k in range(repeats):
            out = Path(tmp) / f"out{k}"
            argv = [PYTHON, "-m", "graspopt", "solve", str(EXAMPLE), "--threads", "1", "--out", str(out), "--quiet"]
            wall, rss, _ = run_child(argv)
            data = json.loads((out / "result.json").read_text())
            runs.append(dict(wall=wall, rss=rss, stats=data["stats"], status=data["status"], rho=data["rho"],
                             optimum=data.get("optimum_index")))
    return dict(runs=runs, argv=" ".join(["python -m graspopt solve", str(EXAMPLE.relative_to(ROOT)),
                                          "--threads 1 --out TMP --quiet"]))


def growth(sides) -> list[dict]:
    g = retry_import()
    base = tomllib.loads(EXAMPLE.read_text())
    rows = []
    for n in sides:
        d = copy.deepcopy(base)
        d["object"]["candidates"] = {"per_side": n}
        d["name"] = f"allegro-box-{n}"
        s = g.build(d)
        t0 = time.perf_counter()
        r = g.solve(s, threads=1)
        wall = time.perf_counter() - t0
        st = r.stats
        rows.append(dict(n=n, points=len(s.object.candidates), candidates=st["candidates"], feasible=st["feasible"],
                         lps=st["lp_solves"], seconds=st["seconds"], step1=st["step1_seconds"], wall=wall,
                         V=vertices(s), status=r.status, rho=r.rho))
    return rows


def slope(x, y) -> float:
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="one solve of the example, growth over 2..4 per side")
    args = ap.parse_args()
    repeats = 1 if args.quick else 3
    sides = [2, 3, 4] if args.quick else [2, 3, 4, 5]
    g = retry_import()
    print("\n".join(machine()), "\n", flush=True)

    s = g.load(str(EXAMPLE))
    V = vertices(s)
    ex = solve_example(repeats)
    runs = ex["runs"]
    st = runs[0]["stats"]
    same = all(r["optimum"] == runs[0]["optimum"] and r["rho"] == runs[0]["rho"] and r["status"] == runs[0]["status"]
               for r in runs)
    F, lps, cand = st["feasible"], st["lp_solves"], st["candidates"]
    seconds = spread(r["stats"]["seconds"] for r in runs)
    walls = spread(r["wall"] for r in runs)
    step1 = spread(r["stats"]["step1_seconds"] for r in runs)
    share = spread(r["stats"]["step1_seconds"] / r["stats"]["seconds"] for r in runs)
    rss = spread(r["rss"] for r in runs)
    lp_bound = LP_FACTOR * (F + V)

    t = Table(f"Spatial: examples/allegro-box.toml, 1 thread ({repeats} solve(s))")
    t.row("candidates", cand, target=">= 10,000,000", verdict=verdict(cand, 10**7, smaller_is_better=False))
    t.row("status / rho (N·m)", f"{runs[0]['status']} / {runs[0]['rho']:.6f}", target="optimal, feasible")
    t.row("feasible candidates F", F)
    t.row("V = poses x RAS x REFS", V, target="(6 x 6 x 7)")
    t.row("LPs solved", lps, target=f"<= 1.5 (F + V) = {lp_bound:,.0f}", verdict=verdict(lps, lp_bound))
    t.row("solve (stats.seconds)", *seconds, unit="s", target=f"<= {TIME_TARGET:.0f} s",
          verdict=verdict(seconds[0], TIME_TARGET))
    t.row("  step 1 (stats.step1_seconds)", *step1, unit="s")
    t.row("  step 1's share of the solve", *(100 * x for x in share), unit="%")
    t.row("  time per candidate", seconds[0] / cand * 1e9, unit="ns")
    t.row("  time per feasible candidate", seconds[0] / max(F, 1) * 1e6, unit="µs")
    t.row("whole command (wall, child process)", *walls, unit="s")
    t.row("peak RSS of the command", *rss, unit="MB", target=f"<= {RSS_TARGET:.0f} MB",
          verdict=verdict(rss[0], RSS_TARGET))
    t.note(f"command: {ex['argv']}; the same optimum, rho and status in every run: {same}; "
           f"optimum index {runs[0]['optimum']}.")
    t.note(rss_method())
    print(t.render(), flush=True)

    rows = growth(sides)
    k_time = slope([r["candidates"] for r in rows], [r["seconds"] for r in rows])
    k_step1 = slope([r["candidates"] for r in rows], [r["step1"] for r in rows])
    k_feasible = slope([r["candidates"] for r in rows], [max(r["feasible"], 1) for r in rows])
    k_lps = slope([max(r["feasible"], 1) for r in rows], [max(r["lps"], 1) for r in rows])
    gt = Table("Spatial growth: allegro-box with per_side = " + ", ".join(map(str, sides)) + " (1 thread, 1 solve each)")
    for r in rows:
        gt.row(f"{r['n']}/side ({r['points']} points): {r['candidates']:,} candidates: solve", r["seconds"], unit="s")
        gt.row(f"  step 1 / its share", f"{r['step1']:.2f} s / {100 * r['step1'] / r['seconds']:.0f}%")
        gt.row(f"  F / LPs / 1.5 (F + V)", f"{r['feasible']:,} / {r['lps']:,} / {LP_FACTOR * (r['feasible'] + r['V']):,.0f}",
               verdict=verdict(r["lps"], LP_FACTOR * (r["feasible"] + r["V"])))
        gt.row(f"  time per candidate", r["seconds"] / r["candidates"] * 1e9, unit="ns")
        gt.row(f"  status / rho", f"{r['status']} / {r['rho']:.6f}" if r["rho"] is not None else r["status"])
    gt.row("growth exponent: solve time vs candidates", k_time, target="<= 1 (linear or better)",
           verdict=f"{'met' if k_time <= 1.0 else 'MISSED'} (slope {k_time:.2f})")
    gt.row("growth exponent: step 1 time vs candidates", k_step1)
    gt.row("growth exponent: feasible vs candidates", k_feasible)
    gt.row("growth exponent: LPs vs feasible", k_lps)
    gt.note("k in figure ~ candidates^k: least-squares slope of log figure against log candidates. Candidates grow "
            "as points^4 but step 1's work as the finger tracks, palms x fingers x points: per finger, not per "
            "candidate; the LPs follow F.")
    print(gt.render(), flush=True)


if __name__ == "__main__":
    main()
