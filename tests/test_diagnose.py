"""Why candidates fail step 1 (``graspopt.diagnose`` and ``graspopt diagnose``):
its counts against the search's own stats and against a brute force that
evaluates every candidate one by one and tallies its fingers' tracks."""

import collections
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from test_search import random_scenario

import graspopt as go

ROOT = Path(__file__).resolve().parents[1]
RULES = ["none", "base_object", "unreachable", "joint_limits", "link_object", "contact_change", "finger_palm",
         "obstacle", "coupled_joints", "finger_finger"]


def test_candidate_counts_are_the_searchs(case1):
    d = go.diagnose(case1)
    st = go.solve(case1, threads=2).stats
    assert sum(d["candidates"].values()) == case1.candidate_count == st["candidates"]
    assert d["candidates"]["none"] == st["feasible"]
    for rule, n in d["candidates"].items():
        if rule != "none":
            assert n == st["rejected"].get(rule, 0), rule


@pytest.mark.parametrize("seed", [0, 3])
def test_counts_equal_a_brute_force(seed):
    s = random_scenario(seed)
    d = go.diagnose(s, examples=2)
    fingers, poses = len(s.hand.fingers), len(s.poses)
    cand = collections.Counter()
    track = {}  # (base index, finger, point) -> (rule, first failing pose + 1)
    touching = set()
    per_base = s.candidate_count // len(s.search.bases)
    for k in range(s.candidate_count):
        e = go.evaluate(s, s.candidate_at(k))
        cand[e.rejection] += 1
        b = k // per_base
        if e.rejection == "base_object":
            touching.add(b)
            continue
        for i, t in enumerate(e.fingers):
            key = (b, i, e.candidate.points[i])
            value = (t.rejection, 0 if t.rejection == "none" else t.failed_pose + 1)
            assert track.setdefault(key, value) == value  # a track does not depend on the other fingers
    assert d["bases_touching"] == len(touching)
    assert d["candidates"] == {r: cand.get(r, 0) for r in RULES}
    expected = {r: np.zeros((fingers, poses + 1), dtype=int) for r in RULES}
    for (_, i, _), (rule, column) in track.items():
        expected[rule][i, column] += 1
    for r in RULES:
        np.testing.assert_array_equal(np.asarray(d["tracks"][r]), expected[r], err_msg=r)
    # every track of every clear base was counted once
    total = sum(np.asarray(d["tracks"][r]).sum() for r in RULES)
    assert total == (len(s.search.bases) - len(touching)) * fingers * len(s.object.candidates)
    # examples: at most 2 per rule, each of a rule that occurs, each one a real failure
    by_rule = collections.Counter(x["rule"] for x in d["examples"])
    for rule, n in by_rule.items():
        assert n <= 2 and d["candidates"][rule] > 0
    for x in d["examples"]:
        if x["finger"] >= 0:
            b = int(np.argmin(np.linalg.norm(np.asarray(s.search.bases) - np.asarray(x["base"]), axis=1)))
            assert track[(b, x["finger"], x["points"][0])] == (x["rule"], x["pose"] + 1)


def tight_limits_case1(tmp_path) -> Path:
    """The paper's Case I with the second joints held to [0, 0.05] rad: the fingers cannot bend."""
    d = tomllib.loads((ROOT / "examples" / "paper-case1.toml").read_text())
    for f in d["hand"]["fingers"]:
        f["links"][1]["lower"], f["links"][1]["upper"] = 0.0, 0.05
    path = tmp_path / "tight.toml"
    path.write_text(go.dump(d))
    return path


def run(*args):
    return subprocess.run([sys.executable, "-m", "graspopt", *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT)


def test_cli_diagnose_names_the_rule_that_rejects_everything(tmp_path):
    path = tight_limits_case1(tmp_path)
    out = tmp_path / "diagnosis.json"
    p = run("diagnose", path, "--examples", "2", "--json", out)
    assert p.returncode == 1, p.stderr
    assert "finger tracks" in p.stdout and "by first failing rule" in p.stdout
    data = json.loads(out.read_text())
    assert data["candidates"]["none"] == 0
    limits = np.asarray(data["tracks"]["joint_limits"]).sum()
    assert limits > 0
    assert re.search(r"joint_limits: .* from base .* to point \d+, first at (B_r|pose \d+): joint 2 would need q = ",
                     p.stdout), p.stdout
    # the solve that finds nothing points to diagnose
    s = run("solve", path, "--no-figures", "--out", tmp_path / "res")
    assert s.returncode == 1
    assert "graspopt diagnose" in s.stdout


def test_cli_diagnose_of_a_feasible_file():
    p = run("diagnose", ROOT / "examples" / "paper-case1.toml", "--examples", "0")
    assert p.returncode == 0, p.stderr
    assert re.search(r"feasible\s+\d+", p.stdout)
    assert "examples:" not in p.stdout


def test_unreachable_says_how_far_beyond_the_reach(case1):
    """Case I's first base (-0.05, -0.155) and point 0 (x = -0.025, y = -0.05 + 0.1/40 = -0.0475): finger 1's
    first joint is at (-0.065, -0.155) (half the 0.03 spacing to the left), so the point is
    sqrt(0.04² + 0.1075²) = 0.11470 m away, 0.01470 m beyond its two 0.05 m links (a hand derivation)."""
    d = go.diagnose(case1, examples=1)
    example = [e for e in d["examples"] if e["rule"] == "unreachable"][0]
    assert example["finger"] == 0 and list(example["points"]) == [0] and example["pose"] == -1
    assert np.allclose(example["base"][:2], [-0.05, -0.155])
    assert example["detail"] == "the point is 0.1147 m from the finger's first joint, 0.0147 m beyond its links' reach of 0.1 m"


def _box_depth(points, half, samples=20001):
    """How deep the polyline's segments reach into the axis-aligned box |x| ≤ half (centred at the origin):
    sampled finely, each inside point's distance to the nearest face (numpy only, no graspopt geometry)."""
    out = []
    for a, b in zip(points[:-1], points[1:]):
        t = np.linspace(0.0, 1.0, samples)[:, None]
        p = a + t * (b - a)
        inside = np.all(np.abs(p) < half, axis=1)
        out.append(float(np.max(np.min(half - np.abs(p[inside]), axis=1))) if inside.any() else 0.0)
    return out


@pytest.mark.parametrize("space", ["planar", "spatial"])
def test_link_object_says_which_link_and_how_deep(space, case1):
    """Case I, planar and as a spatial file: a link_object example names the link and its depth into the box,
    checked against the depth sampled along that link's segment at the configuration evaluate gives (numpy)."""
    if space == "spatial":
        from test_spatial_results import small_spatial
        s = go.build(small_spatial(4))
    else:
        s = case1
    diag = go.diagnose(s, examples=50)
    link_object = [e for e in diag["examples"] if e["rule"] == "link_object"]
    assert link_object and all(e["detail"] for e in link_object), [e["detail"] for e in link_object if not e["detail"]]
    examples = [e for e in link_object if "into the object" in e["detail"]]
    assert examples
    half = np.array([0.05, 0.1, 0.03 if space == "spatial" else 1.0]) / 2.0  # Case I's 0.05 x 0.10 box
    for e in examples[:5]:
        m = re.match(r"link (\d+) \(.*\) reaches ([\d.e+-]+) mm into the object", e["detail"])
        assert m, e["detail"]
        link, depth = int(m.group(1)), float(m.group(2)) / 1e3
        points = [e["points"][0], (e["points"][0] + 1) % len(s.object.candidates)]
        if e["finger"] == 1:
            points.reverse()
        ev = go.evaluate(s, go.Candidate(np.asarray(e["base"]), points))
        track = ev.fingers[e["finger"]]
        fp = track.reference if e["pose"] < 0 else track.poses[e["pose"]]
        X = np.asarray(s.reference_pose if e["pose"] < 0 else s.poses[e["pose"]])
        pts = (np.linalg.inv(X) @ np.c_[np.asarray(fp.points), np.ones(len(fp.points))].T).T[:, :3]  # box frame
        sampled = _box_depth(pts, half)
        assert int(np.argmax(sampled)) + 1 == link
        assert depth == pytest.approx(max(sampled), rel=1e-3, abs=3e-6)  # 4 digits printed
