"""Figures of a spatial (3-D) grasp, drawn from a plain description of it
(:class:`SpatialScene`), so that any spatial solve can be shown by filling one in.

- ``grasp.html`` (:func:`grasp_html`): an interactive page, plotly's script
  embedded (it opens offline): the object translucent, the hand's geometry in
  one colour per finger, the contacts, a slider over the poses (B_r, then each
  pose of S_B) and, at the worst pose, the contact forces and their friction
  pyramids. Lengths in m, forces in N.
- ``grasp.png`` (:func:`grasp_png`): a static matplotlib view of B_r and of
  the worst pose with its forces and pyramids, equal aspect, axes in m, and
  the joint torques there (figures.py's bar chart) when the scene has them.

What the bindings give for the hand (python/bindings/wrap_hand.cpp): a
``Shape``'s kind, pose and, through its description, the size of a box,
sphere, cylinder or capsule (:func:`shape_mesh`); a ``HandModel``'s joint
origins and contact spheres, but not its links' collision shapes.
:func:`hand_model_meshes` therefore draws a URDF hand as capsules along its
joint chain and its contact spheres (an approximation of the links, said so in
the legend); exact link meshes can be passed in the scene as they are.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from . import _core  # noqa: E402
from .figures import CONTACT_COLOUR, DPI, FINGER_COLOURS, _nice, _num, actuator_bars, torque_bars  # noqa: E402
from .result_json import joint_units, rho_unit  # noqa: E402
from .scenario_file import as_loaded  # noqa: E402

Mesh = tuple  # (vertices n×3 float, triangles k×3 int)
KINDS = ("fingertip", "enveloping")
PYRAMID = 0.25  # the pyramids' height, in the object's middle side
APPROXIMATIONS = {"inscribed": _core.ConeApproximation.INSCRIBED,
                  "circumscribed": _core.ConeApproximation.CIRCUMSCRIBED}


# ----------------------------------------------------------------------------------------------- the scene
@dataclass
class SpatialContact:
    """One contact at one pose, in the world frame."""

    finger: int              # index into the scene's fingers
    point: np.ndarray        # (3,) m
    normal: np.ndarray       # (3,) unit, pointing into the object
    kind: str = "fingertip"  # "fingertip" or "enveloping" (a link on the object)

    def __post_init__(self):
        self.point = np.asarray(self.point, float).reshape(3)
        n = np.asarray(self.normal, float).reshape(3)
        if not np.linalg.norm(n) > 0:
            raise ValueError("SpatialContact.normal: must be non-zero")
        self.normal = n / np.linalg.norm(n)
        if self.kind not in KINDS:
            raise ValueError(f"SpatialContact.kind: {self.kind!r}, expected one of {KINDS}")


@dataclass
class SpatialScene:
    """A spatial grasp, as the figures need it. Lengths m, forces N, torques N·m.

    Poses are indexed alike everywhere: ``poses[0]`` is B_r, ``poses[1:]`` the
    poses of S_B (a solver whose S_B index p excludes B_r maps it to p + 1)."""

    name: str
    object_vertices: np.ndarray            # (n, 3) in the object's frame
    object_triangles: np.ndarray           # (k, 3) vertex indices, counter-clockwise from outside
    poses: list                            # per pose: 4×4 object frame → world, or a pair (R 3×3, t (3,))
    fingers: list                          # [pose][finger] → list of meshes (V, T) in the world frame
    palm: list                             # [pose] → list of meshes (V, T) in the world frame (may be empty)
    contacts: list                         # [pose] → list of SpatialContact
    worst_pose: Optional[int] = None       # index into poses where ρ is attained
    forces: Optional[list] = None          # at worst_pose: (3,) force on the object per contacts[worst_pose]
    friction: float = 0.5                  # μ
    cone_sides: int = 4                    # m, the pyramids' sides
    cone_approximation: str = "inscribed"  # "inscribed" (edges on the cone) or "circumscribed" (faces touch it)
    finger_names: Optional[list] = None    # default "finger 1", ...
    pose_names: Optional[list] = None      # default "B_r", "pose 1", ...
    torques: Optional[list] = None         # at the worst case: per finger, (joints,) N·m (a prismatic joint's N)
    rho: Optional[float] = None            # the objective's value (in rho_unit)
    torque_units: Optional[list] = None    # per finger, per joint: "N·m", or "N" for a prismatic joint; None: all N·m
    actuators: Optional[list] = None       # (label, torque) per actuator that drives two fingers' joints
    rho_unit: str = "N·m"                  # ρ's unit: "N" for a hand of prismatic joints, "N or N·m" for both
    hand_note: str = ""                    # e.g. "links approximated by capsules"
    obstacles: Optional[list] = None       # [pose] → list of (mesh (V, T) in the world, "plane" | "box" | "mesh")

    def __post_init__(self):
        self.object_vertices = np.asarray(self.object_vertices, float).reshape(-1, 3)
        self.object_triangles = np.asarray(self.object_triangles, int).reshape(-1, 3)
        self.poses = [pose_matrix(*P) if isinstance(P, tuple) else np.asarray(P, float).reshape(4, 4)
                      for P in self.poses]
        n = len(self.poses)
        if self.obstacles is None:
            self.obstacles = [[] for _ in range(n)]
        self.obstacles = [[(_mesh(m), kind) for m, kind in at] for at in self.obstacles]
        for what in ("fingers", "palm", "contacts", "obstacles"):
            if len(getattr(self, what)) != n:
                raise ValueError(f"SpatialScene.{what}: {len(getattr(self, what))} entries, expected one per pose ({n})")
        self.fingers = [[[_mesh(m) for m in per] for per in at] for at in self.fingers]
        self.palm = [[_mesh(m) for m in at] for at in self.palm]
        if len({len(at) for at in self.fingers}) > 1:
            raise ValueError("SpatialScene.fingers: not the same number of fingers at every pose")
        if self.worst_pose is not None and not 0 <= self.worst_pose < n:
            raise ValueError(f"SpatialScene.worst_pose: {self.worst_pose}, expected 0 .. {n - 1}")
        if self.forces is not None:
            if self.worst_pose is None:
                raise ValueError("SpatialScene.forces: given without worst_pose")
            self.forces = [np.asarray(f, float).reshape(3) for f in self.forces]
            if len(self.forces) != len(self.contacts[self.worst_pose]):
                raise ValueError("SpatialScene.forces: expected one per contact at the worst pose")
        if self.cone_approximation not in APPROXIMATIONS:
            raise ValueError(f"SpatialScene.cone_approximation: {self.cone_approximation!r}, "
                             f"expected one of {tuple(APPROXIMATIONS)}")

    @property
    def finger_count(self) -> int:
        return len(self.fingers[0]) if self.fingers else 0

    def finger_name(self, i: int) -> str:
        return self.finger_names[i] if self.finger_names else f"finger {i + 1}"

    def pose_name(self, k: int) -> str:
        if self.pose_names:
            return self.pose_names[k]
        return "B_r" if k == 0 else f"pose {k}"

    def placed_object(self, k: int) -> np.ndarray:
        """The object's vertices at pose k, in the world."""
        return transform(self.poses[k], self.object_vertices)


def _mesh(m) -> Mesh:
    v, t = m
    return np.asarray(v, float).reshape(-1, 3), np.asarray(t, int).reshape(-1, 3)


def pose_matrix(rotation, translation) -> np.ndarray:
    """4×4 from R (3×3) and t (3,)."""
    P = np.eye(4)
    P[:3, :3] = np.asarray(rotation, float)
    P[:3, 3] = np.asarray(translation, float)
    return P


def transform(P, points) -> np.ndarray:
    P = np.asarray(P, float)
    return np.asarray(points, float) @ P[:3, :3].T + P[:3, 3]


# ----------------------------------------------------------------------------------------------- meshes of shapes
def capsule_mesh(p0, p1, radius: float, sides: int = 16, cap_rings: int = 4) -> Mesh:
    """A closed capsule of the radius around the segment p0–p1 (p0 = p1: a sphere)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    w = axis / length if length > 0 else np.array([0.0, 0.0, 1.0])
    u = np.cross(w, [1.0, 0.0, 0.0] if abs(w[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    ang = 2 * math.pi * np.arange(sides) / sides
    around = np.outer(np.cos(ang), u) + np.outer(np.sin(ang), v)
    rings = []  # from p0's pole to p1's, each a circle of `sides` points
    for phi in np.linspace(-math.pi / 2, 0, cap_rings + 1)[1:]:
        rings.append(p0 + radius * (math.cos(phi) * around + math.sin(phi) * w))
    for phi in np.linspace(0, math.pi / 2, cap_rings + 1)[:-1]:
        rings.append(p1 + radius * (math.cos(phi) * around + math.sin(phi) * w))
    verts = np.vstack([p0 - radius * w] + rings + [p1 + radius * w])
    top = len(verts) - 1
    tris = []
    for i in range(sides):
        j = (i + 1) % sides
        tris.append((0, 1 + j, 1 + i))
        for r in range(len(rings) - 1):
            a, b = 1 + r * sides, 1 + (r + 1) * sides
            tris += [(a + i, a + j, b + j), (a + i, b + j, b + i)]
        last = 1 + (len(rings) - 1) * sides
        tris.append((last + i, last + j, top))
    return verts, np.asarray(tris, int)


def _placed(mesh: Mesh, P) -> Mesh:
    return transform(P, mesh[0]), mesh[1]


_NUMBER = r"([-+0-9.eE]+)"


def shape_mesh(shape, frame=None, sides: int = 24) -> Mesh:
    """A graspopt Shape (box, sphere, cylinder, capsule) as a mesh in the world,
    its carrier at ``frame`` (4×4). The size is read from its description, the
    only place the bindings give it (six significant digits); a mesh's triangles
    are its own (Shape.triangles); FCL geometry does not expose them: ValueError."""
    frame = np.eye(4) if frame is None else np.asarray(frame, float)
    P = frame @ np.asarray(shape.pose)
    text = repr(shape)
    K = _core.Shape.Kind
    if shape.kind == K.BOX:
        sides3 = [float(x) for x in re.search(rf"box {_NUMBER} x {_NUMBER} x {_NUMBER}", text).groups()]
        return _placed(_core.box_mesh(np.asarray(sides3) / 2), P)
    if shape.kind in (K.SPHERE, K.CYLINDER, K.CAPSULE):
        radius = float(re.search(rf"r {_NUMBER}", text).group(1))
        length = 0.0 if shape.kind == K.SPHERE else float(re.search(rf"length {_NUMBER}", text).group(1))
        if shape.kind == K.CYLINDER:
            return _placed(_core.cylinder_mesh(radius, length, sides), P)
        half = np.array([0.0, 0.0, length / 2])
        return _placed(capsule_mesh(-half, half, radius, sides), P)
    if shape.kind == K.MESH:
        vertices, triangles = shape.triangles
        return _placed((np.asarray(vertices, float), np.asarray(triangles, int)), P)
    raise ValueError(f"shape_mesh: {text} does not expose its geometry to Python; pass its mesh to the scene instead")


def hand_model_meshes(hand, q: Sequence, base=None, link_radius: float = 0.008, sides: int = 16) -> list:
    """Per finger of a HandModel at joint angles q[i] and palm pose ``base``:
    meshes in the world frame, capsules of ``link_radius`` along the joint
    chain and the contact sphere (a point contact: a ball of 0.6 link_radius,
    to be seen). An approximation: the bindings give neither the links'
    collision shapes nor their frames."""
    base = np.eye(4) if base is None else np.asarray(base, float)
    out = []
    for i in range(len(hand)):
        qi = np.asarray(q[i], float)
        pts = np.asarray(hand.joint_points(i, qi, base))
        meshes = [capsule_mesh(a, b, link_radius, sides) for a, b in zip(pts[:-1], pts[1:])
                  if np.linalg.norm(b - a) > 1e-9]
        radius = float(hand.contacts[i]["radius"])
        centre = np.asarray(hand.contact_centre(i, qi, base))
        meshes.append(capsule_mesh(centre, centre, radius if radius > 0 else 0.6 * link_radius, sides))
        out.append(meshes)
    return out


# ----------------------------------------------------------------------------------------------- what is drawn
def finger_colour(i: int) -> str:
    """The planar figures' colours (figures.FINGER_COLOURS) as hex."""
    return mcolors.to_hex(FINGER_COLOURS[i % len(FINGER_COLOURS)])


def _merge(meshes) -> Mesh:
    vs, ts, k = [], [], 0
    for v, t in meshes:
        vs.append(v)
        ts.append(t + k)
        k += len(v)
    if not vs:
        return np.zeros((0, 3)), np.zeros((0, 3), int)
    return np.vstack(vs), np.vstack(ts)


def _extent(scene: SpatialScene) -> float:
    """The object's middle side (of its bounding box): the scale of arrows and
    pyramids (the smallest makes them unreadable on a thin object)."""
    return float(np.median(np.ptp(scene.object_vertices, axis=0)))


def friction_pyramid(point, normal, friction: float, sides: int, approximation: str, height: float) -> Mesh:
    """The pyramid of allowed contact forces: apex at the point, axis the inward
    normal, ``height`` along it; its m edges are graspopt's own cone generators
    (those the LPs use). Vertices: apex, then the m base corners; triangles: the sides."""
    E = np.asarray(_core.friction_cone_generators(_core.Space.SPATIAL, np.asarray(normal, float), friction, sides,
                                                  APPROXIMATIONS[approximation]))
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    corners = [np.asarray(point) + height * e / float(e @ n) for e in E.T]
    verts = np.vstack([point] + corners)
    tris = [(0, 1 + j, 1 + (j + 1) % sides) for j in range(sides)]
    return verts, np.asarray(tris, int)


def force_scale(scene: SpatialScene) -> float:
    """Metres of arrow per newton: the largest force half the object's middle side."""
    fmax = max([float(np.linalg.norm(f)) for f in scene.forces or []] + [1e-12])
    return 0.5 * _extent(scene) / fmax


def _arrow_head(tail, tip, radius, sides=12) -> Mesh:
    """A cone from a circle about `tail` to `tip`."""
    d = tip - tail
    w = d / np.linalg.norm(d)
    u = np.cross(w, [1.0, 0.0, 0.0] if abs(w[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    ang = 2 * math.pi * np.arange(sides) / sides
    ring = tail + radius * (np.outer(np.cos(ang), u) + np.outer(np.sin(ang), v))
    verts = np.vstack([ring, tip, tail])
    tris = [(i, (i + 1) % sides, sides) for i in range(sides)] + [((i + 1) % sides, i, sides + 1) for i in range(sides)]
    return verts, np.asarray(tris, int)


def _bounds(scene: SpatialScene, k=None):
    """Lower and upper corners of what is drawn (at pose k, or at every pose), forces included."""
    pts = []
    for p in range(len(scene.poses)) if k is None else [k]:
        pts.append(scene.placed_object(p))
        pts += [m[0] for per in scene.fingers[p] for m in per] + [m[0] for m in scene.palm[p]]
        pts += [c.point[None, :] for c in scene.contacts[p]]
        pts += [m[0] for m, kind in scene.obstacles[p] if kind != "plane"]
        if p == scene.worst_pose and scene.forces:
            s = force_scale(scene)
            pts += [(c.point + s * f)[None, :] for c, f in zip(scene.contacts[p], scene.forces)]
    pts = np.vstack(pts)
    return pts.min(axis=0), pts.max(axis=0)


def _cube(lo, hi, pad=0.05):
    """Equal ranges on x, y, z about the centre of [lo, hi] (equal aspect)."""
    c, half = (lo + hi) / 2, (1 + 2 * pad) * float((hi - lo).max()) / 2
    return c - half, c + half


# ----------------------------------------------------------------------------------------------- grasp.html
def _mesh3d(go, mesh: Mesh, **kw):
    v, t = mesh
    return go.Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], i=t[:, 0], j=t[:, 1], k=t[:, 2], flatshading=True, **kw)


def grasp_figure(scene: SpatialScene, start: int = 0):
    """The plotly Figure of grasp.html. Every trace's ``meta`` is {"pose": k,
    "role": "object" | "finger" | "palm" | "obstacle" | "contacts" | "force" | "pyramid",
    "finger": i or None}; slider step k shows the traces of pose k; the
    page opens on pose ``start``."""
    import plotly.graph_objects as go

    fig = go.Figure()
    worst = scene.worst_pose
    view_lo, view_hi = _cube(*_bounds(scene))

    def add(trace, k, role, finger=None):
        trace.meta = {"pose": k, "role": role, "finger": finger}
        fig.add_trace(trace)

    for k in range(len(scene.poses)):
        add(_mesh3d(go, (scene.placed_object(k), scene.object_triangles), name="object", color="lightgrey",
                    opacity=0.35, showlegend=True, legendgroup="object", hoverinfo="name"), k, "object")
        for i, meshes in enumerate(scene.fingers[k]):
            add(_mesh3d(go, _merge(meshes), name=scene.finger_name(i), color=finger_colour(i), opacity=1.0,
                        showlegend=True, legendgroup=f"finger{i}", hoverinfo="name"), k, "finger", i)
        if scene.palm[k]:
            add(_mesh3d(go, _merge(scene.palm[k]), name="palm", color="dimgrey", opacity=1.0, showlegend=True,
                        legendgroup="palm", hoverinfo="name"), k, "palm")
        for j, (m, kind) in enumerate(scene.obstacles[k]):
            m = fitted_plane(m, view_lo, view_hi) if kind == "plane" else m
            add(_mesh3d(go, m, name=OBSTACLE_NAMES[kind], color=mcolors.to_hex(OBSTACLE_COLOUR),
                        opacity=0.3 if kind == "plane" else 0.5, showlegend=True, legendgroup=f"obstacle{j}",
                        hoverinfo="name"), k, "obstacle")
        cs = scene.contacts[k]
        if cs:
            pts = np.array([c.point for c in cs])
            add(go.Scatter3d(x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], mode="markers", name="contacts (● fingertip, ■ enveloping)",
                             marker=dict(size=5, color=CONTACT_COLOUR, line=dict(color="black", width=1),
                                         symbol=["square" if c.kind == "enveloping" else "circle" for c in cs]),
                             text=[f"{scene.finger_name(c.finger)}: {c.kind} contact" for c in cs],
                             hovertemplate="%{text}<br>(%{x:.4f}, %{y:.4f}, %{z:.4f}) m<extra></extra>",
                             legendgroup="contacts"), k, "contacts")
        if k == worst and scene.forces:
            s = force_scale(scene)
            height = PYRAMID * _extent(scene)
            ref = _nice(0.5 * max(float(np.linalg.norm(f)) for f in scene.forces))
            for j, (c, f) in enumerate(zip(cs, scene.forces)):
                col = finger_colour(c.finger)
                first = j == 0
                pyr = friction_pyramid(c.point, c.normal, scene.friction, scene.cone_sides, scene.cone_approximation,
                                       height)
                add(_mesh3d(go, pyr, name=f"friction pyramids (μ = {scene.friction:g}, {scene.cone_sides} sides, "
                                          f"{scene.cone_approximation})", color=col, opacity=0.25,
                            legendgroup="pyramids", showlegend=first, hoverinfo="name"), k, "pyramid", c.finger)
                if np.linalg.norm(f) <= 1e-9:
                    continue
                tip = c.point + s * f
                add(go.Scatter3d(x=[c.point[0], tip[0]], y=[c.point[1], tip[1]], z=[c.point[2], tip[2]], mode="lines",
                                 line=dict(color=col, width=6), legendgroup="forces", showlegend=first,
                                 name=f"contact forces on the object, in the finger's colour<br>"
                                      f"(arrow {_num(ref * s * 1000)} mm = {_num(ref)} N)",
                                 hovertemplate=f"{scene.finger_name(c.finger)}: {np.linalg.norm(f):.3g} N<extra></extra>"),
                    k, "force", c.finger)
                head = _arrow_head(c.point + s * f * (1 - min(0.3, 0.2 * _extent(scene) / (s * np.linalg.norm(f)))),
                                   tip, 0.03 * _extent(scene))
                add(_mesh3d(go, head, color=col, opacity=1.0, showlegend=False, legendgroup="forces",
                            name="force", hoverinfo="skip"), k, "force", c.finger)

    lo, hi = view_lo, view_hi
    titles = [_title(scene, k) for k in range(len(scene.poses))]
    steps = []
    for k in range(len(scene.poses)):
        visible = [t.meta["pose"] == k for t in fig.data]
        label = scene.pose_name(k) + (" (worst)" if k == worst else "")
        steps.append(dict(method="update", label=label, args=[{"visible": visible}, {"title.text": titles[k]}]))
    for t in fig.data:
        t.visible = t.meta["pose"] == start
    step = _nice(float(hi[0] - lo[0]) / 3)  # plotly's own choice leaves two ticks on an axis

    def axis(a):
        k = "xyz".index(a)
        return dict(title=f"{a} [m]", range=[float(lo[k]), float(hi[k])], tickmode="linear", dtick=step,
                    tick0=0.0, tickformat=".3f")

    fig.update_layout(
        title=dict(text=titles[start], x=0.02, font=dict(size=15)),
        # the legend in the left quarter, the 3-D scene beside it (not under it)
        scene=dict(xaxis=axis("x"), yaxis=axis("y"), zaxis=axis("z"), aspectmode="cube", domain=dict(x=[0.24, 1.0]),
                   camera=dict(eye=dict(x=1.6, y=1.6, z=1.3))),  # a little further than plotly's: no corner cut
        sliders=[dict(active=start, steps=steps, currentvalue=dict(prefix="pose: "), pad=dict(t=10), len=0.9, x=0.05)],
        legend=dict(x=0.0, y=0.9, bgcolor="rgba(255,255,255,0.8)"),
        margin=dict(l=0, r=0, t=70, b=110), autosize=True,  # the page's size: no scroll bars
    )
    return fig


# The paper's names, in one line for a reader who has not read it.
GLOSSARY = ("B_r: the reference pose, where the contacts are chosen;  pose k: the k-th pose of the workspace S_B "
            "the grasp must hold through;  worst case: the pose, required acceleration (RAS) and force (REFS) "
            "needing the largest torque ρ")


def _title(scene: SpatialScene, k: int) -> str:
    parts = [f"{scene.name}: the grasp at {scene.pose_name(k)}"]
    if scene.rho is not None:
        parts.append(f"ρ = {scene.rho:.4g} {scene.rho_unit}")
    if k == scene.worst_pose:
        parts.append("the worst case: contact forces (N) and friction pyramids")
    note = f"hand: {scene.hand_note}; " if scene.hand_note else ""
    return (", ".join(parts) + f"<br><sup>{note}lengths in m; drag to turn; the slider below: B_r, then each pose "
            f"of S_B<br>{GLOSSARY}</sup>")


def grasp_html(scene: SpatialScene, path, start: int = 0) -> Path:
    """Write grasp.html: self-contained (plotly.js embedded, opens offline), opening on pose ``start``."""
    fig = grasp_figure(scene, start)
    fig.write_html(str(path), include_plotlyjs=True, full_html=True, default_width="100%", default_height="94vh")
    return Path(path)


# ----------------------------------------------------------------------------------------------- grasp.png
LIGHT = np.array([-0.4, -0.5, 0.77])  # from the viewer's upper left


OBJECT_COLOUR = (0.85, 0.62, 0.3)  # a warm tan: distinct from every finger's colour and from the grey palm
OBSTACLE_COLOUR = (0.45, 0.55, 0.75)  # a cool slate blue: the static scene, apart from the object and the hand
OBSTACLE_NAMES = {"plane": "table (plane)", "box": "obstacle (box)", "mesh": "obstacle (mesh)"}


def _faces(mesh: Mesh, colour, alpha=1.0, shade=True):
    """The triangles and their colours, lit by LIGHT (both sides alike)."""
    v, t = mesh
    tri = v[t]
    rgba = np.tile(mcolors.to_rgba(colour, alpha), (len(tri), 1))
    if shade and len(tri):
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        rgba[:, :3] *= (0.5 + 0.5 * np.abs(n @ (LIGHT / np.linalg.norm(LIGHT))))[:, None]
    return list(tri), list(rgba)


def _collection(ax, faces, colours, **kw):
    if faces:
        ax.add_collection3d(Poly3DCollection(faces, facecolors=colours, **kw))


def _draw_pose(ax, scene: SpatialScene, k: int, lo, hi):
    # Drawn in this order (computed_zorder off): the hand as one collection
    # (so its parts hide each other correctly), the translucent object over
    # it (so that it is seen where it is in front, and the hand through it),
    # then pyramids, forces and contacts over everything.
    ax.computed_zorder = False
    # The obstacles first, translucent: the scene's floor and furniture behind everything else.
    for m, kind in scene.obstacles[k]:
        if kind == "plane":  # one quadrilateral filling the view's floor (no diagonal drawn)
            _collection(ax, [fitted_plane(m, lo, hi)[0]], [mcolors.to_rgba(OBSTACLE_COLOUR, 0.22)],
                        edgecolors=[(0.25, 0.3, 0.45, 0.6)], linewidths=0.8)
        else:
            _collection(ax, *_faces(m, OBSTACLE_COLOUR, 0.4), edgecolors=(0.25, 0.3, 0.45, 0.6), linewidths=0.4)
    faces, colours = [], []
    for i, meshes in enumerate(scene.fingers[k]):
        for m in meshes:
            f, c = _faces(m, finger_colour(i))
            faces += f
            colours += c
    for m in scene.palm[k]:
        f, c = _faces(m, "dimgrey")
        faces += f
        colours += c
    _collection(ax, faces, colours, linewidths=0)
    _collection(ax, *_faces((scene.placed_object(k), scene.object_triangles), OBJECT_COLOUR, 0.3, shade=True),
                edgecolors=(0.35, 0.25, 0.1, 0.5), linewidths=0.4)
    if k == scene.worst_pose and scene.forces:
        s = force_scale(scene)
        for c, f in zip(scene.contacts[k], scene.forces):
            col = finger_colour(c.finger)
            pyr = friction_pyramid(c.point, c.normal, scene.friction, scene.cone_sides, scene.cone_approximation,
                                   PYRAMID * _extent(scene))
            _collection(ax, *_faces(pyr, col, 0.25, shade=False), edgecolors=col, linewidths=0.8)
            if np.linalg.norm(f) > 1e-9:
                ax.quiver(*c.point, *(s * f), color=col, linewidth=2.5, arrow_length_ratio=0.25)
    for c in scene.contacts[k]:
        ax.scatter(*c.point, s=30, c=CONTACT_COLOUR, edgecolors="black", linewidths=0.6,
                   marker="s" if c.kind == "enveloping" else "o", depthshade=False)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((1, 1, 1))  # the limits are a cube: equal aspect
    for name in "xyz":
        getattr(ax, f"set_{name}label")(f"{name} [m]", fontsize=9, labelpad=8)
    ax.tick_params(labelsize=7)
    title = scene.pose_name(k) + (" (worst case): contact forces and friction pyramids" if k == scene.worst_pose else "")
    ax.set_title(title, fontsize=10)


def draw_grasp(scene: SpatialScene):
    """The matplotlib Figure of grasp.png."""
    k_views = [0] + ([scene.worst_pose] if scene.worst_pose not in (None, 0) else [])
    bars = scene.torques is not None and scene.rho is not None
    fig = plt.figure(figsize=(6.2 * len(k_views) + (5.2 if bars else 0), 6.6))
    # a narrow empty column before the bars keeps their y label off the 3-D view's z label
    ratios = [1.0] * len(k_views) + ([0.12, 0.7] if bars else [])
    gs = fig.add_gridspec(1, len(ratios), width_ratios=ratios, wspace=0.08)
    lo, hi = _cube(*_bounds(scene))  # one cube for every view: sizes compare
    for col, k in enumerate(k_views):
        ax = fig.add_subplot(gs[col], projection="3d")
        _draw_pose(ax, scene, k, lo, hi)
    if bars:
        ax = fig.add_subplot(gs[-1])
        torque_bars(ax, [scene.finger_name(i) for i in range(len(scene.torques))], scene.torques, scene.rho, "ρ",
                    scene.pose_name(scene.worst_pose), legend_loc="best",  # clear of the bars' value labels
                    units=scene.torque_units, actuators=scene.actuators or ())
    handles = [Patch(facecolor=mcolors.to_rgba(OBJECT_COLOUR, 0.45), edgecolor=(0.35, 0.25, 0.1), label="object")]
    handles += [Patch(facecolor=finger_colour(i), label=scene.finger_name(i)) for i in range(scene.finger_count)]
    if any(scene.palm):
        handles.append(Patch(facecolor="dimgrey", label="palm"))
    for kind in dict.fromkeys(kind for at in scene.obstacles for _, kind in at):
        handles.append(Patch(facecolor=mcolors.to_rgba(OBSTACLE_COLOUR, 0.3 if kind == "plane" else 0.5),
                             edgecolor=(0.25, 0.3, 0.45), label=OBSTACLE_NAMES[kind]))
    kinds = {c.kind for cs in scene.contacts for c in cs}
    for kind, marker in (("fingertip", "o"), ("enveloping", "s")):
        if kind in kinds:
            handles.append(Line2D([], [], ls="", marker=marker, color=CONTACT_COLOUR, mec="black", ms=6,
                                  label=f"{kind} contact"))
    if scene.forces:
        ref = _nice(0.5 * max(float(np.linalg.norm(f)) for f in scene.forces))
        handles.append(Line2D([], [], color="black", lw=2.2, marker=">", ms=5,
                              label=f"force on the object: {_num(ref * force_scale(scene) * 1000)} mm per {_num(ref)} N"))
        handles.append(Patch(facecolor=(0.5, 0.5, 0.5, 0.25), edgecolor="0.3",
                             label=f"friction pyramid: μ = {scene.friction:g}, {scene.cone_sides} sides, "
                                   f"{scene.cone_approximation}"))
    fig.legend(handles=handles, loc="lower center", ncol=min(4, len(handles)), fontsize=8, frameon=False)
    head = f"{scene.name}: the grasp" + (f", ρ = {scene.rho:.4g} {scene.rho_unit}" if scene.rho is not None else "")
    note = f"; hand: {scene.hand_note}" if scene.hand_note else ""
    fig.suptitle(head + f" (lengths in m{note})", fontsize=11)
    fig.text(0.5, 0.925, GLOSSARY, ha="center", va="top", fontsize=8, color="0.3")
    fig.subplots_adjust(left=0.02, right=0.98, top=0.86, bottom=0.16)
    return fig


def grasp_png(scene: SpatialScene, path) -> Path:
    fig = draw_grasp(scene)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return Path(path)


# ----------------------------------------------------------------------------------------------- from a solve
LINK_RADIUS = 0.006  # m: how thick a link of radius 0 (a segment, as step 1 sees it) is drawn


def _finger_pose(track, k: int):
    """A FingerTrack at scene pose k (0: B_r, k ≥ 1: S_B's pose k − 1)."""
    return track.reference if k == 0 else track.poses[k - 1]


def _palm_meshes(scenario, candidate, sides: int) -> list:
    """The hand's base segments (the palm's outline step 1 keeps off the object) as capsules, placed by the palm pose."""
    R, t = np.asarray(candidate.rotation, float), np.asarray(candidate.base, float)
    return [capsule_mesh(t + R @ np.asarray(a, float), t + R @ np.asarray(b, float), LINK_RADIUS, sides)
            for a, b in scenario.hand.base_segments]


def _capsule_chain(points, radii, sides: int) -> list:
    """A finger's links as capsules along its joint chain (radii per link; missing or 0: LINK_RADIUS)."""
    pts = np.asarray(points, float)
    out = []
    for k, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
        if np.linalg.norm(b - a) > 1e-9:
            r = radii[k] if k < len(radii) and radii[k] > 0 else LINK_RADIUS
            out.append(capsule_mesh(a, b, r, sides))
    return out


def _urdf_links(model, i: int, q, palm, sides: int) -> Optional[list]:
    """Finger i of a URDF hand at joint angles q: its links' own collision shapes placed by the chain's frames;
    None when a shape cannot be drawn (an FCL geometry: the bindings do not give its triangles)."""
    frames = model.link_frames(i, np.asarray(q, float), palm)
    try:
        return [shape_mesh(shape, frame, sides) for shapes, frame in zip(model.link_shapes(i), frames)
                for shape in shapes]
    except ValueError:
        return None


def scene_from_evaluation(scenario, ev, name: Optional[str] = None, sides: int = 16) -> SpatialScene:
    """The SpatialScene of one evaluated, feasible spatial grasp (``graspopt.evaluate`` or a search's optimum):
    the object's surface placed at B_r and at every pose of S_B, the contacts at each pose and, at the worst
    case, the contact forces (on the object) and the joint torques. The hand: a URDF hand's own collision
    shapes (palm and links, where they are boxes, spheres, cylinders or capsules); otherwise each finger's
    links as capsules along the joint chain step 1 checked (their own radius, or LINK_RADIUS for a segment)
    and the palm as the hand's base segments."""
    from .result_json import split_per_finger  # the worst case cut per finger, as result.json reports it

    if scenario.space != _core.Space.SPATIAL:
        raise ValueError("scene_from_evaluation: a spatial scenario is needed (planar grasps: graspopt.figures)")
    if not ev.feasible:
        raise ValueError(f"scene_from_evaluation: the grasp is infeasible ({ev.reason or ev.rejection})")
    vertices, triangles = scenario.object.surface
    poses = [np.asarray(scenario.reference_pose)] + [np.asarray(P) for P in scenario.poses]
    radii = [[float(link.radius) for link in f.links] for f in scenario.hand.fingers]
    model, palm_pose = scenario.hand.urdf, np.asarray(ev.candidate.palm)
    shown = "capsules on their joint chains"
    if model is not None:
        try:
            palm = [shape_mesh(shape, palm_pose, sides) for shape in model.palm_shapes]
        except ValueError:
            palm = []
    else:
        palm = _palm_meshes(scenario, ev.candidate, sides)
    fingers, contacts = [], []
    for k in range(len(poses)):
        at, cs = [], []
        for i, track in enumerate(ev.fingers):
            fp = _finger_pose(track, k)
            links = _urdf_links(model, i, fp.q, palm_pose, sides) if model is not None else None
            if links is not None:
                shown = "the URDF's collision shapes"
            at.append(links if links is not None else _capsule_chain(fp.points, radii[i], sides))
            cs += [SpatialContact(i, c.point, c.normal, "enveloping" if c.kind == _core.ContactKind.ENVELOPING
                                  else "fingertip") for c in fp.contacts]
        fingers.append(at)
        contacts.append(cs)
    torques, forces, _ = split_per_finger(scenario, ev)
    worst = int(ev.worst[0]) + 1
    obstacles = obstacle_meshes(scenario, poses, [vertices] + [m[0] for at in fingers for per in at for m in per]
                                + [m[0] for m in palm])
    approximation = ("circumscribed" if scenario.cones.approximation == _core.ConeApproximation.CIRCUMSCRIBED
                     else "inscribed")
    return SpatialScene(
        name=name or scenario.name, object_vertices=vertices, object_triangles=triangles, poses=poses,
        fingers=fingers, palm=[palm] * len(poses), contacts=contacts, worst_pose=worst,
        forces=[f for per in forces for f in per], friction=float(scenario.object.friction),
        cone_sides=int(scenario.cones.sides), cone_approximation=approximation,
        finger_names=[f.name or f"finger {i + 1}" for i, f in enumerate(scenario.hand.fingers)],
        pose_names=["B_r"] + [f"pose {p}" for p in range(len(poses) - 1)],
        torques=[list(t) for t in torques], rho=float(ev.rho), obstacles=obstacles, torque_units=joint_units(scenario),
        actuators=actuator_bars(scenario, torques),
        rho_unit=rho_unit(scenario),
        hand_note=("links: the URDF's collision shapes" if shown.startswith("the URDF") else
                   f"links drawn as capsules on their joint chains (a segment link as {LINK_RADIUS * 1000:g} mm)"))


def plane_rectangle(point, normal, lo, hi, grow: float = 1.2) -> Mesh:
    """A square of the plane (point, normal) under the box [lo, hi]: centred on the box centre's
    projection, `grow` times as wide as the box's largest side, two triangles (what a table is drawn as)."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    c = (lo + hi) / 2
    c = c - float(n @ (c - np.asarray(point, float))) * n
    u = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    half = 0.5 * grow * float((hi - lo).max())
    corners = np.array([c + half * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    return corners, np.array([(0, 1, 2), (0, 2, 3)])


def fitted_plane(mesh: Mesh, lo, hi) -> Mesh:
    """A plane's square (plane_rectangle's) made again to fill the view [lo, hi] (a cube) and no more:
    neither matplotlib's 3-D axes nor plotly's clip what reaches beyond them."""
    v = mesh[0]
    return plane_rectangle(v[0], np.cross(v[1] - v[0], v[2] - v[0]), lo, hi, grow=1.0)


def obstacle_meshes(scenario, poses, drawn) -> list:
    """Per pose (B_r first, as ``poses``, the object's 4x4 poses): the scenario's obstacles as meshes in the
    world, each with its shape: a plane as plane_rectangle under what is drawn (``drawn``: point arrays), a box
    as its 12 triangles, a mesh as it is; an object-frame obstacle carried by the pose."""
    if not len(scenario.obstacles):
        return [[] for _ in poses]
    pts = np.vstack([np.asarray(p, float).reshape(-1, 3) for p in drawn] +
                    [transform(P, np.asarray(scenario.object.surface[0])) for P in poses])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    out = []
    for P in poses:
        at = []
        for o in scenario.obstacles:
            frame = np.asarray(P, float) if o.frame == "object" else np.eye(4)
            if o.shape == "plane":
                p = frame[:3, :3] @ np.asarray(o.point) + frame[:3, 3]
                m = plane_rectangle(p, frame[:3, :3] @ np.asarray(o.normal), lo, hi)
            else:
                local = (_core.box_mesh(np.asarray(o.size) / 2) if o.shape == "box"
                         else tuple(np.asarray(x) for x in o.surface))
                m = _placed(local, frame @ np.asarray(o.pose))
            at.append((m, o.shape))
        out.append(at)
    return out


def write_evaluation(loaded, ev, out_dir, name: Optional[str] = None) -> list:
    """grasp.html and grasp.png of one feasible spatial grasp (figures.write_evaluation's counterpart), the page
    opening on its worst pose. loaded: load_file's LoadedScenario or load's Scenario."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scene = scene_from_evaluation(as_loaded(loaded).scenario, ev, name)
    return [grasp_html(scene, out / "grasp.html", start=scene.worst_pose), grasp_png(scene, out / "grasp.png")]


def write_all(loaded, result, out_dir, threads: int = 0, refined=None) -> list:
    """A spatial search's figures (figures.write_all's counterpart): grasp.html and grasp.png of the optimum;
    nothing when no grasp is feasible (no base map: palms are not a plane grid)."""
    if result.status != "optimal":
        return []
    return write_evaluation(loaded, result.optimum, out_dir)
