"""A sample of bench/lp_crosscheck.py in the test run: 1,050 random LPs
(150 of each kind, one in 50 of the large size), each with the same status
as HiGHS and the same objective to 1e-9 relative (the full command runs
100,000: README, "Reliability"; the long tier runs those too)."""

import os
import sys
from pathlib import Path

import pytest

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


# The README's 100,000-LP run (seed 0) lists one LP that HiGHS at 1e-10 feasibility calls infeasible though it
# is consistent by construction (at its default 1e-7 it agrees with ours), and HiGHS may end a few unbounded
# LPs without a verdict: neither is a mismatch of ours.
HIGHS_OWN = {("redundant", 0, 8353)}


@pytest.mark.long
def test_dense_simplex_matches_highs_on_the_readme_run():
    seen, bad = crosscheck(100_000, seed=0, rtol=1e-9, jobs=os.cpu_count() or 1)
    ours = [b for b in bad if b[:3] not in HIGHS_OWN and not b[3].startswith("HiGHS:")]
    assert ours == []
    assert sum(sum(c.values()) for c in seen.values()) == 100_000
