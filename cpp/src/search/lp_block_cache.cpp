#include "lp_block_cache.hpp"

#include <thread>

namespace graspopt {
namespace detail {

LpBlockCache::LpBlockCache(const Scenario& s, Step1Table& table, std::vector<FingerTrack*> tracks,
                           std::vector<size_t> candidate_tracks, int first_workspace)
    : table_(table), tracks_(std::move(tracks)), candidate_tracks_(std::move(candidate_tracks)),
      fingers_(table.fingers()), poses_(static_cast<int>(s.poses.size())), first_workspace_(first_workspace),
      state_(new std::atomic<unsigned char>[tracks_.size() * static_cast<size_t>(poses_)]),
      maker_(tracks_.size() * static_cast<size_t>(poses_), 0) {
  for (size_t i = 0; i < tracks_.size() * static_cast<size_t>(poses_); ++i) state_[i].store(kMissing);
}

void LpBlockCache::make_all(Workers& workers, int pose) {
  workers.parallel_for(static_cast<long>(tracks_.size()), [&](long i, int thread) {
    make(static_cast<size_t>(i), pose, thread);
  }, 16);
}

void LpBlockCache::make_missing(size_t track, int pose, int thread, bool wait) {
  std::atomic<unsigned char>& state = this->state(track, pose);
  for (;;) {
    unsigned char seen = state.load(std::memory_order_acquire);
    if (seen == kReady || (seen == kMaking && !wait)) return;
    if (seen == kMissing && state.compare_exchange_strong(seen, kMaking, std::memory_order_acq_rel)) {
      try {
        FingerTrack& t = *tracks_[track];
        table_.step1().add_lp_blocks_at(table_.workspace(thread + first_workspace_, t.finger), t, pose);
      } catch (...) {
        state.store(kMissing, std::memory_order_release);
        throw;
      }
      maker_[track * static_cast<size_t>(poses_) + static_cast<size_t>(pose)] = static_cast<unsigned char>(thread);
      state.store(kReady, std::memory_order_release);
      return;
    }
    std::this_thread::yield();  // another thread is making them: a few microseconds
  }
}

void LpBlockCache::release(Workers& workers) {
  free_by_maker(workers, maker_, [&](size_t i) {
    if (state_[i].load(std::memory_order_relaxed) == kReady)
      tracks_[i / static_cast<size_t>(poses_)]->poses[i % static_cast<size_t>(poses_)].lp.reset();
  });
}

}  // namespace detail
}  // namespace graspopt
