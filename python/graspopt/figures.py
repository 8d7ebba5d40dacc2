"""Figures of a solve or of one evaluated grasp (matplotlib, Agg backend: no display needed).

- ``grasp.png``: the grasp at B_r (object, candidate points, base, fingers as
  thick links with joints as dots, contacts, the pivot "X" of a rotation
  workspace), and beside it one small tile per pose of S_B, each named by its
  motion, the worst-case pose framed in red (the paper's Fig. 3 and 4).
- ``base_map.png``: over the base grid, the best ρ reachable from each base
  position, blank where nothing is feasible, the optimum marked.
- ``worst_case.png``: the joint torques at the worst case, and the contact
  forces there with their friction cones and a force scale.

``draw_grasp``, ``draw_worst_case`` and ``draw_base_map`` return the matplotlib
Figure (tests inspect it); ``write_all`` and ``write_evaluation`` save them.
Each takes the scenario as ``graspopt.load_file`` or ``graspopt.load`` gives it
(a Scenario has no drawing hints: no pivot mark).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import FancyArrowPatch, Patch, Polygon, Rectangle  # noqa: E402

from . import _core  # noqa: E402
from .result_json import (actuator_torques, clean as _clean, couplings, joint_names, joint_units,  # noqa: E402
                          point_dim, ratio_objective, rho_unit, split_per_finger)
from .scenario_file import as_loaded  # noqa: E402

FINGER_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink"]
CONTACT_COLOUR = "red"
DPI = 120


def _colour(i: int) -> str:
    return FINGER_COLOURS[i % len(FINGER_COLOURS)]


def _finger_name(scenario, i: int) -> str:
    return scenario.hand.fingers[i].name or f"finger {i + 1}"


# ----------------------------------------------------------------------------------------------- text
def _num(x: float) -> str:
    return f"{x:.3g}"


def _split_text(v, d: int, linear: str, angular: str) -> str:
    """A wrench or an acceleration: its d linear entries, then the rest, each with its unit."""
    v = _clean(v)
    lin, ang = v[:d], v[d:]
    fmt = ", ".join(_num(x) for x in lin)
    out = f"({fmt}) {linear}"
    if ang.size:
        out += f", {_num(ang[0]) if ang.size == 1 else '(' + ', '.join(_num(x) for x in ang) + ')'} {angular}"
    return out


def wrench_text(scenario, w) -> str:
    """w_d = (f) N, m N·m."""
    return _split_text(w, point_dim(scenario), "N", "N·m")


def acceleration_text(scenario, a) -> str:
    """r̈_d = (linear) m/s², angular rad/s²."""
    return _split_text(a, point_dim(scenario), "m/s²", "rad/s²")


# ----------------------------------------------------------------------------------------------- labels
def _place_labels(ax, items, avoid_xy=(), fontsize=8):
    """Place text labels near their anchors without overlapping each other,
    the points in ``avoid_xy`` (markers) or the axes' edge.

    items: (anchor (x, y), text, preferred direction (dx, dy), colour). Greedy:
    the first of 16 offsets (8 directions from the preferred one outwards, 2
    distances) whose box is clear; the last tried when none is. The axes'
    limits and position must be final (call after the layout)."""
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    to_px = ax.transData.transform
    keep_out = [to_px(np.asarray(p, float)[:2]) for p in avoid_xy]
    frame = ax.get_window_extent(renderer)
    placed = []
    texts = []
    for anchor, text, prefer, colour in items:
        a = np.asarray(anchor, float)[:2]
        base_angle = math.atan2(prefer[1], prefer[0]) if np.linalg.norm(prefer) > 0 else math.pi / 4
        tries = []
        for dist in (10, 22):
            for k in (0, 1, -1, 2, -2, 3, -3, 4):
                ang = base_angle + k * math.pi / 4
                tries.append((dist * math.cos(ang), dist * math.sin(ang)))
        t = None
        for dx, dy in tries:
            if t is not None:
                t.remove()
            ha = "left" if dx > 3 else "right" if dx < -3 else "center"
            va = "bottom" if dy > 3 else "top" if dy < -3 else "center"
            t = ax.annotate(text, a, xytext=(dx, dy), textcoords="offset points", ha=ha, va=va, fontsize=fontsize,
                            color=colour, zorder=9, annotation_clip=False,
                            bbox=dict(boxstyle="round,pad=0.15", facecolor="white", alpha=0.85, lw=0))
            box = t.get_window_extent(renderer).expanded(1.05, 1.1)
            clear = (frame.contains(box.x0, box.y0) and frame.contains(box.x1, box.y1)
                     and not any(box.overlaps(b) for b in placed)
                     and not any(box.x0 - 4 <= p[0] <= box.x1 + 4 and box.y0 - 4 <= p[1] <= box.y1 + 4 for p in keep_out))
            if clear:
                break
        placed.append(t.get_window_extent(renderer))
        texts.append(t)
    return texts


# ----------------------------------------------------------------------------------------------- drawing parts
def _draw_object(ax, scenario, pose, **kw):
    v = np.asarray(scenario.object.placed_vertices(pose))[:, :2]
    ax.add_patch(Polygon(v, closed=True, **kw))
    return v


OBSTACLE_COLOUR = (0.45, 0.55, 0.75)  # the spatial figures' slate blue (figures3d.OBSTACLE_COLOUR)


def _obstacle_frame(o, pose) -> np.ndarray:
    return np.asarray(pose, float) if o.frame == "object" else np.eye(4)


def _draw_boxes(ax, scenario, pose):
    """The planar scenario's box obstacles (rectangles) at the object's `pose` (for object-frame ones)."""
    for o in scenario.obstacles:
        if o.shape != "box":
            continue
        P = _obstacle_frame(o, pose) @ np.asarray(o.pose)
        hx, hy = np.asarray(o.size)[:2] / 2
        corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]) @ P[:2, :2].T + P[:2, 3]
        ax.add_patch(Polygon(corners, closed=True, facecolor=(*OBSTACLE_COLOUR, 0.35), edgecolor=OBSTACLE_COLOUR,
                             lw=1.0, zorder=0.5))


def _draw_planes(ax, scenario, pose):
    """The planar scenario's half-planes, the solid side shaded to the edges of the axes as they are."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    size = max(x1 - x0, y1 - y0)
    for o in scenario.obstacles:  # a line just outside the view (a table under the scene): widened to show it
        if o.shape == "plane":
            F = _obstacle_frame(o, pose)
            p, n = F[:2, :2] @ np.asarray(o.point)[:2] + F[:2, 3], F[:2, :2] @ np.asarray(o.normal)[:2]
            c = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
            near = c - float((c - p) @ n) * n
            if np.linalg.norm(near - c) < 1.5 * size:
                pad = 0.05 * size
                x0, x1 = min(x0, near[0] - pad), max(x1, near[0] + pad)
                y0, y1 = min(y0, near[1] - pad), max(y1, near[1] + pad)
    # three times the view about its centre: an equal aspect may widen the limits when drawn
    cx, cy, wx, wy = (x0 + x1) / 2, (y0 + y1) / 2, 1.5 * (x1 - x0), 1.5 * (y1 - y0)
    view = np.array([[cx - wx, cy - wy], [cx + wx, cy - wy], [cx + wx, cy + wy], [cx - wx, cy + wy]])
    for o in scenario.obstacles:
        if o.shape != "plane":
            continue
        F = _obstacle_frame(o, pose)
        p, n = F[:2, :2] @ np.asarray(o.point)[:2] + F[:2, 3], F[:2, :2] @ np.asarray(o.normal)[:2]
        h = (view - p) @ n  # the view's corners' heights over the line; clip the box to h ≤ 0
        solid = []
        for i in range(4):
            a, b, ha, hb = view[i], view[(i + 1) % 4], h[i], h[(i + 1) % 4]
            if ha <= 0:
                solid.append(a)
            if (ha < 0) != (hb < 0) and ha != hb:
                solid.append(a + (b - a) * ha / (ha - hb))
        if len(solid) >= 3:
            ax.add_patch(Polygon(np.array(solid), closed=True, facecolor=(*OBSTACLE_COLOUR, 0.25), hatch="///",
                                 edgecolor=OBSTACLE_COLOUR, lw=1.2, zorder=0.5))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def _draw_base(ax, scenario, base, lw=6.0, alpha=1.0, marker=True):
    b = np.asarray(base)[:2]
    for p0, p1 in scenario.hand.base_segments:
        p0, p1 = np.asarray(p0)[:2] + b, np.asarray(p1)[:2] + b
        ax.plot([p0[0], p1[0]], [p0[1], p1[1]], color="black", solid_capstyle="butt", lw=lw, alpha=alpha, zorder=3)
    if marker:  # on top of the bar, white on black so the bar does not hide it
        ax.plot([b[0]], [b[1]], "o", mfc="white", mec="black", ms=6, mew=1.2, zorder=7, alpha=alpha)


def _draw_finger(ax, points, colour, lw=4.0, alpha=1.0, joints=True):
    pts = np.asarray(points)[:, :2]
    ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=lw, alpha=alpha, solid_capstyle="round", zorder=4)
    if joints:
        ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color="black", ms=max(2.5, lw * 1.1), alpha=alpha, zorder=5)
    return pts


def _draw_pivot(ax, pivot, ms=10):
    if pivot is not None:
        ax.plot([pivot[0]], [pivot[1]], "x", color="red", ms=ms, mew=2.5, zorder=8)


def _pivot_handle():
    return Line2D([], [], ls="", marker="x", color="red", ms=8, mew=2.5, label='pivot "X" of the rotations')


def _contact_marker(kind) -> str:
    return "s" if kind == _core.ContactKind.ENVELOPING else "o"


def _draw_grasp(ax, scenario, ev, pose_index: Optional[int], alpha=1.0, contacts=True, lw=4.0, base_marker=True):
    """One configuration: the object, the base and the fingers at B_r (pose_index None) or at a pose.
    Returns the points drawn as markers (joints, contacts), for the labels to avoid."""
    pose = scenario.reference_pose if pose_index is None else scenario.poses[pose_index]
    _draw_object(ax, scenario, pose, facecolor=(0.85, 0.85, 0.85, 0.6 * alpha), edgecolor=(0, 0, 0, alpha), lw=1.2)
    _draw_base(ax, scenario, ev.candidate.base, lw=lw * 1.5, alpha=alpha, marker=base_marker)
    markers = [np.asarray(ev.candidate.base)[:2]]
    for i, track in enumerate(ev.fingers):
        fp = track.reference if pose_index is None else track.poses[pose_index]
        pts = _draw_finger(ax, fp.points, _colour(i), lw=lw, alpha=alpha)
        markers.extend(pts[:-1])
        # points along the links, so that labels keep off them too
        markers.extend(p0 + t * (p1 - p0) for p0, p1 in zip(pts[:-1], pts[1:]) for t in np.linspace(0.1, 0.9, 9))
        for c in fp.contacts if contacts else []:
            ax.plot([c.point[0]], [c.point[1]], _contact_marker(c.kind), color=CONTACT_COLOUR, ms=6, zorder=6, alpha=alpha)
            markers.append(np.asarray(c.point)[:2])
    return markers


def _finish_axes(ax, title, labels=True):
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    if labels:
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.3, alpha=0.5)


def _outward(p, centre):
    d = np.asarray(p, float)[:2] - np.asarray(centre, float)[:2]
    n = np.linalg.norm(d)
    return d / n if n > 0 else np.array([1.0, 1.0])


def _legend_handles(scenario, ev, pivot, candidates=False, base=True):
    h = []
    if candidates:
        h.append(Line2D([], [], ls="", marker=".", color="grey", ms=6, label="candidate contact points"))
    kinds = {c.kind for t in ev.fingers for c in t.reference.contacts}
    if _core.ContactKind.FINGERTIP in kinds:
        h.append(Line2D([], [], ls="", marker="o", color=CONTACT_COLOUR, ms=6, label="fingertip contact"))
    if _core.ContactKind.ENVELOPING in kinds:
        h.append(Line2D([], [], ls="", marker="s", color=CONTACT_COLOUR, ms=6, label="enveloping contact (link on a vertex)"))
    h.append(Line2D([], [], ls="", marker="o", color="black", ms=4, label="joint"))
    if base:
        b = np.asarray(ev.candidate.base)[:2]
        h.append(Line2D([], [], color="black", lw=5, marker="o", mfc="white", mec="black", ms=6,
                        label=f"hand base, centre ({b[0]:.3f}, {b[1]:.3f})"))
    if pivot is not None:
        h.append(_pivot_handle())
    return h


def _pose_label(loaded, p: int) -> str:
    """How pose p moves the object from B_r: the angle about the pivot, or the offset."""
    sc = loaded.scenario
    ref = np.asarray(sc.reference_pose)
    P = np.asarray(sc.poses[p])
    rel = P @ np.linalg.inv(ref)
    theta = math.atan2(rel[1, 0], rel[0, 0])
    parts = []
    if abs(theta) > 1e-12 or (loaded.pivot is not None and not loaded.translation_grid):
        parts.append(f"θ = {theta:+.2f} rad" if abs(theta) > 1e-12 else "θ = 0, B_r")
    if loaded.pivot is None or loaded.translation_grid:
        dx, dy = _clean((P[:2, 3] - ref[:2, 3]) * 1000.0)
        parts.append("Δ = (" + ", ".join("0" if v == 0 else f"{v:+.3g}" for v in (dx, dy)) + ") mm")
    return f"pose {p}: " + ", ".join(parts)


# ----------------------------------------------------------------------------------------------- grasp.png
def _pose_tiles(ax, loaded, ev):
    """Small multiples in one axes (25 axes cost seconds to draw): the grasp at
    each pose in its own framed tile, named by its motion, the worst pose's
    frame red, the object at B_r dotted for comparison."""
    sc = loaded.scenario
    n = len(sc.poses)
    cols = min(5, max(1, math.ceil(math.sqrt(n))))
    worst = int(ev.worst[0])
    # one tile holds what is drawn at any pose
    pts = [np.asarray(sc.object.placed_vertices(P))[:, :2] for P in sc.poses + [sc.reference_pose]]
    pts += [np.asarray(t.poses[p].points)[:, :2] for t in ev.fingers for p in range(n)]
    b = np.asarray(ev.candidate.base)[:2]
    pts += [np.asarray(seg)[:, :2] + b for seg in sc.hand.base_segments] + [b[None, :]]
    if loaded.pivot is not None:
        pts.append(np.asarray(loaded.pivot)[None, :2])
    pts = np.concatenate(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = hi - lo
    pad = 0.08 * float(size.max())
    tw, th = size[0] + 2 * pad, size[1] + 5.5 * pad  # room for the tile's name above
    ref_outline = np.asarray(sc.object.placed_vertices(sc.reference_pose))[:, :2]
    for p in range(n):
        r, c = divmod(p, cols)
        x0, y0 = c * tw, -r * th  # the tile's lower left corner
        shift = np.array([x0 + pad, y0 + pad]) - lo
        first_line, first_patch = len(ax.lines), len(ax.patches)
        ax.add_patch(Polygon(ref_outline, closed=True, fill=False, ls=":", lw=0.8, edgecolor="0.4", zorder=1))
        _draw_grasp(ax, sc, ev, p, lw=2.0, base_marker=False)
        _draw_pivot(ax, loaded.pivot, ms=6)
        for line in ax.lines[first_line:]:
            x, y = line.get_data()
            line.set_data(np.asarray(x) + shift[0], np.asarray(y) + shift[1])
        for patch in ax.patches[first_patch:]:
            patch.set_xy(patch.get_xy() + shift)
        red = p == worst
        ax.add_patch(Rectangle((x0 + 0.15 * pad, y0 + 0.15 * pad), tw - 0.3 * pad, th - 0.3 * pad, fill=False,
                               edgecolor="red" if red else "0.6", lw=2.0 if red else 0.8, zorder=0))
        ax.text(x0 + tw / 2, y0 + th - 0.6 * pad, _pose_label(loaded, p).replace(": ", "\n", 1), ha="center",
                va="top", fontsize=7, linespacing=1.1,
                color="red" if red else "black", gid=f"pose-{p}")
    rows = math.ceil(n / cols)
    ax.set_xlim(0, cols * tw)
    ax.set_ylim(-(rows - 1) * th, th)
    ax.set_aspect("equal")
    ax.axis("off")
    key = "(dotted: the object at B_r; red frame: the worst case)"
    if cols < 3:  # one or two tiles wide: the key on two lines, or it runs off the figure
        key = "(dotted: the object at B_r;\nred frame: the worst case)"
    ax.set_title(f"the grasp at each of the {n} poses of S_B\n{key}", fontsize=9)
    return cols, rows, tw / th


def draw_grasp(loaded, ev, rho: Optional[float] = None):
    """The grasp at B_r, with its candidate points and labels, and one tile per pose."""
    loaded = as_loaded(loaded)
    sc = loaded.scenario
    sym = "φ" if rho is None else "ρ"  # one evaluated candidate's value is its φ; ρ is the optimum's
    rho = ev.rho if rho is None else rho
    n = len(sc.poses)
    # Laid out in inches: the tiles as tall as their aspect needs, beside the B_r panel.
    fig = plt.figure()
    a1 = fig.add_axes([0, 0, 1, 1])
    cols, rows, aspect = _pose_tiles(a1, loaded, ev)
    left, right = 6.0, 1.3 * cols
    tiles = right * rows / (cols * aspect)
    width, height = left + right + 0.3, max(6.0, tiles + 0.9)
    fig.set_size_inches(width, height)
    a1.set_position([(left + 0.1) / width, (height - 0.5 - tiles) / 2 / height, right / width, tiles / height])
    a0 = fig.add_axes([0.75 / width, 1.4 / height, (left - 1.0) / width, (height - 2.0) / height])

    cand = np.array([np.asarray(c.point)[:2] for c in sc.object.candidates])
    a0.plot(cand[:, 0], cand[:, 1], ".", color="grey", ms=3, zorder=2)
    markers = _draw_grasp(a0, sc, ev, None)
    _draw_pivot(a0, loaded.pivot)
    if loaded.pivot is not None:
        markers.append(np.asarray(loaded.pivot)[:2])
    centre = np.asarray(sc.reference_pose)[:2, 3]
    items = []
    for i, k in enumerate(ev.candidate.points):
        p = np.asarray(sc.object.candidates[k].point)[:2]
        items.append((p, f"{_finger_name(sc, i)}: point {k}", _outward(p, centre), "black"))
    for i, track in enumerate(ev.fingers):
        for link, v in enumerate(track.reference.enveloping):
            if v >= 0:
                vv = np.asarray(sc.object.placed_vertices(sc.reference_pose)[v])[:2]
                items.append((vv, f"{_finger_name(sc, i)}, link {link + 1}: envelops vertex {v}", _outward(vv, centre),
                              CONTACT_COLOUR))
    _draw_boxes(a0, sc, sc.reference_pose)
    _finish_axes(a0, f"{sc.name}: the grasp at B_r, {sym} = {rho:.4f} {rho_unit(sc)}")
    handles = _legend_handles(sc, ev, loaded.pivot, candidates=True)
    if len(sc.obstacles):
        handles.append(Patch(facecolor=(*OBSTACLE_COLOUR, 0.3), edgecolor=OBSTACLE_COLOUR, hatch="///"
                             if any(o.shape == "plane" for o in sc.obstacles) else None, label="obstacles"))
    a0.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.1), ncol=2, frameon=False)
    a0.margins(0.12)
    if any(o.shape == "plane" for o in sc.obstacles):
        a0.autoscale_view()
        _draw_planes(a0, sc, sc.reference_pose)
    _place_labels(a0, items, avoid_xy=markers)
    return fig


# ----------------------------------------------------------------------------------------------- base_map.png
def _restricted(sc, base):
    s = sc.search
    space = _core.SearchSpace(np.array([np.asarray(base)[:2]]), 1, 1, s.enveloping_tolerance, s.touch_tolerance)
    return _core.Scenario(sc.name, sc.space, sc.hand, sc.object, sc.poses, sc.sets, space, cones=sc.cones,
                          reference_pose=sc.reference_pose, reference=sc.reference)


def base_map_values(scenario, result=None, threads: int = 0, epsilon: float = 1e-9) -> np.ndarray:
    """Per base of the search space, the best ρ of the candidates on that base (NaN: none feasible).

    From the solve itself when its SearchResult has ``base_best`` (one value per
    base in the order of ``scenario.search.bases``: that base's best ρ_C, NaN
    where no candidate is feasible): no extra work. Without it (an older core),
    one solve restricted to each base, on ``threads`` threads (0: every core):
    a few times the cost of the solve."""
    bases = np.asarray(scenario.search.bases)
    per_base = getattr(result, "base_best", None) if result is not None else None
    if per_base is not None:
        vals = np.asarray(per_base, dtype=float)
        if vals.shape != (len(bases),):
            raise ValueError(f"result.base_best: expected {len(bases)} values (one per base), got shape {vals.shape}")
        return vals

    def one(b):
        r = _core.solve(_restricted(scenario, b), threads=1, epsilon=epsilon)
        return r.rho if r.status == "optimal" else math.nan

    workers = threads if threads > 0 else (len(__import__("os").sched_getaffinity(0)) or 1)
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        return np.array(list(pool.map(one, bases)), dtype=float)


def draw_base_map(loaded, result, threads: int = 0, values: Optional[np.ndarray] = None):
    loaded = as_loaded(loaded)
    sc = loaded.scenario
    bases = np.asarray(sc.search.bases)[:, :2]
    vals = base_map_values(sc, result, threads) if values is None else np.asarray(values, dtype=float)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    nx, ny = sc.search.grid_nx, sc.search.grid_ny
    finite = np.isfinite(vals)
    vmin = np.nanmin(vals) if finite.any() else 0.0
    vmax = np.nanmax(vals) if finite.any() else 1.0
    cmap = plt.get_cmap("viridis_r")
    if nx * ny == len(bases) and nx > 0:
        xs = bases[::ny, 0]
        ys = bases[:ny, 1]
        grid = np.ma.masked_invalid(vals.reshape(nx, ny).T)
        dx = (xs[1] - xs[0]) if nx > 1 else 0.005
        dy = (ys[1] - ys[0]) if ny > 1 else 0.005
        extent = [xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2]
        cmap = cmap.with_extremes(bad="white") if hasattr(cmap, "with_extremes") else cmap
        im = ax.imshow(grid, origin="lower", extent=extent, cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
        ms = 2
    else:
        im = ax.scatter(bases[finite, 0], bases[finite, 1], c=vals[finite], cmap=cmap, vmin=vmin, vmax=vmax, s=40)
        ms = 3
    handles = []
    if (~finite).any():
        ax.plot(bases[~finite, 0], bases[~finite, 1], ".", color="0.6", ms=ms)
        handles.append(Line2D([], [], ls="", marker=".", color="0.6", ms=6, label="base with no feasible candidate"))
    if finite.any():
        fig.colorbar(im, ax=ax, label=f"best ρ from this base [{rho_unit(sc)}]", shrink=0.8)
    _draw_object(ax, sc, sc.reference_pose, facecolor=(0.85, 0.85, 0.85, 0.6), edgecolor="black", lw=1.0)
    handles.append(Patch(facecolor=(0.85, 0.85, 0.85), edgecolor="black", label="object at B_r"))
    if result.status == "optimal":
        b = np.asarray(result.optimum.candidate.base)
        ax.plot([b[0]], [b[1]], "*", color="red", ms=16, mec="white", zorder=7)
        handles.append(Line2D([], [], ls="", marker="*", color="red", mec="white", ms=12,
                              label=f"optimum's base, ρ = {result.rho:.4f} {rho_unit(sc)}"))
    _draw_pivot(ax, loaded.pivot)
    if loaded.pivot is not None:
        handles.append(_pivot_handle())
    n_ok = int(finite.sum())
    _finish_axes(ax, f"{sc.name}: best ρ per base position ({n_ok} of {len(bases)} bases feasible)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.1), ncol=2, frameon=False)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------------------------- worst_case.png
def _nice(x: float) -> float:
    """1, 2 or 5 × 10^k, the largest not above x."""
    if x <= 0:
        return 1.0
    e = 10.0 ** math.floor(math.log10(x))
    return max(m * e for m in (1, 2, 5) if m * e <= x * (1 + 1e-12))


def actuator_bars(scenario, torques) -> list:
    """The shared actuators' bars of torque_bars: per coupling across fingers (a <mimic> between two fingers'
    joints, one actuator), its label and its torque τ_leader + m τ_follower, which ρ bounds; [] for a hand
    without (docs/decisions.md, "Prismatic and coupled joints")."""
    names = joint_names(scenario)
    ratio = ratio_objective(scenario)
    return [(f"actuator\n{names[c['leader_finger']][c['leader_joint']]}\n+ {c['multiplier']:g} × "
             f"{names[c['follower_finger']][c['follower_joint']]}",
             t / scenario.hand.fingers[c["leader_finger"]].effort_limits[c["leader_joint"]] if ratio else t)
            for c, t in zip(couplings(scenario), actuator_torques(scenario, torques))]


def torque_bars(ax, finger_names, torques, rho: float, sym: str, where: str, limits=None, legend_loc="lower right",
                units=None, actuators=()):
    """The joint torques at the worst case as bars, one colour per finger, ±ρ
    dashed. torques: per finger, its joints' τ (N·m; a prismatic joint's force, N); units: per finger, per joint,
    "N·m" or "N" (None: all N·m); limits (per finger, per
    joint τ_max) when the objective is the ratio: then the bars are τ_k / τ_max,k; where: the worst pose's name;
    actuators: (label, torque) of each actuator that drives two fingers' joints (actuator_bars), a grey bar after
    the joints' (its joints' own bars are what it adds up; ±ρ bounds it, not them).
    Shared by the planar worst_case.png and the spatial grasp.png (figures3d)."""
    ratio = limits is not None
    units = units if units is not None else [["N·m"] * len(ts) for ts in torques]
    kinds = {u for us in units for u in us}
    mixed = kinds != {"N·m"}  # a prismatic joint: every bar says its unit
    labels, vals, cols = [], [], []
    for i, ts in enumerate(torques):
        for j, t in enumerate(ts):
            unit = units[i][j]
            labels.append(f"{finger_names[i]}\njoint {j + 1}" + (f" [{unit}]" if mixed and not ratio else "")
                          + (f"\nτ_max {limits[i][j]:g} {unit}" if ratio else ""))
            vals.append(t / limits[i][j] if ratio else t)
            cols.append(_colour(i))
    for label, value in actuators:
        labels.append(label)
        vals.append(value)
        cols.append("0.45")
    ax.bar(range(len(vals)), vals, color=cols)
    grouped = len(vals) > 6  # many joints: number them under each bar, the finger's name once beneath its group
    if grouped:
        labels = [f"{j + 1}" + (" [N]" if mixed and not ratio and units[i][j] == "N" else "")
                  for i, ts in enumerate(torques) for j in range(len(ts))] + ["act."] * len(actuators)
    for k, v in enumerate(vals):
        label = f"{v:+.3f}"
        ax.annotate("0" if label in ("+0.000", "-0.000") else label, (k, v), xytext=(0, 3 if v >= 0 else -3), textcoords="offset points", ha="center",
                    va="bottom" if v >= 0 else "top", fontsize=6 if grouped else 8,
                    rotation=90 if grouped else 0)  # many bars: upright labels of neighbours overlapped
    rho_unit_text = "" if ratio else " or ".join(sorted(kinds))
    ax.axhline(rho, color="red", ls="--", lw=1, label=f"±{sym} = ±{rho:.4f} {rho_unit_text}".rstrip())
    ax.axhline(-rho, color="red", ls="--", lw=1)
    ax.axhline(0, color="black", lw=0.6)
    ax.set_xticks(range(len(vals)), labels, fontsize=8)
    if grouped:
        start = 0
        for i, ts in enumerate(torques):
            ax.annotate(finger_names[i], ((start + start + len(ts) - 1) / 2, 0), xycoords=("data", "axes fraction"),
                        xytext=(0, -22), textcoords="offset points", ha="center", va="top", fontsize=8,
                        color=_colour(i))
            if i:
                ax.axvline(start - 0.5, color="0.75", lw=0.6)
            start += len(ts)
        ax.set_xlabel("joint, per finger", fontsize=8, labelpad=22)
    ax.set_ylabel("joint torque over its limit, τ_k / τ_max,k" if ratio else
                  {"N·m": "joint torque τ [N·m]", "N": "joint force τ [N] (prismatic joints)"}.get(
                      rho_unit_text, "joint torque τ [N·m], prismatic joints' force [N]"))
    ax.set_ylim(-(1.35 if grouped else 1.15) * rho, (1.35 if grouped else 1.15) * rho)  # room for the labels
    ax.legend(fontsize=8, loc=legend_loc)
    ax.set_title(f"joint torques at the worst case ({where})", fontsize=10)
    ax.grid(True, axis="y", lw=0.3)


def draw_worst_case(loaded, ev, rho: Optional[float] = None):
    """The torques at the worst case (bars, ±ρ dashed) and the contact forces there with their cones."""
    loaded = as_loaded(loaded)
    sc = loaded.scenario
    sym = "φ" if rho is None else "ρ"  # one evaluated candidate's value is its φ; ρ is the optimum's
    rho = ev.rho if rho is None else rho
    pose, a, w = (int(x) for x in ev.worst)
    torques, forces, contacts = split_per_finger(sc, ev)
    fig = plt.figure(figsize=(14, 6.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1, 1.25, 0.7], wspace=0.22)
    a0, a1, side = fig.add_subplot(gs[0]), fig.add_subplot(gs[1]), fig.add_subplot(gs[2])
    side.axis("off")

    # With per-joint limits in the objective each bar is τ_k / τ_max,k, so ±ρ bounds them all.
    limits = ([np.asarray(sc.hand.fingers[i].effort_limits, dtype=float) for i in range(len(torques))]
              if ratio_objective(sc) else None)
    torque_bars(a0, [_finger_name(sc, i) for i in range(len(torques))], torques, rho, sym, f"pose {pose}", limits,
                units=joint_units(sc), actuators=actuator_bars(sc, torques))

    markers = _draw_grasp(a1, sc, ev, pose, contacts=False)
    verts = np.asarray(sc.object.placed_vertices(sc.poses[pose]))[:, :2]
    extent = np.ptp(verts, axis=0)
    # Cones reach 0.3 of the object's narrower side (0.34 at their rim): two
    # from opposite sides never meet.
    size = 0.3 * float(extent.min())
    fmax = max([float(np.linalg.norm(f)) for per in forces for f in per] + [1e-12])
    scale = 0.8 * float(extent.min()) / fmax  # metres of arrow per newton
    mu = sc.object.friction
    half = math.atan(mu)
    items, tips = [], []
    centre = verts.mean(axis=0)
    for i, (per_c, per_f) in enumerate(zip(contacts, forces)):
        for c, f in zip(per_c, per_f):
            p = np.asarray(c.point)[:2]
            n = np.asarray(c.normal)[:2]
            ang = math.atan2(n[1], n[0])
            wedge = [p] + [p + size * np.array([math.cos(ang + s), math.sin(ang + s)]) / math.cos(half)
                           for s in np.linspace(-half, half, 12)]
            a1.add_patch(Polygon(np.array(wedge), closed=True, facecolor=matplotlib.colors.to_rgba(_colour(i), 0.18),
                                 edgecolor=_colour(i), lw=0.9, ls="--", zorder=4))
            fv = np.asarray(f)[:2] * scale
            if np.linalg.norm(f) > 1e-9:
                a1.add_patch(FancyArrowPatch(p, p + fv, arrowstyle="-|>", mutation_scale=14, color=_colour(i), lw=2.2,
                                             zorder=7))
            a1.plot([p[0]], [p[1]], _contact_marker(c.kind), color=CONTACT_COLOUR, ms=6, zorder=8)
            markers.append(p)
            tips.extend(p + t * fv for t in np.linspace(0.2, 1.0, 9))  # the arrow, for the labels to avoid
            # the label beside the arrow's middle, on the side away from the object's centre
            mid = p + 0.55 * fv
            side_dir = np.array([-fv[1], fv[0]]) if np.linalg.norm(fv) > 0 else _outward(p, centre)
            if np.dot(side_dir, mid - centre) < 0:
                side_dir = -side_dir
            items.append((mid if np.linalg.norm(fv) > 0 else p, f"{np.linalg.norm(f):.2f} N", side_dir, _colour(i)))
    _draw_pivot(a1, loaded.pivot)

    # the force scale: a reference arrow of a round number of newtons, under the grasp
    xs = np.concatenate([verts[:, 0], [t[0] for t in tips]])
    ys = np.concatenate([verts[:, 1], [t[1] for t in tips]])
    a1.autoscale_view()
    x0, x1 = a1.get_xlim()
    y0, y1 = a1.get_ylim()
    x0, x1 = min(x0, xs.min()), max(x1, xs.max())
    y0, y1 = min(y0, ys.min()), max(y1, ys.max())
    pad = 0.06 * max(x1 - x0, y1 - y0)
    ref_newtons = _nice(0.5 * fmax)
    strip = 0.12 * (y1 - y0)
    sy = y0 - strip / 2
    sx = x0 + pad
    a1.add_patch(FancyArrowPatch((sx, sy), (sx + ref_newtons * scale, sy), arrowstyle="-|>", mutation_scale=14,
                                 color="black", lw=2.2, zorder=7, gid="force-scale"))
    a1.annotate(f"force scale: {_num(ref_newtons)} N", (sx + ref_newtons * scale, sy), xytext=(6, 0),
                textcoords="offset points", va="center", fontsize=8, gid="force-scale-label")
    a1.set_xlim(x0 - pad, x1 + pad)
    a1.set_ylim(y0 - strip - pad, y1 + pad)
    _finish_axes(a1, f"contact forces on the object at pose {pose}")

    # what is resisted and given, and the legend, beside the axes (never over the object)
    acc = sc.sets.accelerations[pose][a]
    wr = sc.sets.wrenches[pose][w].wrench
    info = (f"worst case: {_pose_label(loaded, pose)}\n"
            f"RAS vertex {a}, the acceleration to give:\n  r̈_d = {acceleration_text(sc, acc)}\n"
            f"REFS vertex {w}, the wrench to resist:\n  w_d = {wrench_text(sc, wr)}\n"
            f"μ = {mu:g}: cones of half-angle atan μ = {math.degrees(half):.1f}°\n"
            + (f"{sym} = {rho:.4f}: the largest |τ_k| / τ_max,k over\n" if ratio_objective(sc)
               else f"{sym} = {rho:.4f} {rho_unit(sc)}: the largest |τ| over\n")
            + "every pose × RAS vertex × REFS vertex")
    side.text(0.0, 1.0, info, transform=side.transAxes, fontsize=8, va="top", ha="left", gid="info-box",
              bbox=dict(facecolor="white", edgecolor="0.7", boxstyle="round,pad=0.4"))
    handles = [Line2D([], [], color=_colour(i), lw=2.2, marker=">", ms=5, label=f"{_finger_name(sc, i)}: force on the object")
               for i in range(len(contacts))]
    handles.append(Patch(facecolor=(0.5, 0.5, 0.5, 0.18), edgecolor="0.3", ls="--", label="friction cone (allowed forces)"))
    handles.append(Line2D([], [], color="black", lw=2.2, marker=">", ms=5, label=f"force scale: {_num(ref_newtons)} N"))
    handles += _legend_handles(sc, ev, loaded.pivot, candidates=False)
    side.legend(handles=handles, fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 0.0), frameon=False)
    fig.subplots_adjust(left=0.06, right=0.99, top=0.92, bottom=0.12)
    _place_labels(a1, items, avoid_xy=markers + tips)
    return fig


# ----------------------------------------------------------------------------------------------- refined.png
def draw_refined(loaded, grid_ev, refined):
    """The grid optimum and the refined grasp side by side at B_r, on the same axes limits; the refined
    panel marks where the base and the contacts were on the grid, so the moves (a few mm) can be seen."""
    loaded = as_loaded(loaded)
    sc = loaded.scenario
    unit = rho_unit(sc)
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 7.0), sharex=True, sharey=True)
    panels = ((grid_ev, refined.grid_rho, "grid optimum"), (refined.evaluation, refined.rho, "refined"))
    for ax, (ev, rho, what) in zip(axes, panels):
        _draw_grasp(ax, sc, ev, None)
        _draw_pivot(ax, loaded.pivot)
        _finish_axes(ax, f"{what}: ρ = {rho:.6f} {unit}")
    ax = axes[1]
    grid_base = np.asarray(refined.grid.base)[:2]
    grid_tips = [np.asarray(c.point)[:2] for c in refined.grid.contacts]
    new_base = np.asarray(refined.grasp.base)[:2]
    new_tips = [np.asarray(c.point)[:2] for c in refined.grasp.contacts]
    ax.plot([grid_base[0]], [grid_base[1]], "o", mfc="none", mec="dimgrey", ms=9, mew=1.2, zorder=8)
    for i, p in enumerate(grid_tips):
        ax.plot([p[0]], [p[1]], "o", mfc="none", mec=_colour(i), ms=9, mew=1.2, zorder=8)
    moves = [f"base {1e3 * np.linalg.norm(new_base - grid_base):.2f} mm"]
    moves += [f"{_finger_name(sc, i)}'s contact {1e3 * np.linalg.norm(n - g):.2f} mm along its side"
              for i, (g, n) in enumerate(zip(grid_tips, new_tips))]
    drop = 100.0 * refined.improvement / refined.grid_rho if refined.grid_rho > 0 else 0.0
    handles = _legend_handles(sc, grid_ev, loaded.pivot, base=False)
    handles.append(Line2D([], [], ls="", marker="o", mfc="none", mec="dimgrey", ms=8,
                          label="base and contacts of the grid optimum"))
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.03), ncol=len(handles), fontsize=8,
               frameon=False)
    # The moves are often below a millimetre: said in words, under the panels, where they hide nothing.
    fig.text(0.5, 0.012, "moved off the grid: " + "; ".join(moves) + f". ρ is {drop:.2f} % below the grid's, "
             "verified by step 1 at every pose and a full Subproblem 1", ha="center", va="bottom", fontsize=8.5)
    fig.suptitle(f"{sc.name}: the grid optimum refined continuously ({refined.algorithm}, "
                 f"{refined.evaluations} evaluations)", fontsize=11)
    fig.tight_layout(rect=(0, 0.1, 1, 0.95))
    return fig


def refined_figure(loaded, result, refined, path) -> Path:
    return _save(draw_refined(loaded, result.optimum, refined), path)


# ----------------------------------------------------------------------------------------------- files
def _save(fig, path) -> Path:
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return Path(path)


def grasp_figure(loaded, result, path) -> Path:
    return _save(draw_grasp(loaded, result.optimum, result.rho), path)


def worst_case_figure(loaded, result, path) -> Path:
    return _save(draw_worst_case(loaded, result.optimum, result.rho), path)


def base_map_figure(loaded, result, path, threads: int = 0, values: Optional[np.ndarray] = None) -> Path:
    return _save(draw_base_map(loaded, result, threads, values), path)


def write_all(loaded, result, out_dir, threads: int = 0, refined=None) -> list[Path]:
    """grasp.png, base_map.png and worst_case.png in out_dir (only base_map.png when nothing is feasible);
    refined.png too when `refined` (a RefineResult) moved the grasp off the grid."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    if result.status == "optimal":
        paths.append(grasp_figure(loaded, result, out / "grasp.png"))
    paths.append(base_map_figure(loaded, result, out / "base_map.png", threads=threads))
    if result.status == "optimal":
        paths.append(worst_case_figure(loaded, result, out / "worst_case.png"))
    if refined is not None and refined.refined:
        paths.append(refined_figure(loaded, result, refined, out / "refined.png"))
    return paths


def write_evaluation(loaded, ev, out_dir) -> list[Path]:
    """grasp.png and worst_case.png of one evaluated (feasible) grasp in out_dir; no base map (one base)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [_save(draw_grasp(loaded, ev), out / "grasp.png"), _save(draw_worst_case(loaded, ev), out / "worst_case.png")]
