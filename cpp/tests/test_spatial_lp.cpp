// The planar problem embedded in 3-D, at the vertex-LP level: the paper's
// grasps (small Case I: z-axis two-link fingers, the rectangle given depth
// as a box), solved as planar LPs with the exact planar cone and as spatial
// LPs with the 4-sided inscribed pyramid, which for an in-plane normal is
// n ± μ t, n ± μ z (checked by hand here). Both must give the same status and
// φ; the 8-sided inscribed / circumscribed pair must bracket the planar φ.
// tests/test_spatial_friction.py checks the spatial LP against HiGHS.
#include "gtest_support.hpp"
#include "small_case1.hpp"

#include "graspopt/candidates.hpp"
#include "graspopt/contact.hpp"
#include "graspopt/search.hpp"
#include "graspopt/solid.hpp"
#include "graspopt/subproblem2.hpp"

#include <cmath>
#include <vector>

using namespace graspopt;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

VectorXd lifted(const VectorXd& planar) {
  VectorXd v = VectorXd::Zero(6);
  v << planar(0), planar(1), 0.0, 0.0, 0.0, planar(2);
  return v;
}

}  // namespace

TEST(SpatialLp, FourSidedPyramidIsAlignedForInPlaneNormals) {
  const double mu = 0.4;
  for (const Vector3d& normal : {Vector3d(1, 0, 0), Vector3d(0, -1, 0), Vector3d(-3, 4, 0), Vector3d(0.2, 0.7, 0)}) {
    const Vector3d n = normal.normalized(), t(-n.y(), n.x(), 0.0), z = Vector3d::UnitZ();
    const Eigen::MatrixXd E = friction_cone_generators(Space::Spatial, normal, mu, 4, ConeApproximation::Inscribed);
    Eigen::MatrixXd expected(3, 4);
    expected << n + mu * t, n + mu * z, n - mu * t, n - mu * z;
    EXPECT_LT((E - expected).cwiseAbs().maxCoeff(), 1e-15) << normal.transpose();
  }
}

TEST(SpatialLp, PlanarPaperGraspsEmbeddedIn3d) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  // The rectangle as a 3-D box of depth 0.03: same mass, its own 3-D inertia (I_zz as the lamina's).
  Object box = s.object;
  box.inertia = with_mass(mass_properties(Box{Vector3d(0.025, 0.05, 0.015)}, 1.0), s.object.mass).inertia;
  ASSERT_NEAR(box.inertia(2, 2), s.object.inertia(2, 2), 1e-15);
  ASSERT_GT(std::abs(box.inertia(0, 0) - s.object.inertia(0, 0)), 1e-6);  // not the lamina's
  const ConeModel aligned{4, ConeApproximation::Inscribed}, inner{8, ConeApproximation::Inscribed},
      outer{8, ConeApproximation::Circumscribed};
  int optimal = 0, infeasible = 0, enveloping = 0;
  const long count = count_candidates(s);
  for (long k = 0; k < count && optimal < 400; k += 97) {
    const Evaluation e = evaluate(s, candidate_at(s, k));
    if (!e.feasible) continue;
    enveloping += e.enveloping();
    for (size_t p = 0; p < s.poses.size(); p += 2) {
      std::vector<FingerState> spatial_states;
      std::vector<const FingerState*> planar;
      for (size_t i = 0; i < e.fingers.size(); ++i) {
        const FingerPose& fp = e.fingers[i].poses[p];
        planar.push_back(fp.state.get());
        FingerWorkspace ws(s.hand.fingers[i]);
        Pose base = Pose::Identity();
        base.translation() = e.fingers[i].base;
        spatial_states.push_back(finger_state(Space::Spatial, s.hand.fingers[i], ws, base, fp.q, fp.state->contacts));
      }
      std::vector<const FingerState*> spatial;
      for (const FingerState& st : spatial_states) spatial.push_back(&st);
      const GraspInstance plane = assemble_grasp(Space::Planar, planar, s.object, s.poses[p]);
      const GraspInstance space = assemble_grasp(Space::Spatial, spatial, box, s.poses[p]);
      std::vector<VectorXd> accelerations = s.sets.accelerations[p];
      accelerations.push_back(Vector3d(0.3, -0.2, 0.0));  // a translation: enveloping grasps cannot follow it
      for (const VectorXd& a : accelerations)
        for (size_t x = 0; x < s.sets.wrenches[p].size(); x += 8) {
          const WrenchVertex& v = s.sets.wrenches[p][x];
          const VertexResult ref = solve_vertex(plane, a, v.wrench, v.gravity);
          const VertexResult r = solve_vertex(space, lifted(a), lifted(v.wrench), v.gravity, aligned);
          ASSERT_EQ(r.status, ref.status) << "candidate " << k << " pose " << p;
          if (ref.status != VertexStatus::Optimal) {
            ++infeasible;
            continue;
          }
          ++optimal;
          EXPECT_NEAR(r.phi, ref.phi, 1e-9 * std::max(1.0, ref.phi));
          const VertexResult hi = solve_vertex(space, lifted(a), lifted(v.wrench), v.gravity, inner);
          const VertexResult lo = solve_vertex(space, lifted(a), lifted(v.wrench), v.gravity, outer);
          ASSERT_EQ(hi.status, VertexStatus::Optimal);
          EXPECT_LE(lo.phi, ref.phi * (1 + 1e-9) + 1e-12);
          EXPECT_GE(hi.phi, ref.phi * (1 - 1e-9) - 1e-12);
        }
    }
  }
  EXPECT_GE(optimal, 100);
  if (enveloping > 0) EXPECT_GT(infeasible, 0);  // the translation
  RecordProperty("optimal_vertices", optimal);
  RecordProperty("infeasible_vertices", infeasible);
}
