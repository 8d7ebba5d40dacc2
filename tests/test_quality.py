"""The Ferrari–Canny ε (graspopt.epsilon_quality, cpp/src/grasp_quality.cpp):
a hand-derived value, zero without force closure, invariance under rotation,
and the support function and Qhull as independent checks of the hull."""

import math

import numpy as np
import pytest

import graspopt
from graspopt import _core

PLANAR = _core.Space.PLANAR
SPATIAL = _core.Space.SPATIAL


def contact(point, normal, mu=0.5, finger=0):
    return _core.Contact(finger, 1, np.asarray(point, float), np.asarray(normal, float), mu)


def support_min(W, directions):
    """min over the unit directions u of max_i u·w_i: the support function's least value."""
    return float((directions @ W).max(axis=1).min())


def support_min_refined(W, directions, rounds=3000, seed=3):
    """support_min, then a random local search from the best direction with a
    shrinking step: the least support value to ~1e-7, found without any hull."""
    rng = np.random.default_rng(seed)
    h = lambda u: float((u @ W).max())  # noqa: E731
    u = directions[int(np.argmin((directions @ W).max(axis=1)))]
    best, step = h(u), 0.05
    for _ in range(rounds):
        v = u + step * rng.normal(size=u.shape)
        v /= np.linalg.norm(v)
        hv = h(v)
        if hv < best:
            u, best = v, hv
        else:
            step = max(step * 0.995, 1e-12)
    return best


def sphere(n, dim, seed=1):
    """n unit directions in dim dimensions: a Fibonacci sphere in 3-D (even coverage), else Gaussian."""
    if dim == 3:
        k = np.arange(n) + 0.5
        z = 1 - 2 * k / n
        phi = math.pi * (1 + 5 ** 0.5) * k
        r = np.sqrt(1 - z * z)
        return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    u = np.random.default_rng(seed).normal(size=(n, dim))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def test_symmetric_two_contact_grasp_matches_the_hand_derivation():
    """Two fingertips at (∓a, 0) on the sides of the paper's 0.05 × 0.10
    rectangle, inward normals ±x, μ, torques about the centre divided by
    r = √(0.025² + 0.05²) (its largest radius); s = aμ/r.

    The left contact's cone edges are (1, ±μ) with moment p_x f_y = ∓aμ, the
    right one's (−1, ∓μ) with moment a f_y = ∓aμ, so the four primitive
    wrenches are w1 = (1, μ, −s), w2 = (1, −μ, s), w3 = (−1, −μ, −s),
    w4 = (−1, μ, s). They sum to 0: a tetrahedron with its centroid at the
    origin, whose symmetries ((x, y, z) → (−x, −y, z) and (x, −y, −z)) map any
    vertex to any other, so all four faces are at the same distance. The face
    w1 w2 w3 has normal (w2 − w1) × (w3 − w1) = 4 (μs, −s, −μ) and offset
    n̂·w1 = μs / √(μ²s² + s² + μ²), while n̂·w4 = −3μs/√(…) is below it:
        ε = μs / √(μ²s² + μ² + s²) = 1 / √(1 + 1/μ² + 1/s²).
    (μ = 0.5, a = 0.025: s² = a²μ²/r² = 1/20, so ε = 1/√(1 + 4 + 20) = 1/5.)"""
    a, mu = 0.025, 0.5
    r = math.hypot(0.025, 0.05)
    s = a * mu / r
    cs = [contact([-a, 0], [1, 0], mu), contact([a, 0], [-1, 0], mu, finger=1)]
    W = graspopt.primitive_wrenches(PLANAR, cs, [0, 0], r)
    expected_w = np.array([[1, mu, -s], [1, -mu, s], [-1, -mu, -s], [-1, mu, s]]).T
    np.testing.assert_allclose(W, expected_w, atol=1e-15)
    eps = graspopt.epsilon_quality(PLANAR, cs, [0, 0], r)
    assert eps == pytest.approx(1 / math.sqrt(1 + 1 / mu ** 2 + 1 / s ** 2), rel=1e-12)
    assert eps == pytest.approx(0.2, rel=1e-12)
    # the torque scale matters: without it (r = 1) s = aμ and ε is much smaller
    assert graspopt.epsilon_quality(PLANAR, cs, [0, 0], 1.0) == pytest.approx(
        1 / math.sqrt(1 + 1 / mu ** 2 + 1 / (a * mu) ** 2), rel=1e-12)
    # the object's largest radius, as GraspIt! scales torques
    assert graspopt.max_radius([[0.025, 0.05], [-0.025, -0.05], [0.0, 0.01]], [0, 0]) == pytest.approx(r, rel=1e-15)


@pytest.mark.parametrize("contacts", [
    # both fingertips on the left side: nothing pulls the object left
    [([-0.025, 0.0], [1, 0]), ([-0.025, 0.02], [1, 0])],
    # opposed but frictionless: the hull is a segment, no torque at all
    [([-0.025, 0.0], [1, 0], 0.0), ([0.025, 0.0], [-1, 0], 0.0)],
    # one contact alone holds nothing
    [([-0.025, 0.0], [1, 0])],
])
def test_no_force_closure_gives_zero(contacts):
    cs = [contact(c[0], c[1], c[2] if len(c) > 2 else 0.5, finger=i) for i, c in enumerate(contacts)]
    assert graspopt.epsilon_quality(PLANAR, cs, [0, 0], 0.056) == 0.0


def test_the_origin_on_the_hull_boundary_is_zero():
    # unit square's corners shifted so the origin lies on an edge: not strictly inside
    W = np.array([[0.0, 1.0, 1.0, 0.0], [-0.5, -0.5, 0.5, 0.5]])
    assert graspopt.ball_in_hull_radius(W) == 0.0
    assert graspopt.ball_in_hull_radius(W - np.array([[0.5], [0.0]])) == pytest.approx(0.5, rel=1e-12)
    # a flat hull in 3-D (every point with z = 0) holds no ball
    flat = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0], [0.0, 0.0, 0.0, 0.0]])
    assert graspopt.ball_in_hull_radius(flat) == 0.0


def three_finger_grasp(angle=0.0, shift=(0.0, 0.0)):
    """An asymmetric planar grasp of the paper's rectangle, turned by `angle` and moved by `shift`."""
    R = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    t = np.asarray(shift, float)
    raw = [([-0.025, 0.01], [1, 0], 0.5), ([0.025, -0.01], [-1, 0], 0.6), ([0.004, 0.05], [0, -1], 0.3)]
    return [contact(R @ np.array(p) + t, R @ np.array(n, float), mu, finger=i) for i, (p, n, mu) in enumerate(raw)], t


def test_rotating_the_whole_grasp_keeps_epsilon():
    r = math.hypot(0.025, 0.05)
    base, _ = three_finger_grasp()
    e0 = graspopt.epsilon_quality(PLANAR, base, [0, 0], r)
    assert e0 > 0.05
    for angle, shift in [(0.7, (0.0, 0.0)), (-2.1, (0.3, -0.2)), (math.pi, (1.0, 2.0))]:
        cs, t = three_finger_grasp(angle, shift)
        assert graspopt.epsilon_quality(PLANAR, cs, t, r) == pytest.approx(e0, rel=1e-10)
    # but not under moving the reference point alone: the torques change
    assert graspopt.epsilon_quality(PLANAR, base, [0.01, 0.0], r) != pytest.approx(e0, rel=1e-3)


def test_epsilon_is_the_least_support_value_planar():
    """ε = min over unit u of max_i u·w_i: every sampled direction gives at least
    ε, and a local search from the best of 20,000 evenly spread ones reaches it."""
    r = math.hypot(0.025, 0.05)
    cs, _ = three_finger_grasp()
    W = graspopt.primitive_wrenches(PLANAR, cs, [0, 0], r)
    eps = graspopt.ball_in_hull_radius(W)
    assert eps > 0.05
    dirs = sphere(20_000, 3)
    assert eps <= support_min(W, dirs) + 1e-12
    assert support_min_refined(W, dirs) == pytest.approx(eps, abs=1e-6)


def test_random_point_sets_against_the_support_function_and_qhull():
    rng = np.random.default_rng(7)
    spatial = pytest.importorskip("scipy.spatial")
    for dim, k in [(2, 6), (3, 9), (4, 10)]:
        for _ in range(5):
            W = rng.normal(size=(dim, k))
            eps = graspopt.ball_in_hull_radius(W)
            hull = spatial.ConvexHull(W.T)
            # Qhull's facets: n·x + b ≤ 0 inside, |n| = 1; the origin's margin is −b
            q = max(0.0, float((-hull.equations[:, -1]).min()))
            assert eps == pytest.approx(q, abs=1e-12)
            assert eps <= max(0.0, support_min(W, sphere(20_000, dim))) + 1e-12


def test_spatial_grasp_with_pyramids():
    """Three fingertips on a cube of side 0.05, 8-sided inscribed pyramids: ε > 0,
    every edge has unit normal force, and Qhull's facets agree."""
    cs = [contact([-0.025, 0.0, 0.0], [1, 0, 0]), contact([0.025, 0.01, 0.0], [-1, 0, 0], finger=1),
          contact([0.0, -0.025, 0.01], [0, 1, 0], finger=2), contact([0.0, 0.01, 0.025], [0, 0, -1], finger=3)]
    r = math.sqrt(3) * 0.025
    W = graspopt.primitive_wrenches(SPATIAL, cs, [0, 0, 0], r, sides=4)
    assert W.shape == (6, 16)
    normals = np.repeat(np.array([c.normal for c in cs]), 4, axis=0).T
    np.testing.assert_allclose((W[:3] * normals).sum(axis=0), 1.0, rtol=1e-14)  # unit normal force
    eps = graspopt.epsilon_quality(SPATIAL, cs, [0, 0, 0], r, sides=4)
    assert eps > 0
    assert eps <= support_min(W, sphere(50_000, 6)) + 1e-12
    spatial = pytest.importorskip("scipy.spatial")
    q = float((-spatial.ConvexHull(W.T).equations[:, -1]).min())
    assert eps == pytest.approx(q, rel=1e-9)


def test_too_many_wrenches_is_a_clear_error():
    W = np.random.default_rng(0).normal(size=(6, 60))
    with pytest.raises(ValueError, match="too many for the exact hull"):
        graspopt.ball_in_hull_radius(W)


def test_bad_arguments():
    cs = [contact([-0.025, 0.0], [1, 0])]
    with pytest.raises(ValueError, match="torque_scale"):
        graspopt.epsilon_quality(PLANAR, cs, [0, 0], 0.0)
    with pytest.raises(ValueError, match="wrenches"):
        graspopt.ball_in_hull_radius(np.array([[0.0, math.nan, 1.0, 2.0]]))


def test_result_json_reports_epsilon_of_the_optimum_at_B_r(case1):
    """optimum.epsilon_quality: the contacts at B_r (fingertip and enveloping vertex), torques about
    the object's centre divided by its largest radius, recomputed here from the contacts by hand."""
    from graspopt.result_json import epsilon_quality
    r = graspopt.solve(case1, threads=1)
    cs = [c for t in r.optimum.fingers for c in t.reference.contacts]
    assert len(cs) == 3  # finger 1's fingertip and its enveloped vertex, finger 2's fingertip
    W = []
    for c in cs:
        n = np.asarray(c.normal)[:2]
        t = np.array([-n[1], n[0]])
        p = np.asarray(c.point)[:2]
        for f in (n + 0.5 * t, n - 0.5 * t):
            W.append([f[0], f[1], (p[0] * f[1] - p[1] * f[0]) / math.hypot(0.025, 0.05)])
    W = np.array(W).T
    expected = graspopt.ball_in_hull_radius(W)
    assert expected > 0
    assert epsilon_quality(case1, r.optimum) == pytest.approx(expected, rel=1e-12)
    assert support_min_refined(W, sphere(20_000, 3)) == pytest.approx(expected, abs=1e-6)


def test_result_json_epsilon_is_null_only_for_too_large_hulls(case1, monkeypatch):
    from graspopt import result_json
    ev = graspopt.evaluate(case1, case1.reference)

    def too_many(*a, **k):
        raise ValueError("wrenches: 60 points in 6-D give 5e7 subsets to try, more than 5e6: too many for the exact hull")

    monkeypatch.setattr(result_json._core, "epsilon_quality", too_many)
    assert result_json.epsilon_quality(case1, ev) is None

    def broken(*a, **k):
        raise ValueError("torque_scale: must be positive")

    monkeypatch.setattr(result_json._core, "epsilon_quality", broken)
    with pytest.raises(ValueError, match="torque_scale"):
        result_json.epsilon_quality(case1, ev)
