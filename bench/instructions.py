#!/usr/bin/env python3
"""Instruction counts for Case I: the figure that does not drift with machine noise.

`perf stat -e instructions` is used when the kernel gives the counter (it
does not in most VMs: "<not supported>"); otherwise valgrind's callgrind.
Callgrind: one run of
    valgrind --tool=callgrind python3 -c "import graspopt; s = graspopt.load(case1); graspopt.solve(s, threads=1)"
gives the whole process's instructions (`totals:`) and, from
callgrind_annotate --inclusive=yes, the inclusive count of
graspopt::solve(Scenario const&, SearchOptions const&) and of the functions
below it (the same as --toggle-collect='graspopt::solve(...)' would collect);
one of `python3 -c pass` gives Python's start-up.  Counts are Ir
(instructions executed), deterministic up to a few 0.01 % from Python's
hash randomisation and allocation.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import CASE1, PYTHON, ROOT, Table  # noqa: E402

CODE = ("import graspopt, sys; s = graspopt.load(sys.argv[1]); r = graspopt.solve(s, threads=1); "
        "print(r.stats['lp_solves'], r.stats['feasible'])")

# (label, demangled-name prefix) of functions whose inclusive counts are reported.
FUNCTIONS = [
    ("graspopt::solve (loaded -> result)", "graspopt::solve(graspopt::Scenario const&, graspopt::SearchOptions const&)"),
    ("  VertexLp::solve (LP work, all vertex LPs)", "graspopt::VertexLp::solve("),
    ("    lp::solve (the simplex itself)", "graspopt::lp::solve("),
    ("  VertexLp::prepare (LP matrices)", "graspopt::VertexLp::prepare("),
    ("  add_lp_blocks_at (finger mechanics and LP blocks, per pose on demand)", "graspopt::add_lp_blocks_at("),
    ("  track_finger (step 1: kinematics, interference)", "graspopt::track_finger("),
]


def perf_works():
    if not shutil.which("perf"):
        return False
    p = subprocess.run(["perf", "stat", "-x,", "-e", "instructions", "true"], capture_output=True, text=True)
    return p.returncode == 0 and "not supported" not in p.stderr and "not counted" not in p.stderr


def perf_count(argv):
    p = subprocess.run(["perf", "stat", "-x,", "-e", "instructions:u", *argv], capture_output=True, text=True,
                       cwd=ROOT)
    for line in p.stderr.splitlines():
        if "instructions" in line:
            return int(line.split(",")[0])
    raise RuntimeError(p.stderr)


def callgrind(argv, out):
    p = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *argv],
                       capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0:
        raise RuntimeError(p.stderr[-2000:])
    totals = None
    for line in open(out):
        if line.startswith("totals:") or (totals is None and line.startswith("summary:")):
            totals = int(line.split()[1])
    return totals, p.stdout


def inclusive(out):
    p = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                       capture_output=True, text=True)
    found = {}
    for line in p.stdout.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+\S*?:(.*)$", line)
        if not m:
            continue
        count, name = int(m.group(1).replace(",", "")), m.group(2)
        for label, prefix in FUNCTIONS:
            if name.startswith(prefix) and label not in found:
                found[label] = count
    return found


def run(quick=False):
    t = Table("Instruction counts: Case I (1 thread)")
    if perf_works():
        whole = perf_count([PYTHON, "-c", CODE, str(CASE1)])
        base = perf_count([PYTHON, "-c", "pass"])
        imp = perf_count([PYTHON, "-c", "import graspopt"])
        t.row("whole process: import, load, solve", whole / 1e6, unit="M instr")
        t.row("python3 -c 'import graspopt'", imp / 1e6, unit="M instr")
        t.row("python3 -c pass", base / 1e6, unit="M instr")
        t.row("difference: load + solve", (whole - imp) / 1e6, unit="M instr")
        t.note("perf stat -e instructions:u (user-space instructions).")
        return t, dict(whole=whole)
    if not shutil.which("valgrind"):
        t.note("neither `perf stat -e instructions` nor valgrind is available: skipped.")
        return t, {}
    with tempfile.TemporaryDirectory() as d:
        whole, stdout = callgrind([PYTHON, "-c", CODE, str(CASE1)], f"{d}/solve.out")
        lps, feasible = (int(x) for x in stdout.split())
        funcs = inclusive(f"{d}/solve.out")
        base, _ = callgrind([PYTHON, "-c", "pass"], f"{d}/pass.out")
        imp = None
        if not quick:
            imp, _ = callgrind([PYTHON, "-c", "import graspopt"], f"{d}/import.out")
    solve = funcs.get(FUNCTIONS[0][0])
    t.row("whole process: start, import, load, solve", whole / 1e6, unit="M instr")
    for label, _ in FUNCTIONS:
        if label in funcs:
            t.row(label, funcs[label] / 1e6, unit="M instr")
    if solve:
        t.row("rest of the process (start-up, import, load, Python)", (whole - solve) / 1e6, unit="M instr")
    if imp:
        t.row("python3 -c 'import graspopt'", imp / 1e6, unit="M instr")
    t.row("python3 -c pass", base / 1e6, unit="M instr")
    lp_label = FUNCTIONS[1][0]
    if lp_label in funcs:
        t.row("per vertex LP (VertexLp::solve / lp_solves)", funcs[lp_label] / lps, unit="instr")
    if solve:
        t.row("solve per candidate (687,960)", solve / 687960, unit="instr")
        t.row("solve per feasible candidate", solve / feasible, unit="instr")
    t.note(f"valgrind --tool=callgrind (Ir), one run each (deterministic); {lps:,} LPs, {feasible:,} feasible. "
           "perf stat -e instructions is not supported on this machine (VM without a PMU).")
    t.note("Inclusive counts from callgrind_annotate --inclusive=yes; the same solve figure as "
           "--toggle-collect='graspopt::solve(graspopt::Scenario const&, graspopt::SearchOptions const&)'.")
    return t, dict(whole=whole, solve=solve, funcs=funcs)


if __name__ == "__main__":
    print(run("--quick" in sys.argv)[0].render())
