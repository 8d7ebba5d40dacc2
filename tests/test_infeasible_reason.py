"""When step 1 passes candidates but every one has a vertex LP with no solution, the reason names one
(issue 26): the lowest-index candidate that passed step 1, its base and points, and its first vertex
without a solution, so that `graspopt evaluate` can show it.

The scene: the spatial Case I (planar fingers, the box's side faces, in-plane normals) without friction,
asked to hold a force along z. With μ = 0 every contact force is along its normal, and every normal lies in
the plane z = 0, so no contact forces give a z force: every vertex LP is infeasible (derived here, not
computed), while the zero wrench at rest is held by no force at all."""

import re

import numpy as np

import graspopt
from test_spatial_results import small_spatial


def test_the_reason_names_an_example_candidate_and_vertex():
    d = small_spatial(4)
    d["required"]["wrenches"] = {"vertices": [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 50.0, 0.0, 0.0, 0.0]]}
    d["required"]["accelerations"] = {"vertices": [[0.0] * 6]}  # at rest: f = 0 holds vertex 0
    d["object"]["friction"] = 0.0
    s = graspopt.build(d)
    assert all(abs(c.normal[2]) < 1e-12 for c in s.object.candidates)  # the derivation's premise
    r = graspopt.solve(s, threads=1)
    assert r.status == "infeasible" and r.stats["feasible"] > 0
    m = re.search(r"candidate (\d+) \(base .*\), points ([\d ]+)\) at pose (\d+), acceleration vertex (\d+), "
                  r"wrench vertex (\d+)", r.reason)
    assert m, r.reason
    index, points = int(m.group(1)), [int(p) for p in m.group(2).split()]
    pose, j, xi = int(m.group(3)), int(m.group(4)), int(m.group(5))
    # the lowest-index candidate that passes step 1
    first = next(k for k in range(s.candidate_count) if graspopt.evaluate(s, s.candidate_at(k)).rejection == "none")
    assert index == first and points == list(s.candidate_at(index).points)
    # its first vertex with no solution: the z force (vertex 1) at the first pose and acceleration
    assert (pose, j, xi) == (0, 0, 1)
    ev = graspopt.evaluate(s, s.candidate_at(index))
    assert not ev.feasible
    assert "graspopt evaluate" in r.reason
