"""Per-joint torque limits: the objective max_k |τ_k| / τ_max,k from the scenario file
(``solver.objective = "max_torque_ratio"``, ``torque_limit`` per link), its reports, and its errors.
The vertex LP itself is checked against HiGHS in test_subproblem2.py."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt as go

ROOT = Path(__file__).resolve().parents[1]


def case1_description(limits=None, objective=None):
    d = tomllib.loads((ROOT / "examples" / "paper-case1.toml").read_text())
    if limits is not None:
        for f, per_finger in zip(d["hand"]["fingers"], limits):
            for link, limit in zip(f["links"], per_finger):
                link["torque_limit"] = limit
    if objective is not None:
        d.setdefault("solver", {})["objective"] = objective
    return d


@pytest.fixture(scope="module")
def plain():
    return go.solve(go.build(case1_description()), threads=2)


def test_equal_limits_divide_rho_and_keep_the_optimum(plain):
    c = 2.5
    s = go.build(case1_description([[c, c], [c, c]], "max_torque_ratio"))
    assert s.objective == go.Objective.MAX_TORQUE_RATIO
    np.testing.assert_array_equal(s.torque_limits, [c] * 4)
    r = go.solve(s, threads=2, epsilon=1e-9 / c)
    assert r.status == "optimal"
    assert r.optimum_index == plain.optimum_index
    assert r.rho == pytest.approx(plain.rho / c, rel=1e-9)


def test_limits_alone_change_nothing(plain):
    s = go.build(case1_description([[0.5, 0.25], [0.5, 0.25]]))
    assert s.objective == go.Objective.MAX_TORQUE
    assert s.torque_limits.size == 0
    r = go.solve(s, threads=2)
    assert (r.optimum_index, r.rho) == (plain.optimum_index, plain.rho)


def test_unequal_limits_branch_and_bound_equals_exhaustive_and_the_value_is_the_ratio():
    limits = [[0.6, 0.3], [0.9, 0.2]]
    s = go.build(case1_description(limits, "max_torque_ratio"))
    bb = go.solve(s, threads=2)
    ex = go.solve(s, threads=2, exhaustive=True)
    assert bb.status == ex.status == "optimal"
    assert bb.optimum_index == ex.optimum_index
    assert bb.rho == pytest.approx(ex.rho, rel=1e-12)
    # ρ is the largest |τ_k| / τ_max,k at the worst vertex: recomputed from the torques it reports
    tau = np.asarray(bb.optimum.torques)
    assert np.max(np.abs(tau) / np.concatenate(limits)) == pytest.approx(bb.rho, rel=1e-9)
    # and the ratio objective's optimum is no worse, in its own measure, than the paper's optimum
    paper_opt = go.solve(go.build(case1_description()), threads=2)
    other = go.evaluate(s, paper_opt.optimum.candidate)
    assert bb.rho <= other.rho + 1e-12


def test_result_json_reports_ratios_and_the_objective(tmp_path):
    limits = [[0.6, 0.3], [0.9, 0.2]]
    path = tmp_path / "ratio.toml"
    path.write_text(go.dump(case1_description(limits, "max_torque_ratio")))
    p = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(path), "--no-figures", "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "r" / "result.json").read_text())
    assert data["objective"]["kind"] == "max_torque_ratio"
    assert data["objective"]["torque_limits"] == limits
    ratios = np.concatenate(data["worst"]["torque_ratios"])
    torques = np.concatenate(data["worst"]["torques"])
    np.testing.assert_allclose(ratios, np.abs(torques) / np.concatenate(limits), rtol=1e-12)
    assert max(ratios) == pytest.approx(data["rho"], rel=1e-9)
    assert "× τ_max" in p.stdout and "|τ| / τ_max there" in p.stdout


def test_paper_result_has_no_new_fields(tmp_path):
    p = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(ROOT / "examples" / "paper-case1.toml"),
                        "--no-figures", "--out", str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "result.json").read_text())
    assert "objective" not in data and "torque_ratios" not in data["worst"]


@pytest.mark.parametrize("limits, objective, field, words", [
    (None, "max_torque_ratio", "hand.fingers[0].links[0].torque_limit", "needs a torque limit on every joint"),
    ([[1.0, 1.0], [1.0]], "max_torque_ratio", "hand.fingers[1].links[1].torque_limit", "needs a torque limit"),
    ([[1.0, 0.0], [1.0, 1.0]], None, "hand.fingers[0].links[1].torque_limit", "positive"),
    ([[1.0, -2.0], [1.0, 1.0]], None, "hand.fingers[0].links[1].torque_limit", "positive"),
    (None, "min_torque", "solver.objective", "max_torque"),
])
def test_bad_torque_fields(limits, objective, field, words):
    with pytest.raises(go.ScenarioError) as e:
        go.build(case1_description(limits, objective))
    assert field in str(e.value) and words in str(e.value)
