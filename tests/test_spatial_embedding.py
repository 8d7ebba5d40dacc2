"""The planar problem embedded in 3-D, on random scenarios of this test's own:
each is written twice from the same random numbers, once as a planar
description and once as a spatial one (z-axis joints, the rectangle as a box
of random depth, the same candidates, poses, bases and sets lifted to 3-D,
an aligned 4-sided inscribed pyramid, whose section in the plane is the
planar cone), and both are solved. The two share no step-1 code
(planar_step1 against spatial_step1) and no reader path for geometry, so
agreement checks both: the same feasible and enveloping counts and
rejections, the same optimum and ρ to 1e-9."""

from __future__ import annotations

import math

import numpy as np
import pytest

import graspopt
from conftest import tier_budget

N_SCENARIOS = 30
N_SAMPLE = 12  # the default run's sample (the first seeds); the long tier adds the rest
PI = math.pi


def descriptions(seed: int) -> tuple[dict, dict]:
    """(planar, spatial) descriptions of one random two-finger scenario around a rectangle: random size, μ,
    links, base grid below the object, 4-7 candidate points per vertical side, 1-3 poses (B_r, rotations about
    random points, translations), 1-3 RAS vertices per pose, REFS 3-7 upward forces of m g."""
    rng = np.random.default_rng(7000 + seed)
    w, h, depth = rng.uniform(0.03, 0.07), rng.uniform(0.06, 0.12), rng.uniform(0.01, 0.2)
    mu, mass = float(rng.uniform(0.2, 1.0)), float(rng.uniform(0.2, 0.6))
    points = []  # (x, y, nx)
    for x, nx in ((-w / 2, 1.0), (w / 2, -1.0)):
        points += [(x, float(y), nx) for y in np.sort(rng.uniform(-0.45 * h, 0.45 * h, int(rng.integers(4, 8))))]
    half = float(rng.uniform(0.01, 0.025))
    lengths, masses = rng.uniform(0.035, 0.06, 4), rng.uniform(0.01, 0.04, 4)
    limits = [(PI / 2, PI), (-PI, 0.0), (0.0, PI / 2), (0.0, PI)]
    fingers = [{"name": f"finger {i + 1}",
                "links": [{"length": float(lengths[2 * i + j]), "mass": float(masses[2 * i + j]), "inertia": "rod",
                           "lower": limits[2 * i + j][0], "upper": limits[2 * i + j][1]} for j in range(2)]}
               for i in range(2)]
    nx, ny, step = int(rng.integers(3, 5)), int(rng.integers(3, 5)), float(rng.uniform(0.004, 0.008))
    cx, cy = rng.uniform(-0.005, 0.005), -h / 2 - rng.uniform(0.012, 0.03)
    bases = [(float(cx + step * (i - (nx - 1) / 2)), float(cy + step * (j - (ny - 1) / 2)))
             for i in range(nx) for j in range(ny)]
    poses = []  # (x, y, θ) of the object frame
    for i in range(int(rng.integers(1, 4))):
        u = rng.random()
        if i == 0 and u < 0.4:
            poses.append((0.0, 0.0, 0.0))
        elif u < 0.7:  # a turn by θ about c: origin c − R(θ) c
            c, th = np.array([rng.uniform(-w / 2, w / 2), rng.uniform(-h / 2 - 0.02, -h / 2)]), rng.uniform(-0.1, 0.1)
            R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
            o = c - R @ c
            poses.append((float(o[0]), float(o[1]), float(th)))
        else:
            d = rng.uniform(-0.005, 0.005, 2)
            poses.append((float(d[0]), float(d[1]), 0.0))
    accelerations = [[[float(a) for a in np.concatenate([rng.uniform(-0.5, 0.5, 2), rng.uniform(-1.0, 1.0, 1)])]
                      for _ in range(int(rng.integers(1, 4)))] for _ in poses]
    weight = mass * 9.8
    angles = np.sort(rng.uniform(0.0, PI, int(rng.integers(3, 8))))
    forces = [(weight * math.cos(a), weight * math.sin(a)) for a in angles]

    planar = {
        "name": f"embed-{seed}", "space": "planar",
        "hand": {"base": {"spacing": 2 * half}, "fingers": fingers},
        "object": {"shape": "rectangle", "width": float(w), "height": float(h), "mass": mass, "friction": mu,
                   "candidates": [{"point": [x, y], "normal": [n, 0.0]} for x, y, n in points]},
        "workspace": {"poses": [list(p) for p in poses]},
        "required": {"accelerations": {"per_pose": accelerations},
                     "wrenches": {"vertices": [{"wrench": [fx, fy, 0.0], "gravity": [-fx / mass, -fy / mass]}
                                               for fx, fy in forces]}},
        "search": {"bases": [list(b) for b in bases]},
    }

    def matrix(x, y, th):
        c, s = math.cos(th), math.sin(th)
        return [[c, -s, 0.0, x], [s, c, 0.0, y], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]

    spatial = {
        "name": f"embed-{seed}-3d", "space": "spatial",
        "hand": planar["hand"],
        "object": {"shape": "box", "size": [float(w), float(h), float(depth)], "mass": mass, "friction": mu,
                   "candidates": [{"point": [x, y, 0.0], "normal": [n, 0.0, 0.0]} for x, y, n in points]},
        "workspace": {"poses": [matrix(*p) for p in poses]},
        "required": {"accelerations": {"per_pose": [[[a[0], a[1], 0.0, 0.0, 0.0, a[2]] for a in at]
                                                    for at in accelerations]},
                     "wrenches": {"vertices": [{"wrench": [fx, fy, 0.0, 0.0, 0.0, 0.0],
                                                "gravity": [-fx / mass, -fy / mass, 0.0]} for fx, fy in forces]}},
        "search": {"bases": [[x, y, 0.0] for x, y in bases]},
        "solver": {"cone_sides": 4, "cone_approximation": "inscribed"},
    }
    return planar, spatial


@pytest.mark.parametrize("seed", [k if k < N_SAMPLE else pytest.param(k, marks=pytest.mark.long)
                                  for k in range(N_SCENARIOS)])
def test_random_planar_scenario_embedded_in_3d_gives_the_planar_answer(seed):
    planar_d, spatial_d = descriptions(seed)
    planar = graspopt.solve(graspopt.build(planar_d))
    spatial = graspopt.solve(graspopt.build(spatial_d))
    p, s = planar.stats, spatial.stats
    for key in ("candidates", "feasible", "enveloping"):
        assert s[key] == p[key], key
    assert s["rejected"] == p["rejected"]
    assert spatial.status == planar.status
    if planar.status == "optimal":
        assert spatial.rho == pytest.approx(planar.rho, rel=1e-9, abs=0)
        assert spatial.optimum_index == planar.optimum_index
        assert list(spatial.optimum.candidate.points) == list(planar.optimum.candidate.points)


@pytest.mark.budget
def test_the_family_is_not_trivial():
    """Enough of the family is feasible, with enveloping grasps among them, for the comparison to mean something."""
    n = tier_budget(N_SAMPLE, N_SCENARIOS)
    feasible = enveloping = 0
    for seed in range(n):
        r = graspopt.solve(graspopt.build(descriptions(seed)[0]))
        feasible += r.status == "optimal"
        enveloping += r.stats["enveloping"] > 0
    assert feasible >= n // 2 and enveloping >= 3, (feasible, enveloping)
