#include "graspopt/types.hpp"

#include "graspopt/errors.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace graspopt {

const std::vector<int>& wrench_rows(Space space) {
  static const std::vector<int> planar{0, 1, 5};
  static const std::vector<int> spatial{0, 1, 2, 3, 4, 5};
  return space == Space::Planar ? planar : spatial;
}

const std::vector<int>& point_rows(Space space) {
  static const std::vector<int> planar{0, 1};
  static const std::vector<int> spatial{0, 1, 2};
  return space == Space::Planar ? planar : spatial;
}

Eigen::MatrixXd select_rows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

Eigen::MatrixXd select_columns(const Eigen::MatrixXd& m, const std::vector<int>& columns) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t i = 0; i < columns.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = m.col(columns[i]);
  return out;
}

Eigen::Vector3d lift_point(const Eigen::VectorXd& v, const std::string& what) {
  if (v.size() != 2 && v.size() != 3) {
    std::ostringstream msg;
    msg << "expected 2 (planar) or 3 (spatial) components, got " << v.size();
    throw FieldError(what, msg.str());
  }
  check::finite(v, what);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  out.head(v.size()) = v;
  return out;
}

Pose planar_pose(double x, double y, double theta) {
  check::finite(x, "pose x");
  check::finite(y, "pose y");
  check::finite(theta, "pose theta");
  Pose pose = Pose::Identity();
  const double c = std::cos(theta), s = std::sin(theta);
  pose.linear() << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;  // exactly planar: z stays z
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  return pose;
}

Pose planar_rotation_about(const Eigen::Vector3d& point, double theta) {
  check::finite(point, "point");
  Pose pose = planar_pose(0.0, 0.0, theta);
  pose.translation() = point - pose.linear() * point;
  pose.translation().z() = 0.0;
  return pose;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

namespace check {

void finite(double value, const std::string& name) {
  if (!std::isfinite(value)) throw FieldError(name, "must be a finite number");
}

void finite(const Eigen::Ref<const Eigen::MatrixXd>& value, const std::string& name) {
  if (!value.allFinite()) throw FieldError(name, "must contain only finite numbers");
}

namespace {
std::string magnitude_error(double value) {
  std::ostringstream msg;
  msg << "must be at most " << kMaxMagnitude << " in magnitude (SI units), got " << value;
  return msg.str();
}
}  // namespace

void bounded(double value, const std::string& name) {
  finite(value, name);
  if (std::abs(value) > kMaxMagnitude) throw FieldError(name, magnitude_error(value));
}

void bounded(const Eigen::Ref<const Eigen::MatrixXd>& value, const std::string& name) {
  finite(value, name);
  Eigen::Index r = 0, c = 0;
  if (value.size() > 0 && value.cwiseAbs().maxCoeff(&r, &c) > kMaxMagnitude)
    throw FieldError(name, magnitude_error(value(r, c)));
}

void positive(double value, const std::string& name) {
  finite(value, name);
  if (!(value > 0.0)) {
    std::ostringstream msg;
    msg << "must be positive, got " << value;
    throw FieldError(name, msg.str());
  }
}

void non_negative(double value, const std::string& name) {
  finite(value, name);
  if (value < 0.0) {
    std::ostringstream msg;
    msg << "must not be negative, got " << value;
    throw FieldError(name, msg.str());
  }
}

void at_least(int value, int minimum, const std::string& name) {
  if (value < minimum)
    throw FieldError(name, "expected an integer >= " + std::to_string(minimum) + ", got " + std::to_string(value));
}

void size(const Eigen::MatrixXd& value, Eigen::Index rows, Eigen::Index cols, const std::string& name) {
  if (value.rows() != rows || value.cols() != cols) {
    std::ostringstream msg;
    msg << "expected a " << rows << "x" << cols << " matrix, got " << value.rows() << "x" << value.cols();
    throw FieldError(name, msg.str());
  }
}

void size(const Eigen::VectorXd& value, Eigen::Index rows, const std::string& name) {
  if (value.size() != rows) {
    std::ostringstream msg;
    msg << "expected " << rows << " components, got " << value.size();
    throw FieldError(name, msg.str());
  }
}

}  // namespace check
}  // namespace graspopt
