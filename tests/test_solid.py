"""The spatial foundations through the Python bindings: shapes, their mass
properties (against a tetrahedron decomposition written here with numpy and
against closed forms), candidate points and the spatial generators (by hand)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import graspopt

# Canonical covariance ∫ x xᵀ dV of the unit tetrahedron (0, e1, e2, e3).
CANONICAL = np.array([[2.0, 1.0, 1.0], [1.0, 2.0, 1.0], [1.0, 1.0, 2.0]]) / 120.0


def tetra_mass_properties(vertices, triangles):
    """Volume, centroid and inertia about it of a closed mesh as a sum of signed
    tetrahedra (origin, a, b, c): ∫ x xᵀ dV = det(A) A C Aᵀ, A = (a b c)."""
    V = np.asarray(vertices, dtype=float)
    vol, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for t in np.asarray(triangles):
        Amat = V[t].T
        det = np.linalg.det(Amat)
        vol += det / 6.0
        first += det / 6.0 * Amat.sum(axis=1) / 4.0
        second += det * Amat @ CANONICAL @ Amat.T
    c = first / vol
    cov = second - vol * np.outer(c, c)
    return vol, c, np.trace(cov) * np.eye(3) - cov


def test_box_and_cylinder_closed_forms_and_meshes():
    h = np.array([0.03, 0.02, 0.05])
    p = graspopt.box_mass_properties(h, 500.0)
    m = 500.0 * 8 * h.prod()
    assert p.mass == pytest.approx(m, rel=1e-14)
    assert np.allclose(np.diag(p.inertia), m / 3 * np.array([h[1]**2 + h[2]**2, h[2]**2 + h[0]**2, h[0]**2 + h[1]**2]),
                       rtol=1e-14, atol=0)
    V, T = graspopt.box_mesh(h)
    assert V.shape == (8, 3) and T.shape == (12, 3)
    vol, c, inertia = tetra_mass_properties(V, T)
    q = graspopt.mesh_mass_properties(V, T, 500.0)
    assert q.volume == pytest.approx(vol, rel=1e-13)
    assert np.allclose(q.inertia, 500.0 * inertia, rtol=0, atol=1e-12 * np.abs(inertia).max() * 500)
    cyl = graspopt.cylinder_mass_properties(0.02, 0.1, 1000.0)
    mc = 1000.0 * math.pi * 0.02**2 * 0.1
    assert np.allclose(np.diag(cyl.inertia), [mc * (3 * 0.0004 + 0.01) / 12] * 2 + [mc * 0.0004 / 2], rtol=1e-14)
    V, T = graspopt.cylinder_mesh(0.02, 0.1, 512)
    t = graspopt.mesh_mass_properties(V, T, 1000.0)
    assert t.volume == pytest.approx(cyl.volume, rel=1e-4)
    assert np.allclose(np.diag(t.inertia), np.diag(cyl.inertia), rtol=2e-4)


def test_random_hull_against_tetrahedra():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(25, 3)) * [0.03, 0.02, 0.04] + [0.1, -0.2, 0.3]
    hull = graspopt.convex_hull(pts)
    normals, offsets = np.asarray(hull.normals), np.asarray(hull.offsets)
    # every input point inside every face's half-space; every hull vertex is an input point
    assert (pts @ normals.T - offsets).max() <= 1e-12
    for v in np.asarray(hull.vertices):
        assert np.min(np.linalg.norm(pts - v, axis=1)) == 0.0
    V, T = graspopt.polyhedron_mesh(hull)
    graspopt.check_closed_mesh(V, T)
    vol, c, inertia = tetra_mass_properties(V, T)
    p = graspopt.polyhedron_mass_properties(hull, 2.0)
    assert p.volume == pytest.approx(vol, rel=1e-12)
    assert np.allclose(p.centroid, c, rtol=0, atol=1e-14)
    assert np.allclose(p.inertia, 2.0 * inertia, rtol=0, atol=1e-12 * np.abs(inertia).max())
    with pytest.raises(ValueError, match="coplanar"):
        graspopt.convex_hull(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]]))


def test_open_mesh_is_refused():
    V, T = graspopt.box_mesh(np.ones(3))
    with pytest.raises(ValueError, match="not closed"):
        graspopt.check_closed_mesh(V, T[:-1])
    with pytest.raises(ValueError, match="inward facing"):
        graspopt.mesh_mass_properties(V, T[:, ::-1], 1.0)


def test_candidates_on_surface_with_inward_normals():
    h = np.array([0.03, 0.02, 0.01])
    c = graspopt.box_face_candidates(h, 2)
    assert len(c) == 24
    for p in c:
        x, n = np.asarray(p.point), np.asarray(p.normal)
        assert np.abs(np.abs(x) - h).min() == 0.0
        assert (np.abs(x + 1e-7 * n) < h).all() and not (np.abs(x - 1e-7 * n) < h).all()
    V, T = graspopt.box_mesh(h)
    m = graspopt.mesh_surface_candidates(V, T, 0.01)
    assert len(m) == sum(k * (k + 1) // 2 for k in
                         [math.ceil(max(np.linalg.norm(V[a] - V[b]) for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])))
                                    / 0.01) for t in T])
    cyl = graspopt.cylinder_candidates(0.02, 0.06, 6, 2, 0.0)
    assert len(cyl) == 12
    assert np.allclose(np.asarray(cyl[0].point), [0.02, 0, -0.015]) and np.allclose(np.asarray(cyl[0].normal), [-1, 0, 0])
    hull = graspopt.box_polyhedron(h)
    lat = graspopt.face_lattice_candidates(hull, 0.008)
    assert all(np.abs(np.abs(np.asarray(p.point)) - h).min() < 1e-15 for p in lat)


def test_spatial_generators_by_hand():
    poses = graspopt.translation_grid_workspace([0.0, 0.1], [0.2], [0.0, -0.3])
    assert [tuple(np.asarray(p)[:3, 3]) for p in poses] == [(0.0, 0.2, 0.0), (0.0, 0.2, -0.3), (0.1, 0.2, 0.0),
                                                          (0.1, 0.2, -0.3)]
    turn = graspopt.axis_rotation_workspace(np.array([0, 0, 1.0]), np.array([0.1, 0, 0]), [math.pi])[0]
    assert np.allclose(turn @ [0.0, 0.0, 0.0, 1.0], [0.2, 0.0, 0.0, 1.0], atol=1e-15)
    d = graspopt.spherical_cap_directions(np.array([0, 0, -1.0]), math.pi / 3, 3)
    assert np.allclose(-d[:, 2], [1.0, 0.75, 0.5], atol=1e-15)  # cos θ_i = 1 − (1 − cos 60°) i / 2
    w = graspopt.gravity_cap_wrenches(2.0, 9.8, np.array([0, 0, 1.0]), 0.5, 4)
    assert np.allclose(np.asarray(w[0].wrench), [0, 0, 19.6, 0, 0, 0])
    assert np.allclose(np.asarray(w[0].gravity), [0, 0, -9.8])
    pose = np.eye(4)
    pose[:3, 3] = [0.1, 0.0, 0.0]
    acc = graspopt.axis_rotation_accelerations([pose], np.array([0, 0, 1.0]), np.zeros(3), [3.0, -3.0])
    assert np.allclose(acc[0][0], [0, 0.3, 0, 0, 0, 3.0]) and np.allclose(acc[0][1], [0, -0.3, 0, 0, 0, -3.0])


def _sphere_points(n: int, radius: float, seed: int) -> np.ndarray:
    p = np.random.default_rng(seed).normal(size=(n, 3))
    return radius * p / np.linalg.norm(p, axis=1)[:, None]


def test_a_polyhedron_object_of_2000_vertices_loads():
    """Issue 24: the scenario reader's polyhedron hull (object.vertices) was O(n⁴): 400 vertices took 10 s,
    2,000 hours. With Qhull (cpp/src/solid.cpp) they load at once; the C++ tests check hulls of 20,000."""
    import tomllib
    from pathlib import Path

    d = tomllib.loads((Path(__file__).resolve().parents[1] / "examples" / "mug.toml").read_text())
    d["object"] = {"shape": "polyhedron", "vertices": _sphere_points(2000, 0.04, 5).tolist(), "mass": 0.3,
                   "friction": 0.6, "candidates": {"spacing": 0.01}}
    scenario = graspopt.build(d, source="sphere.toml")
    V, T = scenario.object.surface
    assert len(V) == 2000 and len(T) == 2 * 2000 - 4  # every vertex on the hull, all faces triangles
    assert len(scenario.object.candidates) > 0
