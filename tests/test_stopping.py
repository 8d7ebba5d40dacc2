"""Stopping a solve early: --time-limit / time_limit, the progress callback and
Ctrl-C (SIGINT) give the best grasp found so far and a proven lower bound on ρ
(checked against the paper's Case I optimum, 0.302161 N·m, which
docs/paper-examples.md derives and test_search proves by exhaustive search);
Ctrl-C during `import graspopt` exits 130 without a traceback."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import graspopt

REPO = Path(__file__).resolve().parents[1]
CASE1 = REPO / "examples" / "paper-case1.toml"
RHO_CASE1 = 0.3021611840507853  # the proved optimum (README, docs/paper-examples.md)
TOL = 1e-9


def check_stopped(r):
    """What a stopped solve may claim: lower_bound <= the optimum <= rho."""
    assert r.status in ("stopped", "interrupted"), r.status
    assert r.reason
    if r.lower_bound is not None:
        assert r.lower_bound <= RHO_CASE1 + TOL
    if r.rho is not None:
        assert r.rho >= RHO_CASE1 - TOL
        assert r.optimum.rho == pytest.approx(r.rho, abs=1e-12)
        if r.lower_bound is not None:
            assert r.lower_bound <= r.rho


def test_stopping_in_the_search_bounds_the_optimum(case1):
    """The callback stops the branch and bound at each of its reports in turn: every stop brackets
    the optimum, and a stop after the first incumbent gives both a grasp and a bound."""
    full = graspopt.solve(case1, threads=2)
    assert full.status == "optimal" and full.rho == pytest.approx(RHO_CASE1, abs=1e-12)
    assert full.lower_bound == full.rho
    both = 0
    for stop_at in range(1, 6):
        seen = []

        def progress(done, total, incumbent, phase):
            seen.append(phase)
            return phase != "search" or seen.count("search") < stop_at

        r = graspopt.solve(case1, threads=2, progress=progress)
        if r.status == "optimal":
            break
        check_stopped(r)
        assert r.lower_bound is not None, "every candidate is probed before the search reports"
        both += r.rho is not None
    assert both >= 1, "some stop came after a grasp was solved"


@pytest.mark.parametrize("fraction", [0.2, 0.5, 0.8])
def test_time_limit_brackets_the_optimum(case1, fraction):
    t0 = time.monotonic()
    graspopt.solve(case1, threads=2)
    full = time.monotonic() - t0
    r = graspopt.solve(case1, threads=2, time_limit=fraction * full)
    if r.status == "optimal":  # the machine sped up: then it is the optimum
        assert r.rho == pytest.approx(RHO_CASE1, abs=1e-12)
    else:
        assert r.status == "stopped" and "time limit" in r.reason
        check_stopped(r)


def test_tiny_and_generous_time_limits(case1):
    r = graspopt.solve(case1, threads=2, time_limit=1e-9)
    assert r.status == "stopped" and r.rho is None and r.lower_bound is None  # over before any bound
    r = graspopt.solve(case1, threads=2, time_limit=3600)
    assert r.status == "optimal" and r.rho == pytest.approx(RHO_CASE1, abs=1e-12) and r.lower_bound == r.rho


@pytest.mark.parametrize("bad", [-1.0, float("nan")])
def test_bad_time_limit_is_a_value_error(case1, bad):
    with pytest.raises(ValueError, match="time_limit"):
        graspopt.solve(case1, time_limit=bad)


# ------------------------------------------------------------------------------------ command line
def _run(args, **kw):
    return subprocess.run([sys.executable, "-m", "graspopt", *args], capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, MPLBACKEND="Agg"), **kw)


def _schema_valid(data):
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.Draft202012Validator(json.loads((REPO / "docs/result.schema.json").read_text())).validate(data)


def test_cli_time_limit_writes_a_stopped_result(tmp_path):
    r = _run(["solve", str(CASE1), "--out", str(tmp_path / "out"), "--time-limit", "1e-9", "--threads", "2"])
    assert r.returncode == 3, r.stderr
    assert "Traceback" not in r.stderr and "stopped" in r.stderr
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    _schema_valid(data)
    assert data["status"] == "stopped" and "time limit (1e-09 s)" in data["reason"]
    assert data["rho"] is None and data["optimum"] is None and data["lower_bound"] is None
    assert data["options"]["time_limit"] == 1e-9
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["result.json"]


@pytest.mark.parametrize("bad", ["0", "-3", "nan", "inf", "soon"])
def test_cli_bad_time_limit_is_exit_2(tmp_path, bad):
    r = _run(["solve", str(CASE1), "--out", str(tmp_path / "out"), "--time-limit", bad])
    assert r.returncode == 2 and "--time-limit" in r.stderr and "Traceback" not in r.stderr


def test_sigint_during_a_solve_writes_a_stopped_result(tmp_path):
    """SIGINT once the search runs (the progress bar's first report tells when): exit 130, result.json
    'stopped' with what was found, valid against the schema."""
    out = tmp_path / "out"
    # Case II by exhaustive search takes minutes: long enough on any machine to be interrupted in it.
    p = subprocess.Popen([sys.executable, "-m", "graspopt", "solve", str(REPO / "examples/paper-case2.toml"),
                          "--out", str(out), "--threads", "1", "--no-figures", "--exhaustive"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, MPLBACKEND="Agg"))
    time.sleep(3.0)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=600)
    assert "Traceback" not in stderr, stderr
    if p.returncode == 0:
        pytest.skip("the solve ended before the signal")
    assert p.returncode == 130, (p.returncode, stderr)
    data = json.loads((out / "result.json").read_text())
    _schema_valid(data)
    assert data["status"] == "stopped" and "Ctrl-C" in data["reason"]


CTRL_C_IN_IMPORT = textwrap.dedent("""
    import sys
    class CtrlC:  # Ctrl-C as numpy's import starts, as a user would press it while graspopt loads
        def find_spec(self, name, path=None, target=None):
            if name == {module!r}:
                raise KeyboardInterrupt
    sys.meta_path.insert(0, CtrlC())
    sys.argv = ["-m", "validate", "x.toml"]  # what runpy sets while it imports the package of `-m graspopt`
    import runpy
    runpy.run_module("graspopt", run_name="__main__", alter_sys=False)
""")


@pytest.mark.parametrize("module", ["numpy", "graspopt._core", "graspopt.cli", "matplotlib"])
def test_ctrl_c_during_import_exits_130(module):
    r = subprocess.run([sys.executable, "-c", CTRL_C_IN_IMPORT.format(module=module)], capture_output=True, text=True,
                       timeout=120)
    assert "Traceback" not in r.stderr, r.stderr
    if module == "matplotlib":  # not imported by validate: the command runs, and fails on the missing file
        assert r.returncode == 2, r.stderr
        return
    assert r.returncode == 130, r.stderr
    assert "interrupted" in r.stderr


def test_sigint_at_moments_of_the_import():
    """The real signal at a few moments after Python's own start (the child says when): graspopt's import
    and the command; exit 130 or the command's own status, never a traceback."""
    child = ("import runpy, sys; sys.stderr.write('go\\n'); sys.stderr.flush(); sys.argv = ['-m', 'validate', {case!r}]; "
             "runpy.run_module('graspopt', run_name='__main__', alter_sys=False)").format(case=str(CASE1))
    for delay in (0.05, 0.1, 0.2, 0.4):  # (before 0.05 s runpy itself may still be finding the package)
        p = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert p.stderr.readline() == "go\n"
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        _, stderr = p.communicate(timeout=120)
        assert "Traceback" not in stderr, (delay, stderr)
        # −SIGINT: the signal came as the finished command's interpreter shut down (Python restores the
        # default handler then), which a shell shows as 130 too; a quiet machine validates in under 0.2 s.
        assert p.returncode in (0, 130, -signal.SIGINT), (delay, p.returncode, stderr)


def test_a_stop_in_step_1_ends_it_there(case2):
    """A stop asked at step 1's first report (Ctrl-C, or a time limit) ends step 1 there: no slice after it runs
    (it ran to its end before, 90 % of a spatial solve), no candidate is solved and no bound is claimed."""
    phases = []

    def stop_at_once(done, total, incumbent, phase):
        phases.append((phase, done))
        return False
    r = graspopt.solve(case2, threads=1, progress=stop_at_once)
    assert r.status == "interrupted" and "during step 1" in r.reason
    assert r.optimum_index == -1 and r.lower_bound is None
    assert [p for p, _ in phases] == ["step 1"]  # the callback heard one report: nothing ran after the stop
    timed = graspopt.solve(case2, threads=1, time_limit=1e-6)
    assert timed.status == "stopped" and timed.reason.startswith("the time limit (1e-06 s) was reached during step 1")
