// HandModel: the URDF hand as one thing. Each query makes its own
// FingerWorkspace (KDL solvers are not shareable), so every method is const
// and safe from several threads.
#include "graspopt/hand_model.hpp"

#include "graspopt/errors.hpp"

#include <cmath>
#include <stdexcept>

namespace graspopt {
namespace {

std::string spec_field(size_t i, const std::string& key) { return "fingers[" + std::to_string(i) + "]." + key; }

}  // namespace

HandModel::HandModel(std::string urdf, std::string palm, std::vector<FingerSpec> specs, UrdfHandParts parts,
                     const IkOptions& ik_options)
    : urdf_(std::move(urdf)),
      palm_(std::move(palm)),
      specs_(std::move(specs)),
      fingers_(std::move(parts.fingers)),
      geometry_(std::move(parts.geometry)) {
  if (specs_.size() != fingers_.size())
    throw std::invalid_argument("fingers: " + std::to_string(specs_.size()) + " specs for " +
                                std::to_string(fingers_.size()) + " fingers");
  for (size_t i = 0; i < specs_.size(); ++i) {
    const FingerSpec& s = specs_[i];
    if (!s.contact.centre.allFinite()) throw FieldError(spec_field(i, "contact.centre"), "expected finite numbers");
    if (!(std::isfinite(s.contact.radius) && s.contact.radius >= 0.0))
      throw FieldError(spec_field(i, "contact.radius"), "expected a finite number >= 0");
    if (s.rest) {
      if (s.rest->size() != fingers_[i].joints())
        throw FieldError(spec_field(i, "rest"), "expected " + std::to_string(fingers_[i].joints()) +
                                                    " angles (one per joint of finger " + fingers_[i].name() + "), got " +
                                                    std::to_string(s.rest->size()));
      if (!s.rest->allFinite()) throw FieldError(spec_field(i, "rest"), "expected finite angles");
    }
    ik_.emplace_back(fingers_[i], ik_options);
  }
}

const Finger& HandModel::finger(int i) const {
  if (i < 0 || i >= size())
    throw std::invalid_argument("finger index " + std::to_string(i) + ": the hand has " + std::to_string(size()) +
                                " fingers");
  return fingers_[i];
}

Eigen::Matrix3Xd HandModel::joint_points(int i, const Eigen::VectorXd& q, const Pose& base) const {
  const Finger& f = finger(i);
  if (q.size() != f.joints())
    throw std::invalid_argument("q: expected " + std::to_string(f.joints()) + " angles, got " + std::to_string(q.size()));
  FingerWorkspace ws(f);
  Eigen::Matrix3Xd points(3, f.joints() + 1);
  link_points(f, ws, base, q, points);
  return points;
}

Pose HandModel::tip_frame(int i, const Eigen::VectorXd& q, const Pose& base) const {
  const Finger& f = finger(i);
  return link_frames(f, base, q).back();
}

Eigen::Vector3d HandModel::contact_centre(int i, const Eigen::VectorXd& q, const Pose& base) const {
  return tip_frame(i, q, base) * specs_[i].contact.centre;
}

Eigen::Vector3d HandModel::contact_point(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& inward_normal,
                                         const Pose& base) const {
  return contact_centre(i, q, base) + specs_[i].contact.radius * inward_normal;
}

Eigen::MatrixXd HandModel::contact_jacobian(int i, const Eigen::VectorXd& q, const Pose& base) const {
  return point_jacobian(i, q, finger(i).joints() - 1, contact_centre(i, q, base), base);
}

Eigen::MatrixXd HandModel::point_jacobian(int i, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point,
                                          const Pose& base) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::point_jacobian(f, ws, base, q, link, point);
}

Eigen::MatrixXd HandModel::joint_inertia(int i, const Eigen::VectorXd& q) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::joint_inertia(f, ws, q);
}

Eigen::VectorXd HandModel::gravity_torques(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& gravity,
                                           const Pose& base) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::gravity_torques(f, ws, base, q, gravity);
}

GeneralIkResult HandModel::inverse_kinematics(int i, const Eigen::Vector3d& target, const Eigen::Vector3d& inward_normal,
                                              const Pose& base) const {
  finger(i);
  const TipContact& c = specs_[i].contact;
  if (c.radius > 0.0 && !(std::abs(inward_normal.norm() - 1.0) <= 1e-6))
    throw std::invalid_argument("inward_normal: expected a unit vector (a sphere contact's centre goes to target - r n)");
  return ik_[i].solve(base, c.centre, target - c.radius * inward_normal, specs_[i].rest);
}

Clearance HandModel::finger_finger(const std::vector<Eigen::VectorXd>& q, const Pose& base) const {
  return finger_finger_clearance(fingers_, geometry_, q, base);
}

Clearance HandModel::finger_palm(const std::vector<Eigen::VectorXd>& q, const Pose& base) const {
  return finger_palm_clearance(fingers_, geometry_, q, base);
}

std::vector<Clearance> HandModel::finger_object(int i, const Eigen::VectorXd& q, const std::vector<Shape>& object,
                                                const Pose& object_pose, const Pose& base) const {
  return finger_object_clearances(fingers_, geometry_, i, q, base, object, object_pose);
}

Clearance HandModel::palm_object(const std::vector<Shape>& object, const Pose& object_pose, const Pose& base) const {
  return palm_object_clearance(geometry_, base, object, object_pose);
}

HandModel load_hand(const std::string& path, const std::string& palm, const std::vector<FingerSpec>& fingers,
                    const IkOptions& ik_options) {
  std::vector<std::string> tips;
  for (const FingerSpec& f : fingers) tips.push_back(f.tip);
  return HandModel(path, palm, fingers, load_urdf_hand_parts(path, palm, tips), ik_options);
}

}  // namespace graspopt
