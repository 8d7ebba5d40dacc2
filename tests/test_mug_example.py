"""examples/mug.toml: a non-convex mesh (the mug of examples/make_mug.py)
held by a three-finger hand written in the file. It loads, its candidate list
is what make_mug.py --candidates prints, and a copy with one of its palm
placements solves to a feasible optimum that exhaustive search confirms (the
same candidate and ρ). The mug is not
convex: the segment between two of its vertices crosses its cavity."""

from __future__ import annotations

import importlib.util
import math
import tomllib

import numpy as np

import graspopt

from test_cli import REPO

MUG = REPO / "examples" / "mug.toml"


def _make_mug():
    spec = importlib.util.spec_from_file_location("make_mug", REPO / "examples" / "make_mug.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_mug_is_not_convex():
    # Two of its vertices, on the outer wall at 0° and 180°, 70 mm up: their
    # midpoint is on the axis, in the cavity (above the 6 mm bottom).
    m = _make_mug()
    v, _ = m.mug_mesh()
    a, b = np.array([m.R, 0.0, m.Z3]), np.array([-m.R, 0.0, m.Z3])
    assert np.min(np.linalg.norm(v - a, axis=1)) < 1e-15 and np.min(np.linalg.norm(v - b, axis=1)) < 1e-15
    mid = (a + b) / 2
    assert m.BOTTOM < mid[2] < m.H and np.hypot(mid[0], mid[1]) < m.r


def test_candidates_are_what_make_mug_prints():
    listed = tomllib.loads(MUG.read_text())["object"]["candidates"]
    made = _make_mug().mug_candidates(REPO / "examples" / "mug.obj")
    assert len(listed) == len(made) > 0
    for c, (p, n, _) in zip(listed, made):
        assert c["point"] == [float(x) for x in p]
        assert c["normal"] == [float(x) + 0.0 for x in n]


def test_mug_loads_and_solves_as_exhaustive_search_does():
    s = graspopt.load(str(MUG))
    assert len(s.hand.fingers) == 3 and len(s.object.candidates) == 54
    # A copy with one of its three palm placements (the whole file takes
    # three times as long: `graspopt solve examples/mug.toml`), searched both
    # ways: a feasible optimum, the same.
    d = tomllib.loads(MUG.read_text())
    d["object"]["file"] = str(REPO / "examples" / "mug.obj")
    d["search"]["bases"] = [[-0.095, 0.0, 0.0]]
    one = graspopt.build(d)
    bb = graspopt.solve(one, threads=1)
    ex = graspopt.solve(one, threads=1, exhaustive=True)
    assert bb.status == ex.status == "optimal"
    assert bb.optimum_index == ex.optimum_index
    assert bb.rho == ex.rho
    assert bb.stats["feasible"] == ex.stats["feasible"] > 0
    assert math.isfinite(bb.rho) and bb.rho > 0
