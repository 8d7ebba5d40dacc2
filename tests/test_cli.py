"""The graspopt command line on small scenarios: result.json valid against the
schema and equal to graspopt.solve, figures written, evaluate, exit statuses."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt  # noqa: E402
import jsonschema  # noqa: E402
from graspopt import cli  # noqa: E402
from graspopt.scenario_file import dump, load  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "docs" / "result.schema.json"
SHARED_SCHEMA = REPO.parent / "shared" / "design" / "result.schema.json"


def validate(data: dict):
    schema = json.loads(SCHEMA.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(data)


def small_toml(tmp_path, name="small", **search) -> Path:
    d = tomllib.loads((REPO / "examples" / "paper-case1.toml").read_text())
    d["name"] = name
    d["search"]["base_x"] = search.get("base_x", {"min": 0.005, "max": 0.015, "step": 0.005})
    d["search"]["base_y"] = search.get("base_y", {"min": -0.07, "max": -0.06, "step": 0.005})
    p = tmp_path / f"{name}.toml"
    p.write_text(dump(d))
    return p


def test_schema_copy_matches_shared():
    if not SHARED_SCHEMA.exists():
        pytest.skip("no ../shared/design beside the repository")
    assert json.loads(SCHEMA.read_text()) == json.loads(SHARED_SCHEMA.read_text())


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("solve")
    path = small_toml(tmp)
    out = tmp / "out"
    code = cli.main(["solve", str(path), "--out", str(out), "--threads", "2"])
    return path, out, code


def test_solve_writes_valid_result_matching_python(solved, capsys):
    path, out, code = solved
    assert code == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    sc = load(path)
    r = graspopt.solve(sc, threads=1)
    assert data["status"] == r.status == "optimal"
    assert data["rho"] == pytest.approx(r.rho, rel=1e-12, abs=1e-15)
    assert data["optimum_index"] == r.optimum_index
    assert data["optimum"]["points"] == list(r.optimum.candidate.points)
    np.testing.assert_allclose(data["optimum"]["base"], np.asarray(r.optimum.candidate.base)[:2])
    assert data["worst"]["pose"] == r.optimum.worst[0]
    assert max(abs(t) for ts in data["worst"]["torques"] for t in ts) == pytest.approx(r.rho)
    # the optimum of this small grid is the full problem's: the enveloping grasp of Case I
    assert data["optimum"]["base"] == [0.01, -0.065]
    kinds = [[c["kind"] for c in cs] for cs in data["optimum"]["contacts"]]
    assert "enveloping" in kinds[0]
    assert len(data["worst"]["forces"][0]) == len(data["optimum"]["contacts"][0])
    ev = graspopt.evaluate(sc, sc.reference)
    assert data["reference"]["rho"] == pytest.approx(ev.rho)
    assert data["stats"]["candidates"] == 9 * 40 * 39


def test_solve_writes_figures(solved):
    _, out, _ = solved
    for name in ("grasp.png", "base_map.png", "worst_case.png"):
        p = out / name
        assert p.exists() and p.stat().st_size > 10_000, name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_solve_summary_and_default_out(tmp_path, capsys, monkeypatch):
    path = small_toml(tmp_path, name="tiny", base_x=[0.01], base_y=[-0.065, -0.07])
    monkeypatch.chdir(tmp_path)
    code = cli.main(["solve", str(path), "--no-figures", "--exhaustive", "--threads", "1"])
    assert code == 0
    text = capsys.readouterr().out
    assert "ρ = " in text and "base at (0.01, -0.065)" in text and "envelops object vertex 0" in text
    assert "reference grasp: ρ = " in text and "exhaustive" in text
    data = json.loads((tmp_path / "results" / "tiny" / "result.json").read_text())
    validate(data)
    assert data["stats"]["method"] == "exhaustive"
    assert not (tmp_path / "results" / "tiny" / "grasp.png").exists()
    assert [p.name for p in (tmp_path / "results" / "tiny").iterdir()] == ["result.json"]  # no temp file left


def test_subsample(tmp_path):
    path = small_toml(tmp_path)
    out = tmp_path / "o"
    assert cli.main(["solve", str(path), "--out", str(out), "--subsample", "500", "--seed", "3", "--quiet",
                     "--no-figures"]) in (0, 1)
    data = json.loads((out / "result.json").read_text())
    validate(data)
    assert data["stats"]["candidates"] == 500
    r = graspopt.solve(load(path), subsample=500, seed=3)
    assert data["rho"] == r.rho


def test_infeasible_exit_1_with_result(tmp_path, capsys):
    # bases far below the object: no finger reaches it
    path = small_toml(tmp_path, name="far", base_x=[0.0], base_y=[-1.0, -0.9])
    out = tmp_path / "out"
    code = cli.main(["solve", str(path), "--out", str(out)])
    assert code == 1
    data = json.loads((out / "result.json").read_text())
    validate(data)
    assert data["status"] == "infeasible" and data["rho"] is None and data["optimum"] is None
    assert data["reason"]
    assert "infeasible" in capsys.readouterr().out
    assert (out / "base_map.png").exists()


def test_evaluate(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = tmp_path / "ev"
    code = cli.main(["evaluate", str(path), "--base", "0.01", "-0.065", "--points", "12", "29", "--out", str(out)])
    assert code == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    sc = load(path)
    ev = graspopt.evaluate(sc, graspopt.Candidate(np.array([0.01, -0.065]), [12, 29]))
    assert data["rho"] == ev.rho and data["command"] == "evaluate"
    assert "φ = " in capsys.readouterr().out
    # an infeasible candidate: exit 1, reason given
    code = cli.main(["evaluate", str(path), "--base", "0.0", "-1.0", "--points", "0", "20", "--out", str(out)])
    assert code == 1
    data = json.loads((out / "result.json").read_text())
    validate(data)
    assert data["status"] == "infeasible" and data["reason"]


@pytest.mark.parametrize("argv,words", [
    (["solve", "{f}", "--threads", "-1"], "--threads"),
    (["solve", "{f}", "--threads", "two"], "--threads"),
    (["solve", "{f}", "--bogus"], "unrecognized arguments"),
    (["solve", "{f}", "--seed", "3"], "--seed"),
    (["solve"], "FILE"),
    (["evaluate", "{f}", "--base", "0.0", "--points", "1", "2"], "--base"),
    (["evaluate", "{f}", "--base", "0.0", "-0.08", "--points", "1"], "--points: expected one candidate point index per finger"),
    (["evaluate", "{f}", "--base", "0.0", "-0.08", "--points", "1", "40"], "--points: expected indices below 40"),
    (["evaluate", "{f}", "--base", "0.0", "-0.08", "--points", "3", "3"], "distinct"),
    (["evaluate", "{f}", "--base", "nan", "-0.08", "--points", "1", "2"], "--base"),
    (["frobnicate"], "invalid choice"),
    (["solve", "{missing}"], "no such file"),
])
def test_bad_options_exit_2(tmp_path, capsys, argv, words):
    path = small_toml(tmp_path)
    argv = [a.format(f=path, missing=tmp_path / "missing.toml") for a in argv]
    with_exit = None
    try:
        code = cli.main(argv)
    except SystemExit as e:  # argparse
        with_exit = e.code
        code = e.code
    assert code == 2, (argv, with_exit)
    err = capsys.readouterr().err
    assert words in err, err


@pytest.mark.parametrize("argv,first", [
    (["solve", "{f}", "--threads", "two"], "graspopt solve: error: argument --threads: expected a non-negative integer"),
    (["solve", "{f}", "--seed", "3"], "graspopt solve: error: --seed: only meaningful with --subsample N"),
    (["evaluate", "{f}", "--base", "0.0", "--points", "1", "2"], "graspopt evaluate: error: --base: expected 2 numbers"),
    (["solve", "{f}", "--out", "/proc/graspopt-cannot-be-here"], "graspopt solve: error: --out: cannot write in"),
    (["frobnicate"], "graspopt: error: argument COMMAND: invalid choice: 'frobnicate'"),
])
def test_an_option_error_is_one_line_and_a_hint_without_the_usage(tmp_path, capsys, argv, first):
    """As GNU tools do: the command, the error, and where to read more (the usage is --help's), exit 2."""
    argv = [a.format(f=small_toml(tmp_path)) for a in argv]
    try:
        code = cli.main(argv)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    assert code == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2 and lines[0].startswith(first), lines
    command = first.split(":")[0]
    assert lines[1] == f"Try '{command} --help' for more information."


@pytest.mark.parametrize("command", [["diagnose", "{f}", "--json", "{o}/diagnosis.json"],
                                     ["solve", "{f}", "--no-figures", "--out", "{o}/out"]])
def test_a_closed_stdout_ends_quietly_with_the_work_done(tmp_path, command):
    """`graspopt diagnose FILE | head`: the reader has gone before anything is printed. The run still
    writes its files, exits with its own status (0 here) and prints nothing about the pipe."""
    argv = [a.format(f=small_toml(tmp_path), o=tmp_path) for a in command]
    with subprocess.Popen([sys.executable, "-m", "graspopt", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True) as p:
        p.stdout.close()  # before the child can write: its first write finds no reader
        err = p.stderr.read()
        assert p.wait(timeout=120) == 0, err
    assert err == ""
    written = tmp_path / ("diagnosis.json" if command[0] == "diagnose" else "out/result.json")
    assert json.loads(written.read_text())


def test_python_m_graspopt(tmp_path):
    path = small_toml(tmp_path, name="sub", base_x=[0.01], base_y=[-0.065])
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(path), "--out", str(tmp_path / "o"), "--quiet",
                        "--no-figures"], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    validate(json.loads((tmp_path / "o" / "result.json").read_text()))
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("mass = 0.025", "mass = -0.025", 1))
    r = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(bad)], capture_output=True, text=True, env=env,
                       timeout=120)
    assert r.returncode == 2
    assert "bad.toml: hand.fingers[0].links[0].mass: expected a positive number" in r.stderr


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_paper_files_through_cli(tmp_path, case):
    out = tmp_path / case
    assert cli.main(["solve", str(REPO / "examples" / f"paper-{case}.toml"), "--out", str(out), "--quiet",
                     "--no-figures"]) == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    from graspopt import paper
    r = graspopt.solve(getattr(paper, case)())
    assert data["rho"] == r.rho and data["optimum_index"] == r.optimum_index
    # the structure the paper reports: enveloping in Case I, one contact per finger in Case II
    assert data["optimum"]["enveloping"] == (case == "case1")


def test_docs_show_the_case1_file():
    doc = (REPO / "docs" / "scenario-format.md").read_text()
    assert (REPO / "examples" / "paper-case1.toml").read_text().strip() in doc


# ----------------------------------------------------------------------------------------------- the first hour
def test_one_thread_is_singular(tmp_path, capsys):
    path = small_toml(tmp_path)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o1"), "--threads", "1", "--no-figures"]) == 0
    out = capsys.readouterr().out
    assert ", 1 thread, " in out and "1 threads" not in out
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o2"), "--threads", "2", "--no-figures"]) == 0
    assert ", 2 threads, " in capsys.readouterr().out


def test_help_texts(capsys):
    with pytest.raises(SystemExit):
        cli.main(["solve", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "solver.epsilon" in text and "(default 1e-9)" not in text
    with pytest.raises(SystemExit):
        cli.main(["evaluate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "FILE scenario file" in text
    assert "--quiet no summary" in text
    assert "grasp.png and worst_case.png" in text


def test_evaluate_draws_the_grasp_figures(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = tmp_path / "ev"
    assert cli.main(["evaluate", str(path), "--base", "0.01", "-0.065", "--points", "12", "29", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["grasp.png", "result.json", "worst_case.png"]
    said = capsys.readouterr().out
    assert "wrote" in said and "grasp.png" in said and "worst_case.png" in said
    out2 = tmp_path / "ev2"
    assert cli.main(["evaluate", str(path), "--base", "0.01", "-0.065", "--points", "12", "29", "--out", str(out2),
                     "--no-figures"]) == 0
    assert sorted(p.name for p in out2.iterdir()) == ["result.json"]


def test_paper_module_after_plain_import():
    code = "import graspopt; s = graspopt.paper.case1(); print(len(s.poses))"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=str(REPO.parent))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "5"


def test_epsilon_quality_in_result_and_summary(solved, capsys):
    path, out, code = solved
    data = json.loads((out / "result.json").read_text())
    validate(data)
    from graspopt.result_json import epsilon_quality
    sc = load(path)
    r = graspopt.solve(sc, threads=1)
    assert data["optimum"]["epsilon_quality"] == epsilon_quality(sc, r.optimum) > 0
    cli.main(["solve", str(path), "--out", str(out.parent / "again"), "--no-figures"])
    said = capsys.readouterr().out
    assert f"Ferrari–Canny ε (L1, torques divided by the object's largest radius): {data['optimum']['epsilon_quality']:.4g}" in said


def test_summary_has_no_round_off(tmp_path, capsys):
    path = small_toml(tmp_path)
    cli.main(["solve", str(path), "--out", str(tmp_path / "o"), "--no-figures"])
    said = capsys.readouterr().out
    assert "e-16" not in said and "e-17" not in said
    assert "wrench vertex 32 (-4, 0, 0)" in said


def test_values_by_pose(case1):
    """(poses, RAS, REFS) when every pose has the same counts: the flat values in that order; else one
    2-D array per pose; result.json's max_per_pose from either."""
    from graspopt.result_json import values_summary
    ev = graspopt.evaluate(case1, case1.reference)
    v = ev.values_by_pose(case1)
    assert v.shape == (5, 2, 33)
    np.testing.assert_array_equal(v.ravel(), np.asarray(ev.values))
    assert values_summary(case1, ev)["max_per_pose"] == [float(np.nanmax(v[p])) for p in range(5)]
    assert max(values_summary(case1, ev)["max_per_pose"]) == ev.rho
    # pose 0 keeps one RAS vertex: the counts differ, so a list
    sets = case1.sets
    acc = [list(a) for a in sets.accelerations]
    acc[0] = acc[0][:1]
    ragged = graspopt.Scenario(case1.name, case1.space, case1.hand, case1.object, case1.poses,
                               graspopt.RequiredSets(acc, [list(w) for w in sets.wrenches]), case1.search,
                               cones=case1.cones, reference_pose=case1.reference_pose, reference=case1.reference)
    er = graspopt.evaluate(ragged, ragged.reference)
    per = er.values_by_pose(ragged)
    assert isinstance(per, list) and [p.shape for p in per] == [(1, 33)] + [(2, 33)] * 4
    np.testing.assert_array_equal(np.concatenate([p.ravel() for p in per]), np.asarray(er.values))
    np.testing.assert_array_equal(per[0][0], v[0][0])  # the kept vertex: the same values
    with pytest.raises(ValueError, match="vertex pairs"):
        ev.values_by_pose(ragged)


def test_top_k_and_values_csv(tmp_path, capsys):
    """--top 3 lists the three least ρ_C of Subproblem 1 candidate by candidate
    (evaluate), best first; --values writes every feasible candidate, the exact
    ones equal to evaluate's ρ_C and the bounds never above it."""
    import csv

    path = small_toml(tmp_path)
    s = load(path)
    brute = {}
    for k in range(s.candidate_count):
        e = graspopt.evaluate(s, s.candidate_at(k))
        if e.feasible:
            brute[k] = e.rho
    ranked, left = [], dict(brute)
    while len(ranked) < 3:  # the tie rule: the lowest index within 1e-9 of the least value left
        least = min(left.values())
        ranked.append(min(k for k, v in left.items() if v <= least + 1e-9))
        del left[ranked[-1]]
    out, table = tmp_path / "o", tmp_path / "values.csv"
    assert cli.main(["solve", str(path), "--out", str(out), "--top", "3", "--values", str(table), "--no-figures"]) == 0
    data = json.loads((out / "result.json").read_text())
    validate(data)
    assert [t["index"] for t in data["top"]] == ranked and [t["rank"] for t in data["top"]] == [1, 2, 3]
    assert [t["rho"] for t in data["top"]] == pytest.approx([brute[k] for k in ranked], abs=1e-12)
    assert data["top"][0]["index"] == data["optimum_index"]
    printed = capsys.readouterr().out
    assert f"#2: ρ = {brute[ranked[1]]:.6f} N·m, candidate {ranked[1]}" in printed
    with table.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == data["stats"]["feasible"] and list(rows[0])[:4] == ["index", "base_x", "base_y", "point_1"]
    for row in rows:
        k = int(row["index"])
        c = s.candidate_at(k)
        assert [float(row["base_x"]), float(row["base_y"])] == list(c.base[:2])
        assert [int(row["point_1"]), int(row["point_2"])] == list(c.points)
        if row["kind"] == "exact":
            assert float(row["value"]) == pytest.approx(brute[k], abs=1e-12)
        elif row["kind"] == "lower_bound":  # (a candidate with an infeasible LP elsewhere has no ρ_C)
            assert k not in brute or float(row["value"]) <= brute[k] + 1e-12
        else:
            assert row["kind"] == "infeasible" and row["value"] == "" and k not in brute


# ------------------------------------------------------------- outputs checked before the solve, and counts
def test_out_under_a_regular_file_is_refused_before_solving(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = cli.main(["solve", str(small_toml(tmp_path)), "--out", str(blocker / "sub"), "--no-figures", "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--out: cannot write in" in err and "Traceback" not in err
    code = cli.main(["solve", str(small_toml(tmp_path)), "--out", str(blocker), "--no-figures", "--quiet"])
    assert code == 2 and "exists and is not a folder" in capsys.readouterr().err


def test_unwritable_out_is_refused(tmp_path, capsys):
    code = cli.main(["solve", str(small_toml(tmp_path)), "--out", "/proc/graspopt-cannot-be-here", "--no-figures",
                     "--quiet"])
    assert code == 2 and "--out: cannot write in /proc/graspopt-cannot-be-here" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["..", "."])
def test_a_dot_name_stays_inside_results(tmp_path, monkeypatch, name):
    path = small_toml(tmp_path, name="dots")
    d = tomllib.loads(path.read_text())
    d["name"] = name
    path.write_text(dump(d))
    monkeypatch.chdir(tmp_path)
    assert cli.main(["solve", str(path), "--no-figures", "--quiet"]) == 0
    assert (tmp_path / "results" / "scenario" / "result.json").is_file()
    assert not (tmp_path / "result.json").exists()


def test_a_search_space_too_large_to_count_is_refused_at_load():
    """20 fingers on 40 points: 40!/20! ≈ 3.4e29 point tuples per base, beyond 2^63."""
    d = tomllib.loads((REPO / "examples" / "paper-case1.toml").read_text())
    d["hand"]["fingers"] = [dict(d["hand"]["fingers"][i % 2], name=f"f{i}") for i in range(20)]
    d.pop("reference", None)  # its two points would be refused first
    with pytest.raises(graspopt.ScenarioError) as e:
        graspopt.build(d)
    assert e.value.field == "search" and "64-bit" in str(e.value)


def test_assemble_grasp_with_no_fingers_is_an_error_not_a_crash(case1):
    with pytest.raises(ValueError, match="at least one finger"):
        graspopt.assemble_grasp(graspopt.Space.PLANAR, [], case1.object, np.eye(4))


def test_max_candidates_refuses_before_any_work(tmp_path, capsys):
    path = small_toml(tmp_path)
    n = graspopt.load(path).candidate_count
    code = cli.main(["solve", str(path), "--max-candidates", str(n - 1), "--no-figures", "--quiet",
                     "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and f"{n:,} candidates" in err and "--max-candidates" in err
    assert not (tmp_path / "o" / "result.json").exists()
    assert cli.main(["solve", str(path), "--max-candidates", str(n), "--no-figures", "--quiet",
                     "--out", str(tmp_path / "o")]) == 0


def test_absurd_thread_counts_are_capped_with_a_note(tmp_path, capsys):
    code = cli.main(["solve", str(small_toml(tmp_path)), "--threads", str(2**70), "--no-figures", "--quiet",
                     "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 0, err
    assert "threads capped at" in err
    assert json.loads((tmp_path / "o" / "result.json").read_text())["stats"]["threads"] <= 4 * (os.cpu_count() or 1)


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["object"].update(weight=5e-324), "object.weight"),
    (lambda d: d["hand"]["fingers"][0]["links"][0].update(length=1e308), "hand.fingers[0].links[0].length"),
    (lambda d: d["hand"]["fingers"][0]["links"][0].update(com=[1e200, 0.0]), "hand.fingers[0].links[0].com[0]"),
    (lambda d: d["search"].update(base_x={"min": -0.05, "max": 0.05, "step": 2e-8}), "search"),
])
def test_magnitudes_are_refused_at_load_naming_the_field(edit, field):
    d = tomllib.loads((REPO / "examples" / "paper-case1.toml").read_text())
    edit(d)
    with pytest.raises(graspopt.ScenarioError) as e:
        graspopt.build(d)
    assert e.value.field == field, str(e.value)


def test_an_internal_failure_of_the_core_is_exit_4_with_a_message(tmp_path, monkeypatch, capsys):
    """A RuntimeError from the core (what a vertex LP's numerical_failure raises) is a defect of graspopt, not of
    the file: exit 4 and one line naming the file, never a traceback."""
    from graspopt import cli

    def fails(*args, **kwargs):
        raise RuntimeError("vertex LP: numerical_failure")

    monkeypatch.setattr(cli._core, "solve", fails)
    path = small_toml(tmp_path)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 4
    err = capsys.readouterr().err
    assert "internal error" in err and str(path) in err and "numerical_failure" in err and "Traceback" not in err
    assert not (tmp_path / "o" / "result.json").exists()


@pytest.mark.parametrize("argv", [["solve", "{case}", "--top", "2147483648"],
                                  ["solve", "{case}", "--subsample", "99999999999999999999"],
                                  ["solve", "{case}", "--subsample", "5", "--seed", "18446744073709551616"],
                                  ["diagnose", "{case}", "--examples", "4294967296"]])
def test_integers_beyond_c_int_range_exit_2(tmp_path, argv):
    """Beyond a C int, an option was a TypeError traceback (exit 1) from the binding (issue 24): now exit 2."""
    case = str(Path(__file__).resolve().parents[1] / "examples" / "paper-case1.toml")
    argv = [a.replace("{case}", case) for a in argv] + (["--out", str(tmp_path / "out")] if argv[0] == "solve" else [])
    r = subprocess.run([sys.executable, "-m", "graspopt", *argv], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and "2147483647" in r.stderr
