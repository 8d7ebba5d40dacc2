// graspopt internals: the helper thread beside the branch and bound's
// sequential refinement (steps 5-7), and the Background that runs it.
#pragma once

#include "lp_block_cache.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

namespace graspopt {
namespace detail {

/// How many vertices at the head of the shared order every candidate tries first.
constexpr size_t kOrderHead = 8;

/// \brief A background task of the search, stopped (through `stop`, which
/// the task watches) and waited for when the search leaves its scope by any
/// path: it reads what the search owns, so declare it after what the task uses.
class Background {
 public:
  Background(Workers& workers, std::atomic<bool>& stop) : workers_(workers), stop_(stop) {}
  ~Background();
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  /// Start `task` on a helper thread; false (nothing runs) with one thread.
  bool start(std::function<void(int)> task);
  /// Stop the task and wait for it.
  void finish();

 private:
  Workers& workers_;
  std::atomic<bool>& stop_;
  bool running_ = false;
};

/// \brief With two threads or more, a helper works beside the refinement
/// (which is sequential) and makes LP blocks ahead of need: the rest of the
/// poses of the candidate being refined, from the last pose down (the
/// refinement goes up); then, since candidates are first refined in the
/// order of their probe values, the next few in that order at every pose
/// (the best ones are solved everywhere), and a window of the next ones at
/// the poses at the head of the vertex order (where most stays end). It
/// changes who computes what, never a value.
class RefinementHelper {
 public:
  /// `order`: the candidates in the order of their probe values.
  RefinementHelper(const Scenario& scenario, LpBlockCache& blocks, const std::vector<size_t>& order)
      : s_(scenario), blocks_(blocks), queue_(order) {}

  /// The helper's loop, on thread `thread`, until `stop` is set.
  void run(int thread);

  std::atomic<bool> stop{false};
  // Hints the refinement publishes (relaxed: they steer the helper, they are
  // not data).
  std::atomic<long> first_refined{0};  ///< how far along the order the refinement is
  std::atomic<long> refining{-1};      ///< the candidate being refined
  std::array<std::atomic<int>, kOrderHead> head_poses{};  ///< the poses of the head of the vertex order

 private:
  bool stopping() const { return stop.load(std::memory_order_relaxed); }
  bool one_pose_of_current(int thread);
  const Scenario& s_;
  LpBlockCache& blocks_;
  const std::vector<size_t>& queue_;
};

}  // namespace detail
}  // namespace graspopt
