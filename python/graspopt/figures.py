"""Figures of a solve (matplotlib, Agg backend: no display needed).

- ``grasp.png``: the optimal grasp at B_r and drawn at every pose of S_B (object
  outlines, fingers as thick links with joints as dots, contact points, the pivot
  "X" of a rotation workspace or the object centres of a translation grid), like
  the paper's Fig. 3 and 4.
- ``base_map.png``: over the base grid, the best ρ reachable from each base
  position (a solve restricted to that base), blank where nothing is feasible,
  the optimum marked.
- ``worst_case.png``: the joint torques at the worst case, and the contact
  forces there with their friction cones.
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
from matplotlib.patches import Polygon  # noqa: E402

from . import _core  # noqa: E402
from .result_json import split_per_finger  # noqa: E402

FINGER_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink"]


def _colour(i: int) -> str:
    return FINGER_COLOURS[i % len(FINGER_COLOURS)]


def _finger_name(scenario, i: int) -> str:
    return scenario.hand.fingers[i].name or f"finger {i + 1}"


def _draw_object(ax, scenario, pose, **kw):
    v = np.asarray(scenario.object.placed_vertices(pose))[:, :2]
    ax.add_patch(Polygon(v, closed=True, **kw))


def _draw_base(ax, scenario, base, **kw):
    b = np.asarray(base)[:2]
    for p0, p1 in scenario.hand.base_segments:
        p0, p1 = np.asarray(p0)[:2] + b, np.asarray(p1)[:2] + b
        ax.plot([p0[0], p1[0]], [p0[1], p1[1]], color="black", solid_capstyle="butt", **kw)


def _draw_finger(ax, points, colour, lw=4.0, alpha=1.0, joints=True):
    pts = np.asarray(points)[:, :2]
    ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=lw, alpha=alpha, solid_capstyle="round", zorder=3)
    if joints:
        ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color="black", ms=lw * 1.1, alpha=alpha, zorder=4)


def _draw_pivot(ax, pivot):
    if pivot is not None:
        ax.plot([pivot[0]], [pivot[1]], "x", color="red", ms=10, mew=2.5, zorder=6, label='pivot "X"')


def _draw_grasp(ax, scenario, ev, pose_index: Optional[int], alpha=1.0, contacts=True, lw=4.0):
    """One configuration: the object, the base and the fingers at B_r (pose_index None) or at a pose."""
    pose = scenario.reference_pose if pose_index is None else scenario.poses[pose_index]
    _draw_object(ax, scenario, pose, facecolor=(0.85, 0.85, 0.85, 0.5 * alpha), edgecolor=(0, 0, 0, alpha), lw=1.2)
    _draw_base(ax, scenario, ev.candidate.base, lw=lw * 1.5, alpha=alpha)
    for i, track in enumerate(ev.fingers):
        fp = track.reference if pose_index is None else track.poses[pose_index]
        _draw_finger(ax, fp.points, _colour(i), lw=lw, alpha=alpha)
        if contacts:
            for c in fp.contacts:
                marker = "s" if c.kind == _core.ContactKind.ENVELOPING else "o"
                ax.plot([c.point[0]], [c.point[1]], marker, color="red", ms=6, zorder=5, alpha=alpha)


def _finish_axes(ax, title):
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.3, alpha=0.5)


def grasp_figure(loaded, result, path):
    """The optimal grasp at B_r (with the candidate points) and at every pose."""
    sc = loaded.scenario
    ev = result.optimum
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(11, 5.5))
    cand = np.array([np.asarray(c.point)[:2] for c in sc.object.candidates])
    a0.plot(cand[:, 0], cand[:, 1], ".", color="grey", ms=3, zorder=2, label="candidate points")
    _draw_grasp(a0, sc, ev, None)
    for i, k in enumerate(ev.candidate.points):
        p = np.asarray(sc.object.candidates[k].point)[:2]
        a0.annotate(f"{_finger_name(sc, i)}: point {k}", p, xytext=(6 if p[0] > 0 else -6, 4), textcoords="offset points",
                    ha="left" if p[0] > 0 else "right", fontsize=8)
    for i, track in enumerate(ev.fingers):
        for link, v in enumerate(track.reference.enveloping):
            if v >= 0:
                vv = np.asarray(sc.object.vertices[v])[:2]
                a0.annotate(f"link {link + 1} envelops vertex {v}", vv, xytext=(8, -12), textcoords="offset points",
                            fontsize=8, color="red")
    b = np.asarray(ev.candidate.base)
    a0.plot([b[0]], [b[1]], "+", color="black", ms=10, label=f"base ({b[0]:.3f}, {b[1]:.3f})")
    _draw_pivot(a0, loaded.pivot)
    a0.legend(fontsize=7, loc="upper right")
    _finish_axes(a0, f"{sc.name}: optimum at B_r, ρ = {result.rho:.4f} N·m")

    n = len(sc.poses)
    for p in range(n):
        _draw_grasp(a1, sc, ev, p, alpha=0.25 + 0.6 / max(1, n) if n > 1 else 1.0, contacts=False, lw=3.0)
    _draw_grasp(a1, sc, ev, None, alpha=1.0, lw=2.0)
    if loaded.translation_grid or loaded.pivot is None:
        o = np.array([np.asarray(P)[:2, 3] for P in sc.poses])
        a1.plot(o[:, 0], o[:, 1], ".", color="black", ms=4, zorder=6, label="object centre at each pose")
    _draw_pivot(a1, loaded.pivot)
    a1.legend(fontsize=7, loc="upper right")
    _finish_axes(a1, f"the grasp at all {n} poses of S_B (B_r bold)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)


def _restricted(sc, base):
    s = sc.search
    space = _core.SearchSpace(np.array([np.asarray(base)[:2]]), 1, 1, s.enveloping_tolerance, s.touch_tolerance)
    return _core.Scenario(sc.name, sc.space, sc.hand, sc.object, sc.poses, sc.sets, space, cones=sc.cones,
                          reference_pose=sc.reference_pose, reference=sc.reference)


def base_map_values(scenario, threads: int = 0, epsilon: float = 1e-9) -> np.ndarray:
    """Per base of the search space, the best ρ of the candidates on that base (NaN: none feasible)."""
    bases = np.asarray(scenario.search.bases)

    def one(b):
        r = _core.solve(_restricted(scenario, b), threads=1, epsilon=epsilon)
        return r.rho if r.status == "optimal" else math.nan

    workers = threads if threads > 0 else (len(__import__("os").sched_getaffinity(0)) or 1)
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        return np.array(list(pool.map(one, bases)), dtype=float)


def base_map_figure(loaded, result, path, threads: int = 0, values: Optional[np.ndarray] = None):
    sc = loaded.scenario
    bases = np.asarray(sc.search.bases)[:, :2]
    vals = base_map_values(sc, threads) if values is None else values
    fig, ax = plt.subplots(figsize=(7, 6))
    nx, ny = sc.search.grid_nx, sc.search.grid_ny
    finite = np.isfinite(vals)
    vmin = np.nanmin(vals) if finite.any() else 0.0
    vmax = np.nanmax(vals) if finite.any() else 1.0
    if nx * ny == len(bases) and nx > 0:
        xs = bases[::ny, 0]
        ys = bases[:ny, 1]
        grid = np.ma.masked_invalid(vals.reshape(nx, ny).T)
        dx = (xs[1] - xs[0]) if nx > 1 else 0.005
        dy = (ys[1] - ys[0]) if ny > 1 else 0.005
        extent = [xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2]
        cmap = plt.get_cmap("viridis_r")
        cmap = cmap.with_extremes(bad="white") if hasattr(cmap, "with_extremes") else cmap
        im = ax.imshow(grid, origin="lower", extent=extent, cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
        ax.plot(bases[~finite, 0], bases[~finite, 1], ".", color="0.8", ms=2)
    else:
        ax.plot(bases[~finite, 0], bases[~finite, 1], ".", color="0.8", ms=3)
        im = ax.scatter(bases[finite, 0], bases[finite, 1], c=vals[finite], cmap="viridis_r", vmin=vmin, vmax=vmax, s=40)
    if finite.any():
        fig.colorbar(im, ax=ax, label="best ρ from this base [N·m]")
    _draw_object(ax, sc, sc.reference_pose, facecolor=(0.85, 0.85, 0.85, 0.6), edgecolor="black", lw=1.0)
    if result.status == "optimal":
        b = np.asarray(result.optimum.candidate.base)
        ax.plot([b[0]], [b[1]], "*", color="red", ms=16, mec="white", label=f"optimum ρ = {result.rho:.4f}")
        ax.legend(fontsize=8, loc="upper right")
    _draw_pivot(ax, loaded.pivot)
    n_ok = int(finite.sum())
    _finish_axes(ax, f"{sc.name}: best ρ per base position ({n_ok} of {len(bases)} bases feasible)")
    ax.set_aspect("equal", adjustable="datalim")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)


def worst_case_figure(loaded, result, path):
    sc = loaded.scenario
    ev = result.optimum
    pose, a, w = ev.worst
    torques, forces, contacts = split_per_finger(sc, ev)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": [1, 1.3]})
    labels, vals, cols = [], [], []
    for i, ts in enumerate(torques):
        for j, t in enumerate(ts):
            labels.append(f"{_finger_name(sc, i)}\njoint {j + 1}")
            vals.append(t)
            cols.append(_colour(i))
    a0.bar(range(len(vals)), vals, color=cols)
    a0.axhline(result.rho, color="red", ls="--", lw=1, label=f"±ρ = ±{result.rho:.4f} N·m")
    a0.axhline(-result.rho, color="red", ls="--", lw=1)
    a0.axhline(0, color="black", lw=0.6)
    a0.set_xticks(range(len(vals)), labels, fontsize=8)
    a0.set_ylabel("joint torque τ [N·m]")
    a0.legend(fontsize=8)
    acc = np.asarray(sc.sets.accelerations[pose][a])
    wr = np.asarray(sc.sets.wrenches[pose][w].wrench)
    a0.set_title(f"torques at the worst case: pose {pose}, RAS vertex {a}, REFS vertex {w}", fontsize=9)
    a0.grid(True, axis="y", lw=0.3)

    _draw_grasp(a1, sc, ev, pose, contacts=False)
    mu = sc.object.friction
    fmax = max([float(np.linalg.norm(f)) for per in forces for f in per] + [1e-12])
    size = 0.35 * float(np.ptp(np.asarray(sc.object.vertices)[:, :2], axis=0).max())
    scale = size / fmax
    half = math.atan(mu)
    for i, (per_c, per_f) in enumerate(zip(contacts, forces)):
        for c, f in zip(per_c, per_f):
            p = np.asarray(c.point)[:2]
            n = np.asarray(c.normal)[:2]
            ang = math.atan2(n[1], n[0])
            wedge = [p] + [p + size * np.array([math.cos(ang + s), math.sin(ang + s)]) / math.cos(half)
                           for s in np.linspace(-half, half, 12)]
            a1.add_patch(Polygon(np.array(wedge), closed=True, facecolor=(1, 0.6, 0.6, 0.25), edgecolor=(0.8, 0, 0, 0.6),
                                 lw=0.8, zorder=4))
            fv = np.asarray(f)[:2] * scale
            a1.annotate("", xy=p + fv, xytext=p, arrowprops=dict(arrowstyle="-|>", color=_colour(i), lw=2), zorder=7)
            a1.plot([p[0]], [p[1]], "o", color="red", ms=5, zorder=8)
            a1.annotate(f"{np.linalg.norm(f):.2f} N", p + fv, fontsize=8, xytext=(3, 3), textcoords="offset points")
    # the wrench w_d to resist and the acceleration to give, as text
    a1.text(0.02, 0.98, f"w_d = {np.array2string(wr, precision=3)}\nr̈_d = {np.array2string(acc, precision=3)}\n"
                        f"μ = {mu:g} (cones: half-angle atan μ)", transform=a1.transAxes, fontsize=8, va="top",
            bbox=dict(facecolor="white", alpha=0.8, lw=0))
    _draw_pivot(a1, loaded.pivot)
    _finish_axes(a1, f"contact forces and friction cones at pose {pose} (arrow: force on the object)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)


def write_all(loaded, result, out_dir, threads: int = 0) -> list[Path]:
    """grasp.png, base_map.png and worst_case.png in out_dir (only base_map.png when nothing is feasible)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    if result.status == "optimal":
        paths.append(grasp_figure(loaded, result, out / "grasp.png"))
    paths.append(base_map_figure(loaded, result, out / "base_map.png", threads=threads))
    if result.status == "optimal":
        paths.append(worst_case_figure(loaded, result, out / "worst_case.png"))
    return paths
