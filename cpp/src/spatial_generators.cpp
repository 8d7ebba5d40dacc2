#include "graspopt/spatial_generators.hpp"

#include "graspopt/errors.hpp"

#include <cmath>
#include <string>

namespace graspopt {

namespace {

Eigen::Vector3d unit_axis(const Eigen::Vector3d& axis, const std::string& name) {
  check::finite(axis, name);
  if (axis.norm() < 1e-12) throw FieldError(name, "must not be zero");
  return axis.normalized();
}

}  // namespace

std::vector<Pose> translation_grid_workspace(const std::vector<double>& xs, const std::vector<double>& ys,
                                             const std::vector<double>& zs, const Eigen::Matrix3d& rotation) {
  check::finite(rotation, "rotation");
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-9 || rotation.determinant() < 0.0)
    throw FieldError("rotation", "must be a rotation matrix");
  std::vector<Pose> out;
  for (double x : xs)
    for (double y : ys)
      for (double z : zs) {
        Pose pose = Pose::Identity();
        pose.linear() = rotation;
        pose.translation() = Eigen::Vector3d(x, y, z);
        check::finite(pose.translation(), "translation");
        out.push_back(pose);
      }
  return out;
}

std::vector<Pose> axis_rotation_workspace(const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
                                          const std::vector<double>& angles) {
  const Eigen::Vector3d u = unit_axis(axis, "axis");
  check::finite(point, "point");
  std::vector<Pose> out;
  for (double angle : angles) {
    check::finite(angle, "angle");
    Pose pose = Pose::Identity();
    pose.linear() = Eigen::AngleAxisd(angle, u).toRotationMatrix();
    pose.translation() = point - pose.linear() * point;
    out.push_back(pose);
  }
  return out;
}

std::vector<Eigen::Vector3d> spherical_cap_directions(const Eigen::Vector3d& centre, double cap_angle, int count) {
  const Eigen::Vector3d n = unit_axis(centre, "centre");
  check::non_negative(cap_angle, "cap_angle");
  if (cap_angle > kPi) throw FieldError("cap_angle", "must be at most pi");
  check::at_least(count, 1, "count");
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    const double c = count == 1 ? 1.0 : 1.0 - (1.0 - std::cos(cap_angle)) * i / (count - 1);
    const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
    const double azimuth = i * golden;
    out.push_back((c * n + s * (std::cos(azimuth) * e1 + std::sin(azimuth) * e2)).normalized());
  }
  return out;
}

std::vector<WrenchVertex> gravity_cap_wrenches(double mass, double gravity, const Eigen::Vector3d& up,
                                               double cap_angle, int count) {
  check::positive(mass, "mass");
  check::positive(gravity, "gravity");
  std::vector<WrenchVertex> out;
  for (const Eigen::Vector3d& u : spherical_cap_directions(up, cap_angle, count)) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
    w.head<3>() = mass * gravity * u;
    out.push_back({w, -gravity * u});
  }
  return out;
}

std::vector<std::vector<Eigen::VectorXd>> axis_rotation_accelerations(const std::vector<Pose>& poses,
                                                                      const Eigen::Vector3d& axis,
                                                                      const Eigen::Vector3d& point,
                                                                      const std::vector<double>& alphas) {
  const Eigen::Vector3d u = unit_axis(axis, "axis");
  check::finite(point, "point");
  std::vector<std::vector<Eigen::VectorXd>> out;
  for (const Pose& pose : poses) {
    const Eigen::Vector3d lever = u.cross(pose.translation() - point);
    std::vector<Eigen::VectorXd> vertices;
    for (double alpha : alphas) {
      check::finite(alpha, "alpha");
      Eigen::VectorXd a(6);
      a << alpha * lever, alpha * u;
      vertices.push_back(a);
    }
    out.push_back(std::move(vertices));
  }
  return out;
}

}  // namespace graspopt
