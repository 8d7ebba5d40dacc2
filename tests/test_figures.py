"""The figures (graspopt.figures) of both paper cases and of a three-finger
hexagon: drawn, not blank, and holding what a reader needs: legend entries
for every mark, a force scale that matches the arrows, an info box with units
and without round-off beside (not over) the object, labels clear of each other
and of the markers, one panel per pose, and a base map from ``base_best`` when
the solve gives it."""

import re
import types
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import graspopt  # noqa: E402
from graspopt import _core, figures  # noqa: E402
from graspopt.result_json import split_per_finger  # noqa: E402
from graspopt.scenario_file import load_file  # noqa: E402

REPO = Path(__file__).resolve().parent.parent

HEXAGON = """
# A hexagon held by three two-link fingers, translated over a 3 x 3 grid
# while accelerated diagonally and resisting 2 N from above.
name = "hexagon-three-fingers"
[hand.base]
spacing = 0.04
[[hand.fingers]]
links = [ { length = 0.05, mass = 0.025, lower = "pi/2", upper = "pi" },
          { length = 0.05, mass = 0.025, lower = "-pi", upper = 0.0 } ]
[[hand.fingers]]
links = [ { length = 0.05, mass = 0.025, lower = "pi/4", upper = "3*pi/4" },
          { length = 0.05, mass = 0.025, lower = "-pi", upper = 0.0 } ]
[[hand.fingers]]
links = [ { length = 0.05, mass = 0.025, lower = 0.0, upper = "pi/2" },
          { length = 0.05, mass = 0.025, lower = 0.0, upper = "pi" } ]
[object]
vertices = [[0.03, 0.0], [0.015, 0.026], [-0.015, 0.026], [-0.03, 0.0], [-0.015, -0.026], [0.015, -0.026]]
weight = 2.0
friction = 0.5
candidates = { per_edge = 3 }
[workspace.translation]
x = [-0.005, 0.0, 0.005]
y = [-0.005, 0.0, 0.005]
[required.accelerations]
vertices = [[0.5, 0.5, 0.0], [-0.5, 0.5, 0.0], [0.5, -0.5, 0.0], [-0.5, -0.5, 0.0]]
[required.wrenches.half_circle]
radius = 2.0
count = 9
[search]
base_x = { min = -0.02, max = 0.02, step = 0.005 }
base_y = { min = -0.09, max = -0.05, step = 0.005 }
"""


@pytest.fixture(scope="module", params=["case1", "case2", "hexagon"])
def solved(request, tmp_path_factory):
    if request.param == "hexagon":
        path = tmp_path_factory.mktemp("hexagon") / "hexagon.toml"
        path.write_text(HEXAGON)
    else:
        path = REPO / "examples" / f"paper-{request.param}.toml"
    loaded = load_file(path)
    result = graspopt.solve(loaded.scenario, threads=1)
    assert result.status == "optimal"
    return request.param, loaded, result


def legend_texts(fig):
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
    return out


def not_blank(fig):
    fig.canvas.draw()
    px = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float)
    ink = (px.sum(axis=2) < 600).mean()  # share of pixels clearly not white
    assert 0.02 < ink < 0.8, ink


def label_boxes(ax, renderer):
    """The window boxes of the axes' annotations that carry text (the placed labels)."""
    return [(t.get_text(), t.get_window_extent(renderer)) for t in ax.texts if t.get_text() and t.get_bbox_patch()]


def assert_clear(ax, markers_xy):
    renderer = ax.figure.canvas.get_renderer()
    boxes = label_boxes(ax, renderer)
    assert boxes
    for i, (ti, bi) in enumerate(boxes):
        for tj, bj in boxes[i + 1:]:
            assert not bi.overlaps(bj), (ti, tj)
        for p in markers_xy:  # a marker is a disc of about 4 px radius
            x, y = ax.transData.transform(np.asarray(p, float)[:2])
            assert not (bi.x0 - 4 <= x <= bi.x1 + 4 and bi.y0 - 4 <= y <= bi.y1 + 4), (ti, p)


def test_grasp_figure(solved):
    name, loaded, result = solved
    sc, ev = loaded.scenario, result.optimum
    fig = figures.draw_grasp(loaded, ev, result.rho)
    try:
        not_blank(fig)
        legend = legend_texts(fig)
        for entry in ["candidate contact points", "fingertip contact", "joint", "hand base"]:
            assert any(entry in t for t in legend), (entry, legend)
        assert any("pivot" in t for t in legend) == (loaded.pivot is not None)
        assert any("enveloping contact" in t for t in legend) == bool(ev.enveloping)
        # one tile per pose, named by its motion, the worst one in red
        (tiles,) = [ax for ax in fig.axes if not ax.axison]
        (main,) = [ax for ax in fig.axes if ax.axison]
        names = {t.get_gid(): t for t in tiles.texts if (t.get_gid() or "").startswith("pose-")}
        assert len(names) == len(sc.poses)
        worst = ev.worst[0]
        for p in range(len(sc.poses)):
            t = names[f"pose-{p}"]
            title = t.get_text()
            assert title.startswith(f"pose {p}\n")
            assert ("θ = " in title) if name == "case1" else ("Δ = (" in title and "mm" in title)
            assert matplotlib.colors.same_color(t.get_color(), "red") == (p == worst)
        frames = [r for r in tiles.patches if isinstance(r, matplotlib.patches.Rectangle)]
        assert len(frames) == len(sc.poses)
        assert [matplotlib.colors.same_color(r.get_edgecolor(), "red") for r in frames].count(True) == 1
        if name == "case1":
            assert names["pose-2"].get_text() == "pose 2\nθ = 0, B_r"
        if name == "case2":  # Case II: Δx outer, Δy inner, 5 mm steps
            assert names["pose-0"].get_text() == "pose 0\nΔ = (-10, -10) mm"
            assert names["pose-7"].get_text() == "pose 7\nΔ = (-5, 0) mm"
        # the tiles do not overlap: every tile's drawing stays inside its frame
        renderer = fig.canvas.get_renderer()
        boxes = [r.get_window_extent(renderer) for r in frames]
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.overlaps(b)
        for line in tiles.lines:
            x, y = line.get_data()
            xy = tiles.transData.transform(np.column_stack([x, y]))
            assert any(b.x0 <= xy[:, 0].min() and xy[:, 0].max() <= b.x1 and b.y0 <= xy[:, 1].min()
                       and xy[:, 1].max() <= b.y1 for b in boxes)
        # every fingertip named; labels clear of each other and of contacts, joints and the base
        texts = [t.get_text() for t in main.texts]
        for i, k in enumerate(ev.candidate.points):
            assert any(f"point {k}" in t for t in texts)
        markers = [np.asarray(ev.candidate.base)[:2]]
        for track in ev.fingers:
            markers += list(np.asarray(track.reference.points)[:-1, :2])
            markers += [np.asarray(c.point)[:2] for c in track.reference.contacts]
        assert_clear(main, markers)
        # the base's centre is drawn above its bar
        bar_z = max(line.get_zorder() for line in main.lines if line.get_linewidth() >= 6)
        centre = [line for line in main.lines if line.get_marker() == "o" and
                  matplotlib.colors.same_color(line.get_markerfacecolor(), "white")]
        assert len(centre) == 1 and centre[0].get_zorder() > bar_z
        np.testing.assert_allclose(np.ravel(centre[0].get_data()), np.asarray(ev.candidate.base)[:2])
    finally:
        matplotlib.pyplot.close(fig)


def test_worst_case_figure(solved):
    name, loaded, result = solved
    sc, ev = loaded.scenario, result.optimum
    fig = figures.draw_worst_case(loaded, ev, result.rho)
    try:
        not_blank(fig)
        bars, forces_ax, side = fig.axes
        # bars: every joint torque, and ρ is the largest |τ|
        heights = [p.get_height() for p in bars.patches]
        np.testing.assert_allclose(heights, np.asarray(ev.torques), rtol=1e-12)
        assert max(abs(h) for h in heights) == pytest.approx(result.rho, rel=1e-9)
        # the force scale: a round number of newtons, as long per newton as every force arrow
        scale = [p for p in forces_ax.patches if p.get_gid() == "force-scale"]
        assert len(scale) == 1
        label = [t for t in forces_ax.texts if t.get_gid() == "force-scale-label"][0].get_text()
        newtons = float(re.fullmatch(r"force scale: ([0-9.]+) N", label).group(1))
        (x0, y0), (x1, y1) = scale[0]._posA_posB
        metres_per_newton = np.hypot(x1 - x0, y1 - y0) / newtons
        _, forces, _ = split_per_finger(sc, ev)
        arrows = [p for p in forces_ax.patches if isinstance(p, matplotlib.patches.FancyArrowPatch)
                  and p.get_gid() != "force-scale"]
        nonzero = [f for per in forces for f in per if np.linalg.norm(f) > 1e-9]
        assert len(arrows) == len(nonzero) > 0
        for arrow, f in zip(arrows, nonzero):
            (a0, b0), (a1, b1) = arrow._posA_posB
            assert np.hypot(a1 - a0, b1 - b0) == pytest.approx(np.linalg.norm(f) * metres_per_newton, rel=1e-9)
        assert any(f"force scale: {label.split(': ')[1]}" == t for t in legend_texts(fig))
        # the info box: units, no round-off, beside the axes and so never over the object
        info = [t for t in side.texts if t.get_gid() == "info-box"][0]
        text = info.get_text()
        for unit in [" N,", "N·m", "m/s²", "rad/s²", "rad\n" if name == "case1" else "mm\n"]:
            assert unit in text, (unit, text)
        assert not re.search(r"\d[eE][-+]?\d", text), text
        assert "w_d = (-4, 0) N, 0 N·m" in text if name == "case1" else True
        renderer = fig.canvas.get_renderer()
        assert not info.get_window_extent(renderer).overlaps(forces_ax.get_window_extent(renderer))
        # legend: the forces, the cones, the scale and the marks
        legend = legend_texts(fig)
        for entry in ["force on the object", "friction cone", "fingertip contact", "hand base"]:
            assert any(entry in t for t in legend), (entry, legend)
        assert any("pivot" in t for t in legend) == (loaded.pivot is not None)
        # force labels clear of each other, of the contacts and of the arrow tips
        tips = [np.asarray(c.point)[:2] for per in split_per_finger(sc, ev)[2] for c in per]
        assert_clear(forces_ax, tips)
    finally:
        matplotlib.pyplot.close(fig)


def test_friction_cones_do_not_overlap(solved):
    """No two contacts' cones share area on the paper's rectangle (they merged into one blob)."""
    name, loaded, result = solved
    if name == "hexagon":
        pytest.skip("cones at adjacent sides of a hexagon may meet")
    fig = figures.draw_worst_case(loaded, result.optimum, result.rho)
    try:
        cones = [matplotlib.path.Path(p.get_xy()) for p in fig.axes[1].patches
                 if isinstance(p, matplotlib.patches.Polygon) and len(p.get_xy()) > 10]
        assert len(cones) == sum(len(t.poses[result.optimum.worst[0]].contacts) for t in result.optimum.fingers)
        for i, a in enumerate(cones):
            for b in cones[i + 1:]:
                assert not a.intersects_path(b, filled=True)
    finally:
        matplotlib.pyplot.close(fig)


def test_base_map_from_base_best_needs_no_solve(solved, monkeypatch):
    name, loaded, result = solved
    sc = loaded.scenario
    n = len(sc.search.bases)
    fake = np.full(n, np.nan)
    fake[:3] = [1.0, 2.0, 3.0]
    monkeypatch.setattr(_core, "solve", lambda *a, **k: pytest.fail("solved again despite base_best"))
    stub = types.SimpleNamespace(status=result.status, rho=result.rho, optimum=result.optimum, base_best=list(fake))
    np.testing.assert_array_equal(figures.base_map_values(sc, stub), fake)
    fig = figures.draw_base_map(loaded, stub)
    try:
        not_blank(fig)
        image = fig.axes[0].images[0].get_array()
        np.testing.assert_array_equal(np.ma.filled(image.T.ravel(), np.nan), fake)  # x outer, y inner
        legend = legend_texts(fig)
        for entry in ["base with no feasible candidate", "object at B_r", "optimum's base"]:
            assert any(entry in t for t in legend), (entry, legend)
        assert any("pivot" in t for t in legend) == (loaded.pivot is not None)
    finally:
        matplotlib.pyplot.close(fig)
    stub.base_best = [1.0, 2.0]
    with pytest.raises(ValueError, match="one per base"):
        figures.base_map_values(sc, stub)


def test_base_map_fallback_is_the_per_base_optimum():
    """Without base_best: one restricted solve per base. Its least value is the optimum's ρ, at the
    optimum's base (an independent check of both), on the small hexagon scenario."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "h.toml"
        path.write_text(HEXAGON)
        loaded = load_file(path)
    sc = loaded.scenario
    result = graspopt.solve(sc, threads=1)
    assert getattr(result, "base_best", None) is None or len(result.base_best) == len(sc.search.bases)
    vals = figures.base_map_values(sc, types.SimpleNamespace(), threads=1)
    assert np.nanmin(vals) == pytest.approx(result.rho, rel=1e-12)
    k = int(np.argmin(np.linalg.norm(np.asarray(sc.search.bases) - np.asarray(result.optimum.candidate.base), axis=1)))
    assert vals[k] == pytest.approx(result.rho, rel=1e-12)
    if getattr(result, "base_best", None) is not None:  # once the core reports it: the same numbers
        np.testing.assert_allclose(np.asarray(result.base_best, float), vals, rtol=1e-12)


def test_write_all_and_write_evaluation(tmp_path, solved):
    name, loaded, result = solved
    if name != "case1":
        pytest.skip("files once are enough")
    paths = figures.write_all(loaded, result, tmp_path / "solve", threads=1)
    assert sorted(p.name for p in paths) == ["base_map.png", "grasp.png", "worst_case.png"]
    ev = graspopt.evaluate(loaded.scenario, loaded.scenario.reference)
    paths = figures.write_evaluation(loaded, ev, tmp_path / "eval")
    assert sorted(p.name for p in paths) == ["grasp.png", "worst_case.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 20_000


def test_the_figures_take_load_s_scenario_as_well_as_load_file_s(tmp_path):
    """A Scenario (graspopt.load's, as graspopt.build and graspopt.paper give) draws the same files as
    load_file's LoadedScenario; anything else is refused by name."""
    path = REPO / "examples" / "paper-case1.toml"
    scenario = graspopt.load(path)
    result = graspopt.solve(scenario, threads=1, per_base=True)
    paths = figures.write_all(scenario, result, tmp_path / "solve", threads=1)
    assert sorted(p.name for p in paths) == ["base_map.png", "grasp.png", "worst_case.png"]
    with pytest.raises(TypeError, match="Scenario"):
        figures.write_all(str(path), result, tmp_path / "bad")


def test_text_helpers():
    class Planar:
        space = _core.Space.PLANAR
    assert figures.wrench_text(Planar, [-4.0, 4.898587196589413e-16, 0.0]) == "(-4, 0) N, 0 N·m"
    assert figures.acceleration_text(Planar, [-0.0325, 0.0025, 0.5]) == "(-0.0325, 0.0025) m/s², 0.5 rad/s²"
    assert figures._nice(3.7) == 2 and figures._nice(0.26) == 0.2 and figures._nice(5.0) == 5
