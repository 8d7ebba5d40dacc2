#!/usr/bin/env python3
"""The paper's Case I and Case II end to end, LP counts, peak memory and the
command line's whole-process cost.

Timing (in process): t_load = graspopt.load(file) (TOML -> Scenario),
then graspopt.solve(scenario, threads=N); its stats split it into step 1
(step1_seconds: feasibility and finger mechanics of every candidate), LP work
(search_seconds: the branch and bound — vertex LPs, their matrices, bounds;
of it refine_seconds, the best-first refinement, which is sequential but
for the full sweep of the few candidates it evaluates, the optimum among
them) and the rest (the solve's wall time in Python minus both: freeing the
search's tracks, building the result, the binding).

LPs: lp_solves against the floor F + V (F feasible candidates each need at
least one LP; the optimum needs all V = sum over poses of l_a * l_e vertex
LPs, which the search solves in its evaluation of the optimum) and against
exhaustive search (solve(exhaustive=True): every feasible
candidate at every vertex, bar those stopped by an infeasible LP).

Memory and start-up: child processes of the real interpreter
(common.PYTHON), wall time around Popen..wait4 and the child's ru_maxrss.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE1, CASE2, PYTHON, Table, retry_import, rss_method, run_children, spread, verdict  # noqa: E402

TARGET_SOLVE_MS = {"I": 50.0, "II": 200.0}


def vertex_count(s):
    return sum(len(s.sets.accelerations[p]) * len(s.sets.wrenches[p]) for p in range(len(s.poses)))


def time_cases(paths, repeats, thread_counts=(1, 2)):
    """Rows per case and thread count. Cases and thread counts alternate run
    by run, so that the machine's drift (it is shared, and slows down for
    seconds at a time) falls on all of them alike."""
    g = retry_import()
    rows = {(name, n): [] for name in paths for n in thread_counts}
    scenarios = {}
    for _ in range(repeats):
        for name, path in paths.items():
            for threads in thread_counts:
                t0 = time.perf_counter()
                s = g.load(str(path))
                t1 = time.perf_counter()
                r = g.solve(s, threads=threads)
                t2 = time.perf_counter()
                st = r.stats
                scenarios[name] = s
                rows[(name, threads)].append(dict(
                    load=t1 - t0, solve=t2 - t1, total=t2 - t0, step1=st["step1_seconds"], lp=st["search_seconds"],
                    rest=(t2 - t1) - st["step1_seconds"] - st["search_seconds"], refine=st["refine_seconds"],
                    stats=st, index=r.optimum_index,
                    rho=r.rho, status=r.status))
    return scenarios, rows


# Two processes at once, each solving on one thread, against one alone: what
# two cores of this machine give to perfectly parallel work at that moment.
CEILING_CODE = ("import graspopt, sys, time; s = graspopt.load(sys.argv[1]); graspopt.solve(s, threads=1); "
                "t = time.perf_counter(); [graspopt.solve(s, threads=1) for _ in range(int(sys.argv[2]))]; "
                "print(time.perf_counter() - t)")


def parallel_ceiling(path, solves, repeats):
    import subprocess
    ratios = []
    for _ in range(repeats):
        argv = [PYTHON, "-c", CEILING_CODE, str(path), str(solves)]
        alone = float(subprocess.run(argv, capture_output=True, text=True, check=True).stdout)
        pair = [subprocess.Popen(argv, stdout=subprocess.PIPE, text=True) for _ in range(2)]
        both = max(float(p.communicate()[0]) for p in pair)
        ratios.append(2.0 * alone / both)
    return ratios


def run(quick=False):
    g = retry_import()
    repeats = 3 if quick else 15
    tables, data = [], {}
    timing = Table("End to end: scenario file -> result (in process)")
    lps = Table("LPs solved (branch and bound) vs the floor F + V and exhaustive search")
    scenarios, timed = time_cases({"I": CASE1, "II": CASE2}, repeats)
    for name, path in (("I", CASE1), ("II", CASE2)):
        s = scenarios[name]
        per_thread = {n: timed[(name, n)] for n in (1, 2)}
        for threads in (1, 2):
            rows = per_thread[threads]
            ms = lambda k: spread([r[k] * 1e3 for r in rows])  # noqa: E731
            tag = f"Case {name}, {threads} thread{'s' if threads > 1 else ''}"
            timing.row(f"{tag}: file -> result", *ms("total"), "ms")
            timing.row(f"{tag}:   load (TOML -> Scenario)", *ms("load"), "ms")
            m = ms("solve")
            if threads == 1:
                timing.row(f"{tag}:   solve (loaded -> result)", *m, "ms", f"<= {TARGET_SOLVE_MS[name]:.0f} ms",
                           verdict(m[0], TARGET_SOLVE_MS[name]))
            else:
                timing.row(f"{tag}:   solve (loaded -> result)", *m, "ms")
            timing.row(f"{tag}:     step 1", *ms("step1"), "ms")
            timing.row(f"{tag}:     LP work (branch and bound)", *ms("lp"), "ms")
            timing.row(f"{tag}:       of which the best-first refinement", *ms("refine"), "ms")
            timing.row(f"{tag}:     rest (freeing, result, binding)", *ms("rest"), "ms")
        one, two = per_thread[1], per_thread[2]
        same = all((r["index"], r["rho"], r["status"]) == (one[0]["index"], one[0]["rho"], one[0]["status"])
                   for r in one + two)
        lp_counts = {r["stats"]["lp_solves"] for r in one + two}
        speed = [a["solve"] / b["solve"] for a, b in zip(one, two)]
        med_speed = spread([r["solve"] for r in one])[0] / spread([r["solve"] for r in two])[0]
        target = ">= 1.8x" if name == "II" else ""
        v = verdict(med_speed, 1.8, smaller_is_better=False) if name == "II" else ""
        timing.row(f"Case {name}: speed-up 2 threads vs 1 (solve)", med_speed, min(speed), max(speed), "x",
                   target + (" same result" if target else ""),
                   f"{v}; result {'identical' if same else 'DIFFERS'}" if v else "")
        timing.row(f"Case {name}:   the same, median of back-to-back pairs", *spread(speed), "x")
        if name == "II":
            ceiling = parallel_ceiling(path, 3 if quick else 10, 2 if quick else 3)
            timing.row("Case II: the machine's ceiling (two 1-thread solves at once vs one)", *spread(ceiling), "x")
            timing.row("Case II: speed-up as a share of the ceiling", med_speed / spread(ceiling)[0], unit="x")
            timing.note("The ceiling: two processes each solving Case II on one thread, against one process "
                        "alone; perfectly parallel work gets this, so it bounds what 2 threads can give. "
                        "1.8x asks for 1.8 / ceiling of it.")
            t1, r1, r2 = (spread([r[k] for r in rows])[0] for rows, k in ((one, "solve"), (one, "refine"), (two, "refine")))
            bound = t1 / (r2 + (t1 - r1) / spread(ceiling)[0])
            timing.row("Case II: Amdahl estimate from the sequential refinement (see below)", bound, unit="x")
            timing.note("The Amdahl estimate: the best-first refinement is sequential whatever the thread count (a "
                        "helper makes its LP blocks beside it, and the full sweep of the optimum in it runs on both threads); were everything "
                        "else parallel at the machine's ceiling c, 2 threads would take refine_2 + (solve_1 - "
                        "refine_1) / c (medians). The ceiling is measured at another moment than the solves, so on "
                        "a noisy machine the two can disagree.")
        timing.note(f"Case {name}: optimum index {one[0]['index']}, rho {one[0]['rho']:.6f}, "
                    f"identical over all runs and thread counts: {'yes' if same else 'NO'}; "
                    f"lp_solves over runs: {sorted(lp_counts)}.")

        st = one[0]["stats"]
        F, V = st["feasible"], vertex_count(s)
        floor = F + V
        lps.row(f"Case {name}: candidates", st["candidates"])
        lps.row(f"Case {name}: feasible after step 1 (F)", F)
        lps.row(f"Case {name}: vertices V = n_b l_a l_e", V)
        lps.row(f"Case {name}: LPs solved", st["lp_solves"], unit="LPs", target=f"<= 1.5 (F+V) = {1.5 * floor:,.0f}",
                verdict=verdict(st["lp_solves"], 1.5 * floor))
        lps.row(f"Case {name}:   LPs / (F + V)", st["lp_solves"] / floor, unit="x")
        lps.row(f"Case {name}:   LPs / F", st["lp_solves"] / F, unit="x")
        lps.row(f"Case {name}: eliminated by the bound / LP-infeasible", f"{st['eliminated']:,} / {st['lp_infeasible']:,}")
        ex = None
        if not quick:
            t0 = time.perf_counter()
            r = g.solve(s, threads=2, exhaustive=True)
            t_ex = time.perf_counter() - t0
            ex = r.stats["lp_solves"]
            lps.row(f"Case {name}: exhaustive search LPs", ex, unit="LPs")
            lps.row(f"Case {name}:   exhaustive / branch and bound", ex / st["lp_solves"], unit="x")
            lps.row(f"Case {name}:   exhaustive wall time (2 threads)", t_ex * 1e3, unit="ms")
            lps.note(f"Case {name}: exhaustive optimum index {r.optimum_index} "
                     f"({'same' if r.optimum_index == one[0]['index'] else 'DIFFERENT'}), rho {r.rho:.6f}.")
        data[name] = dict(rows=per_thread, F=F, V=V, exhaustive=ex)
    if quick:
        lps.note("exhaustive search skipped (--quick).")
    timing.note(f"{repeats} repeats per row, the cases and 1 and 2 threads alternating (a 1-thread and a 2-thread solve "
                "of a case run back to back: the pairs' ratios share the machine's state); threads as given to solve(); 'rest' = "
                "solve's wall time in Python minus step1_seconds and search_seconds (freeing the search's tracks "
                "and LP blocks, the result, the binding; the optimum's evaluation is part of the refinement).")
    tables += [timing, lps]

    # Peak memory of a Case II solve, next to the bare import.
    mem = Table("Peak memory (child process ru_maxrss)")
    mrep = 2 if quick else 5
    _, base = run_children([PYTHON, "-c", "import graspopt"], mrep)
    code = "import graspopt, sys; s = graspopt.load(sys.argv[1]); graspopt.solve(s, threads=int(sys.argv[2]))"
    m0 = spread(base)
    mem.row("python3 -c 'import graspopt'", *m0, "MB")
    for threads in (1, 2):
        _, rss = run_children([PYTHON, "-c", code, str(CASE2), str(threads)], mrep)
        m = spread(rss)
        mem.row(f"Case II load + solve, {threads} thread{'s' if threads > 1 else ''}", *m, "MB", "<= 200 MB",
                verdict(m[0], 200))
        mem.row(f"  of which the solve (minus the import)", m[0] - m0[0], unit="MB")
    _, rss = run_children([PYTHON, "-c", code, str(CASE1), "1"], mrep)
    m = spread(rss)
    mem.row("Case I load + solve, 1 thread", *m, "MB")
    mem.note(f"{mrep} runs each; {rss_method()}.")
    tables.append(mem)

    # The command line from process start.
    cli = Table("Whole process: `graspopt solve` from process start (wall, child processes)")
    rep = 3 if quick else 15
    cmds = [
        ("python3 -c pass", [PYTHON, "-c", "pass"]),
        ("python3 -c 'import numpy'", [PYTHON, "-c", "import numpy"]),
        ("python3 -c 'import graspopt'", [PYTHON, "-c", "import graspopt"]),
        ("python3 -m graspopt solve paper-case1.toml --quiet --no-figures",
         [PYTHON, "-m", "graspopt", "solve", str(CASE1), "--out", "/tmp/graspopt-bench-cli", "--quiet", "--no-figures"]),
    ]
    # Round robin, so that the machine's drift falls on every command alike;
    # the decomposition below uses minima (start-up cost without interference).
    walls = {label: [] for label, _ in cmds}
    rsss = {label: [] for label, _ in cmds}
    for _ in range(rep):
        for label, argv in cmds:
            w, r = run_children(argv, 1, cwd="/tmp")
            walls[label] += w
            rsss[label] += r
    res = {label: (spread([w * 1e3 for w in walls[label]]), spread(rsss[label])) for label, _ in cmds}
    (pw, pr), (nw, nr), (iw, ir), (cw, cr) = res.values()
    cli.row("python3 -c pass", *pw, "ms")
    cli.row("python3 -c 'import numpy'", *nw, "ms")
    cli.row("python3 -c 'import graspopt'", *iw, "ms")
    cli.row("graspopt solve Case I (CLI, whole process)", *cw, "ms")
    solve1 = min(r["solve"] * 1e3 for r in data["I"]["rows"][2])
    lo = lambda m: m[1]  # noqa: E731  (the minimum of a spread)
    cli.row("  CLI - python3 -c pass (what the command adds to a bare interpreter)", lo(cw) - lo(pw), unit="ms")
    cli.row("  of which: import graspopt (import - pass)", lo(iw) - lo(pw), unit="ms")
    cli.row("    of which: numpy (import numpy - pass; pybind11's Eigen arguments need it)", lo(nw) - lo(pw), unit="ms")
    cli.row("  of which: the solve (in process, 2 threads, as the CLI runs it)", solve1, unit="ms")
    rest = lo(cw) - lo(iw) - solve1
    cli.row("  of which: the rest (load, result.json, exit: CLI - import - solve)", rest, unit="ms",
            target="start-up only", verdict=f"{rest / lo(cw):.0%} of the command")
    cli.row("peak RSS: python3 -c pass", *pr, "MB")
    cli.row("peak RSS: import numpy", *nr, "MB")
    cli.row("peak RSS: import graspopt", *ir, "MB")
    cli.row("peak RSS: graspopt solve Case I", *cr, "MB")
    cli.note(f"{rep} runs each, round robin, cwd /tmp, interpreter {PYTHON} (the real binary, not a shim); the "
             "'of which' rows are differences of minima (and the solve's in-process minimum); the CLI runs with "
             "the file's [solver] threads = 0, i.e. every core (2 here).")
    tables.append(cli)
    return tables, data


if __name__ == "__main__":
    for t in run("--quick" in sys.argv)[0]:
        print(t.render())
