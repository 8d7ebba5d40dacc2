"""Non-convex planar objects (docs/decisions.md, "Non-convex planar objects"): a
U-shaped object held from inside its notch, through the scenario file and the
command line, its optimum's fingers inside the convex hull but outside the U
(point-in-polygon by matplotlib, not graspopt); branch and bound against
exhaustive search; the figures drawing the U's own outline; and bad polygons
refused with exit status 2 naming object.vertices."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import graspopt  # noqa: E402
from graspopt import ScenarioError, cli, figures  # noqa: E402
from graspopt.scenario_file import load_file  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402

# A U opening down (its notch toward the hand), 0.07 x 0.05 with a notch
# 0.04 wide and 0.035 deep; its area centroid at the origin: the full
# rectangle's centre is at y = -0.005 and the notch's at y = -0.0125, so
# (0.0035 * -0.005 - 0.0014 * -0.0125) / 0.0021 = 0.
U = [[0.035, 0.02], [-0.035, 0.02], [-0.035, -0.03], [-0.02, -0.03], [-0.02, 0.005], [0.02, 0.005],
     [0.02, -0.03], [0.035, -0.03]]
U_TOML = """
# A U held from inside its notch by two short fingers pushing on its walls.
name = "u-notch"
[hand.base]
spacing = 0.03
[[hand.fingers]]
links = [ { length = 0.025, mass = 0.025, lower = 0.0, upper = "pi" },
          { length = 0.025, mass = 0.025, lower = 0.0, upper = "pi" } ]
[[hand.fingers]]
links = [ { length = 0.025, mass = 0.025, lower = 0.0, upper = "pi" },
          { length = 0.025, mass = 0.025, lower = "-pi", upper = 0.0 } ]
[object]
vertices = VERTICES
mass = 0.2
friction = 0.6
candidates = [
  { point = [-0.02, -0.025], normal = [-1.0, 0.0] }, { point = [-0.02, -0.015], normal = [-1.0, 0.0] },
  { point = [-0.02, -0.005], normal = [-1.0, 0.0] }, { point = [-0.01, 0.005], normal = [0.0, 1.0] },
  { point = [0.0, 0.005], normal = [0.0, 1.0] }, { point = [0.01, 0.005], normal = [0.0, 1.0] },
  { point = [0.02, -0.005], normal = [1.0, 0.0] }, { point = [0.02, -0.015], normal = [1.0, 0.0] },
  { point = [0.02, -0.025], normal = [1.0, 0.0] } ]
[workspace.rotation]
about = [0.0, -0.02]
angles = [-0.1, 0.0, 0.1]
[required.accelerations.rotation]
about = [0.0, -0.02]
angular_accelerations = [0.5, -0.5]
[required.wrenches.half_circle]
radius = 1.0
count = 5
[search]
base_x = { min = -0.01, max = 0.01, step = 0.005 }
base_y = { min = -0.05, max = -0.03, step = 0.005 }
"""


def write_u(tmp_path: Path, vertices=U) -> Path:
    p = tmp_path / "u.toml"
    p.write_text(U_TOML.replace("VERTICES", json.dumps(vertices)))
    return p


@pytest.fixture(scope="module")
def u_solved(tmp_path_factory):
    loaded = load_file(write_u(tmp_path_factory.mktemp("u")))
    return loaded, graspopt.solve(loaded.scenario, threads=1)


def test_u_inertia_is_the_rectangle_minus_the_notch(u_solved):
    loaded, _ = u_solved
    # Independent: I_zz of the 0.07 x 0.05 rectangle minus the notch's, each by parallel axes (same density).
    rho = 0.2 / 0.0021
    def izz(w, h, cx, cy):
        m = rho * w * h
        return m * (w * w + h * h) / 12 + m * (cx * cx + cy * cy)
    want = izz(0.07, 0.05, 0.0, -0.005) - izz(0.04, 0.035, 0.0, -0.0125)
    assert loaded.scenario.object.inertia[2][2] == pytest.approx(want, rel=1e-12)


def test_the_optimum_reaches_into_the_notch(u_solved):
    loaded, r = u_solved
    assert r.status == "optimal"
    s = loaded.scenario
    outline = MplPath(np.array(U))
    hull = MplPath(np.array([[-0.035, -0.03], [0.035, -0.03], [0.035, 0.02], [-0.035, 0.02]]))
    inside_hull = 0
    for p, f in enumerate(r.optimum.fingers):
        for pose in [f.reference] + list(f.poses):
            pts = np.asarray(pose.points)[:, :2]
            # points along every link, the tip excluded (it touches the object)
            for a, b in zip(pts[:-1], pts[1:]):
                ts = np.linspace(0.0, 0.98, 50)
                seg = a + ts[:, None] * (b - a)
                inside_hull += int(hull.contains_points(seg, radius=-1e-6).sum())
        # at B_r (identity pose) the links stay outside the U itself
        pts = np.asarray(f.reference.points)[:, :2]
        for a, b in zip(pts[:-1], pts[1:]):
            seg = a + np.linspace(0.0, 0.98, 200)[:, None] * (b - a)
            assert not outline.contains_points(seg, radius=-1e-9).any(), f"finger {p + 1} enters the U"
    assert inside_hull > 0, "the optimum must use the notch (inside the convex hull)"
    # its fingertips are on the notch's walls
    for point in r.optimum.candidate.points:
        c = s.object.candidates[point]
        assert abs(abs(c.point[0]) - 0.02) < 1e-12 or abs(c.point[1] - 0.005) < 1e-12


def test_branch_and_bound_is_exhaustive_on_the_u(u_solved):
    loaded, bb = u_solved
    ex = graspopt.solve(loaded.scenario, threads=1, exhaustive=True)
    assert ex.status == bb.status == "optimal"
    assert ex.optimum_index == bb.optimum_index
    assert ex.rho == pytest.approx(bb.rho, abs=1e-12)
    assert ex.stats["feasible"] == bb.stats["feasible"] > 0


def test_cli_solves_the_u(u_solved, tmp_path):
    path = write_u(tmp_path)
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--no-figures"]) == 0
    data = json.loads((out / "result.json").read_text())
    _, r = u_solved
    assert data["rho"] == pytest.approx(r.rho, abs=1e-12)
    assert data["optimum"]["points"] == list(r.optimum.candidate.points)


def test_figures_draw_the_u_outline(u_solved, tmp_path):
    loaded, r = u_solved
    assert figures.worst_case_figure(loaded, r, tmp_path / "worst_case.png").stat().st_size > 10_000
    # The object patch is the U itself (eight vertices, the notch kept), not its hull.
    fig = figures.draw_grasp(loaded, r.optimum, r.rho)
    outlines = [np.asarray(p.get_xy())[:-1] for ax in fig.axes for p in ax.patches
                if isinstance(p, matplotlib.patches.Polygon) and len(p.get_xy()) == len(U) + 1]
    assert any(np.allclose(o, U) for o in outlines), "the U's outline is not drawn"
    matplotlib.pyplot.close(fig)


@pytest.mark.parametrize("vertices, words", [
    ([[0, 0], [0.1, 0], [0, 0.1], [0.1, 0.1]], "edges 1 (vertex 1 to 2) and 3 (vertex 3 to 0) meet"),
    (U[:5] + [U[1]] + U[5:], "vertices 1 and 5 are the same point"),
    (U[::-1], "clockwise"),
    ([[0, 0], [0.05, 0], [0.1, 0], [0.05, 0.05]], "vertex 1 lies on the line through its neighbours"),
    ([[0, 0], [0.05, 0], [0.1, 0]], "vertex 0 lies on the line"),
])
def test_bad_polygons_exit_2_naming_object_vertices(tmp_path, capsys, vertices, words):
    path = write_u(tmp_path, vertices)
    with pytest.raises(ScenarioError, match="object.vertices"):
        load_file(path)
    assert cli.main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "object.vertices" in err and words in err, err
