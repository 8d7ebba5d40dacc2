"""The progress callback of graspopt.solve, stopping a solve from it, and
Ctrl-C (SIGINT) during a solve: a clean stop, never a crash. The command
line's bar: the elapsed time, what is left of the phase, and which of the
bracket's two searches it follows."""

import io
import math
import re
import signal
import sys
import time

import pytest

import graspopt
from graspopt import cli
from graspopt.progress import ProgressBar

from test_spatial_results import small_spatial


@pytest.mark.parametrize("exhaustive", [False, True])
def test_progress_reports_and_completes(case1, exhaustive):
    calls = []
    kwargs = dict(subsample=20000, seed=1) if exhaustive else {}
    r = graspopt.solve(case1, threads=2, exhaustive=exhaustive,
                       progress=lambda done, total, rho: calls.append((done, total, rho)), **kwargs)
    assert r.status == "optimal" and calls
    feasible = r.stats["feasible"]
    for done, total, rho in calls:
        assert total == feasible and 0 <= done <= total
    dones = [c[0] for c in calls]
    assert dones == sorted(dones), "progress never goes back"
    finite = [c[2] for c in calls if c[2] != float("inf")]
    assert finite and min(finite) == pytest.approx(r.rho, abs=1e-12), "the incumbent reaches ρ"


def test_returning_false_stops_the_solve(case1):
    r = graspopt.solve(case1, threads=2, progress=lambda done, total, rho: False)
    assert r.status == "interrupted" and r.rho is None
    assert r.stats["feasible"] > 0


def test_exception_in_the_callback_propagates(case1):
    def boom(done, total, rho):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        graspopt.solve(case1, threads=2, progress=boom)
    # and the module still works afterwards
    assert graspopt.solve(case1, threads=1, subsample=5000, seed=2).status in ("optimal", "infeasible")


def test_sigint_during_a_solve_raises_keyboardinterrupt(case1):
    sent = []

    def interrupt(done, total, rho):
        if not sent:
            sent.append(True)
            signal.raise_signal(signal.SIGINT)  # as Ctrl-C would, while the solve runs
        return True

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            graspopt.solve(case1, threads=2, progress=interrupt)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert sent


@pytest.mark.parametrize("exhaustive", [False, True])
def test_a_four_argument_callback_hears_every_phase_in_order(case1, exhaustive):
    """Progress from the start: step 1 first (its work items counted up to
    their total), then the branch and bound's probe, then the search."""
    calls = []
    graspopt.solve(case1, threads=2, exhaustive=exhaustive,
                   progress=lambda done, total, rho, phase: calls.append((phase, done, total)))
    phases = [p for p, _, _ in calls]
    expected = ["step 1", "search"] if exhaustive else ["step 1", "probe", "search"]
    assert [p for i, p in enumerate(phases) if i == 0 or phases[i - 1] != p] == expected
    for phase in expected[:-1]:
        seen = [(d, t) for p, d, t in calls if p == phase]
        assert [d for d, _ in seen] == sorted(d for d, _ in seen) and seen[-1][0] == seen[-1][1] > 0
    assert len([p for p in phases if p == "step 1"]) > 10, "step 1 is told in slices, not once"


def test_stopping_in_step_1_interrupts(case1):
    r = graspopt.solve(case1, threads=2, progress=lambda done, total, rho, phase: phase != "step 1")
    assert r.status == "interrupted"


# ----------------------------------------------------------------------------------------------- the bar
class Terminal(io.StringIO):
    """stderr as a terminal: the bar draws only there."""

    def isatty(self):
        return True


def last_line(term: Terminal) -> str:
    return term.getvalue().rsplit("\r", 1)[-1].rstrip()


def test_the_bar_shows_the_elapsed_time_and_what_is_left():
    now = [0.0]
    term = Terminal()
    bar = ProgressBar(enabled=True, stream=term, unit="N·m", clock=lambda: now[0])
    bar(0, 100, math.inf, "step 1")
    assert term.getvalue() == ""  # nothing in the first second
    now[0] = 2.0
    bar(40, 100, math.inf, "step 1")  # 40 % in 2 s: ~3 s for the other 60 %
    line = last_line(term)
    assert "40%" in line and "step 1" in line and "0:02 elapsed" in line and "~0:03 left" in line, line
    now[0] = 3.0
    bar(0, 10, 0.5, "search")  # a new phase: its own estimate; the elapsed time goes on
    now[0] = 65.0
    bar(5, 10, 0.5, "search")
    line = last_line(term)
    assert "50%" in line and "search" in line and "1:05 elapsed" in line and "~1:02 left" in line, line
    assert "ρ̂ = 0.5000 N·m" in line
    bar.close()
    assert last_line(term) == ""


def test_the_bracket_s_second_search_is_labelled_and_both_are_timed(tmp_path, monkeypatch, capsys):
    """A spatial solve with its bracket runs two searches: the bar names each (the file's pyramid, then the
    other), and the summary's time is the wall time of both (each search here takes 0.3 s more than the core
    counts, so the core's own seconds of one search cannot reach it)."""
    d = small_spatial(4)
    d["search"]["bases"] = [[0.01, -0.065, 0.0]]  # the optimum's base alone: a quick solve
    path = tmp_path / "case1-3d.toml"
    path.write_text(graspopt.dump(d))
    solve = cli._core.solve

    def slow(*args, **kwargs):
        result = solve(*args, **kwargs)
        time.sleep(0.3)
        return result

    monkeypatch.setattr(cli._core, "solve", slow)
    monkeypatch.setattr(ProgressBar, "DELAY", 0.0)
    monkeypatch.setattr(ProgressBar, "INTERVAL", 0.0)
    term = Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o"), "--no-figures", "--threads", "1"]) == 0
    drawn = term.getvalue().split("\r")
    first = [i for i, line in enumerate(drawn) if line.startswith("1/2 inscribed [")]
    second = [i for i, line in enumerate(drawn) if line.startswith("2/2 circumscribed [")]
    assert first and second and max(first) < min(second), drawn
    stats = next(line for line in capsys.readouterr().out.splitlines() if " candidates, " in line)
    seconds = float(re.search(r", ([0-9.]+) s for both searches", stats).group(1))
    assert seconds >= 0.6, stats
