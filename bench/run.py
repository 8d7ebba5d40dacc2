#!/usr/bin/env python3
"""graspopt's benchmark suite: one command, one report.

    python3 bench/run.py            # the full run (< 10 minutes on 2 cores)
    python3 bench/run.py --quick    # a smoke run (< 1 minute)

Sections (each also runs alone: python3 bench/<module>.py [--quick]):
  lp_case1     vertex LP: Case I's LPs, ours cold / warm vs highspy
  end_to_end   Case I and II, 1 and 2 threads, split into step 1 / LP work /
               rest; LPs vs F + V and exhaustive; peak memory; the CLI's
               whole-process wall time and RSS vs Python's start-up
  growth       Case II refined to ~16x the candidates; bench/out/growth.png
  instructions callgrind (or perf stat) instruction counts for Case I

Writes bench/out/report.txt (the printed report) and bench/out/growth.png.
See bench/README.md for what each figure means.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import OUT, Table, machine  # noqa: E402

SECTIONS = ["lp_case1", "end_to_end", "growth", "instructions"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="a < 1 minute smoke run (fewer repeats and sizes)")
    ap.add_argument("--only", nargs="*", choices=SECTIONS, help="run only these sections")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    parts = [f"graspopt benchmark report ({'quick' if args.quick else 'full'} run, "
             f"{time.strftime('%Y-%m-%d %H:%M:%S')})", *machine(), ""]
    print("\n".join(parts), flush=True)
    tables = []
    for name in args.only or SECTIONS:
        t0 = time.perf_counter()
        mod = __import__(name)
        got = mod.run(quick=args.quick)[0]
        got = got if isinstance(got, list) else [got]
        for t in got:
            t.note(f"[{name}: {time.perf_counter() - t0:.0f} s]") if t is got[-1] else None
            text = t.render()
            print(text, flush=True)
            parts.append(text)
            tables.append(t)

    summary = Table("Targets: measured vs target")
    for t in tables:
        for fig, med, lo, hi, unit, target, verdict in t.rows:
            if target:
                summary.row(" ".join(fig.split()), med, lo, hi, unit, target, verdict)
    summary.note(f"total run time {time.perf_counter() - t_start:.0f} s.")
    text = summary.render()
    print(text, flush=True)
    parts.append(text)
    (OUT / "report.txt").write_text("\n".join(parts))
    print(f"wrote {OUT / 'report.txt'}")


if __name__ == "__main__":
    main()
