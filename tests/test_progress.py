"""The progress callback of graspopt.solve, stopping a solve from it, and
Ctrl-C (SIGINT) during a solve: a clean stop, never a crash."""

import signal

import pytest

import graspopt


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
