"""Generated candidate points are counted before any is made (issue 24). A tiny `spacing` or `cap_spacing`
allocated for minutes or exhausted memory (a mesh spacing of 1e-20 even overflowed each triangle's
subdivision count and silently gave one point per triangle); now every generator refuses more than
10,000,000 points (kMaxCandidatePoints, cpp/include/graspopt/solid.hpp) naming the field and the count it
would need. And an 82,000-triangle mesh, whose load checked every candidate point against every triangle
(67-80 s), loads through the mesh's bounding-volume tree."""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt import ScenarioError, cli

REPO = Path(__file__).resolve().parents[1]
LIMIT = 10_000_000


def icosphere(level: int, radius: float):
    """The icosahedron's triangles cut in four `level` times, pushed out to the sphere: 20·4^level triangles,
    counter-clockwise seen from outside."""
    t = (1 + 5 ** 0.5) / 2
    V = [np.array(v, float) / np.linalg.norm(v) for v in
         [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
          (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        middle = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in middle:
                p = V[a] + V[b]
                V.append(p / np.linalg.norm(p))
                middle[key] = len(V) - 1
            return middle[key]

        F = [f for a, b, c in F for f in ((a, m(a, b), m(c, a)), (b, m(b, c), m(a, b)), (c, m(c, a), m(b, c)),
                                          (m(a, b), m(b, c), m(c, a)))]
    return radius * np.array(V), np.array(F)


@pytest.fixture(scope="module")
def fine_sphere(tmp_path_factory):
    """An 81,920-triangle sphere of radius 5 cm as OBJ, and its (vertices, triangles)."""
    V, F = icosphere(6, 0.05)
    path = tmp_path_factory.mktemp("mesh") / "sphere.obj"
    path.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V.tolist()) +
                    "".join(f"f {a} {b} {c}\n" for a, b, c in (F + 1).tolist()))
    return path, V, F


def mug_with(obj: dict) -> dict:
    d = tomllib.loads((REPO / "examples" / "mug.toml").read_text())
    d["object"] = dict(obj, mass=0.3, friction=0.6)
    return d


def mesh_count(V, F, spacing: float) -> float:
    """mesh_surface_candidates' count by its rule: k = ⌈longest edge / spacing⌉ per triangle, k(k+1)/2 points."""
    P = V[F]
    longest = np.max([np.linalg.norm(P[:, a] - P[:, b], axis=1) for a, b in ((0, 1), (1, 2), (2, 0))], axis=0)
    k = np.maximum(1.0, np.ceil(longest / spacing - 1e-12))
    return float(np.sum(k * (k + 1) / 2))


def refused_count(message: str, field: str) -> float:
    """The count a refusal names, after checking it names the field and the limit."""
    assert f"{field}: expected at most {LIMIT} candidate points" in message, message
    return float(re.search(r"would need ([0-9.e+]+)$", message).group(1))


def test_an_82k_triangle_mesh_loads(fine_sphere):
    """Its 81,920 points (one per triangle at a 2 mm spacing) each checked against the triangles near it."""
    path, V, F = fine_sphere
    assert len(F) == 81_920
    scenario = graspopt.build(mug_with({"shape": "mesh", "file": str(path), "candidates": {"spacing": 0.002}}))
    assert len(scenario.object.candidates) == mesh_count(V, F, 0.002) == len(F)


@pytest.mark.parametrize("spacing", [1e-9, 1e-21, 5e-324])
def test_an_82k_triangle_mesh_refuses_a_tiny_spacing_with_its_count(fine_sphere, spacing):
    """1e-9 would need 4e16 points (it allocated until memory ran out); 1e-21 and the smallest double overflowed
    each triangle's subdivision count (an int) and gave one point per triangle."""
    path, V, F = fine_sphere
    with pytest.raises(ScenarioError) as e:
        graspopt.build(mug_with({"shape": "mesh", "file": str(path), "candidates": {"spacing": spacing}}))
    message = str(e.value)
    if spacing == 5e-324:  # longest edge / spacing is +inf
        assert "object.candidates.spacing: expected at most" in message and "would need more than 1e308" in message
    else:
        assert refused_count(message, "object.candidates.spacing") == pytest.approx(mesh_count(V, F, spacing), rel=5e-3)


def test_the_command_line_refuses_a_tiny_mesh_spacing_with_exit_2(fine_sphere, tmp_path, capsys):
    path, _, _ = fine_sphere
    text = (REPO / "examples" / "mug.toml").read_text()
    start = text.index("[object]")
    end = text.index("\n[", start + 1)
    scenario = tmp_path / "sphere.toml"
    scenario.write_text(text[:start] + f'[object]\nshape = "mesh"\nfile = "{path}"\nmass = 0.3\nfriction = 0.6\n'
                        'candidates = { spacing = 1e-9 }\n' + text[end:])
    assert cli.main(["validate", str(scenario)]) == 2
    err = capsys.readouterr().err
    assert "object.candidates.spacing: expected at most 10000000 candidate points" in err and "would need" in err


def test_a_polyhedron_refuses_a_tiny_face_spacing_with_its_count():
    """The cube's 6 faces of 6 cm: at a spacing s each face's lattice is (⌊0.06/s⌋ + 1)² points."""
    corners = [[x, y, z] for x in (-0.03, 0.03) for y in (-0.03, 0.03) for z in (-0.03, 0.03)]
    d = mug_with({"shape": "polyhedron", "vertices": corners, "candidates": {"spacing": 1e-9}})
    with pytest.raises(ScenarioError) as e:
        graspopt.build(d)
    assert refused_count(str(e.value), "object.candidates.spacing") == pytest.approx(6 * (0.06 / 1e-9 + 1) ** 2, rel=1e-6)
    d["object"]["candidates"]["spacing"] = 0.005  # a spacing the limit allows: made as before
    assert len(graspopt.build(d).object.candidates) == 6 * 11 * 11


def test_a_cylinder_refuses_a_tiny_cap_spacing_with_its_count():
    """Radius 2 cm: each cap's square lattice has (2⌊r/s⌋ + 1)² points, beside around × along on the side."""
    d = mug_with({"shape": "cylinder", "radius": 0.02, "height": 0.1,
                  "candidates": {"around": 12, "along": 4, "cap_spacing": 1e-9}})
    with pytest.raises(ScenarioError) as e:
        graspopt.build(d)
    expected = 12 * 4 + 2 * (2 * math.floor(0.02 / 1e-9) + 1) ** 2
    assert refused_count(str(e.value), "object.candidates.cap_spacing") == pytest.approx(expected, rel=1e-6)
    d["object"]["candidates"].update(around=10000, along=10000, cap_spacing=0.0)  # 10^8 on the side alone
    with pytest.raises(ScenarioError, match=r"object\.candidates\.around: expected at most 10000000 candidate points, "
                                            r"around x along = 10000 x 10000 would need 100000000"):
        graspopt.build(d)


def test_a_box_refuses_too_many_points_per_side_before_making_them():
    d = mug_with({"shape": "box", "size": [0.06, 0.04, 0.1], "candidates": {"per_side": 2000}})
    with pytest.raises(ScenarioError, match=r"object\.candidates\.per_side: expected at most 10000000 candidate "
                                            r"points, per_side 2000 would need 24000000"):
        graspopt.build(d)


def test_the_generators_refuse_alike_through_python():
    V, T = graspopt.box_mesh(np.array([0.03, 0.02, 0.01]))
    with pytest.raises(ValueError, match=r"^spacing: expected at most 10000000 candidate points, spacing 1e-20"):
        graspopt.mesh_surface_candidates(V, T, 1e-20)
    with pytest.raises(ValueError, match=r"^cap_spacing: expected at most 10000000"):
        graspopt.cylinder_candidates(0.02, 0.1, 8, 2, 1e-9)
    with pytest.raises(ValueError, match=r"^spacing: expected at most 10000000"):
        graspopt.face_lattice_candidates(graspopt.box_polyhedron(np.array([0.03, 0.02, 0.01])), 1e-9)
