"""A sample of bench/lp_crosscheck.py in the test run: 1,050 random LPs
(150 of each kind, one in 50 of the large size), each with the same status
as HiGHS and the same objective to 1e-9 relative (the full command runs
100,000: README, "Reliability")."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

from lp_crosscheck import KINDS, crosscheck  # noqa: E402


def test_dense_simplex_matches_highs_on_a_sample():
    seen, bad = crosscheck(150 * len(KINDS), seed=2026, rtol=1e-9)
    assert bad == []
    assert all(sum(seen[k].values()) == 150 for k in KINDS)
    assert seen["infeasible"]["infeasible"] == 150 and seen["unbounded"]["unbounded"] > 0


def test_unbounded_lp_found_by_the_100000_run():
    """Found by the 100,000-LP run (README, "Reliability"): HiGHS proves this LP unbounded (at 1e-7 and at
    1e-10; the generator built it around a ray); our simplex returned "optimal" at |x| ~ 1e12 with an
    equality row off by 0.14, after a primal pivot on a rounding-level entry (1.2e-9 in a column whose
    largest is 2.7e5). The pivot tolerance is now relative to the column (docs/lp.md, "Tolerances")."""
    from lp_crosscheck import one

    assert one("unbounded", 0, 6226, 1e-9) == ("unbounded", None)
