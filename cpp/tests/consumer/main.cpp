// Uses the installed graspopt as another planner would: build the paper's
// finger, check one number against its closed form, exit 0 when it holds.
#include <graspopt/finger.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double pi = 3.141592653589793, l = 0.05, m = 0.025;
  graspopt::Finger finger({graspopt::rod_link(l, m, -pi, pi), graspopt::rod_link(l, m, -pi, pi)});
  graspopt::FingerWorkspace ws(finger);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  // Straight finger along x: M_22 = m l²/3 (rod about its end).
  const double m22 = graspopt::joint_inertia(finger, ws, q)(1, 1);
  std::printf("consumer: M_22 = %.12g (closed form %.12g)\n", m22, m * l * l / 3.0);
  return std::abs(m22 - m * l * l / 3.0) < 1e-12 ? 0 : 1;
}
