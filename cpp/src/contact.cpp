#include "graspopt/contact.hpp"

#include <cmath>
#include <stdexcept>

namespace graspopt {

const char* to_string(ContactKind kind) { return kind == ContactKind::Fingertip ? "fingertip" : "enveloping"; }

Eigen::MatrixXd grasp_matrix_block(Space space, const Eigen::Vector3d& point, const Eigen::Vector3d& object_origin) {
  Eigen::MatrixXd spatial(6, 3);
  spatial.topRows<3>().setIdentity();
  spatial.bottomRows<3>() = skew(point - object_origin);
  return select_columns(select_rows(spatial, wrench_rows(space)), point_rows(space));
}

Eigen::MatrixXd grasp_matrix(Space space, const std::vector<Contact>& contacts, const Eigen::Vector3d& object_origin) {
  const int d = point_dim(space);
  Eigen::MatrixXd G(wrench_dim(space), d * static_cast<int>(contacts.size()));
  for (size_t j = 0; j < contacts.size(); ++j)
    G.middleCols(d * static_cast<int>(j), d) = grasp_matrix_block(space, contacts[j].point, object_origin);
  return G;
}

Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks) {
  Eigen::Index rows = 0, cols = 0;
  for (const auto& b : blocks) {
    rows += b.rows();
    cols += b.cols();
  }
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::Index r = 0, c = 0;
  for (const auto& b : blocks) {
    out.block(r, c, b.rows(), b.cols()) = b;
    r += b.rows();
    c += b.cols();
  }
  return out;
}

Eigen::MatrixXd finger_contact_jacobian(Space space, const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                        const Eigen::VectorXd& q, const std::vector<Contact>& contacts) {
  const int d = point_dim(space);
  Eigen::MatrixXd J(d * static_cast<int>(contacts.size()), finger.joints());
  for (size_t j = 0; j < contacts.size(); ++j) {
    const Eigen::MatrixXd Jp = point_jacobian(finger, ws, base, q, contacts[j].link, contacts[j].point);
    J.middleRows(d * static_cast<int>(j), d) = select_rows(Jp, point_rows(space));
  }
  return J;
}

Eigen::MatrixXd contact_jacobian(Space space, const std::vector<Finger>& fingers, const Pose& base,
                                 const std::vector<Eigen::VectorXd>& q, const std::vector<Contact>& contacts) {
  if (q.size() != fingers.size())
    throw std::invalid_argument("q: expected one joint vector per finger (" + std::to_string(fingers.size()) +
                                "), got " + std::to_string(q.size()));
  std::vector<Eigen::MatrixXd> blocks(fingers.size());
  int previous = -1;
  for (const Contact& c : contacts) {
    if (c.finger < 0 || c.finger >= static_cast<int>(fingers.size()))
      throw std::invalid_argument("contacts: finger index " + std::to_string(c.finger) + " out of range");
    if (c.finger < previous) throw std::invalid_argument("contacts: must be grouped by finger, in finger order");
    previous = c.finger;
  }
  for (size_t i = 0; i < fingers.size(); ++i) {
    std::vector<Contact> own;
    for (const Contact& c : contacts)
      if (c.finger == static_cast<int>(i)) own.push_back(c);
    FingerWorkspace ws(fingers[i]);
    blocks[i] = finger_contact_jacobian(space, fingers[i], ws, base, q[i], own);
  }
  return block_diagonal(blocks);
}

Eigen::MatrixXd friction_cone_generators(Space space, const Eigen::Vector3d& normal, double friction, int sides,
                                         ConeApproximation approximation) {
  check::finite(normal, "normal");
  check::non_negative(friction, "friction");
  if (normal.norm() < 1e-12) throw std::invalid_argument("normal: must not be zero");
  const Eigen::Vector3d n = normal.normalized();
  if (space == Space::Planar) {
    const Eigen::Vector3d t = Eigen::Vector3d::UnitZ().cross(n);
    Eigen::MatrixXd E(2, 2);
    E.col(0) = (n + friction * t).head<2>();
    E.col(1) = (n - friction * t).head<2>();
    return E;
  }
  if (sides < 3) throw std::invalid_argument("sides: a friction pyramid needs at least 3 sides, got " + std::to_string(sides));
  // Inscribed: edges on the cone, at 2πk/m. Circumscribed: faces tangent to
  // it at 2πk/m, so its edges sit at (2k+1)π/m and reach μ / cos(π/m). Both
  // kinds are then nested as m doubles (4 ⊂ 8 ⊂ 16 …, or ⊃), so each side of
  // the bracket moves monotonically towards the exact cone.
  const bool inscribed = approximation == ConeApproximation::Inscribed;
  const double reach = inscribed ? friction : friction / std::cos(kPi / sides);
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  Eigen::MatrixXd E(3, sides);
  for (int k = 0; k < sides; ++k) {
    const double a = kPi * (2 * k + (inscribed ? 0 : 1)) / sides;
    E.col(k) = n + reach * (std::cos(a) * t1 + std::sin(a) * t2);
  }
  return E;
}

}  // namespace graspopt
