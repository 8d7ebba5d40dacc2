"""Shared helpers of the benchmark suite: statistics, the report table, the
machine description and child-process accounting (wall time, peak RSS)."""

from __future__ import annotations

import os

# numpy's OpenBLAS keeps spinning threads after a BLAS call; on 2 cores they
# would compete with the timed solves. Set before numpy is first imported (the
# child processes inherit it).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import platform  # noqa: E402
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent  # the repository
OUT = Path(__file__).resolve().parent / "out"
CASE1 = ROOT / "examples" / "paper-case1.toml"
CASE2 = ROOT / "examples" / "paper-case2.toml"
# The real interpreter (a pyenv/venv shim in front of `python3` would add its
# own start-up to every child-process figure). In a venv, its own python: the
# resolved binary would be the base interpreter, without the venv's graspopt.
PYTHON = sys.executable if sys.prefix != sys.base_prefix else os.path.realpath(sys.executable)


def retry_import():
    """graspopt may be briefly missing while it is reinstalled: retry."""
    for attempt in range(30):
        try:
            import graspopt  # noqa: F401

            return graspopt
        except ImportError:
            if attempt == 29:
                raise
            time.sleep(2)


def spread(values):
    """(median, min, max) of a list of numbers."""
    v = list(values)
    return statistics.median(v), min(v), max(v)


def machine() -> list[str]:
    model = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "?"
    g = retry_import()
    import numpy

    try:
        from importlib.metadata import version

        hv = version("highspy")
    except Exception:  # noqa: BLE001
        hv = "absent"
    return [
        f"machine : {platform.node()}, {platform.system()} {platform.release()}",
        f"cpu     : {model}, nproc = {os.cpu_count()} (affinity {len(os.sched_getaffinity(0))})",
        f"python  : {platform.python_version()} ({PYTHON}), numpy {numpy.__version__}, highspy {hv}",
        f"graspopt: {g.__version__} ({Path(g.__file__).parent})",
        f"load avg: {load} (at start; the machine is shared, so figures are medians over repeats)",
    ]


class Table:
    """Plain-text rows: figure, median, min-max, unit, target, verdict/ratio."""

    def __init__(self, title: str):
        self.title = title
        self.rows: list[tuple] = []
        self.notes: list[str] = []

    def row(self, figure, median=None, lo=None, hi=None, unit="", target="", verdict=""):
        self.rows.append((figure, median, lo, hi, unit, target, verdict))

    def note(self, text):
        self.notes.append(text)

    def render(self) -> str:
        def num(x):
            if x is None:
                return ""
            if isinstance(x, str):
                return x
            if isinstance(x, int) or (isinstance(x, float) and x.is_integer() and abs(x) >= 1000):
                return f"{int(x):,}"
            ax = abs(x)
            if ax >= 100:
                return f"{x:.0f}"
            if ax >= 10:
                return f"{x:.1f}"
            if ax >= 1:
                return f"{x:.2f}"
            return f"{x:.3g}"

        cells = []
        for fig, med, lo, hi, unit, target, verdict in self.rows:
            rng = f"{num(lo)}-{num(hi)}" if lo is not None and hi is not None else ""
            cells.append((fig, num(med), rng, unit, target, verdict))
        head = ("figure", "median", "min-max", "unit", "target", "measured vs target")
        w = [max(len(str(r[i])) for r in cells + [head]) for i in range(6)]
        lines = [f"== {self.title} ==", ""]
        fmt = lambda r: "  ".join(  # noqa: E731
            str(c).rjust(w[i]) if i in (1, 2) else str(c).ljust(w[i]) for i, c in enumerate(r)
        ).rstrip()
        lines.append(fmt(head))
        lines.append(fmt(tuple("-" * x for x in w)))
        lines += [fmt(r) for r in cells]
        if self.notes:
            lines.append("")
            lines += [f"  {n}" for n in self.notes]
        return "\n".join(lines) + "\n"


def verdict(measured, target, smaller_is_better=True):
    """'met'/'MISSED' and the ratio measured/target."""
    if measured is None or target is None:
        return ""
    ok = measured <= target if smaller_is_better else measured >= target
    ratio = measured / target if target else float("inf")
    return f"{'met' if ok else 'MISSED'} ({ratio:.2f}x target)"


GNU_TIME = "/usr/bin/time" if os.access("/usr/bin/time", os.X_OK) else None


def rss_method() -> str:
    if GNU_TIME:
        return ("peak RSS: GNU time's %M (its wait4 ru_maxrss of the child; a 1 MB launcher, so the fork's copy of "
                "this benchmark's own memory does not count)")
    return ("peak RSS: os.wait4 ru_maxrss of the child (/usr/bin/time absent: Linux counts the forked copy of this "
            "benchmark process before exec, so small figures are inflated to this process's size)")


def run_child(argv, cwd=ROOT, env=None):
    """Run a child process; return (wall seconds, peak RSS in MB, returncode).

    Wall: time.perf_counter around Popen .. os.wait4.  Peak RSS: Linux's
    ru_maxrss of a child also counts the memory of the pre-exec fork, i.e. a
    copy of *this* (large) process, so the child is started through GNU
    time (`/usr/bin/time -f %M`, a ~1 MB program whose own child's wait4
    ru_maxrss it prints) when available; that adds ~1 ms to the wall time.
    """
    with tempfile.TemporaryFile() as err, tempfile.NamedTemporaryFile("r") as rss_file:
        full = [GNU_TIME, "-f", "%M", "-o", rss_file.name, *argv] if GNU_TIME else list(argv)
        t0 = time.perf_counter()
        p = subprocess.Popen(full, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=err)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            err.seek(0)
            raise RuntimeError(f"{argv} failed ({p.returncode}): {err.read().decode(errors='replace')[-2000:]}")
        if GNU_TIME:
            kib = float(rss_file.read().split()[-1])
        else:
            kib = ru.ru_maxrss
    return wall, kib / 1024.0, p.returncode


def run_children(argv, repeat, **kw):
    walls, rss = [], []
    for _ in range(repeat):
        w, r, _ = run_child(argv, **kw)
        walls.append(w)
        rss.append(r)
    return walls, rss
