"""The k best grasps (``solve(..., top=K)``) and every feasible candidate's
value or bound (``keep_values=True``), checked against Subproblem 1 of every
candidate one by one (``evaluate``): the brute force the search must equal.
Through the command line, a spatial candidate is named by its whole palm pose."""

import csv
import json
import math

import jsonschema
import numpy as np
import pytest
from test_cli import SCHEMA, validate
from test_search import random_scenario
from test_spatial_results import _rot_z, small_spatial

import graspopt as go
from graspopt import cli


def brute_force(s):
    """(ρ_C, index) of every candidate whose Subproblem 1 has a value, by evaluate()."""
    out = []
    for k in range(s.candidate_count):
        e = go.evaluate(s, s.candidate_at(k))
        if e.feasible:
            out.append((e.rho, k))
    return out


def k_best(values, k, eps):
    """The tie rule written out: each time, the lowest index within eps of the least value left."""
    left, ranked = list(values), []
    while left and len(ranked) < k:
        least = min(v for v, _ in left)
        pick = min(i for v, i in left if v <= least + eps)
        ranked.append(pick)
        left = [(v, i) for v, i in left if i != pick]
    return ranked


@pytest.mark.parametrize("seed", [0, 3, 7])
@pytest.mark.parametrize("k", [1, 3, 10, 2**31 - 1])  # the last: every feasible candidate, ranked (issue 24)
def test_top_k_equals_brute_force(seed, k):
    s = random_scenario(seed)
    brute = brute_force(s)
    if not brute:
        pytest.skip("no feasible candidate in this random scenario")
    expected = k_best(brute, k, 1e-9)
    value_of = dict((i, v) for v, i in brute)
    for exhaustive in (False, True):
        r = go.solve(s, threads=2, exhaustive=exhaustive, top=k)
        assert r.status == "optimal"
        assert list(r.top_index) == expected, (exhaustive, r.top_index, expected)
        assert len(r.top) == len(expected)
        assert r.top[0].candidate.points == r.optimum.candidate.points and r.top_index[0] == r.optimum_index
        for ev, i in zip(r.top, expected):
            assert ev.rho == pytest.approx(value_of[i], abs=1e-12)
            assert list(ev.candidate.points) == list(s.candidate_at(i).points)
        rhos = [ev.rho for ev in r.top]
        assert all(a <= b + 1e-9 for a, b in zip(rhos, rhos[1:]))  # best first


def test_top_one_is_the_plain_solve():
    s = random_scenario(3)
    plain, top1 = go.solve(s, threads=1), go.solve(s, threads=1, top=1)
    assert plain.optimum_index == top1.optimum_index and plain.rho == top1.rho
    assert plain.stats["lp_solves"] == top1.stats["lp_solves"]


@pytest.mark.parametrize("seed", [0, 7])
def test_values_equal_subproblem1(seed):
    """Exhaustive: every value is ρ_C by Subproblem 1; branch and bound: exact
    ones equal ρ_C, bounds never exceed it, and each bound rules its candidate
    out (it lies above the optimum)."""
    s = random_scenario(seed)
    brute = dict((i, v) for v, i in brute_force(s))
    ex = go.solve(s, threads=2, exhaustive=True, keep_values=True)
    bb = go.solve(s, threads=2, keep_values=True)
    if ex.status != "optimal":
        pytest.skip("no feasible candidate in this random scenario")
    assert ex.values["index"].dtype == np.int64 and len(ex.values["index"]) == ex.stats["feasible"]
    for i, v, kind in zip(ex.values["index"], ex.values["value"], ex.values["kind"]):
        if int(i) in brute:
            assert kind == "exact" and v == pytest.approx(brute[int(i)], abs=1e-12)
        else:
            assert kind == "infeasible" and math.isnan(v)
    kinds = set(bb.values["kind"])
    assert "lower_bound" in kinds and "exact" in kinds
    for i, v, kind in zip(bb.values["index"], bb.values["value"], bb.values["kind"]):
        if kind == "exact":
            assert v == pytest.approx(brute[int(i)], abs=1e-12)
        elif kind == "lower_bound":
            assert v <= brute[int(i)] + 1e-12 and v > bb.rho
        elif kind == "infeasible":
            assert int(i) not in brute
    assert go.solve(s, threads=1).values is None  # only when asked


def test_top_must_be_positive():
    with pytest.raises(ValueError, match="top"):
        go.solve(random_scenario(0), top=0)


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_base_best_equals_the_least_value_on_each_base(seed):
    """per_base=True: each base's best ρ_C equals the least of Subproblem 1
    over that base's candidates (evaluate, candidate by candidate), NaN where
    none has a value; the main answer and its statistics stay as without it."""
    s = random_scenario(seed)
    per_base = len(s.search.bases)
    tuples = s.candidate_count // per_base
    expected = [math.nan] * per_base
    for rho, k in brute_force(s):
        b = k // tuples
        expected[b] = rho if math.isnan(expected[b]) else min(expected[b], rho)
    plain = go.solve(s, threads=2)
    r = go.solve(s, threads=2, per_base=True)
    assert plain.base_best is None
    np.testing.assert_allclose(np.asarray(r.base_best, float), expected, rtol=0, atol=1e-12, equal_nan=True)
    assert r.optimum_index == plain.optimum_index and r.stats["lp_solves"] == plain.stats["lp_solves"]
    if r.status == "optimal":
        assert np.nanmin(r.base_best) == pytest.approx(r.rho, abs=1e-12)


def test_spatial_top_and_values_name_the_whole_palm_pose(tmp_path, capsys):
    """Spatial Case I on one base with the palm unturned or turned -0.02 rad about z: the 4th and 6th best grasps
    have the same base and points and differ only in the palm's rotation, so --top's summary lines, result.json's
    top and the --values CSV must each give the palm's position and rotation (as optimum.palm) to tell them apart."""
    turn = _rot_z(-0.02)
    d = small_spatial(4, orientations=[np.eye(3).tolist(), turn.tolist()])
    d["search"]["bases"] = [[0.01, -0.065, 0.0]]
    path, out, table = tmp_path / "turned.toml", tmp_path / "o", tmp_path / "values.csv"
    path.write_text(go.dump(d))
    s = go.load(path)
    assert cli.main(["solve", str(path), "--out", str(out), "--top", "6", "--values", str(table), "--no-figures",
                     "--no-bracket"]) == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    schema = json.loads(SCHEMA.read_text())  # top[i].palm is "as optimum.palm": check it against that shape
    palm = jsonschema.Draft202012Validator(dict(schema["properties"]["optimum"]["oneOf"][1]["properties"]["palm"],
                                                **{"$defs": schema["$defs"]}))
    top = data["top"]
    assert len(top) == 6
    for t in top:
        c = s.candidate_at(t["index"])
        palm.validate(t["palm"])
        assert t["palm"]["position"] == t["base"] == list(c.base)
        assert np.array(t["palm"]["rotation"]) == pytest.approx(np.asarray(c.rotation), abs=0)
    assert top[0]["palm"] == data["optimum"]["palm"]
    twins = [t for t in top if t["points"] == [8, 28]]
    assert len(twins) == 2 and twins[0]["base"] == twins[1]["base"]
    unturned, turned = sorted((np.array(t["palm"]["rotation"]) for t in twins), key=lambda r: r[0, 1])
    assert unturned == pytest.approx(np.eye(3), abs=0) and turned == pytest.approx(turn, abs=0)

    printed = capsys.readouterr().out
    lines = {t["rank"]: next(line for line in printed.splitlines() if line.startswith(f"  #{t['rank']}: "))
             for t in twins}
    assert len(set(lines.values())) == 2, lines
    for rank, line in lines.items():
        assert "base at (0.01, -0.065, 0)" in line
        is_turned = top[rank - 1]["palm"]["rotation"][0][1] != 0
        assert ("palm turned 1.146° about (0, 0, -1)" if is_turned else "palm unturned") in line, line

    # evaluate names an infeasible candidate by its palm too
    assert cli.main(["evaluate", str(path), "--palm", "1", "--points", "0", "1", "--out", str(tmp_path / "e"),
                     "--quiet"]) == 1
    infeasible = json.loads((tmp_path / "e" / "result.json").read_text())
    validate(infeasible)
    assert np.array(infeasible["candidate"]["palm"]["rotation"]) == pytest.approx(turn, abs=0)

    with table.open() as f:
        rows = list(csv.DictReader(f))
    axes = [a + b for a in "xyz" for b in "xyz"]
    assert list(rows[0])[:4] == ["index", "base_x", "base_y", "base_z"]
    assert [k for k in rows[0] if k.startswith("rotation_")] == [f"rotation_{a}" for a in axes]
    for row in rows:
        c = s.candidate_at(int(row["index"]))
        assert [float(row[f"base_{a}"]) for a in "xyz"] == list(c.base)
        assert np.array([float(row[f"rotation_{a}"]) for a in axes]) == pytest.approx(
            np.asarray(c.rotation).ravel(), abs=0)
