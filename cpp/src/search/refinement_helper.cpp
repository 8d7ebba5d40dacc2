#include "refinement_helper.hpp"

#include <algorithm>
#include <thread>

namespace graspopt {
namespace detail {

// How far ahead of the refinement the helper goes: candidates at every
// pose, and candidates at the head poses.
constexpr long kPrefetchEverywhere = 16, kPrefetchWindow = 64;

Background::~Background() {
  try {
    finish();
  } catch (...) {  // an error of the search itself is on its way out already
  }
}

bool Background::start(std::function<void(int)> task) {
  stop_.store(false);
  running_ = workers_.start_background(std::move(task));
  return running_;
}

void Background::finish() {
  stop_.store(true);
  if (running_) {
    running_ = false;
    workers_.finish_background();
  }
}

// One pose of the candidate being refined: true if there was one to make.
bool RefinementHelper::one_pose_of_current(int thread) {
  const long c = refining.load(std::memory_order_relaxed);
  if (c < 0) return false;
  for (int p = static_cast<int>(s_.poses.size()) - 1; p >= 0; --p) {
    if (blocks_.ready_for(static_cast<size_t>(c), p)) continue;
    blocks_.make_for(static_cast<size_t>(c), p, thread, false);
    return true;
  }
  return false;
}

void RefinementHelper::run(int thread) {
  const int poses = static_cast<int>(s_.poses.size());
  const long size = static_cast<long>(queue_.size());
  long next = 0, deep = 0;  // the next candidate to prefetch at the head poses, at every pose
  while (!stopping()) {
    if (one_pose_of_current(thread)) continue;
    const long from = first_refined.load(std::memory_order_relaxed);
    next = std::max(next, from);
    deep = std::max(deep, from);
    if (deep < std::min(size, from + kPrefetchEverywhere)) {
      for (int p = poses - 1; p >= 0 && !stopping(); --p) {
        blocks_.make_for(queue_[deep], p, thread, false);
        while (one_pose_of_current(thread)) {  // what the refinement needs now comes first
        }
      }
      ++deep;
    } else if (next < std::min(size, from + kPrefetchWindow)) {
      for (const auto& head : head_poses) {
        const int p = head.load(std::memory_order_relaxed);
        if (p >= 0) blocks_.make_for(queue_[next], p, thread, false);
      }
      ++next;
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace detail
}  // namespace graspopt
