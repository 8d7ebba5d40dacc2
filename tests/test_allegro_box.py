"""examples/allegro-box.toml (the Allegro hand holding a box, issue 15): it
loads through package:// (example-robot-data); its candidate count is the
one the file's own numbers give (palm placements x ordered tuples of
distinct points, counted here from the TOML, not by the core); and a reduced
copy of it (one palm: the nearer position, tilted, where the full example's
optimum is) solved by branch and bound equals an exhaustive solve of the same
copy (optimum, ρ, every count), and its ρ is the full example's.
(Before issue 25 the copy had 2 x 2 points per face and two palms; with the
whole finger checked that copy has no feasible candidate.)
The full example's speed is bench/bench_spatial.py's, not asserted here."""

from __future__ import annotations

import copy
import importlib.metadata
import math
import tomllib
from pathlib import Path

import pytest

import graspopt

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "allegro-box.toml"


@pytest.fixture(scope="module", autouse=True)
def _needs_example_robot_data():
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (scripts/setup.sh installs it)")


def description() -> dict:
    return tomllib.loads(EXAMPLE.read_text())


def expected_count(d: dict) -> int:
    """Palm placements x ordered tuples of distinct points: the search gives each finger its own point
    (a finger may not take a point another finger took), every palm with every such tuple."""
    search = d["search"]
    palms = len(search["palms"]) if "palms" in search else len(search["bases"]) * len(search.get("orientations", [[]]))
    assert d["object"]["shape"] == "box"
    points = 6 * d["object"]["candidates"]["per_side"] ** 2  # a per_side x per_side grid on each of 6 faces
    fingers = len(d["hand"]["fingers"])
    tuples = 1
    for i in range(fingers):
        tuples *= points - i
    return palms * tuples


def test_the_example_loads_with_the_count_its_numbers_give():
    d = description()
    assert d["hand"]["urdf"].startswith("package://")
    loaded = graspopt.load_file(str(EXAMPLE))
    s = loaded.scenario
    assert len(s.hand.fingers) == 4
    assert len(s.object.candidates) == 6 * d["object"]["candidates"]["per_side"] ** 2
    assert s.candidate_count == expected_count(d)
    assert s.candidate_count >= 10**7  # issue 15's size
    assert s.candidate_count == math.perm(54, 4) * 4  # and written out: 4 palms x 54·53·52·51


def test_a_reduced_copy_branch_and_bound_equals_exhaustive():
    d = copy.deepcopy(description())
    d["name"] = "allegro-box-reduced"
    d["search"]["bases"] = d["search"]["bases"][1:]  # one palm: the nearer position, tilted
    d["search"]["orientations"] = d["search"]["orientations"][1:]
    s = graspopt.build(d)
    assert s.candidate_count == expected_count(d) == math.perm(54, 4)
    bnb = graspopt.solve(s, threads=1)
    full = graspopt.solve(s, threads=1, exhaustive=True)
    assert full.stats["method"] == "exhaustive" and bnb.stats["method"] == "branch-and-bound"
    assert full.status == bnb.status == "optimal"
    assert bnb.stats["feasible"] >= 10  # enough candidates for the bound to have something to prune
    for key in ("candidates", "feasible", "enveloping", "rejected"):
        assert bnb.stats[key] == full.stats[key], key
    assert bnb.optimum_index == full.optimum_index
    assert bnb.rho == pytest.approx(full.rho, rel=1e-12, abs=0)
    assert bnb.stats["lp_solves"] < full.stats["lp_solves"]
    from test_contact_shape import RHO  # the full example's optimum (issue 25), on this palm

    assert bnb.rho == pytest.approx(RHO, rel=1e-12, abs=0)
