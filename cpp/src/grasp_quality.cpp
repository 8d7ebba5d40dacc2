// The Ferrari–Canny ε: primitive wrenches and the exact facets of their hull.
#include "graspopt/grasp_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace graspopt {

Eigen::MatrixXd primitive_wrenches(Space space, const std::vector<Contact>& contacts,
                                   const Eigen::Vector3d& reference, double torque_scale, int sides) {
  check::finite(reference, "reference");
  check::finite(torque_scale, "torque_scale");
  check::positive(torque_scale, "torque_scale");
  const int D = wrench_dim(space);
  const int d = point_dim(space);
  std::vector<Eigen::MatrixXd> blocks;
  Eigen::Index k = 0;
  for (const Contact& c : contacts) {
    check::finite(c.point, "contact point");
    // Cone edges with unit normal force, mapped to wrenches by G_ij.
    const Eigen::MatrixXd E = friction_cone_generators(space, c.normal, c.friction, sides);
    Eigen::MatrixXd W = grasp_matrix_block(space, c.point, reference) * E;
    W.bottomRows(D - d) /= torque_scale;
    k += W.cols();
    blocks.push_back(std::move(W));
  }
  Eigen::MatrixXd out(D, k);
  k = 0;
  for (const auto& W : blocks) {
    out.middleCols(k, W.cols()) = W;
    k += W.cols();
  }
  return out;
}

namespace {

double choose(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

double ball_in_hull_radius(const Eigen::MatrixXd& W, double max_subsets) {
  check::finite(W, "wrenches");
  const int D = static_cast<int>(W.rows());
  const int K = static_cast<int>(W.cols());
  if (D < 1 || K < D + 1) return 0.0;  // fewer than D + 1 points: no full-dimensional hull
  const double subsets = choose(K, D);
  if (subsets > max_subsets)
    throw std::invalid_argument("wrenches: " + std::to_string(K) + " points in " + std::to_string(D) +
                                "-D give " + std::to_string(subsets) + " subsets to try, more than " +
                                std::to_string(max_subsets) + ": too many for the exact hull");
  const double scale = std::max(W.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const double tol = 1e-10 * scale;  // side test and flatness, relative to the wrenches' size
  double best = std::numeric_limits<double>::infinity();
  bool facet = false;
  std::vector<int> idx(D);
  for (int i = 0; i < D; ++i) idx[i] = i;
  Eigen::MatrixXd V(D - 1, D);
  while (true) {
    // The hyperplane through the D points: its normal spans the null space of
    // their differences (rank D − 1, else they span no hyperplane).
    for (int r = 1; r < D; ++r) V.row(r - 1) = (W.col(idx[r]) - W.col(idx[0])).transpose();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(V);
    lu.setThreshold(1e-12);
    if (D == 1 || lu.rank() == D - 1) {
      Eigen::VectorXd a = D == 1 ? Eigen::VectorXd::Ones(1) : Eigen::VectorXd(lu.kernel().col(0));
      a.normalize();
      double b = a.dot(W.col(idx[0]));
      const Eigen::VectorXd s = W.transpose() * a - Eigen::VectorXd::Constant(K, b);
      const double hi = s.maxCoeff(), lo = s.minCoeff();
      if (hi <= tol && lo < -tol) {
        facet = true;
        best = std::min(best, b);  // all on the side a·x ≤ b: the origin's margin is b
      } else if (lo >= -tol && hi > tol) {
        facet = true;
        best = std::min(best, -b);
      } else if (hi <= tol && lo >= -tol) {
        return 0.0;  // every point on this hyperplane: the hull is flat
      }
    }
    // next D-subset in lexicographic order
    int i = D - 1;
    while (i >= 0 && idx[i] == K - D + i) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < D; ++j) idx[j] = idx[j - 1] + 1;
  }
  if (!facet || !(best > tol)) return 0.0;  // the origin on or outside a facet
  return best;
}

double epsilon_quality(Space space, const std::vector<Contact>& contacts, const Eigen::Vector3d& reference,
                       double torque_scale, int sides) {
  return ball_in_hull_radius(primitive_wrenches(space, contacts, reference, torque_scale, sides));
}

double max_radius(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& reference) {
  if (vertices.empty()) throw std::invalid_argument("vertices: need at least one");
  double r = 0.0;
  for (const auto& v : vertices) {
    check::finite(v, "vertices");
    r = std::max(r, (v - reference).norm());
  }
  return r;
}

}  // namespace graspopt
