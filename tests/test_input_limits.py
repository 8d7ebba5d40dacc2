"""Inputs that used to exhaust memory, spin or overflow (issue 24), refused at load time naming the field and the
figure, or handled in memory that follows what was asked, not the whole search space:

- magnitudes beyond 1e9 (SI units): a link mass of 1e308 spun in the branch and bound, and 1e308 masses and
  wrenches ended in exit 4 or an OverflowError in the figures;
- sets whose vertices over all poses pass 10,000,000 (a half circle or gravity cap of 10^7, or 10^6 poses):
  a MemoryError;
- `cone_sides` up to 2^31 − 1 was accepted;
- `--subsample` allocated 8 bytes per candidate of the whole space, `--top 2147483647` 8 bytes per rank;
- the refinement and the bracket's second search went on (or lost what was proved) after Ctrl-C;
- a slow load did not hear Ctrl-C at all."""

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt import ScenarioError, cli
from test_spatial_results import small_spatial

REPO = Path(__file__).resolve().parents[1]
CASE1 = (REPO / "examples/paper-case1.toml").read_text()
MUG = (REPO / "examples/mug.toml").read_text()


def case1_with(tmp_path, old: str, new: str, name: str = "s.toml") -> Path:
    assert old in CASE1
    path = tmp_path / name
    path.write_text(CASE1.replace(old, new))
    return path


# ------------------------------------------------------------------ magnitudes

@pytest.mark.parametrize("old,new,field", [
    ("mass = 0.025", "mass = 1e308", "hand.fingers[0].links[0].mass"),
    ("weight = 4.0", "weight = 1e308", "object.weight"),
    ("weight = 4.0", "weight = 2e9", "object.weight"),
    ("radius = 4.0", "radius = 1e308", "required.wrenches.half_circle.radius"),
    ("angular_accelerations = [0.5, -0.5]", "angular_accelerations = [0.5, -1e10]",
     "required.accelerations.rotation.angular_accelerations[1]"),
    ("width = 0.05", "width = -1e300", "object.width"),
])
def test_magnitudes_beyond_1e9_are_refused_naming_the_field(tmp_path, old, new, field):
    with pytest.raises(ScenarioError, match=r"magnitude at most 1000000000") as e:
        graspopt.load(case1_with(tmp_path, old, new))
    assert field in str(e.value)


def test_a_weight_whose_mass_passes_1e9_names_the_weight(tmp_path):
    path = case1_with(tmp_path, "g = 9.8", "g = 1e-3")
    path.write_text(path.read_text().replace("weight = 4.0", "weight = 1e7"))
    with pytest.raises(ScenarioError, match=r"object\.weight: .*at most 1000000000.0 kg, got mass 10000000000.0 kg"):
        graspopt.load(path)


def test_a_spatial_density_whose_mass_passes_1e9_names_the_density(tmp_path):
    (tmp_path / "mug.obj").write_bytes((REPO / "examples/mug.obj").read_bytes())
    path = tmp_path / "mug.toml"
    path.write_text(MUG.replace("mass = 0.3\n", "density = 1e9\n"))  # ~3.5e-4 m³ of mug: 3.5e5 kg, fine
    graspopt.load(path)
    path.write_text(MUG.replace("mass = 0.3\n", "density = 1e9\n").replace("[object]\nshape = \"mesh\"\n",
                                                                         "[object]\nshape = \"mesh\"\nscale = [100.0, 100.0, 100.0]\n"))
    with pytest.raises(ScenarioError, match=r"object\.density: expected a mass of at most"):
        graspopt.load(path)


def test_large_magnitudes_within_the_bound_keep_the_problem_well_posed(tmp_path):
    """Near the bound the problem is still well posed: with every mass and force ×1e8 (link masses, the weight,
    the half circle: up to 4e8), rho is ×1e8 (the torques are linear in them together: an independent check)."""
    grid = {"base_x = { min = -0.05, max = 0.05, step = 0.005 }": "base_x = { min = 0.0, max = 0.01, step = 0.005 }",
            "base_y = { min = -0.155, max = -0.055, step = 0.005 }": "base_y = { min = -0.07, max = -0.06, step = 0.005 }"}
    base = CASE1
    for a, b in grid.items():
        base = base.replace(a, b)
    big = base.replace("mass = 0.025", "mass = 2500000.0").replace("weight = 4.0", "weight = 4e8")
    big = big.replace("radius = 4.0", "radius = 4e8")
    (tmp_path / "base.toml").write_text(base)
    (tmp_path / "big.toml").write_text(big)
    ref = graspopt.solve(graspopt.load(tmp_path / "base.toml"), threads=1)
    scaled = graspopt.solve(graspopt.load(tmp_path / "big.toml"), threads=1)
    assert ref.status == scaled.status == "optimal"
    assert scaled.rho == pytest.approx(1e8 * ref.rho, rel=1e-9)
    assert scaled.optimum_index == ref.optimum_index


def test_the_core_refuses_magnitudes_from_the_api_too():
    r = graspopt._core
    with pytest.raises(ValueError, match=r"object\.mass: must be at most 1e\+09 in magnitude"):
        r.Object(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), 1e308, np.eye(3), 0.5)
    with pytest.raises(ValueError, match=r"object\.inertia: must be at most 1e\+09"):
        r.Object(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), 1.0, 1e12 * np.eye(3), 0.5)


# ------------------------------------------------------------------ counts before memory

@pytest.mark.parametrize("old,new,field,figures", [
    ("count = 33", "count = 10000000", "required.wrenches.half_circle.count", "10000000 vertices x 5 poses"),
    ("count = 33", "count = 2000001", "required.wrenches.half_circle.count", "2000001 vertices x 5 poses"),
    ("angles = [-0.2, -0.1, 0.0, 0.1, 0.2]", "angles = { min = -0.2, max = 0.2, step = 0.0000004 }",
     "required.wrenches.half_circle.count", "33 vertices x 1000001 poses"),
])
def test_sets_beyond_1e7_vertices_over_all_poses_are_refused_before_they_are_made(tmp_path, old, new, field, figures):
    t0 = time.process_time()
    with pytest.raises(ScenarioError, match="expected at most 10000000 vertices over all poses") as e:
        graspopt.load(case1_with(tmp_path, old, new))
    assert field in str(e.value) and figures in str(e.value)
    assert time.process_time() - t0 < 30  # nothing of 10^7 made: a refusal, not a long load (it took 11 s to fail)


def test_gravity_cap_counts_times_poses_are_refused(tmp_path):
    (tmp_path / "mug.obj").write_bytes((REPO / "examples/mug.obj").read_bytes())
    path = tmp_path / "mug.toml"
    path.write_text(MUG.replace("count = 3\n", "count = 5000001\n"))
    with pytest.raises(ScenarioError, match=r"gravity_cap\.count: expected at most 10000000 vertices over all poses, "
                                            r"got 5000001 vertices x 2 poses"):
        graspopt.load(path)


def test_cone_sides_at_most_1024(tmp_path):
    text = graspopt.dump(small_spatial(8))
    (tmp_path / "ok.toml").write_text(text.replace("cone_sides = 8", "cone_sides = 1024"))
    assert graspopt.load(tmp_path / "ok.toml").cones.sides == 1024
    (tmp_path / "big.toml").write_text(text.replace("cone_sides = 8", "cone_sides = 2147483647"))
    with pytest.raises(ScenarioError, match=r"solver\.cone_sides: expected an integer <= 1024, got 2147483647"):
        graspopt.load(tmp_path / "big.toml")


def _splitmix_subsample(n: int, k: int, seed: int) -> list:
    """The documented sample (docs/decisions.md): splitmix64 and a partial Fisher–Yates shuffle of 0..n−1, the
    first k sorted, written out with the whole array (the reference the sparse one in the core must equal)."""
    mask = (1 << 64) - 1
    state = seed
    idx = list(range(n))
    for i in range(min(k, n)):
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        z ^= z >> 31
        j = i + z % (n - i)
        idx[i], idx[j] = idx[j], idx[i]
    return sorted(idx[:min(k, n)])


@pytest.mark.parametrize("k,seed", [(3000, 0), (20000, 7)])
def test_the_subsample_is_the_documented_one(case1, k, seed):
    """The candidates a subsample searches are exactly the reference shuffle's: the feasible ones among them are
    the feasible candidates of the whole space (a full solve) that the reference sample holds."""
    every = graspopt.solve(case1, threads=1, keep_values=True)
    feasible = set(int(i) for i in every.values["index"])
    sub = graspopt.solve(case1, threads=1, subsample=k, seed=seed, keep_values=True)
    sample = _splitmix_subsample(case1.candidate_count, k, seed)
    assert sub.stats["candidates"] == k
    assert sorted(int(i) for i in sub.values["index"]) == sorted(feasible.intersection(sample))


def _limited_memory(gib: float):
    def apply():
        limit = int(gib * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return apply


def test_subsample_of_a_huge_space_needs_memory_for_the_sample_only(tmp_path):
    """The mug with a candidate on every triangle: 6.6e8 candidates. --subsample 10 allocated 5.3 GB (8 bytes per
    candidate of the space); under a 3 GiB address-space limit it now searches its ten candidates."""
    (tmp_path / "mug.obj").write_bytes((REPO / "examples/mug.obj").read_bytes())
    start, end = MUG.index("candidates = ["), MUG.index("]\n\n# S_B")
    (tmp_path / "mug.toml").write_text(MUG[:start] + "candidates = { spacing = 0.1 }\n" + MUG[end + 2:])
    run = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(tmp_path / "mug.toml"), "--out",
                          str(tmp_path / "out"), "--subsample", "10", "--threads", "1", "--quiet", "--no-figures"],
                         capture_output=True, text=True, timeout=300, preexec_fn=_limited_memory(3))
    assert run.returncode in (0, 1), run.stderr  # optimal, or none of the ten feasible: a result either way
    data = json.loads((tmp_path / "out/result.json").read_text())
    assert data["stats"]["candidates"] == 10 and "Traceback" not in run.stderr


# ------------------------------------------------------------------ Ctrl-C

def test_refine_stops_when_asked_and_the_grid_optimum_stands(case1):
    result = graspopt.solve(case1, threads=1)
    calls = []

    def keep_going():
        calls.append(1)
        return len(calls) < 3

    refined = graspopt._core.refine(case1, result, keep_going=keep_going)
    assert not refined.refined and refined.reason == "interrupted: the grid optimum stands"
    assert len(calls) == 3 and refined.rho == result.rho
    full = graspopt._core.refine(case1, result)
    assert full.refined and full.evaluations > 3  # the stop cut a refinement that had more to do


def test_ctrl_c_during_refine_keeps_the_proven_grid_optimum(tmp_path, monkeypatch):
    """SIGINT while --refine runs: it stops at the next evaluation, result.json keeps the proven grid optimum
    (status optimal) with the refinement marked interrupted, and the exit status is 130."""
    path = tmp_path / "s.toml"
    path.write_text(CASE1)
    real = cli._refine

    def refine_with_a_ctrl_c(sc, result, keep_going=None):
        first = [True]

        def hit_once():
            if first[0]:
                first[0] = False
                signal.raise_signal(signal.SIGINT)  # the user's Ctrl-C, at the first evaluation
            return keep_going()
        return real(sc, result, keep_going=hit_once)
    monkeypatch.setattr(cli, "_refine", refine_with_a_ctrl_c)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "out"), "--refine", "--quiet"]) == 130
    data = json.loads((tmp_path / "out/result.json").read_text())
    assert data["status"] == "optimal" and data["rho"] == pytest.approx(0.302161, abs=1e-6)
    assert data["refined"]["refined"] is False and "interrupted" in data["refined"]["reason"]


def test_ctrl_c_during_the_brackets_second_search_says_what_was_proved(tmp_path, monkeypatch, capsys):
    """SIGINT in the second (circumscribed) search: result.json is "stopped", saying so, with the first search's
    proven optimum (rho, its own lower bound too) as the inscribed side of the bracket, the other side null."""
    path = tmp_path / "s.toml"
    path.write_text(graspopt.dump(small_spatial(8)))
    real, calls = graspopt._core.solve, []

    def solve(scenario, **kw):
        calls.append(scenario.cones.approximation)
        if len(calls) == 2:
            inner = kw["progress"]

            def progress(*a):
                signal.raise_signal(signal.SIGINT)
                return inner(*a)
            kw["progress"] = progress
        return real(scenario, **kw)
    monkeypatch.setattr(cli._core, "solve", solve)
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 130
    data = json.loads((tmp_path / "out/result.json").read_text())
    first = real(graspopt.load(path), threads=1)
    assert len(calls) == 2 and first.status == "optimal"
    assert data["status"] == "stopped" and "second search (circumscribed pyramid)" in data["reason"]
    assert data["rho"] == pytest.approx(first.rho, rel=1e-12) and data["lower_bound"] == data["rho"]
    assert data["bracket"]["inscribed"] == data["rho"] and data["bracket"]["circumscribed"] is None
    assert "stopped: interrupted by Ctrl-C" in capsys.readouterr().err


def test_ctrl_c_ends_a_slow_load_at_once(tmp_path):
    """A load that takes seconds in the core (10^7 candidate points on a rectangle) ends within a second of
    SIGINT (it did not hear it until the load returned), by the signal: nothing has been written."""
    path = case1_with(tmp_path, "candidates = { vertical_sides = 20 }", "candidates = { vertical_sides = 2500000, "
                                                                            "horizontal_sides = 2500000 }")
    proc = subprocess.Popen([sys.executable, "-m", "graspopt", "validate", str(path)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    time.sleep(1.5)  # the interpreter started and the core is reading
    assert proc.poll() is None, "the load ended before it could be interrupted"
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=30)
    assert time.monotonic() - t0 < 1.0 and proc.returncode == -signal.SIGINT


# ------------------------------------------------------------------ the Python API's argument types

@pytest.mark.parametrize("finger, key", [
    ({"tip": 3}, r"fingers\[0\]\.tip: expected the tip link's name \(a str\), got int"),
    ({"tip": "l_tip", "contact": 5}, r"fingers\[0\]\.contact: expected a dict"),
    ({"tip": "l_tip", "contact": {"centre": "x"}}, r"fingers\[0\]\.contact\.centre: expected 3 numbers, got str"),
    ({"tip": "l_tip", "contact": {"radius": [1]}}, r"fingers\[0\]\.contact\.radius: expected a number, got list"),
    ({"tip": "l_tip", "rest": {"a": 1}}, r"fingers\[0\]\.rest: expected a list of joint angles, got dict"),
])
def test_wrong_types_in_a_finger_spec_are_type_errors_naming_the_key(finger, key):
    """They were RuntimeError("Unable to cast Python instance ...") from pybind11, naming nothing."""
    urdf = str(REPO / "tests/data/planar_two_finger_hand.urdf")
    with pytest.raises(TypeError, match=key):
        graspopt._core.load_hand(urdf, palm="palm", fingers=[finger])


def test_a_progress_callback_may_return_any_truth_value(case1):
    """Its answer is read as Python reads a truth value (it was cast to bool: a RuntimeError for, e.g., a str)."""
    assert graspopt.solve(case1, threads=1, progress=lambda *a: "go on").status == "optimal"
    assert graspopt.solve(case1, threads=1, progress=lambda *a: 0).status == "interrupted"


def test_a_workspace_whose_step_1_could_not_fit_in_memory_is_refused_before_any_work(tmp_path, capsys):
    """10^6 poses with one vertex in each set load (2·10^6 vertices); step 1 would keep each of Case I's 35,280
    finger tracks at every pose, 8 TB were all feasible: refused at once with the figures (exit 2)."""
    text = CASE1.replace("angles = [-0.2, -0.1, 0.0, 0.1, 0.2]", "angles = { min = -0.2, max = 0.2, step = 0.0000004 }")
    text = text.replace("angular_accelerations = [0.5, -0.5]", "angular_accelerations = [0.5]")
    text = text.replace("[required.wrenches.half_circle]\nradius = 4.0\ncount = 33",
                        "[required.wrenches]\nvertices = [[0.0, 4.0, 0.0]]")
    path = tmp_path / "poses.toml"
    path.write_text(text)
    assert len(graspopt.load(path).poses) == 1_000_001
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "out"), "--quiet", "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert "workspace: step 1 may keep 3.53e+04 finger tracks" in err and "1000001 poses" in err
    assert not (tmp_path / "out").exists()
