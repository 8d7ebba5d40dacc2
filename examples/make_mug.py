"""Write examples/mug.obj: a mug we make ourselves, a closed, consistently
oriented (outward) triangle mesh with no randomness, in metres.

The cup is a prism on a regular N-gon (N = 36, a vertex on +x): outer
radius R = 40 mm (circumradius), height H = 100 mm; a cavity of radius
r = 36 mm (4 mm wall) from the bottom's top at b = 6 mm up to the rim. Its
volume is the polygonal closed form (N/2) sin(2π/N) (R² H − r² (H − b)).

The handle is a C-shaped tube of rectangular section (two facets of the wall
wide, 10 mm thick) on the +x side: an arm out from the wall at z = 20–30 mm,
up at x = X = 65 mm (centre line), and back to the wall at z = 70–80 mm,
mitred at 45° at both bends. Its ends are the wall's own facets (holes cut
in the outer wall's grid), so the surface stays one closed manifold.

Run: python3 examples/make_mug.py [OUT.obj]
     python3 examples/make_mug.py --candidates   (needs graspopt: the list in examples/mug.toml)
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

N = 36                    # sides of the polygon
R, H = 0.040, 0.100       # outer circumradius, height (m)
WALL, BOTTOM = 0.004, 0.006
r = R - WALL              # the cavity's circumradius
Z1, Z2, Z3, Z4 = 0.020, 0.030, 0.070, 0.080   # the handle's lower and upper ends on the wall
X = 0.065                 # the handle's vertical arm: centre line x
HANDLE_COLUMNS = (N - 1, 0)  # the wall facets the handle covers: from vertex N-1 to 0, 0 to 1


def mug_mesh(handle: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(vertices n×3, triangles k×3) of the mug (handle=False: the plain cup)."""
    verts: list[tuple[float, float, float]] = []
    tris: list[tuple[int, int, int]] = []
    ang = [2 * math.pi * i / N for i in range(N)]

    def ring(radius, z):
        start = len(verts)
        verts.extend((radius * math.cos(a), radius * math.sin(a), z) for a in ang)
        return list(range(start, start + N))

    def vertex(p):
        verts.append(tuple(p))
        return len(verts) - 1

    def quad(a, b, c, d):  # counter-clockwise seen from outside
        tris.extend([(a, b, c), (a, c, d)])

    # The outer wall's rows: the handle's ends are rows of it.
    levels = [0.0, Z1, Z2, Z3, Z4, H] if handle else [0.0, H]
    outer = [ring(R, z) for z in levels]
    inner_top, inner_bottom = ring(r, H), ring(r, BOTTOM)
    bottom_pole, floor_pole = vertex((0, 0, 0)), vertex((0, 0, BOTTOM))
    holes = {(levels.index(Z1), c) for c in HANDLE_COLUMNS} | {(levels.index(Z3), c) for c in HANDLE_COLUMNS} \
        if handle else set()

    for i in range(N):
        j = (i + 1) % N
        tris.append((bottom_pole, outer[0][j], outer[0][i]))        # outside bottom, facing −z
        for row in range(len(levels) - 1):                          # outer wall, facing out
            if (row, i) not in holes:
                quad(outer[row][i], outer[row][j], outer[row + 1][j], outer[row + 1][i])
        quad(outer[-1][i], outer[-1][j], inner_top[j], inner_top[i])  # the rim, facing +z
        quad(inner_top[i], inner_top[j], inner_bottom[j], inner_bottom[i])  # cavity wall, facing the axis
        tris.append((floor_pole, inner_bottom[i], inner_bottom[j]))  # the cavity's floor, facing +z

    if handle:
        lo, up = levels.index(Z1), levels.index(Z3)
        cols = [N - 1, 0, 1]  # the vertices across the handle's width, −y to +y
        # Each end's loop: along the lower row (−y → +y), back along the upper row.
        lower = [outer[lo][c] for c in cols] + [outer[lo + 1][c] for c in reversed(cols)]
        upper = [outer[up + 1][c] for c in cols] + [outer[up][c] for c in reversed(cols)]
        zc_lo, zc_up = (Z1 + Z2) / 2, (Z3 + Z4) / 2
        pts = np.asarray(verts)
        # The mitre rings: a point at height offset u from the lower arm's
        # centre line lies at (X − u, zc_lo + u) on the lower bend and at
        # (X − u, zc_up − u) on the upper one (inside of the C: u > 0).
        bend_lo = [vertex((X - (pts[k, 2] - zc_lo), pts[k, 1], zc_lo + (pts[k, 2] - zc_lo))) for k in lower]
        bend_up = [vertex((X - (pts[k, 2] - zc_lo), pts[k, 1], zc_up - (pts[k, 2] - zc_lo))) for k in lower]
        # upper[m] is where lower[m] arrives: the lower arm's bottom (z1) is the upper arm's top (z4).
        for a, b in ((lower, bend_lo), (bend_lo, bend_up), (bend_up, upper)):
            for m in range(len(a)):
                n = (m + 1) % len(a)
                quad(a[m], a[n], b[n], b[m])
    return np.asarray(verts, float), np.asarray(tris, int)


def write_obj(path, vertices, triangles) -> None:
    with open(path, "w", encoding="ascii") as f:
        f.write("# mug: examples/make_mug.py (metres; outward, counter-clockwise triangles)\n")
        f.write(f"# {len(vertices)} vertices, {len(triangles)} triangles\n")
        for v in vertices:
            f.write("v {:.9g} {:.9g} {:.9g}\n".format(*(0.0 if abs(c) < 1e-15 else c for c in v)))
        for t in triangles:
            f.write("f {} {} {}\n".format(*(int(k) + 1 for k in t)))


def mug_candidates(obj_path) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """examples/mug.toml's candidate points: the centroids of the mug's triangles as
    graspopt reads and samples the mesh (`{ spacing = 0.1 }`: one per triangle, in
    Σ_O, the centre of mass) on the faces a hand on the cup's -x side can reach:
    the outer wall's facets at 55, 75, 95 and 115 degrees either side of +x (z from
    30 to 70 and 80 to 100 mm up), and on the near side the rim (facets at 145-215
    degrees) and the cavity's wall (155-205 degrees): (point, inward normal, where)."""
    import graspopt  # only for this list: the mesh as graspopt reads it (assimp's single precision)

    v, t = graspopt.load_mesh(str(obj_path))
    v = v - graspopt.mesh_mass_properties(v, t, 1.0).centroid  # as the scenario reader does
    shift = graspopt.mesh_mass_properties(*mug_mesh(), 1.0).centroid  # Σ_O in make_mug's frame
    out = []
    for c in graspopt.mesh_surface_candidates(v, t, 0.1):
        p, n = np.asarray(c.point), np.asarray(c.normal)
        x, y, z = p + shift  # back in this file's frame (cup axis x = y = 0), to choose
        deg = math.degrees(math.atan2(y, x)) % 360
        mid = lambda *ds: any(abs(deg - d) < 5 for d in ds)  # noqa: E731 (a facet's middle 5° away)
        near = lambda lo, hi: lo < deg < hi  # noqa: E731
        if abs(n[2]) < 1e-9 and n[:2] @ [x, y] < 0 and (Z2 < z < Z3 or z > Z4) and mid(55, 75, 95, 115, 245, 265, 285, 305):
            out.append((p, n, "outer wall"))
        elif n[2] < -0.5 and z > H - 1e-6 and near(140, 220):
            out.append((p, n, "rim"))
        elif abs(n[2]) < 1e-9 and n[:2] @ [x, y] > 0 and near(150, 210) and z > 0.06:
            out.append((p, n, "cavity wall"))
    return out


if __name__ == "__main__":
    if sys.argv[1:] == ["--candidates"]:
        for p, n, where in mug_candidates(Path(__file__).with_name("mug.obj")):
            p, n = (float(c) + 0.0 for c in p), (float(c) + 0.0 for c in n)  # + 0.0: no -0
            print("  {{ point = [{!r}, {!r}, {!r}], normal = [{!r}, {!r}, {!r}] }},  # {}".format(*p, *n, where))
        sys.exit(0)
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("mug.obj")
    write_obj(out, *mug_mesh())
    print(out)
