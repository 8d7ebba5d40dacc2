#include "graspopt/solid.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/generators.hpp"  // shortest_repr

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

// Qhull, reentrant (Debian's libqhull-dev): the hull of many points (convex_hull). Last: its macros.
#include <libqhull_r/libqhull_r.h>
#include <libqhull_r/geom_r.h>  // qh_getarea

namespace graspopt {

namespace {

std::string index_text(int i) { return std::to_string(i); }

void require_positive_vector(const Eigen::Vector3d& v, const std::string& name) {
  check::finite(v, name);
  for (int k = 0; k < 3; ++k) check::positive(v(k), name + "[" + index_text(k) + "]");
}

void check_cylinder(const Cylinder& c) {
  check::positive(c.radius, "cylinder.radius");
  check::positive(c.height, "cylinder.height");
}

// The largest distance of any point from the first: the scale tolerances are relative to.
double extent_of(const std::vector<Eigen::Vector3d>& points) {
  double e = 0.0;
  for (const auto& p : points) e = std::max(e, (p - points.front()).norm());
  return e;
}

// Andrew's monotone chain in 2-D, counter-clockwise; a point within tol of the chord of its neighbours on the
// hull (on an edge) is dropped.
std::vector<int> hull_2d(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& ids, double tol) {
  std::vector<int> order(pts.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return pts[a].x() < pts[b].x() || (pts[a].x() == pts[b].x() && pts[a].y() < pts[b].y());
  });
  // a drops out between o and b: a right turn, or a within tol of the chord o b
  auto drops = [&](int o, int a, int b) {
    const Eigen::Vector2d u = pts[a] - pts[o], v = pts[b] - pts[o];
    return u.x() * v.y() - u.y() * v.x() <= tol * v.norm();
  };
  std::vector<int> h(2 * order.size());
  size_t k = 0;
  for (int i : order) {
    while (k >= 2 && drops(h[k - 2], h[k - 1], i)) --k;
    h[k++] = i;
  }
  for (size_t t = order.size() - 1, lower = k + 1; t-- > 0;) {
    const int i = order[t];
    while (k >= lower && drops(h[k - 2], h[k - 1], i)) --k;
    h[k++] = i;
  }
  h.resize(k - 1);
  std::vector<int> out;
  for (int i : h) out.push_back(ids[i]);
  return out;
}

// The face polygon's points in its plane: origin at its first vertex, axes the first edge u and n × u.
struct FaceFrame {
  Eigen::Vector3d origin, u, w, normal;
  Eigen::Vector2d coordinates(const Eigen::Vector3d& p) const { return {u.dot(p - origin), w.dot(p - origin)}; }
  Eigen::Vector3d point(double a, double b) const { return origin + a * u + b * w; }
};

FaceFrame face_frame(const ConvexPolyhedron& poly, const PolyhedronFace& face) {
  FaceFrame f;
  f.origin = poly.vertices[face.vertices[0]];
  f.u = (poly.vertices[face.vertices[1]] - f.origin).normalized();
  f.normal = face.normal;
  f.w = face.normal.cross(f.u);
  return f;
}

std::vector<CandidatePoint> lattice_in_polygon(const std::vector<Eigen::Vector2d>& polygon, const FaceFrame& frame,
                                               double spacing) {
  Eigen::Vector2d lo = polygon[0], hi = polygon[0];
  for (const auto& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d centre = (lo + hi) / 2.0;
  const int na = static_cast<int>(std::floor((hi.x() - lo.x()) / spacing)) + 1;  // face_lattice_candidate_count
  const int nb = static_cast<int>(std::floor((hi.y() - lo.y()) / spacing)) + 1;  // bounds na · nb
  const double margin = spacing / 2.0 - 1e-12 * spacing;
  std::vector<CandidatePoint> out;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      const Eigen::Vector2d x(centre.x() + (i - (na - 1) / 2.0) * spacing, centre.y() + (j - (nb - 1) / 2.0) * spacing);
      bool inside = true;
      for (size_t e = 0; e < polygon.size() && inside; ++e) {
        const Eigen::Vector2d p = polygon[e], q = polygon[(e + 1) % polygon.size()];
        const Eigen::Vector2d t = (q - p).normalized();
        inside = t.x() * (x - p).y() - t.y() * (x - p).x() >= margin;  // distance to the left of the edge
      }
      if (inside) out.push_back({frame.point(x.x(), x.y()), -frame.normal});
    }
  if (out.empty()) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : polygon) mean += p;
    mean /= static_cast<double>(polygon.size());
    out.push_back({frame.point(mean.x(), mean.y()), -frame.normal});
  }
  return out;
}

// A count as text: exact while a double holds it, else three digits ("1.23e+17").
std::string count_text(double count) {
  if (!std::isfinite(count)) return "more than 1e308";
  if (count < 1e15) return std::to_string(static_cast<long long>(count));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", count);
  return buffer;
}

// Refuses, before any point is made, a generator whose count exceeds kMaxCandidatePoints.
void check_count(double count, const std::string& field, const std::string& what) {
  if (count > static_cast<double>(kMaxCandidatePoints))
    throw FieldError(field, "expected at most " + std::to_string(kMaxCandidatePoints) + " candidate points, " + what +
                                " would need " + count_text(count));
}

// A face's polygon in its frame's coordinates, and its lattice's rows and columns (as face_lattice_candidates
// walks them), as doubles: a tiny spacing's counts overflow an int.
std::vector<Eigen::Vector2d> face_polygon(const ConvexPolyhedron& poly, const PolyhedronFace& face, const FaceFrame& frame) {
  std::vector<Eigen::Vector2d> polygon;
  for (int i : face.vertices) polygon.push_back(frame.coordinates(poly.vertices[i]));
  return polygon;
}

double lattice_size(const std::vector<Eigen::Vector2d>& polygon, double spacing) {
  Eigen::Vector2d lo = polygon[0], hi = polygon[0];
  for (const auto& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (std::floor((hi.x() - lo.x()) / spacing) + 1) * (std::floor((hi.y() - lo.y()) / spacing) + 1);
}

MassProperties scaled(double volume, const Eigen::Vector3d& centroid, const Eigen::Matrix3d& unit_inertia,
                      double density) {
  check::positive(density, "density");
  MassProperties m;
  m.volume = volume;
  m.mass = density * volume;
  m.centroid = centroid;
  m.inertia = density * unit_inertia;
  return m;
}

}  // namespace

// ------------------------------------------------------------------ hull

namespace {

// A cell of a uniform grid over space, hashed.
struct Cell {
  std::int64_t x, y, z;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

// Qhull's hull, read into plain arrays (indices of the points given to it).
struct QhullFacets {
  std::vector<Eigen::Vector3d> normal;      // outward unit
  std::vector<std::vector<int>> vertices;   // point indices; the facet's plane passes near the first
  std::vector<std::vector<int>> coplanar;   // the other points kept with the facet (Qc: coplanar, Qi: inside)
  std::vector<std::vector<int>> neighbours;  // facet indices
  std::vector<double> area;
};

// Runs qhull_r on the points with `options`; false (and Qhull's message in `error`) where Qhull fails.
bool run_qhull(const std::vector<Eigen::Vector3d>& pts, const char* options, QhullFacets& out, std::string& error) {
  // Qhull works about the points' bounding-box centre: its rounding is relative to their spread.
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d centre = (lo + hi) / 2.0;
  std::vector<coordT> coords;
  coords.reserve(3 * pts.size());
  for (const auto& p : pts)
    for (int k = 0; k < 3; ++k) coords.push_back(p(k) - centre(k));
  char* buffer = nullptr;
  size_t buffer_size = 0;
  FILE* messages = open_memstream(&buffer, &buffer_size);  // Qhull's errors and warnings: for our message only
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, messages);
  std::string command = std::string("qhull ") + options;
  const int code = qh_new_qhull(qh, 3, static_cast<int>(pts.size()), coords.data(), False, command.data(), nullptr,
                                messages ? messages : stderr);
  if (code == 0) {
    std::unordered_map<const facetT*, int> index;
    facetT* facet;
    FORALLfacets index.emplace(facet, static_cast<int>(index.size()));
    const size_t nf = index.size();
    out.normal.assign(nf, Eigen::Vector3d::Zero());
    out.vertices.assign(nf, {});
    out.coplanar.assign(nf, {});
    out.neighbours.assign(nf, {});
    out.area.assign(nf, 0.0);
    qh_getarea(qh, qh->facet_list);
    FORALLfacets {
      const int f = index.at(facet);
      out.normal[f] = Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]);
      out.area[f] = facet->isarea ? facet->f.area : 0.0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) out.vertices[f].push_back(qh_pointid(qh, vertex->point));
      if (facet->coplanarset) {
        pointT *point, **pointp;
        FOREACHpoint_(facet->coplanarset) out.coplanar[f].push_back(qh_pointid(qh, point));
      }
      facetT *neighbor, **neighborp;
      FOREACHneighbor_(facet) {
        const auto it = index.find(neighbor);
        if (it != index.end()) out.neighbours[f].push_back(it->second);
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (messages) {
    std::fclose(messages);
    if (code != 0) error = std::string(buffer, buffer_size);
    std::free(buffer);
  }
  return code == 0;
}

// Whether the faces make a closed surface: each edge traversed once each way, Euler's V − E + F = 2.
bool closed_surface(const ConvexPolyhedron& p) {
  std::vector<std::pair<int, int>> edges;
  for (const PolyhedronFace& f : p.faces) {
    if (f.vertices.size() < 3) return false;
    for (size_t k = 0; k < f.vertices.size(); ++k) edges.emplace_back(f.vertices[k], f.vertices[(k + 1) % f.vertices.size()]);
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const auto& [a, b] : edges)
    if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a))) return false;
  return static_cast<long>(p.vertices.size()) - static_cast<long>(edges.size() / 2) + static_cast<long>(p.faces.size()) == 2;
}

}  // namespace

// Qhull (qhull_r with its default merging of facets coplanar within rounding, C-0) finds the hull; Qc and Qi
// keep every other point with a facet, so that the points within the tolerance of each face are at hand. Its
// facets are then joined into the faces of that tolerance (docs/decisions.md, "Convex hulls and candidate
// counts").
ConvexPolyhedron convex_hull(const std::vector<Eigen::Vector3d>& input) {
  if (input.size() < 4)
    throw std::invalid_argument("convex polyhedron: needs at least 4 vertices, got " + index_text(static_cast<int>(input.size())));
  for (size_t i = 0; i < input.size(); ++i) check::finite(input[i], "vertices[" + index_text(static_cast<int>(i)) + "]");
  const double extent = extent_of(input);
  if (extent == 0.0) throw std::invalid_argument("convex polyhedron: all vertices coincide");
  const double tol = 1e-9 * extent;
  // Drop points within tol of an earlier kept one: one hull vertex each. A grid of cells 2 tol wide holds the
  // kept points: those within tol of a point are in the 27 cells around its own.
  std::vector<Eigen::Vector3d> pts;
  std::vector<int> source;  // input index of each kept point
  {
    std::unordered_map<Cell, std::vector<int>, CellHash> grid;
    const double cell = std::max(2.0 * tol, std::numeric_limits<double>::min());  // never a division by 0
    for (size_t i = 0; i < input.size(); ++i) {
      const Eigen::Vector3d q = (input[i] - input.front()) / cell;
      const Cell c{static_cast<std::int64_t>(std::floor(q.x())), static_cast<std::int64_t>(std::floor(q.y())),
                   static_cast<std::int64_t>(std::floor(q.z()))};
      bool repeated = false;
      for (std::int64_t dx = -1; dx <= 1 && !repeated; ++dx)
        for (std::int64_t dy = -1; dy <= 1 && !repeated; ++dy)
          for (std::int64_t dz = -1; dz <= 1 && !repeated; ++dz) {
            const auto it = grid.find(Cell{c.x + dx, c.y + dy, c.z + dz});
            if (it == grid.end()) continue;
            for (int k : it->second) repeated = repeated || (pts[k] - input[i]).norm() <= tol;
          }
      if (!repeated) {
        grid[c].push_back(static_cast<int>(pts.size()));
        pts.push_back(input[i]);
        source.push_back(static_cast<int>(i));
      }
    }
  }
  const int n = static_cast<int>(pts.size());
  // A solid needs a tetrahedron: the farthest point from the first, from their line, from their plane.
  int a = 0, b = 0, c = 0;
  double best = 0.0;
  for (int i = 0; i < n; ++i)
    if ((pts[i] - pts[a]).norm() > best) best = (pts[i] - pts[a]).norm(), b = i;
  const Eigen::Vector3d line = (pts[b] - pts[a]).normalized();
  best = 0.0;
  for (int i = 0; i < n; ++i)
    if (line.cross(pts[i] - pts[a]).norm() > best) best = line.cross(pts[i] - pts[a]).norm(), c = i;
  if (best <= tol) throw std::invalid_argument("convex polyhedron: all vertices are collinear (no volume)");
  const Eigen::Vector3d plane = line.cross(pts[c] - pts[a]).normalized();
  best = 0.0;
  for (int i = 0; i < n; ++i)
    best = std::max(best, std::abs(plane.dot(pts[i] - pts[a])));
  if (best <= tol) throw std::invalid_argument("convex polyhedron: all vertices are coplanar (no volume)");

  QhullFacets qf;
  std::string error;
  // Joggled input (QJ) only where the merging run fails: its facets are triangles, joined below all the same.
  if (!run_qhull(pts, "Qc Qi", qf, error) && !run_qhull(pts, "QJ Qc Qi", qf, error))
    throw std::invalid_argument("convex polyhedron: Qhull cannot make the hull: " + error);
  const int nf = static_cast<int>(qf.normal.size());
  // Every plane is a unit normal and a point it passes through: distances as differences, which keep their
  // precision far from the origin.
  auto distance = [&](const Eigen::Vector3d& normal, int through, int p) { return normal.dot(pts[p] - pts[through]); };
  auto within = [&](int facet, const Eigen::Vector3d& normal, int through) {
    for (int v : qf.vertices[facet])
      if (!(std::abs(distance(normal, through, v)) <= tol)) return false;
    return true;
  };

  // Facets into faces: from each facet not yet taken (the largest first: their planes are the surest), the
  // neighbours whose vertices all lie within tol of its plane, and theirs, and so on.
  std::vector<int> order(nf);
  for (int f = 0; f < nf; ++f) order[f] = f;
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return qf.area[x] > qf.area[y]; });
  std::vector<int> group(nf, -1);
  std::vector<std::vector<int>> members;
  for (int seed : order) {
    if (group[seed] >= 0) continue;
    const int g = static_cast<int>(members.size());
    members.push_back({seed});
    group[seed] = g;
    for (size_t next = 0; next < members[g].size(); ++next)
      for (int k : qf.neighbours[members[g][next]])
        if (group[k] < 0 && qf.normal[k].dot(qf.normal[seed]) > 0.0 && within(k, qf.normal[seed], qf.vertices[seed][0])) {
          group[k] = g;
          members[g].push_back(k);
        }
  }

  // Each face as the tolerance defines it: the plane through the first three of its points (the first triple by
  // index) that are not within tol of a line, leave every point on one side within tol and all its facets'
  // vertices within tol; its points, those within tol of that plane.
  struct Face {
    std::array<int, 3> key;  // the three points the plane passes through; key[0] < 0: none found
    Eigen::Vector3d normal;
    std::vector<int> points;  // within tol of the plane, ascending
  };
  std::vector<int> stamp(n, -1);
  int stamp_id = 0;
  std::vector<int> near;  // the points that may lie within tol of a face: its facets' and their neighbours'
  auto make_face = [&](const std::vector<int>& facets) {
    near.clear();
    ++stamp_id;
    auto take = [&](int f) {
      for (const auto* list : {&qf.vertices[f], &qf.coplanar[f]})
        for (int p : *list)
          if (stamp[p] != stamp_id) stamp[p] = stamp_id, near.push_back(p);
    };
    for (int f : facets) {
      take(f);
      for (int k : qf.neighbours[f]) take(k);
    }
    auto on_plane = [&](const Eigen::Vector3d& normal, int through) {
      std::vector<int> on;
      for (int p : near)
        if (std::abs(distance(normal, through, p)) <= tol) on.push_back(p);
      std::sort(on.begin(), on.end());
      return on;
    };
    const int seed = facets.front();
    Face face{{-1, -1, -1}, qf.normal[seed], on_plane(qf.normal[seed], qf.vertices[seed][0])};
    for (int round = 0; round < 4; ++round) {  // the plane through the face's first points, until it stays
      const std::vector<int>& s = face.points;
      bool found = false;
      int tries = 0;  // a bound for faces no triple fits (then left to the checks below)
      for (size_t i = 0; i + 2 < s.size() && !found && tries < 100000; ++i)
        for (size_t j = i + 1; j + 1 < s.size() && !found && tries < 100000; ++j)
          for (size_t k = j + 1; k < s.size() && !found && tries < 100000; ++k, ++tries) {
            Eigen::Vector3d nrm = (pts[s[j]] - pts[s[i]]).cross(pts[s[k]] - pts[s[i]]);
            if (nrm.norm() <= tol * (pts[s[j]] - pts[s[i]]).norm()) continue;  // s[k] within tol of the line s[i] s[j]
            nrm.normalize();
            bool all = true;  // the plane of all its facets' vertices
            for (int f : facets)
              for (int v : qf.vertices[f]) all = all && std::abs(distance(nrm, s[i], v)) <= tol;
            if (!all) continue;
            double above = 0.0, below = 0.0;
            for (int p : near) {
              const double d = distance(nrm, s[i], p);
              above = std::max(above, d);
              below = std::min(below, d);
            }
            if (above > tol && below < -tol) continue;  // points on both sides: not this face's plane
            if (above > tol) nrm = -nrm;
            face.key = {s[i], s[j], s[k]};
            face.normal = nrm;
            found = true;
          }
      if (!found) {
        face.key = {-1, -1, -1};
        break;
      }
      std::vector<int> on = on_plane(face.normal, face.key[0]);
      if (on == face.points) break;
      face.points = std::move(on);
    }
    return face;
  };
  std::vector<Face> faces;
  for (const auto& m : members) faces.push_back(make_face(m));
  // A face split over groups (a seed facet's plane off the face's by more than tol, among points that stand out
  // of it by less): a neighbouring group within tol of a face's plane joins it, until none does.
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    // A facet off its face's plane by more than tol (its group's seed plane let it in) leaves for a face of its own.
    const size_t groups = members.size();
    for (size_t g = 0; g < groups; ++g) {
      if (members[g].size() < 2) continue;
      std::vector<int> stay;
      for (int f : members[g])
        if (faces[g].key[0] >= 0 && within(f, faces[g].normal, faces[g].key[0])) {
          stay.push_back(f);
        } else {
          group[f] = static_cast<int>(members.size());
          members.push_back({f});
          faces.push_back(Face{{-1, -1, -1}, qf.normal[f], {}});
          any = true;
        }
      members[g] = std::move(stay);
    }
    std::vector<bool> absorbed(members.size(), false);
    for (size_t g = 0; g < members.size(); ++g) {
      if (absorbed[g] || members[g].empty() || faces[g].key[0] < 0) continue;
      for (size_t next = 0; next < members[g].size(); ++next)
        for (int k : qf.neighbours[members[g][next]]) {
          const int h = group[k];
          if (h == static_cast<int>(g) || absorbed[h] || qf.normal[k].dot(faces[g].normal) <= 0.0) continue;
          bool flat = true;
          for (int f : members[h]) flat = flat && within(f, faces[g].normal, faces[g].key[0]);
          if (!flat) continue;
          absorbed[h] = true;
          any = true;
          for (int f : members[h]) group[f] = static_cast<int>(g);
          members[g].insert(members[g].end(), members[h].begin(), members[h].end());
          members[h].clear();
        }
    }
    if (!any) break;
    std::vector<std::vector<int>> kept;
    for (auto& m : members)
      if (!m.empty()) kept.push_back(std::move(m));
    members = std::move(kept);
    faces.clear();
    for (size_t g = 0; g < members.size(); ++g) {
      for (int f : members[g]) group[f] = static_cast<int>(g);
      faces.push_back(make_face(members[g]));
    }
  }
  faces.erase(std::remove_if(faces.begin(), faces.end(), [](const Face& f) { return f.key[0] < 0; }), faces.end());
  // Faces ordered by the points their planes pass through; a plane reached from two groups, once.
  std::stable_sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.key < y.key; });
  faces.erase(std::unique(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.key == y.key; }),
              faces.end());

  // Each face's points, ordered counter-clockwise about its outward normal.
  std::vector<std::vector<int>> polygons;
  for (const Face& q : faces) {
    const Eigen::Vector3d u = q.normal.unitOrthogonal(), w = q.normal.cross(u);
    std::vector<Eigen::Vector2d> flat;
    for (int i : q.points) flat.emplace_back(u.dot(pts[i]), w.dot(pts[i]));
    polygons.push_back(hull_2d(flat, q.points, tol));
  }
  // Hull vertices in input order.
  std::vector<int> used(n, -1);
  for (const auto& poly : polygons)
    for (int i : poly) used[i] = 0;
  // A vertex within tol of another face's edge (where a sliver between them is no face within tol) joins that
  // edge too, so that the faces meet edge to edge.
  for (size_t f = 0; f < faces.size(); ++f) {
    std::vector<int> extra;
    for (int p : faces[f].points)
      if (used[p] == 0 && std::find(polygons[f].begin(), polygons[f].end(), p) == polygons[f].end()) extra.push_back(p);
    if (extra.empty()) continue;
    std::vector<int> joined;
    const std::vector<int>& poly = polygons[f];
    for (size_t k = 0; k < poly.size(); ++k) {
      const Eigen::Vector3d a = pts[poly[k]], b = pts[poly[(k + 1) % poly.size()]];
      const Eigen::Vector3d along = (b - a).normalized();
      std::vector<std::pair<double, int>> on_edge;
      for (int p : extra) {
        const double t = along.dot(pts[p] - a);
        if (t > tol && t < (b - a).norm() - tol && (pts[p] - a - t * along).norm() <= tol) on_edge.emplace_back(t, p);
      }
      std::sort(on_edge.begin(), on_edge.end());
      joined.push_back(poly[k]);
      for (const auto& [t, p] : on_edge) joined.push_back(p);
    }
    polygons[f] = std::move(joined);
  }
  ConvexPolyhedron out;
  for (int i = 0; i < n; ++i)
    if (used[i] == 0) {
      used[i] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(input[source[i]]);
    }
  for (size_t f = 0; f < faces.size(); ++f) {
    PolyhedronFace face;
    for (int i : polygons[f]) face.vertices.push_back(used[i]);
    face.normal = faces[f].normal;
    face.offset = faces[f].normal.dot(pts[faces[f].key[0]]);
    out.faces.push_back(std::move(face));
  }
  // Points that stand out of a plane by little more than tol (a very flat solid, a vertex barely off a face)
  // leave faces that the tolerance cannot resolve into a closed surface: refused, not returned open.
  if (!closed_surface(out))
    throw std::invalid_argument("convex polyhedron: its faces cannot be resolved within 1e-9 of the vertices' extent "
                                "(some vertices lie barely off a face's plane, or the solid is nearly flat)");
  return out;
}

ConvexPolyhedron box_polyhedron(const Box& box) {
  require_positive_vector(box.half_extents, "box.half_extents");
  const Eigen::Vector3d h = box.half_extents;
  ConvexPolyhedron out;
  // Vertex 4 ix + 2 iy + iz sits at (±a, ±b, ±c), + where the index bit is 1.
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      for (int iz = 0; iz < 2; ++iz) out.vertices.emplace_back(ix ? h.x() : -h.x(), iy ? h.y() : -h.y(), iz ? h.z() : -h.z());
  const std::array<std::vector<int>, 6> faces = {{{4, 6, 7, 5}, {0, 1, 3, 2}, {2, 3, 7, 6}, {0, 4, 5, 1}, {1, 5, 7, 3}, {0, 2, 6, 4}}};
  for (int f = 0; f < 6; ++f) {
    PolyhedronFace face;
    face.vertices = faces[f];
    face.normal = Eigen::Vector3d::Zero();
    face.normal(f / 2) = f % 2 == 0 ? 1.0 : -1.0;
    face.offset = h(f / 2);
    out.faces.push_back(face);
  }
  return out;
}

// --------------------------------------------------------------- surfaces

TriangleMesh surface_mesh(const ConvexPolyhedron& polyhedron) {
  TriangleMesh mesh;
  mesh.vertices = polyhedron.vertices;
  for (const PolyhedronFace& f : polyhedron.faces)
    for (size_t k = 1; k + 1 < f.vertices.size(); ++k) mesh.triangles.emplace_back(f.vertices[0], f.vertices[k], f.vertices[k + 1]);
  return mesh;
}

TriangleMesh surface_mesh(const Box& box) { return surface_mesh(box_polyhedron(box)); }

TriangleMesh surface_mesh(const Cylinder& cylinder, int sides) {
  check_cylinder(cylinder);
  check::at_least(sides, 3, "sides");
  const double r = cylinder.radius, z = cylinder.height / 2.0;
  TriangleMesh mesh;
  for (int level = 0; level < 2; ++level)  // bottom ring 0 … sides − 1, top ring sides … 2 sides − 1
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * kPi * k / sides;
      mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), level ? z : -z);
    }
  const int bottom_centre = 2 * sides, top_centre = 2 * sides + 1;
  mesh.vertices.emplace_back(0.0, 0.0, -z);
  mesh.vertices.emplace_back(0.0, 0.0, z);
  for (int k = 0; k < sides; ++k) {
    const int b0 = k, b1 = (k + 1) % sides, t0 = sides + k, t1 = sides + (k + 1) % sides;
    mesh.triangles.emplace_back(b0, b1, t1);
    mesh.triangles.emplace_back(b0, t1, t0);
    mesh.triangles.emplace_back(top_centre, t0, t1);
    mesh.triangles.emplace_back(bottom_centre, b1, b0);
  }
  return mesh;
}

void check_closed_mesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("mesh: has no triangles");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) check::finite(mesh.vertices[i], "mesh.vertices[" + index_text(static_cast<int>(i)) + "]");
  const int nv = static_cast<int>(mesh.vertices.size());
  const double extent = extent_of(mesh.vertices);
  std::map<std::pair<int, int>, int> directed;  // edge a → b: the triangle traversing it
  double six_volume = 0.0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const std::string name = "mesh.triangles[" + index_text(static_cast<int>(t)) + "]";
    for (int k = 0; k < 3; ++k)
      if (tri(k) < 0 || tri(k) >= nv)
        throw std::invalid_argument(name + ": vertex index " + index_text(tri(k)) + " out of range (" + index_text(nv) + " vertices)");
    const Eigen::Vector3d &p0 = mesh.vertices[tri(0)], &p1 = mesh.vertices[tri(1)], &p2 = mesh.vertices[tri(2)];
    if ((p1 - p0).cross(p2 - p0).norm() <= 1e-12 * extent * extent)
      throw std::invalid_argument(name + ": has zero area (repeated or collinear vertices)");
    six_volume += p0.dot(p1.cross(p2));
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> e(tri(k), tri((k + 1) % 3));
      const auto [it, fresh] = directed.emplace(e, static_cast<int>(t));
      if (!fresh)
        throw std::invalid_argument(name + " and mesh.triangles[" + index_text(it->second) + "] both traverse edge " +
                                    index_text(e.first) + " -> " + index_text(e.second) +
                                    ": the triangles are not consistently oriented, or the edge has more than two");
    }
  }
  for (const auto& [e, t] : directed)
    if (!directed.count({e.second, e.first}))
      throw std::invalid_argument("mesh: edge " + index_text(e.first) + " - " + index_text(e.second) +
                                  " belongs to one triangle only (mesh.triangles[" + index_text(t) + "]): the mesh is not closed");
  if (six_volume <= 0.0)
    throw std::invalid_argument("mesh: encloses a negative volume: its triangles are clockwise seen from outside (inward facing)");
}

// --------------------------------------------------------- mass properties

MassProperties mass_properties(const Box& box, double density) {
  require_positive_vector(box.half_extents, "box.half_extents");
  const Eigen::Vector3d h = box.half_extents;
  const double volume = 8.0 * h.prod();
  const Eigen::Vector3d s = h.cwiseProduct(h);
  const Eigen::Matrix3d unit = (volume / 3.0 * Eigen::Vector3d(s.y() + s.z(), s.z() + s.x(), s.x() + s.y())).asDiagonal();
  return scaled(volume, Eigen::Vector3d::Zero(), unit, density);
}

MassProperties mass_properties(const Cylinder& cylinder, double density) {
  check_cylinder(cylinder);
  const double r = cylinder.radius, h = cylinder.height;
  const double volume = kPi * r * r * h;
  const double side = volume * (3.0 * r * r + h * h) / 12.0;
  const Eigen::Matrix3d unit = Eigen::Vector3d(side, side, volume * r * r / 2.0).asDiagonal();
  return scaled(volume, Eigen::Vector3d::Zero(), unit, density);
}

MassProperties mass_properties(const TriangleMesh& mesh, double density) {
  check_closed_mesh(mesh);
  // Integrate about a point inside the vertices' range: the terms stay small.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) shift += v;
  shift /= static_cast<double>(mesh.vertices.size());
  // Eberly's integrals of 1, x, y, z, x², y², z², xy, yz, zx over the solid.
  std::array<double, 10> in{};
  auto sub = [](double w0, double w1, double w2, double& f1, double& f2, double& f3, double& g0, double& g1, double& g2) {
    const double t0 = w0 + w1, t1 = w0 * w0, t2 = t1 + w1 * t0;
    f1 = t0 + w2;
    f2 = t2 + w2 * f1;
    f3 = w0 * t1 + w1 * t2 + w2 * f2;
    g0 = f2 + w0 * (f1 + w0);
    g1 = f2 + w1 * (f1 + w1);
    g2 = f2 + w2 * (f1 + w2);
  };
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d p0 = mesh.vertices[tri(0)] - shift, p1 = mesh.vertices[tri(1)] - shift,
                          p2 = mesh.vertices[tri(2)] - shift;
    const Eigen::Vector3d d = (p1 - p0).cross(p2 - p0);
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    sub(p0.x(), p1.x(), p2.x(), f1x, f2x, f3x, g0x, g1x, g2x);
    sub(p0.y(), p1.y(), p2.y(), f1y, f2y, f3y, g0y, g1y, g2y);
    sub(p0.z(), p1.z(), p2.z(), f1z, f2z, f3z, g0z, g1z, g2z);
    in[0] += d.x() * f1x;
    in[1] += d.x() * f2x;
    in[2] += d.y() * f2y;
    in[3] += d.z() * f2z;
    in[4] += d.x() * f3x;
    in[5] += d.y() * f3y;
    in[6] += d.z() * f3z;
    in[7] += d.x() * (p0.y() * g0x + p1.y() * g1x + p2.y() * g2x);
    in[8] += d.y() * (p0.z() * g0y + p1.z() * g1y + p2.z() * g2y);
    in[9] += d.z() * (p0.x() * g0z + p1.x() * g1z + p2.x() * g2z);
  }
  const std::array<double, 10> scale = {1.0 / 6, 1.0 / 24, 1.0 / 24, 1.0 / 24, 1.0 / 60,
                                        1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int k = 0; k < 10; ++k) in[k] *= scale[k];
  const double v = in[0];
  const Eigen::Vector3d c(in[1] / v, in[2] / v, in[3] / v);  // about `shift`
  Eigen::Matrix3d I;
  I(0, 0) = in[5] + in[6] - v * (c.y() * c.y() + c.z() * c.z());
  I(1, 1) = in[4] + in[6] - v * (c.z() * c.z() + c.x() * c.x());
  I(2, 2) = in[4] + in[5] - v * (c.x() * c.x() + c.y() * c.y());
  I(0, 1) = I(1, 0) = -(in[7] - v * c.x() * c.y());
  I(1, 2) = I(2, 1) = -(in[8] - v * c.y() * c.z());
  I(0, 2) = I(2, 0) = -(in[9] - v * c.z() * c.x());
  return scaled(v, c + shift, I, density);
}

MassProperties mass_properties(const ConvexPolyhedron& polyhedron, double density) {
  return mass_properties(surface_mesh(polyhedron), density);
}

MassProperties with_mass(const MassProperties& properties, double mass) {
  check::positive(mass, "mass");
  check::positive(properties.volume, "volume");
  MassProperties out = properties;
  out.inertia *= mass / properties.mass;
  out.mass = mass;
  return out;
}

// ------------------------------------------------------ candidate contacts

double box_face_candidate_count(int per_side) { return 6.0 * per_side * per_side; }

double face_lattice_candidate_count(const ConvexPolyhedron& polyhedron, double spacing) {
  double count = 0.0;
  for (const PolyhedronFace& face : polyhedron.faces) {
    const FaceFrame frame = face_frame(polyhedron, face);
    count += lattice_size(face_polygon(polyhedron, face, frame), spacing);
  }
  return count;
}

double cylinder_candidate_count(const Cylinder& cylinder, int around, int along, double cap_spacing) {
  const double side = static_cast<double>(around) * along;
  if (cap_spacing == 0.0) return side;
  const double reach = std::floor(cylinder.radius / cap_spacing);
  return side + 2.0 * (2.0 * reach + 1) * (2.0 * reach + 1);
}

double mesh_surface_candidate_count(const TriangleMesh& mesh, double spacing) {
  double count = 0.0;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d &p0 = mesh.vertices[tri(0)], &p1 = mesh.vertices[tri(1)], &p2 = mesh.vertices[tri(2)];
    const double longest = std::max({(p1 - p0).norm(), (p2 - p0).norm(), (p2 - p1).norm()});
    const double k = std::max(1.0, std::ceil(longest / spacing - 1e-12));  // as mesh_surface_candidates
    count += k * (k + 1) / 2;
  }
  return count;
}

std::vector<CandidatePoint> box_face_candidates(const Box& box, int per_side) {
  require_positive_vector(box.half_extents, "box.half_extents");
  check::at_least(per_side, 1, "per_side");
  check_count(box_face_candidate_count(per_side), "per_side", "per_side " + std::to_string(per_side));
  const Eigen::Vector3d h = box.half_extents;
  auto part = [&](int axis, int i) { return -h(axis) + (i + 0.5) * 2.0 * h(axis) / per_side; };
  std::vector<CandidatePoint> out;
  for (int f = 0; f < 6; ++f) {
    const int axis = f / 2, outer = (axis + 1) % 3, inner = (axis + 2) % 3;
    const double sign = f % 2 == 0 ? 1.0 : -1.0;
    for (int i = 0; i < per_side; ++i)
      for (int j = 0; j < per_side; ++j) {
        CandidatePoint c;
        c.point(axis) = sign * h(axis);
        c.point(outer) = part(outer, i);
        c.point(inner) = part(inner, j);
        c.normal(axis) = -sign;
        out.push_back(c);
      }
  }
  return out;
}

std::vector<CandidatePoint> face_lattice_candidates(const ConvexPolyhedron& polyhedron, double spacing) {
  check::positive(spacing, "spacing");
  check_count(face_lattice_candidate_count(polyhedron, spacing), "spacing",
              "spacing " + shortest_repr(spacing) + " (the lattice over the faces' bounding rectangles)");
  std::vector<CandidatePoint> out;
  for (const PolyhedronFace& face : polyhedron.faces) {
    const FaceFrame frame = face_frame(polyhedron, face);
    const auto points = lattice_in_polygon(face_polygon(polyhedron, face, frame), frame, spacing);
    out.insert(out.end(), points.begin(), points.end());
  }
  return out;
}

std::vector<CandidatePoint> cylinder_candidates(const Cylinder& cylinder, int around, int along, double cap_spacing) {
  check_cylinder(cylinder);
  check::at_least(around, 1, "around");
  check::at_least(along, 1, "along");
  check::non_negative(cap_spacing, "cap_spacing");
  const double side = static_cast<double>(around) * along;
  check_count(side, "around", "around x along = " + std::to_string(around) + " x " + std::to_string(along));
  check_count(cylinder_candidate_count(cylinder, around, along, cap_spacing), "cap_spacing",
              "cap_spacing " + shortest_repr(cap_spacing) + " (the side's " + count_text(side) + " and the caps' squares)");
  const double r = cylinder.radius, h = cylinder.height;
  std::vector<CandidatePoint> out;
  for (int k = 0; k < around; ++k) {
    const double a = 2.0 * kPi * k / around;
    for (int j = 0; j < along; ++j)
      out.push_back({{r * std::cos(a), r * std::sin(a), -h / 2.0 + (j + 0.5) * h / along}, {-std::cos(a), -std::sin(a), 0.0}});
  }
  if (cap_spacing == 0.0) return out;
  const int reach = static_cast<int>(std::floor(r / cap_spacing));
  for (double sign : {1.0, -1.0})
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j) {
        const double x = i * cap_spacing, y = j * cap_spacing;
        if ((i != 0 || j != 0) && std::hypot(x, y) > r - cap_spacing / 2.0 + 1e-12 * r) continue;
        out.push_back({{x, y, sign * h / 2.0}, {0.0, 0.0, -sign}});
      }
  return out;
}

std::vector<CandidatePoint> mesh_surface_candidates(const TriangleMesh& mesh, double spacing) {
  check::positive(spacing, "spacing");
  check_closed_mesh(mesh);
  const double count = mesh_surface_candidate_count(mesh, spacing);
  check_count(count, "spacing", "spacing " + shortest_repr(spacing) + " over " + std::to_string(mesh.triangles.size()) + " triangles");
  std::vector<CandidatePoint> out;
  out.reserve(static_cast<size_t>(count));
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d &p0 = mesh.vertices[tri(0)], &p1 = mesh.vertices[tri(1)], &p2 = mesh.vertices[tri(2)];
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const Eigen::Vector3d inward = -e1.cross(e2).normalized();
    const double longest = std::max({e1.norm(), e2.norm(), (p2 - p1).norm()});
    const int k = std::max(1, static_cast<int>(std::ceil(longest / spacing - 1e-12)));
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j)
        out.push_back({p0 + (i + 1.0 / 3.0) / k * e1 + (j + 1.0 / 3.0) / k * e2, inward});
  }
  return out;
}

}  // namespace graspopt
