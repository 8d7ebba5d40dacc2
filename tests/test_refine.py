"""Continuous refinement (issue 16) from Python and the command line: the
refined block valid against the schema, its ρ re-verified by evaluate, the
paper files' result.json unchanged without --refine."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt import cli

from test_cli import REPO, small_toml, validate


def test_refine_from_python_improves_case1_and_is_verified():
    sc = graspopt.load_file(str(REPO / "examples" / "paper-case1.toml")).scenario
    result = graspopt.solve(sc)
    refined = graspopt.refine(sc, result)
    assert refined.verified
    assert refined.refined, refined.reason
    assert refined.grid_rho == result.rho
    assert refined.rho <= result.rho
    assert refined.improvement == pytest.approx(result.rho - refined.rho, abs=1e-15)
    assert refined.evaluation.feasible and refined.evaluation.rho == refined.rho
    # Contacts on the sides the grid optimum's lie on (x = ∓w/2 for a rectangle).
    assert [abs(c.point[0]) for c in refined.grasp.contacts] == pytest.approx([0.025, 0.025])
    # solve_refined is solve then refine.
    r2, ref2 = graspopt.solve_refined(sc)
    assert r2.rho == result.rho and ref2.rho == refined.rho


def test_refine_refuses_bad_input_without_crashing():
    sc = graspopt.load_file(str(REPO / "examples" / "paper-case1.toml")).scenario
    result = graspopt.solve(sc)
    with pytest.raises(ValueError, match="algorithm"):
        graspopt.refine(sc, result, algorithm="newton")
    r = graspopt.refine(sc, result, max_evaluations=0)
    assert not r.refined and "max_evaluations" in r.reason and r.rho == result.rho


def test_cli_refine_block_valid_and_summary(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--no-figures", "--refine"]) == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    ref = data["refined"]
    assert ref["grid_rho"] == data["rho"]
    assert ref["rho"] <= data["rho"] and ref["verified"]
    assert len(ref["fingertips"]) == 2 and len(ref["base"]) == 2
    assert "refined:" in capsys.readouterr().out


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_paper_results_unchanged_without_refine(tmp_path, case):
    """The grid answer of the paper files is what it was before issue 16 (the numbers of docs/reproduction.md)."""
    out = tmp_path / case
    assert cli.main(["solve", str(REPO / "examples" / f"paper-{case}.toml"), "--out", str(out), "--quiet",
                     "--no-figures"]) == 0
    data = json.loads((out / "result.json").read_text())
    assert "refined" not in data
    expected = {"case1": (0.3021611840507853, [0.01, -0.065], [[-0.025, 0.0125], [0.025, -0.0025]]),
                "case2": (0.4155326603329032, [0.0, -0.065], [[-0.025, -0.0075], [0.025, -0.0075]])}[case]
    assert data["rho"] == expected[0]
    assert data["optimum"]["base"] == pytest.approx(expected[1], abs=1e-15)
    assert np.array(data["optimum"]["fingertips"]) == pytest.approx(np.array(expected[2]), abs=1e-15)


def test_refined_figure_shows_both_grasps_and_marks_the_grid_points(tmp_path):
    """refined.png: two panels (grid, refined) with their ρ in the titles; the refined panel's hollow
    markers sit on the grid optimum's contacts, which are the scenario's candidate points of result.optimum."""
    import matplotlib
    matplotlib.use("Agg")
    from graspopt import figures

    loaded = graspopt.load_file(str(REPO / "examples" / "paper-case1.toml"))
    sc = loaded.scenario
    result = graspopt.solve(sc)
    refined = graspopt.refine(sc, result)
    assert refined.refined
    fig = figures.draw_refined(loaded, result.optimum, refined)
    left, right = fig.axes[:2]
    assert f"{result.rho:.6f}" in left.get_title() and f"{refined.rho:.6f}" in right.get_title()
    hollow = [line for line in right.get_lines() if line.get_markerfacecolor() == "none"]
    marked = {tuple(np.round(np.c_[line.get_xdata(), line.get_ydata()][0], 12)) for line in hollow}
    grid_points = {tuple(np.round(np.asarray(sc.object.candidates[k].point)[:2], 12))
                   for k in result.optimum.candidate.points}
    assert grid_points <= marked
    assert tuple(np.round(np.asarray(result.optimum.candidate.base)[:2], 12)) in marked
    matplotlib.pyplot.close(fig)
    # The command line writes it beside the other figures.
    out = tmp_path / "out"
    assert cli.main(["solve", str(small_toml(tmp_path)), "--out", str(out), "--quiet", "--refine"]) == 0
    data = json.loads((out / "result.json").read_text())
    assert (out / "refined.png").exists() == data["refined"]["refined"]
