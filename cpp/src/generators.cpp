#include "graspopt/generators.hpp"

#include "graspopt/errors.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace graspopt {
namespace {

void require_count(int n, int minimum, const char* field) {
  if (n < minimum) throw FieldError(field, "expected an integer >= " + std::to_string(minimum) + ", got " + std::to_string(n));
}

}  // namespace

double round_decimals(double x, int decimals) {
  if (!std::isfinite(x) || x == 0.0 || decimals < 0) return x;
  // std::to_chars with a precision is correctly rounded from the exact binary
  // value (as CPython's dtoa in round()), and locale-independent; from_chars
  // reads the decimal back to the nearest double, as CPython does.
  std::string buf(330 + static_cast<size_t>(decimals), '\0');
  const auto out = std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::fixed, decimals);
  double y = 0.0;
  std::from_chars(buf.data(), out.ptr, y);
  return y;
}

std::string shortest_repr(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto out = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);  // shortest round trip
  const std::string s(buf, out.ptr);
  const size_t e = s.find('e');
  std::string mantissa = s.substr(0, e);
  const int exponent = std::stoi(s.substr(e + 1));
  const bool negative = mantissa[0] == '-';
  std::string digits;
  for (char c : mantissa)
    if (c >= '0' && c <= '9') digits += c;
  const int decpt = exponent + 1;  // x = 0.d1d2… × 10^decpt
  const int nd = static_cast<int>(digits.size());
  std::string r = negative ? "-" : "";
  if (decpt <= -4 || decpt > 16) {  // CPython's repr switches to an exponent outside this window
    r += digits.substr(0, 1);
    if (nd > 1) r += "." + digits.substr(1);
    const int ex = decpt - 1;
    char eb[16];
    std::snprintf(eb, sizeof eb, "e%c%02d", ex < 0 ? '-' : '+', ex < 0 ? -ex : ex);
    r += eb;
  } else if (decpt <= 0) {
    r += "0." + std::string(static_cast<size_t>(-decpt), '0') + digits;
  } else if (decpt < nd) {
    r += digits.substr(0, static_cast<size_t>(decpt)) + "." + digits.substr(static_cast<size_t>(decpt));
  } else {
    r += digits + std::string(static_cast<size_t>(decpt - nd), '0') + ".0";
  }
  return r;
}

std::vector<double> range_values(double min, double max, double step) {
  check::finite(min, "min");
  check::finite(max, "max");
  if (!std::isfinite(step) || !(step > 0.0)) throw FieldError("step", "expected a positive number, got " + shortest_repr(step));
  if (max < min) throw FieldError("max", "expected max >= min (" + shortest_repr(min) + "), got " + shortest_repr(max));
  const double n = std::nearbyint((max - min) / step);  // Python's round(): half to even
  const double tolerance = 1e-9 * std::fmax(1.0, std::fmax(std::abs(max), std::abs(min)));
  if (std::isfinite(n) && std::abs(min + n * step - max) > tolerance)
    throw FieldError("step", "expected (max - min) to be a whole number of steps, got (" + shortest_repr(max) + " - " +
                                 shortest_repr(min) + ") / " + shortest_repr(step));
  if (!std::isfinite(n) || n + 1 > static_cast<double>(kMaxRangeValues)) {
    char count[400] = "more";
    if (std::isfinite(n)) std::snprintf(count, sizeof count, "%.0f", n + 1);
    throw FieldError("", "expected at most 10,000,000 values, got " + std::string(count));
  }
  std::vector<double> out;
  const long count = static_cast<long>(n) + 1;
  out.reserve(static_cast<size_t>(count));
  for (long i = 0; i < count; ++i) out.push_back(round_decimals(min + static_cast<double>(i) * step));
  return out;
}

std::vector<CandidatePoint> side_candidates(double width, double height, int vertical, int horizontal) {
  check::positive(width, "width");
  check::positive(height, "height");
  require_count(vertical, 0, "vertical_sides");
  require_count(horizontal, 0, "horizontal_sides");
  const double w = width / 2, h = height / 2;
  std::vector<CandidatePoint> out;
  std::vector<double> ys, xs;
  for (int k = 0; k < vertical; ++k) ys.push_back(round_decimals(-h + (k + 0.5) * height / vertical));
  for (int k = 0; k < horizontal; ++k) xs.push_back(round_decimals(-w + (k + 0.5) * width / horizontal));
  for (double y : ys) out.push_back({{-w, y, 0.0}, {1.0, 0.0, 0.0}});
  for (double y : ys) out.push_back({{w, y, 0.0}, {-1.0, 0.0, 0.0}});
  for (double x : xs) out.push_back({{x, -h, 0.0}, {0.0, 1.0, 0.0}});
  for (double x : xs) out.push_back({{x, h, 0.0}, {0.0, -1.0, 0.0}});
  return out;
}

std::vector<CandidatePoint> per_edge_candidates(const std::vector<Eigen::Vector3d>& vertices, int per_edge) {
  require_count(per_edge, 1, "per_edge");
  std::vector<CandidatePoint> out;
  const size_t nv = vertices.size();
  for (size_t i = 0; i < nv; ++i) {
    const Eigen::Vector3d& a = vertices[i];
    const Eigen::Vector3d e = vertices[(i + 1) % nv] - a;
    const double length = std::hypot(e.x(), e.y());
    const Eigen::Vector3d normal(-e.y() / length, e.x() / length, 0.0);
    for (int k = 0; k < per_edge; ++k) {
      const double t = (k + 0.5) / per_edge;
      out.push_back({{round_decimals(a.x() + t * e.x()), round_decimals(a.y() + t * e.y()), 0.0}, normal});
    }
  }
  return out;
}

Eigen::Matrix3d polygon_inertia(const std::vector<Eigen::Vector3d>& v, double mass) {
  // Green's theorem over the edges (i, i + 1); the sums run in vertex order.
  double area2 = 0.0, ixx = 0.0, iyy = 0.0, ixy = 0.0;
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i) {
    const double x = v[i].x(), y = v[i].y(), xn = v[(i + 1) % n].x(), yn = v[(i + 1) % n].y();
    const double cross = x * yn - xn * y;
    area2 += cross;
    ixx += cross * (y * y + y * yn + yn * yn);                      // 12 ∫ y² dA
    iyy += cross * (x * x + x * xn + xn * xn);                      // 12 ∫ x² dA
    ixy += cross * (x * yn + 2 * x * y + 2 * xn * yn + xn * y);     // 24 ∫ x y dA
  }
  const double area = area2 / 2, rho = mass / area;
  ixx /= 12;
  iyy /= 12;
  ixy /= 24;
  Eigen::Matrix3d out;
  out << rho * ixx, rho * -ixy, 0.0, rho * -ixy, rho * iyy, 0.0, 0.0, 0.0, rho * (ixx + iyy);
  return out;
}

std::vector<Pose> rotation_workspace(const Eigen::Vector3d& about, const std::vector<double>& angles) {
  std::vector<Pose> out;
  for (double a : angles) out.push_back(planar_rotation_about(about, a));
  return out;
}

std::vector<Pose> translation_workspace(const std::vector<double>& xs, const std::vector<double>& ys, double theta) {
  std::vector<Pose> out;
  for (double dx : xs)
    for (double dy : ys) out.push_back(planar_pose(dx, dy, theta));
  return out;
}

std::vector<std::vector<Eigen::VectorXd>> rotation_accelerations(const std::vector<Pose>& poses,
                                                                 const Eigen::Vector3d& about,
                                                                 const std::vector<double>& alphas) {
  std::vector<std::vector<Eigen::VectorXd>> out;
  for (const Pose& pose : poses) {
    const double rx = pose.translation().x() - about.x(), ry = pose.translation().y() - about.y();
    std::vector<Eigen::VectorXd> verts;
    for (double alpha : alphas) verts.push_back(Eigen::Vector3d(-alpha * ry, alpha * rx, alpha));
    out.push_back(std::move(verts));
  }
  return out;
}

Eigen::Vector3d counteracted_gravity(const Eigen::VectorXd& wrench, double mass) {
  // A spatial wrench's force has a z component too.
  return Eigen::Vector3d(-wrench(0) / mass, -wrench(1) / mass, wrench.size() == 6 ? -wrench(2) / mass : 0.0);
}

std::vector<WrenchVertex> half_circle_wrenches(double radius, int count, double mass,
                                               const std::optional<Eigen::Vector3d>& gravity) {
  check::positive(radius, "radius");
  require_count(count, 2, "count");
  std::vector<WrenchVertex> out;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d w(radius * std::cos(i * kPi / (count - 1)), radius * std::sin(i * kPi / (count - 1)), 0.0);
    out.push_back({w, gravity ? *gravity : counteracted_gravity(w, mass)});
  }
  return out;
}

std::vector<std::vector<WrenchVertex>> with_palm_accelerations(const std::vector<std::vector<WrenchVertex>>& wrenches,
                                                               const std::vector<Eigen::Vector3d>& accelerations,
                                                               double mass, int wrench_dim) {
  if (accelerations.empty()) return wrenches;
  check::positive(mass, "mass");
  if (wrench_dim != 3 && wrench_dim != 6) throw FieldError("wrench_dim", "must be 3 (planar) or 6 (spatial)");
  const int forces = wrench_dim == 3 ? 2 : 3;  // the wrench's force part
  for (size_t h = 0; h < accelerations.size(); ++h) {
    const std::string field = "accelerations[" + std::to_string(h) + "]";
    check::bounded(accelerations[h], field);
    if (forces == 2 && accelerations[h].z() != 0.0) throw FieldError(field, "a planar palm acceleration has no z");
  }
  std::vector<std::vector<WrenchVertex>> out(wrenches.size());
  for (size_t p = 0; p < wrenches.size(); ++p) {
    out[p].reserve(wrenches[p].size() * accelerations.size());
    for (const WrenchVertex& v : wrenches[p])
      for (const Eigen::Vector3d& a : accelerations) {
        WrenchVertex moved = v;
        moved.wrench.head(forces) += mass * a.head(forces);
        moved.gravity -= a;
        out[p].push_back(std::move(moved));
      }
  }
  return out;
}

SpacedBase spaced_base(int fingers, double spacing) {
  check::positive(spacing, "spacing");
  require_count(fingers, 2, "fingers");
  SpacedBase out;
  for (int i = 0; i < fingers; ++i) out.mounts.push_back(planar_pose((i - (fingers - 1) / 2.0) * spacing, 0.0, 0.0));
  out.segment = {out.mounts.front().translation(), out.mounts.back().translation()};
  return out;
}

}  // namespace graspopt
