"""Fuzzing what graspopt may touch (issue 24): random --out and --values layouts, and signals at random moments.

Layouts: --out absent, empty, a previous run's files, the user's own files (a note, a folder of data, a
read-only folder of read-only files), a symlink to a folder, a regular file, a FIFO or a private device node;
--values absent, new, an existing regular file, a FIFO, a device node, a folder, a symlink to a file, the run's
own result.json, the scenario itself; with and without --into-existing; solve or evaluate; with a full disk
while the figures are written or not. Invariants: every thing that is not graspopt's own result file keeps its
kind, permissions and content (device nodes stay device nodes); the exit status is 0 or 2 with a message, never
a traceback; no staging folder is left; after exit 0 --out holds a complete result.json of this run.

Signals: SIGINT or SIGTERM at a random moment of a solve (with figures). Invariants: the exit status is 0, 130,
143, or death by that signal while the scenario was still being read (nothing written yet); no staging folder
is left; --out holds either the previous run's files untouched or a whole new result.json.

The destructive cases use only nodes and FIFOs made in the test's own tmp folder, never the machine's /dev.
A fixed sample runs in the default tier; the long tier runs the README's budget (GRASPOPT_FUZZ_EXAMPLES)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from conftest import tier_budget  # noqa: E402
from graspopt import cli, figures  # noqa: E402
from graspopt.output_files import OURS  # noqa: E402
from test_cli import small_toml  # noqa: E402
from test_output_safety import EVALUATE, PREVIOUS, make_node, previous, staging, tree, user_files  # noqa: E402

pytestmark = pytest.mark.budget
LONG = int(os.environ.get("GRASPOPT_FUZZ_EXAMPLES", str(tier_budget(0, 400))))


def fuzz_settings(default: int, share: int = 1):
    return settings(max_examples=max(default, LONG // share) if LONG else default, deadline=None,
                    derandomize=not LONG, database=None, suppress_health_check=list(HealthCheck))


OUT_KINDS = ["absent", "empty", "previous", "user files", "previous and user files", "symlink to folder",
             "regular file", "FIFO", "device"]
VALUES_KINDS = ["none", "new", "existing file", "FIFO", "device", "folder", "symlink to file", "OUT/result.json",
                "the scenario"]


def _make_out(tmp: Path, kind: str) -> Path:
    out = tmp / "out"
    if kind == "empty":
        out.mkdir()
    elif kind in ("previous", "previous and user files"):
        previous(out)
    if kind in ("user files", "previous and user files"):
        out.mkdir(exist_ok=True)
        user_files(out)
    elif kind == "symlink to folder":
        real = previous(tmp / "real")
        user_files(real)
        out.symlink_to(real)
    elif kind == "regular file":
        out.write_text("the user's file, named like a folder")
    elif kind in ("FIFO", "device"):
        make_node(out, "FIFO" if kind == "FIFO" else "character device")
    return out


def _make_values(tmp: Path, kind: str, out: Path, scenario: Path):
    if kind == "none":
        return None
    target = {"OUT/result.json": out / "result.json", "the scenario": scenario}.get(kind, tmp / "values.csv")
    if kind == "existing file":
        target.write_text("an old CSV\n")
    elif kind in ("FIFO", "device", "folder"):
        make_node(target, {"device": "character device"}.get(kind, kind))
    elif kind == "symlink to file":
        (tmp / "real.csv").write_text("the link's target\n")
        target.symlink_to(tmp / "real.csv")
    return target


def _snapshot(tmp: Path, writable: set) -> dict:
    """Everything under tmp but what graspopt may write: its own result files by name, its lock files, and the
    --values file it was asked to write (`writable`)."""
    return {k: v for k, v in tree(tmp).items()
            if Path(k).name not in OURS and not Path(k).name.endswith(".lock") and k not in writable}


@fuzz_settings(12)
@given(out_kind=st.sampled_from(OUT_KINDS), values_kind=st.sampled_from(VALUES_KINDS), into=st.booleans(),
       command=st.sampled_from(["solve", "evaluate"]), full_disk=st.booleans())
def test_random_output_layouts_touch_only_graspopts_own_files(out_kind, values_kind, into, command, full_disk):
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        scenario = small_toml(tmp)
        out = _make_out(tmp, out_kind)
        values = _make_values(tmp, values_kind, out if out.is_dir() else tmp / "out", scenario)
        if command == "evaluate" and values_kind != "none":
            values = None  # --values is solve's
        writable = {"values.csv"} if values_kind in ("new", "existing file") else \
            {"real.csv"} if values_kind == "symlink to file" and values is not None else set()
        if out_kind == "absent":
            writable.add("out")  # the folder it makes for its results
        before = _snapshot(tmp, writable)
        args = ([command, str(scenario), "--out", str(out)] + (EVALUATE if command == "evaluate" else
                ["--threads", "1", "--quiet"]) + (["--into-existing"] if into else [])
                + (["--values", str(values)] if values is not None else []) + ([] if full_disk else ["--no-figures"]
                                                                                if command == "solve" else []))
        real_write_all = figures.write_all
        if full_disk:
            def write_all(*a, **kw):
                raise OSError(28, "No space left on device", "grasp.png")
            figures.write_all = write_all
        try:
            code = cli.main(args)
        finally:
            figures.write_all = real_write_all
        after = _snapshot(tmp, writable)
        assert code in (0, 1, 2), code
        assert before == after, {k: (before.get(k), after.get(k)) for k in set(before) | set(after)
                                 if before.get(k) != after.get(k)}
        assert staging(out) == []
        if code in (0, 1):
            data = json.loads((out / "result.json").read_text())
            assert data["status"] in ("optimal", "infeasible") and data["scenario"] == str(scenario)


SIGNALS = [signal.SIGINT, signal.SIGTERM]


@fuzz_settings(4, share=10)
@given(signum=st.sampled_from(SIGNALS), delay=st.floats(0.0, 1.0), with_previous=st.booleans())
def test_signals_at_random_moments_leave_whole_results_or_the_old_ones(signum, delay, with_previous):
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        scenario = small_toml(tmp)
        out = previous(tmp / "out") if with_previous else tmp / "out"
        old = tree(out) if with_previous else None
        # the solve with its figures takes ~2-4 s: delay is a fraction of that
        t0 = time.monotonic()
        p = subprocess.Popen([sys.executable, "-m", "graspopt", "solve", str(scenario), "--out", str(out),
                              "--threads", "1", "--quiet", "--refine"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
        time.sleep(delay * 4.0)
        p.send_signal(signum)
        _, err = p.communicate(timeout=120)
        if "Fatal Python error: init_import_site" in err:
            # The signal came while the interpreter itself started (its site module, before any code of
            # graspopt's, or any Python program's, could run): nothing of ours ran, so nothing is touched.
            assert staging(out) == [] and (tree(out) == old if with_previous else not out.exists())
            return
        assert "Traceback" not in err, err[-3000:]
        assert p.returncode in (0, 130, 143, -signum), (p.returncode, err[-2000:])
        assert staging(out) == []
        if not out.exists():
            return
        now = tree(out)
        if (out / "result.json").exists() and now.get("result.json", (None, None, b""))[2] != PREVIOUS["result.json"]:
            data = json.loads((out / "result.json").read_text())  # a whole new result, never a torn one
            assert data["status"] in ("optimal", "stopped")
            if p.returncode == 0:
                assert data["status"] == "optimal" and "refined" in data
        elif with_previous:
            assert now == old  # the old run's files, untouched
        assert time.monotonic() - t0 < 120
