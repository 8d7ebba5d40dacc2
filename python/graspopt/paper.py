"""The paper's two numerical examples (Watanabe & Yoshikawa 2003, §5), built in
code exactly as ``docs/paper-examples.md`` fixes them, with the core's
generators (graspopt/generators.hpp), the same ones the scenario file reader uses.

Orders that the spec leaves to us (they decide candidate indices and ties):
- candidate points: the left side (x = -0.025) bottom to top, indices 0-19,
  then the right side (x = 0.025) bottom to top, indices 20-39;
- base grid: ``bases[ix * 21 + iy]``, b_x ascending outer, b_y ascending inner;
- Case II poses: Δx ascending outer, Δy ascending inner;
- RAS vertices in the paper's order (Case I: α = +0.5, then -0.5).
"""

from __future__ import annotations

import math

import numpy as np

from . import _core

G = 9.8
WEIGHT = 4.0
MASS = WEIGHT / G
WIDTH, HEIGHT = 0.05, 0.10
FRICTION = 0.5
LINK_LENGTH, LINK_MASS = 0.05, 0.025
JOINT_SPACING = 0.03
PIVOT = np.array([-0.005, -0.065])
DELTA = 0.001


def grid(lo: float, hi: float, step: float) -> list[float]:
    """lo, lo + step, …, hi, each rounded to the nearest double of its decimal value (the core's range)."""
    return list(_core.range_values(lo, hi, step))


def hand() -> _core.Hand:
    pi = math.pi
    mounts, segment = _core.spaced_base(2, JOINT_SPACING)
    f1 = _core.Finger([_core.rod_link(LINK_LENGTH, LINK_MASS, pi / 2, pi),
                       _core.rod_link(LINK_LENGTH, LINK_MASS, -pi, 0.0)], mounts[0], "finger 1")
    f2 = _core.Finger([_core.rod_link(LINK_LENGTH, LINK_MASS, 0.0, pi / 2),
                       _core.rod_link(LINK_LENGTH, LINK_MASS, 0.0, pi)], mounts[1], "finger 2")
    return _core.Hand([f1, f2], [segment])


def candidate_points() -> list[_core.CandidatePoint]:
    """20 points on each vertical side: left bottom to top (0-19), then right (20-39)."""
    return _core.side_candidates(WIDTH, HEIGHT, 20)


def rectangle() -> _core.Object:
    return _core.rectangle_object(WIDTH, HEIGHT, MASS, FRICTION, candidate_points())


def refs_vertices() -> list[_core.WrenchVertex]:
    """The 33 vertices of the upward half circle of radius 4 N, with g̃_i = -w_i / m_b."""
    return _core.half_circle_wrenches(WEIGHT, 33, MASS)


def search_space() -> _core.SearchSpace:
    bx = grid(-0.05, 0.05, 0.005)
    by = grid(-0.155, -0.055, 0.005)
    bases = np.array([[x, y] for x in bx for y in by])
    return _core.SearchSpace(bases, len(bx), len(by), DELTA, 1e-9)


def reference_grasp() -> _core.Candidate:
    return _core.Candidate(np.array([0.0, -0.08]), [10, 30])


def rotation_about(point: np.ndarray, theta: float) -> np.ndarray:
    """The object pose rotated by theta about a point of the reference frame."""
    return _core.planar_rotation_about(point, theta)


def case1() -> _core.Scenario:
    poses = _core.rotation_workspace(PIVOT, [-0.2, -0.1, 0.0, 0.1, 0.2])
    accelerations = _core.rotation_accelerations(poses, PIVOT, [0.5, -0.5])
    sets = _core.RequiredSets(accelerations, [refs_vertices() for _ in poses])
    return _core.Scenario("paper-case1", _core.Space.PLANAR, hand(), rectangle(), poses, sets, search_space(),
                          reference=reference_grasp())


def case2() -> _core.Scenario:
    shifts = grid(-0.01, 0.01, 0.005)
    poses = _core.translation_workspace(shifts, shifts, 0.0)
    ras = [np.array(v, dtype=float) for v in ((0.5, -0.5, 0), (-0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0))]
    sets = _core.RequiredSets([list(ras) for _ in poses], [refs_vertices() for _ in poses])
    return _core.Scenario("paper-case2", _core.Space.PLANAR, hand(), rectangle(), poses, sets, search_space(),
                          reference=reference_grasp())
