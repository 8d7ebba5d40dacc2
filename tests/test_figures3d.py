"""The spatial figures (graspopt.figures3d) on hand-made scenes (a box held
by two capsule fingers; the Allegro hand pinching a box when example-robot-data
is there) and the mug of examples/make_mug.py.

Checked against what the scene says, computed here independently: the page
is self-contained, has one slider step per pose showing that pose's traces
only, one trace per finger / object / contacts per pose; the object's plotted
vertices are the placement applied to the mesh; the friction pyramids' edges
(inscribed) or faces' midlines (circumscribed) make atan μ with the normal;
the PNG has the size its inches × DPI give and is not blank. The mug is read by
load_mesh, closed and outward, with the volume and centroid of its polygonal
closed form."""

import base64
import importlib.util
import json
import math
import pathlib
import re

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

import graspopt  # noqa: E402
from graspopt import figures3d  # noqa: E402
from graspopt.figures3d import SpatialContact, SpatialScene  # noqa: E402

from test_urdf import allegro_path  # noqa: E402  (the installed Allegro URDF, or a skip)

ROOT = pathlib.Path(__file__).resolve().parent.parent


# ----------------------------------------------------------------------------------------------- scenes
def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def box(h):
    """A box of half extents h, written out by hand: 8 corners, 12 outward triangles."""
    hx, hy, hz = h
    v = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    # corner index = 4 (x>0) + 2 (y>0) + (z>0)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = [tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))]
    return v, np.array(t)


def pose(R, t):
    P = np.eye(4)
    P[:3, :3], P[:3, 3] = R, t
    return P


HALF = np.array([0.03, 0.02, 0.05])


def two_finger_scene(approximation="inscribed", mu=0.5, sides=4):
    """A 6 × 4 × 10 cm box pinched on its ±x faces by two fingers of two
    capsule links each; B_r, then S_B: a turn of 0.3 rad about z and a lift of
    2 cm with a tilt. The hand follows the object rigidly (enough for a figure)."""
    v, t = box(HALF)
    poses = [pose(np.eye(3), [0, 0, 0.1]), pose(rot_z(0.3), [0.0, 0.0, 0.1]), pose(rot_x(0.2), [0.01, 0.0, 0.12])]
    # in the object's frame: contact points, inward normals, and each finger's chain ending at its contact
    local = [(np.array([-HALF[0], 0, 0.01]), np.array([1.0, 0, 0])),
             (np.array([HALF[0], 0, 0.01]), np.array([-1.0, 0, 0]))]
    chains = [np.array([[-0.08, 0, -0.08], [-0.08, 0, 0.0], [-HALF[0] - 0.008, 0, 0.01]]),
              np.array([[0.08, 0, -0.08], [0.08, 0, 0.0], [HALF[0] + 0.008, 0, 0.01]])]
    fingers, contacts = [], []
    for P in poses:
        R, c = P[:3, :3], P[:3, 3]
        fingers.append([[figures3d.capsule_mesh(R @ a + c, R @ b + c, 0.008) for a, b in zip(ch[:-1], ch[1:])]
                        for ch in chains])
        contacts.append([SpatialContact(i, R @ p + c, R @ n, "fingertip") for i, (p, n) in enumerate(local)])
    worst = 2
    R = poses[worst][:3, :3]
    # squeeze 4 N, carry the 3 N weight half each: inside a 0.5 cone
    forces = [R @ np.array([4.0, 0, 0]) + np.array([0, 0, 1.5]), R @ np.array([-4.0, 0, 0]) + np.array([0, 0, 1.5])]
    return SpatialScene(name="box, two fingers", object_vertices=v, object_triangles=t, poses=poses, fingers=fingers,
                        palm=[[] for _ in poses], contacts=contacts, worst_pose=worst, forces=forces, friction=mu,
                        cone_sides=sides, cone_approximation=approximation, finger_names=["left", "right"],
                        torques=[np.array([0.12, -0.05]), np.array([-0.2, 0.08])], rho=0.2)


ALLEGRO_TIPS = ["link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"]
TIP_RADIUS = 0.012


def allegro_scene():
    """The Allegro hand's three fingers on the top of a box and its thumb under
    it (near every joint mid-range), at B_r and with the box moved 5 mm along
    ±x, the fingers placed by the hand's own inverse kinematics."""
    hand = graspopt.load_hand(str(allegro_path()), palm="palm_link",
                              fingers=[{"tip": t, "contact": {"centre": [0, 0, 0], "radius": TIP_RADIUS}} for t in ALLEGRO_TIPS])
    q0 = [(np.asarray(f.lower_limits) + np.asarray(f.upper_limits)) / 2 for f in hand.fingers]
    down, up = np.array([0, 0, -1.0]), np.array([0, 0, 1.0])
    normals = [down, down, down, up]  # fingers press down on the top face, the thumb up on the bottom
    touch = [np.asarray(hand.contact_point(i, q0[i], normals[i])) for i in range(4)]
    top, bottom = min(p[2] for p in touch[:3]), touch[3][2]
    for p in touch[:3]:
        p[2] = top  # the three fingers on one plane: the box's top
    centre = np.array([np.mean([p[0] for p in touch]), 0.0, (top + bottom) / 2])
    half = np.array([0.03, 0.07, (top - bottom) / 2])
    v, t = box(half)
    # the palm's collision box, as allegro_right_hand.urdf gives it
    palm = [figures3d.shape_mesh(graspopt.Shape.box([0.0408, 0.1130, 0.095], pose(np.eye(3), [-0.0093, 0, -0.0475])))]
    poses, fingers, contacts, q_ref = [], [], [], None
    for dx in (0.0, 0.005, -0.005):
        shift = np.array([dx, 0, 0])
        results = [hand.inverse_kinematics(i, touch[i] + shift, normals[i]) for i in range(4)]
        assert all(r.status == graspopt.IkStatus.OK for r in results)
        q = [np.asarray(r.q) for r in results]
        q_ref = q if q_ref is None else q_ref
        poses.append(pose(np.eye(3), centre + shift))
        fingers.append(figures3d.hand_model_meshes(hand, q))
        contacts.append([SpatialContact(i, hand.contact_point(i, q[i], normals[i]), normals[i]) for i in range(4)])
    weight = 0.5 * 9.81 * 0.2  # half of a 200 g box's weight on the thumb, the rest on the fingers
    forces = [np.array([0.0, 0.0, -1.0])] * 3 + [np.array([0.0, 0.0, 3.0 + weight])]
    return SpatialScene(name="Allegro hand, box pinch", object_vertices=v, object_triangles=t, poses=poses,
                        fingers=fingers, palm=[palm] * len(poses), contacts=contacts, worst_pose=1, forces=forces,
                        friction=0.6, cone_sides=6, finger_names=["index", "middle", "ring", "thumb"],
                        pose_names=["B_r", "Δx = +5 mm", "Δx = −5 mm"],
                        hand_note="links as capsules on the joint chain"), hand, q_ref


# ----------------------------------------------------------------------------------------------- reading the page
def _decode(x):
    """plotly ≥ 6 writes numeric arrays as {"dtype", "bdata"(, "shape")}: back to numpy."""
    if isinstance(x, dict) and "bdata" in x:
        a = np.frombuffer(base64.b64decode(x["bdata"]), dtype=np.dtype(x["dtype"]))
        if "shape" in x:
            a = a.reshape([int(s) for s in str(x["shape"]).split(",")])
        return a
    return np.asarray(x)


def read_page(path):
    """The traces and layout that the page's Plotly.newPlot call draws."""
    html = pathlib.Path(path).read_text(encoding="utf-8")
    m = re.search(r'Plotly\.newPlot\(\s*"[^"]+",\s*', html)
    assert m, "no Plotly.newPlot call in the page"
    dec = json.JSONDecoder()
    data, end = dec.raw_decode(html, m.end())
    rest = re.match(r"\s*,\s*", html[end:])
    layout, _ = dec.raw_decode(html, end + rest.end())
    return html, data, layout


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    scene = two_finger_scene()
    path = figures3d.grasp_html(scene, tmp_path_factory.mktemp("html") / "grasp.html")
    return (scene,) + read_page(path)


def test_the_page_is_self_contained(page):
    _, html, _, _ = page
    assert not re.search(r"<script[^>]*\bsrc\s*=", html, re.I), "a script loaded from elsewhere"
    assert not re.search(r"<link[^>]*\bhref\s*=\s*[\"']?(https?:)?//", html, re.I), "a stylesheet from elsewhere"
    assert "plotly.js" in html and len(html) > 1_000_000  # the library itself is in the page


def test_one_slider_step_per_pose_showing_that_pose_only(page):
    scene, _, data, layout = page
    steps = layout["sliders"][0]["steps"]
    assert len(steps) == len(scene.poses) == 3
    assert "worst" in steps[scene.worst_pose]["label"] and "B_r" in steps[0]["label"]
    for k, step in enumerate(steps):
        visible = step["args"][0]["visible"]
        assert len(visible) == len(data)
        assert all(v == (t["meta"]["pose"] == k) for v, t in zip(visible, data))
    # the page opens on B_r
    assert all(t.get("visible", True) == (t["meta"]["pose"] == 0) for t in data)


def test_one_trace_per_finger_object_and_contacts_at_each_pose(page):
    scene, _, data, _ = page
    for k in range(len(scene.poses)):
        at = [t for t in data if t["meta"]["pose"] == k]
        roles = [t["meta"]["role"] for t in at]
        assert roles.count("object") == 1 and roles.count("contacts") == 1
        assert sorted(t["meta"]["finger"] for t in at if t["meta"]["role"] == "finger") == [0, 1]
        colours = {t["color"] for t in at if t["meta"]["role"] == "finger"}
        assert len(colours) == 2, "each finger its own colour"
        # forces and pyramids at the worst pose only, one pyramid per contact
        assert roles.count("pyramid") == (2 if k == scene.worst_pose else 0)
        assert ("force" in roles) == (k == scene.worst_pose)
        contacts = next(t for t in at if t["meta"]["role"] == "contacts")
        assert len(_decode(contacts["x"])) == 2


def test_the_object_is_drawn_where_each_pose_places_it(page):
    scene, _, data, _ = page
    v, t = box(HALF)
    for k, P in enumerate(scene.poses):
        obj = next(tr for tr in data if tr["meta"]["pose"] == k and tr["meta"]["role"] == "object")
        drawn = np.column_stack([_decode(obj[a]) for a in "xyz"])
        expected = np.einsum("ij,nj->ni", P[:3, :3], v) + P[:3, 3]
        np.testing.assert_allclose(drawn, expected, atol=1e-12)
        np.testing.assert_array_equal(np.column_stack([_decode(obj[a]) for a in "ijk"]), t)


def test_units_and_what_is_shown_are_named(page):
    _, _, data, layout = page
    assert layout["scene"]["xaxis"]["title"]["text"] == "x [m]"
    assert layout["scene"]["zaxis"]["title"]["text"] == "z [m]"
    # equal aspect: a cube of equal ranges shown as a cube
    spans = [np.ptp(layout["scene"][a]["range"]) for a in ("xaxis", "yaxis", "zaxis")]
    assert layout["scene"]["aspectmode"] == "cube" and np.allclose(spans, spans[0])
    names = " ".join(t.get("name", "") for t in data)
    assert " N)" in names and "mm" in names and "μ = 0.5" in names


def test_contacts_marked_by_kind_and_poses_given_as_rotation_and_translation(tmp_path):
    s = two_finger_scene()
    s.contacts[0][1].kind = "enveloping"
    R, t = s.poses[1][:3, :3], s.poses[1][:3, 3]
    s2 = SpatialScene(name=s.name, object_vertices=s.object_vertices, object_triangles=s.object_triangles,
                      poses=[s.poses[0], (R, t), s.poses[2]], fingers=s.fingers, palm=s.palm, contacts=s.contacts)
    np.testing.assert_array_equal(s2.poses[1], s.poses[1])
    _, data, _ = read_page(figures3d.grasp_html(s2, tmp_path / "g.html"))
    marks = next(t for t in data if t["meta"] == {"pose": 0, "role": "contacts", "finger": None})
    assert list(marks["marker"]["symbol"]) == ["circle", "square"]
    assert marks["text"] == ["finger 1: fingertip contact", "finger 2: enveloping contact"]  # no names given
    np.testing.assert_allclose(np.column_stack([_decode(marks[a]) for a in "xyz"]),
                               [c.point for c in s.contacts[0]], atol=1e-12)


def _angle(a, b):
    return math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))


@pytest.mark.parametrize("approximation", ["inscribed", "circumscribed"])
@pytest.mark.parametrize("mu,sides", [(0.5, 4), (0.3, 6), (1.0, 8)])
def test_friction_pyramids_make_atan_mu_with_the_normal(tmp_path, approximation, mu, sides):
    scene = two_finger_scene(approximation, mu, sides)
    _, data, _ = read_page(figures3d.grasp_html(scene, tmp_path / "g.html"))
    pyramids = [t for t in data if t["meta"]["role"] == "pyramid"]
    contacts = scene.contacts[scene.worst_pose]
    assert len(pyramids) == len(contacts)
    for tr, c in zip(pyramids, contacts):
        v = np.column_stack([_decode(tr[a]) for a in "xyz"])
        np.testing.assert_allclose(v[0], c.point, atol=1e-12)  # the apex at the contact
        edges = v[1:] - v[0]
        assert len(edges) == sides
        # the pyramid's rim goes round: consecutive corners, side faces from the apex
        mids = (edges + np.roll(edges, -1, axis=0)) / 2
        on_cone = edges if approximation == "inscribed" else mids
        for e in on_cone:
            assert _angle(e, c.normal) == pytest.approx(math.atan(mu), abs=1e-9)
        wider = math.atan(mu / math.cos(math.pi / sides))
        for e in (mids if approximation == "inscribed" else edges):
            other = _angle(e, c.normal)
            if approximation == "inscribed":
                assert other == pytest.approx(math.atan(mu * math.cos(math.pi / sides)), abs=1e-9)
            else:
                assert other == pytest.approx(wider, abs=1e-9)
        tri = np.column_stack([_decode(tr[a]) for a in "ijk"])
        assert len(tri) == sides and (tri[:, 0] == 0).all()


def test_force_arrows_start_at_the_contacts_and_point_along_the_forces(page):
    scene, _, data, _ = page
    lines = [t for t in data if t["meta"]["role"] == "force" and t["type"] == "scatter3d"]
    contacts = scene.contacts[scene.worst_pose]
    assert len(lines) == len(contacts)
    for tr, c, f in zip(lines, contacts, scene.forces):
        p = np.column_stack([_decode(tr[a]) for a in "xyz"])
        np.testing.assert_allclose(p[0], c.point, atol=1e-12)
        d = p[1] - p[0]
        assert _angle(d, f) == pytest.approx(0.0, abs=1e-7)
        # length proportional to |f|: one scale for every arrow
        assert np.linalg.norm(d) / np.linalg.norm(f) == pytest.approx(figures3d.force_scale(scene))


# ----------------------------------------------------------------------------------------------- the PNG
def _check_png(path, fig_inches):
    img = matplotlib.image.imread(path)
    w, h = (round(x * figures3d.DPI) for x in fig_inches)
    assert img.shape[:2] == (h, w)
    rgb = img[..., :3]
    not_white = (rgb < 0.95).any(axis=-1).mean()
    assert not_white > 0.05, f"only {not_white:.1%} of the image is drawn"
    return img


def test_png_has_two_views_and_the_torques(tmp_path):
    scene = two_finger_scene()
    fig = figures3d.draw_grasp(scene)
    views = [ax for ax in fig.axes if ax.name == "3d"]
    assert len(views) == 2  # B_r and the worst pose
    for ax in views:
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x [m]", "y [m]", "z [m]")
        spans = [np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())]
        assert np.allclose(spans, spans[0]) and np.allclose(ax.get_box_aspect() / ax.get_box_aspect()[0], 1)
    bars = [ax for ax in fig.axes if ax.name != "3d"][0]
    heights = [p.get_height() for p in bars.patches]
    np.testing.assert_allclose(heights, [0.12, -0.05, -0.2, 0.08])
    size = fig.get_size_inches()
    figures3d.plt.close(fig)
    img = _check_png(figures3d.grasp_png(scene, tmp_path / "grasp.png"), size)
    # the fingers' colours are in the picture
    for i in range(2):
        c = np.array(matplotlib.colors.to_rgb(figures3d.finger_colour(i)))
        assert (np.abs(img[..., :3] - c).max(axis=-1) < 0.12).sum() > 200


def test_png_without_a_worst_case_has_one_view(tmp_path):
    s = two_finger_scene()
    s.worst_pose, s.forces, s.torques = None, None, None
    fig = figures3d.draw_grasp(s)
    assert sum(ax.name == "3d" for ax in fig.axes) == 1 and len(fig.axes) == 1
    size = fig.get_size_inches()
    figures3d.plt.close(fig)
    _check_png(figures3d.grasp_png(s, tmp_path / "grasp.png"), size)


def test_write_all_takes_load_s_scenario_as_well_as_load_file_s(tmp_path):
    """As figures.write_all: a Scenario (graspopt.load's) draws the files a LoadedScenario (load_file's) does."""
    from test_spatial_results import small_spatial
    d = small_spatial(4)
    d["search"]["bases"] = [[0.01, -0.065, 0.0]]  # the optimum's base alone: a quick solve
    path = tmp_path / "case1-3d.toml"
    path.write_text(graspopt.dump(d))
    scenario = graspopt.load(path)
    result = graspopt.solve(scenario, threads=1)
    assert sorted(p.name for p in figures3d.write_all(scenario, result, tmp_path / "o")) == ["grasp.html", "grasp.png"]


# ----------------------------------------------------------------------------------------------- the scene
def test_the_scene_refuses_what_does_not_fit():
    s = two_finger_scene()
    kw = dict(name="x", object_vertices=s.object_vertices, object_triangles=s.object_triangles, poses=s.poses,
              fingers=s.fingers, palm=s.palm, contacts=s.contacts)
    with pytest.raises(ValueError, match="palm"):
        SpatialScene(**{**kw, "palm": s.palm[:2]})
    with pytest.raises(ValueError, match="worst_pose"):
        SpatialScene(**kw, worst_pose=3)
    with pytest.raises(ValueError, match="one per contact"):
        SpatialScene(**kw, worst_pose=0, forces=[np.zeros(3)])
    with pytest.raises(ValueError, match="cone_approximation"):
        SpatialScene(**kw, cone_approximation="outer")
    with pytest.raises(ValueError, match="kind"):
        SpatialContact(0, np.zeros(3), [0, 0, 1], "pinch")


# ----------------------------------------------------------------------------------------------- shapes as meshes
def _segment_distance(p, a, b):
    t = np.clip((p - a) @ (b - a) / max((b - a) @ (b - a), 1e-300), 0, 1)
    return np.linalg.norm(p - (a + np.outer(t, b - a)), axis=-1)


def _assert_closed_and_outward(v, t):
    """Every directed edge once and its reverse once; positive volume (outward)."""
    edges = {}
    for tri in t:
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges[(int(a), int(b))] = edges.get((int(a), int(b)), 0) + 1
    assert all(n == 1 for n in edges.values()), "an edge used twice in one direction"
    assert all((b, a) in edges for a, b in edges), "an edge without its opposite: not closed"
    vol = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
    assert vol > 0
    return vol


def test_capsule_mesh_is_a_closed_capsule():
    a, b, r = np.array([0.01, 0.02, 0.0]), np.array([0.05, -0.01, 0.03]), 0.008
    v, t = figures3d.capsule_mesh(a, b, r, sides=16)
    np.testing.assert_allclose(_segment_distance(v, a, b), r, atol=1e-12)
    _assert_closed_and_outward(v, t)
    graspopt.check_closed_mesh(v, t)


def test_shape_mesh_of_the_primitives():
    P = pose(rot_z(0.4) @ rot_x(0.3), [0.1, -0.2, 0.3])
    frame = pose(rot_x(-0.5), [0.0, 0.05, 0.0])
    world = frame @ P
    v, _ = figures3d.shape_mesh(graspopt.Shape.box([0.02, 0.04, 0.06], P), frame)
    local = (v - world[:3, 3]) @ world[:3, :3]
    np.testing.assert_allclose(np.sort(np.unique(np.round(np.abs(local), 12), axis=0), axis=0),
                               [[0.01, 0.02, 0.03]], atol=1e-12)
    assert len(v) == 8
    v, t = figures3d.shape_mesh(graspopt.Shape.capsule(0.01, 0.05, P), frame)
    axis = world[:3, 2] * 0.025
    np.testing.assert_allclose(_segment_distance(v, world[:3, 3] - axis, world[:3, 3] + axis), 0.01, atol=1e-12)
    v, _ = figures3d.shape_mesh(graspopt.Shape.sphere(0.02, P), frame)
    np.testing.assert_allclose(np.linalg.norm(v - world[:3, 3], axis=1), 0.02, atol=1e-12)
    v, _ = figures3d.shape_mesh(graspopt.Shape.cylinder(0.01, 0.04, P), frame)
    local = (v - world[:3, 3]) @ world[:3, :3]
    radial = np.linalg.norm(local[:, :2], axis=1)
    assert np.all((np.abs(radial - 0.01) < 1e-12) | (radial < 1e-12))  # the rims and the caps' centres
    np.testing.assert_allclose(np.abs(local[:, 2]), 0.02, atol=1e-12)
    # A mesh: its own triangles, placed by its pose and the frame (the vertices as given, in order).
    bv, bt = box(HALF)
    v, t = figures3d.shape_mesh(graspopt.Shape.mesh(bv, bt, P), frame)
    np.testing.assert_allclose(v, np.asarray(bv) @ world[:3, :3].T + world[:3, 3], atol=1e-15)
    assert np.array_equal(t, np.asarray(bt))
    v, t = graspopt.Shape.mesh(bv, bt, P).triangles  # in its own frame: the pose not applied
    assert np.array_equal(v, np.asarray(bv, float)) and np.array_equal(t, np.asarray(bt))
    assert graspopt.Shape.box([0.01, 0.01, 0.01]).triangles is None


# ----------------------------------------------------------------------------------------------- Allegro
def test_allegro_hand_scene(tmp_path):
    scene, hand, q0 = allegro_scene()
    assert scene.finger_count == 4
    # each finger's meshes hug its joint chain (capsules) and its contact sphere
    for i in range(4):
        pts = np.asarray(hand.joint_points(i, q0[i]))
        v = np.vstack([m[0] for m in scene.fingers[0][i]])
        d = np.min([_segment_distance(v, a, b) for a, b in zip(pts[:-1], pts[1:])]
                   + [np.linalg.norm(v - np.asarray(hand.contact_centre(i, q0[i])), axis=1)], axis=0)
        assert d.max() <= max(0.008, TIP_RADIUS) + 1e-12
    # the contacts on the box's top and bottom faces (IK put them there at the moved poses)
    for k, P in enumerate(scene.poses):
        for c in scene.contacts[k]:
            local = (c.point - P[:3, 3]) @ P[:3, :3]
            assert abs(abs(local[2]) - np.abs(scene.object_vertices[:, 2]).max()) < 1e-4
    _, data, layout = read_page(figures3d.grasp_html(scene, tmp_path / "grasp.html"))
    assert len(layout["sliders"][0]["steps"]) == 3
    at0 = [t for t in data if t["meta"]["pose"] == 0]
    assert sorted(t["meta"]["finger"] for t in at0 if t["meta"]["role"] == "finger") == [0, 1, 2, 3]
    assert sum(t["meta"]["role"] == "palm" for t in at0) == 1
    fig = figures3d.draw_grasp(scene)
    size = fig.get_size_inches()
    figures3d.plt.close(fig)
    _check_png(figures3d.grasp_png(scene, tmp_path / "grasp.png"), size)


# ----------------------------------------------------------------------------------------------- the mug
def _load_make_mug():
    spec = importlib.util.spec_from_file_location("make_mug", ROOT / "examples" / "make_mug.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_mug_obj_is_what_make_mug_writes(tmp_path):
    mug = _load_make_mug()
    mug.write_obj(tmp_path / "mug.obj", *mug.mug_mesh())
    assert (tmp_path / "mug.obj").read_bytes() == (ROOT / "examples" / "mug.obj").read_bytes()


def _cup_closed_form(m):
    """The N-gon cup: outer prism minus the cavity above the bottom."""
    area = lambda rad: m.N / 2 * math.sin(2 * math.pi / m.N) * rad ** 2  # noqa: E731
    outer, cavity = area(m.R) * m.H, area(m.r) * (m.H - m.BOTTOM)
    zc = (outer * m.H / 2 - cavity * (m.BOTTOM + m.H) / 2) / (outer - cavity)
    return outer - cavity, np.array([0.0, 0.0, zc])


def _handle_closed_form(m):
    """The C-shaped handle as three extrusions of a W × 2h rectangle, W the two
    facets' width: V = ∫∫ length dA and first moments ∫∫∫ x, z dV, each
    integrand at most quadratic, integrated exactly by 3-point Gauss–Legendre."""
    a = 2 * math.pi / m.N
    W, h = 2 * m.R * math.sin(a), (m.Z2 - m.Z1) / 2
    zl, zu = (m.Z1 + m.Z2) / 2, (m.Z3 + m.Z4) / 2
    g, w = np.polynomial.legendre.leggauss(3)
    wall = lambda y: m.R - (m.R - m.R * math.cos(a)) * abs(y) / (W / 2)  # noqa: E731  the two facets
    V = Mx = Mz = 0.0
    for y0, y1 in ((-W / 2, 0.0), (0.0, W / 2)):  # the wall's kink at y = 0
        for gy, wy in zip(g, w):
            y = (y0 + y1) / 2 + gy * (y1 - y0) / 2
            for gu, wu in zip(g, w):
                u = gu * h
                dA = wy * (y1 - y0) / 2 * wu * h
                x0, x1 = wall(y), m.X - u  # the arms: wall to the mitre, at height zl + u and zu - u
                for z in (zl + u, zu - u):
                    V += (x1 - x0) * dA
                    Mx += (x1 ** 2 - x0 ** 2) / 2 * dA
                    Mz += z * (x1 - x0) * dA
                z0, z1 = zl + u, zu - u  # the vertical arm between the mitres, at x = X - u
                V += (z1 - z0) * dA
                Mx += (m.X - u) * (z1 - z0) * dA
                Mz += (z1 ** 2 - z0 ** 2) / 2 * dA
    return V, np.array([Mx / V, 0.0, Mz / V])


@pytest.mark.parametrize("handle", [False, True])
def test_mug_is_closed_with_the_closed_form_volume_and_centroid(handle):
    mug = _load_make_mug()
    v, t = mug.mug_mesh(handle=handle)
    graspopt.check_closed_mesh(v, t)
    vol = _assert_closed_and_outward(v, t)
    V, c = _cup_closed_form(mug)
    if handle:
        Vh, ch = _handle_closed_form(mug)
        c = (V * c + Vh * ch) / (V + Vh)
        V += Vh
    props = graspopt.mesh_mass_properties(v, t, 1000.0)
    assert vol == pytest.approx(V, rel=1e-12)
    assert props.volume == pytest.approx(V, rel=1e-12)
    np.testing.assert_allclose(props.centroid, c, atol=1e-14)
    # sized as a real mug: 8 cm across, 10 cm tall, about 0.13 l of ceramic
    ext = np.ptp(v, axis=0)
    assert ext[2] == pytest.approx(0.10) and ext[1] == pytest.approx(0.08)
    assert 1e-4 < V < 2e-4


def test_load_mesh_reads_mug_obj_closed():
    mug = _load_make_mug()
    v, t = (np.asarray(a) for a in graspopt.load_mesh(str(ROOT / "examples" / "mug.obj")))
    graspopt.check_closed_mesh(v, t)
    _assert_closed_and_outward(v, t)
    v0, t0 = mug.mug_mesh()
    # assimp renumbers the vertices and reads single precision: each read
    # vertex is one of ours to ~1e-8 m, and the triangles are ours, same turn
    d = np.linalg.norm(v[:, None, :] - v0[None, :, :], axis=-1)
    ours = d.argmin(axis=1)
    assert d.min(axis=1).max() < 1e-8
    canon = lambda tri: min(tuple(np.roll(tri, s)) for s in range(3))  # noqa: E731
    assert sorted(canon(ours[tri]) for tri in t) == sorted(canon(tri) for tri in t0)
    assert graspopt.mesh_mass_properties(v, t, 1.0).volume == pytest.approx(
        graspopt.mesh_mass_properties(v0, t0, 1.0).volume, rel=1e-5)
