#include "branch_and_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspopt {
namespace detail {

namespace {
// A candidate the refinement has solved exactly at 1/kEvaluateAt of its
// vertices is most likely the optimum (in Case II only the optimum gets that
// far, in Case I the optimum and its mirror twin): the rest of its vertices
// are not refined one by one but swept as evaluate() sweeps them, on every
// thread; the result needs that evaluation of the optimum anyway.
constexpr long kEvaluateAt = 8;
// The vertex order follows the leading candidate once it has this many values.
constexpr long kLeaderMinimum = 8;
}  // namespace

BranchAndBound::BranchAndBound(SearchContext& context)
    : ctx_(context), s_(context.scenario), eps_(context.options.epsilon), nodes_(context.candidates.size()),
      slot_offset_(vertex_offsets(context.scenario)), helper_(context.scenario, context.blocks, queue_),
      beside_(context.workers, helper_.stop) {
  for (int p = 0; p < static_cast<int>(s_.poses.size()); ++p)
    for (int j = 0; j < static_cast<int>(s_.sets.accelerations[p].size()); ++j)
      for (int xi = 0; xi < static_cast<int>(s_.sets.wrenches[p].size()); ++xi) all_.push_back(VertexRef{p, j, xi});
}

MethodResult BranchAndBound::run() {
  seeded_ = find_seed();
  if (seeded_) {
    order_from_seed();
    probe();
  }
  ctx_.progress.report();
  refine();
  MethodResult out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.rho.assign(nodes_.size(), nan);
  out.lower.assign(nodes_.size(), nan);
  out.infeasible.assign(nodes_.size(), 0);
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    out.infeasible[i] = n.infeasible;
    if (n.alive && n.solved) out.rho[i] = n.rho;
    if (!n.infeasible && n.lower > -lp::kInfinity) out.lower[i] = n.solved ? n.rho : n.lower;
  }
  out.evaluations = std::move(evaluations_);
  return out;
}

void BranchAndBound::drop(Node& n, bool infeasible) {
  n.alive = false;
  n.infeasible = infeasible;
  ctx_.progress.settle();
  ++(infeasible ? ctx_.stats.lp_infeasible : ctx_.stats.eliminated);
}

size_t BranchAndBound::slot_of(const VertexRef& v) const {
  return slot_offset_[v.pose] + static_cast<size_t>(v.acceleration * s_.sets.wrenches[v.pose].size() + v.wrench);
}

// A likely worst vertex x₀, by a coordinate search on the first candidate
// (in index order) whose LPs are solvable: every RAS × REFS vertex at the
// first pose, then the best of them at every pose.
bool BranchAndBound::find_seed() {
  for (size_t k = 0; k < nodes_.size(); ++k) {
    Node& n = nodes_[k];
    for (int p = 0; p < static_cast<int>(s_.poses.size()); ++p) ctx_.blocks.make_for(k, p, 0);
    ThreadState& t = ctx_.per_thread[0];
    t.sp1.begin(s_, ctx_.candidates[k].fingers);
    double best = -lp::kInfinity;
    bool ok = true;
    auto try_vertex = [&](const VertexRef& v) {
      const VertexResult r = solve_at(s_, t.sp1.at(v.pose), v, lp::kInfinity, VertexOutput::ValueOnly);
      ++t.solves;
      ok = r.feasible();
      if (ok && r.phi > best) best = r.phi, seed_ = v;
    };
    for (int j = 0; j < static_cast<int>(s_.sets.accelerations[0].size()) && ok; ++j)
      for (int xi = 0; xi < static_cast<int>(s_.sets.wrenches[0].size()) && ok; ++xi) try_vertex(VertexRef{0, j, xi});
    const VertexRef pair = seed_;
    for (int p = 1; p < static_cast<int>(s_.poses.size()) && ok; ++p)
      if (pair.acceleration < static_cast<int>(s_.sets.accelerations[p].size()) &&
          pair.wrench < static_cast<int>(s_.sets.wrenches[p].size()))
        try_vertex(VertexRef{p, pair.acceleration, pair.wrench});
    if (ok) return true;
    drop(n, true);
  }
  return false;
}

// The order in which a candidate's vertices are tried: x₀, x₀'s (j, ξ) at
// every pose, then the rest; a vertex that lifts a candidate's bound past
// its rival moves to the front (it is likely binding for others).
void BranchAndBound::order_from_seed() {
  order_.push_back(slot_of(seed_));
  for (size_t v = 0; v < all_.size(); ++v)
    if (all_[v].acceleration == seed_.acceleration && all_[v].wrench == seed_.wrench && v != order_[0])
      order_.push_back(v);
  std::vector<char> listed(all_.size(), 0);
  for (size_t v : order_) listed[v] = 1;
  for (size_t v = 0; v < all_.size(); ++v)
    if (!listed[v]) order_.push_back(v);
  x0_ = order_[0];
}

// Step 4 at x₀ for every candidate (in parallel): its first lower bound.
void BranchAndBound::probe() {
  ctx_.blocks.make_all(ctx_.workers, all_[x0_].pose);
  std::vector<char> infeasible(nodes_.size(), 0);
  ctx_.progress.parallel_for(ctx_.workers, static_cast<long>(nodes_.size()), [&](long i, int thread) {
    Node& n = nodes_[i];
    // A stop heard between the slices skips the rest: their bounds stay unknown.
    if (!n.alive || ctx_.progress.interrupted()) return;
    ThreadState& t = ctx_.per_thread[thread];
    t.sp1.begin(s_, ctx_.candidates[i].fingers);
    const VertexResult r = solve_at(s_, t.sp1.at(all_[x0_].pose), all_[x0_], lp::kInfinity, VertexOutput::ValueOnly);
    ++t.solves;
    if (!r.feasible()) {
      infeasible[i] = 1;
      return;
    }
    n.lower = r.phi;  // the rest of what is known is set up if it is ever refined
    n.solved_count = 1;
    n.worst_slot = x0_;
  }, 32, "probe", 0, static_cast<long>(nodes_.size()));
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (infeasible[i]) drop(nodes_[i], true);
}

bool BranchAndBound::heap_worse(size_t a, size_t b) const {  // least bound, then least index, on top
  const double la = nodes_[a].lower, lb = nodes_[b].lower;
  return la > lb || (la == lb && ctx_.candidates[a].index > ctx_.candidates[b].index);
}

void BranchAndBound::publish_head() {
  for (size_t k = 0; k < kOrderHead; ++k)
    helper_.head_poses[k].store(k < order_.size() ? all_[order_[k]].pose : -1, std::memory_order_relaxed);
}

void BranchAndBound::start_helper() {  // none on one thread
  beside_.start([this](int thread) { helper_.run(thread); });
}

// Every thread sweeps the pending candidate, the helper too: the helper
// stops for it.
void BranchAndBound::settle_pending() {
  if (pending_ < 0) return;
  const size_t c = static_cast<size_t>(pending_);
  Node& n = nodes_[c];
  pending_ = -1;
  beside_.finish();
  Evaluation e = evaluate(s_, candidate_at(s_, ctx_.candidates[c].index), ctx_.workers);
  start_helper();
  ctx_.per_thread[0].solves += e.result.lp_solves;
  if (e.result.status != Subproblem1Status::Optimal) {
    drop(n, true);
    return;
  }
  n.solved = true;
  // Never below the bound the refinement proved (its LPs and the sweep's
  // may differ in the last bit), so that waiting above changes nothing.
  n.rho = std::max(n.lower, e.result.rho);
  ctx_.progress.settle();
  ctx_.progress.improve(n.rho);
  evaluations_.emplace(ctx_.candidates[c].index, std::move(e));
}

// A candidate to evaluate in full (see kEvaluateAt) waits until a step of
// the refinement needs its value: the refinement goes on as far as its
// steps cannot depend on it (the value is at least what the refinement had
// found, `pending_lower_`, so the incumbent is needed only above that).
void BranchAndBound::evaluate_in_full(size_t c) {
  settle_pending();  // one at a time
  pending_ = static_cast<long>(c);
  pending_lower_ = nodes_[c].lower;
}

double BranchAndBound::incumbent_for(double value) {  // as a comparison with `value` needs it
  if (pending_ >= 0 && value > pending_lower_ + eps_) settle_pending();
  return ctx_.progress.incumbent();
}

// The next vertex to solve for candidate c: one the cut-off left inexact
// (it bounds c from below, so its exact value comes first); then the head
// of the shared order (where the leader peaks, and what beat rivals
// lately); then a coordinate search around c's own worst vertex (its
// (j, ξ) at every pose, then every (j, ξ) at its pose); then the rest of
// the order.
size_t BranchAndBound::next_vertex(size_t c, long& order_pos) {
  Node& n = nodes_[c];
  if (!n.bounded.empty()) return n.bounded.back();
  for (size_t k = 0; k < std::min(kOrderHead, order_.size()); ++k) {
    if (n.done[order_[k]] == kUnsolved) {
      order_pos = static_cast<long>(k);
      return order_[k];
    }
  }
  const VertexRef w = all_[n.worst_slot];
  if (scans_.swept_worst != n.worst_slot) {
    for (int p = 0; p < static_cast<int>(s_.poses.size()); ++p) {
      if (w.acceleration >= static_cast<int>(s_.sets.accelerations[p].size()) ||
          w.wrench >= static_cast<int>(s_.sets.wrenches[p].size()))
        continue;
      const size_t slot = slot_of(VertexRef{p, w.acceleration, w.wrench});
      if (n.done[slot] == kUnsolved) return slot;
    }
    scans_.swept_worst = n.worst_slot;
  }
  for (size_t& slot = scans_.pose_next[w.pose]; slot < slot_offset_[w.pose + 1]; ++slot)
    if (n.done[slot] == kUnsolved) return slot;
  size_t& cursor = scans_.cursor;
  while (n.done[order_[cursor]] != kUnsolved) ++cursor;
  order_pos = static_cast<long>(cursor);
  return order_[cursor];
}

void BranchAndBound::stay(size_t c, double stop) {
  Node& n = nodes_[c];
  if (n.done.empty()) {  // first refinement: x₀ is known from the probe
    helper_.first_refined.fetch_add(1, std::memory_order_relaxed);
    n.done.assign(all_.size(), kUnsolved);
    n.done[x0_] = kExact;
    n.solved_values.emplace_back(x0_, n.lower);
  }
  ThreadState& t = ctx_.per_thread[0];
  t.sp1.begin(s_, ctx_.candidates[c].fingers);
  bool infeasible = false;
  scans_.cursor = 0;
  scans_.swept_worst = static_cast<size_t>(-1);
  scans_.pose_next.assign(slot_offset_.begin(), slot_offset_.end() - 1);
  const long evaluate_at = std::max(1L, static_cast<long>(all_.size()) / kEvaluateAt);
  while (n.solved_count < evaluate_at && n.lower <= stop) {
    long order_pos = -1;
    const size_t v = next_vertex(c, order_pos);
    // A new vertex only needs to be known above `stop`: the LP may stop
    // there (cut-off). A vertex left inexact that way is solved exactly.
    const bool again = n.done[v] == kBounded;
    ctx_.blocks.make_for(c, all_[v].pose, 0);
    const VertexResult r =
        solve_at(s_, t.sp1.at(all_[v].pose), all_[v], again ? lp::kInfinity : stop, VertexOutput::ValueOnly);
    ++t.solves;
    if (!r.feasible()) {
      infeasible = true;
      break;
    }
    if (r.status == VertexStatus::CutOff) {
      n.done[v] = kBounded;
      n.bounded.push_back(v);
    } else {
      if (again) n.bounded.pop_back();
      n.done[v] = kExact;
      ++n.solved_count;
    }
    n.solved_values.emplace_back(v, r.phi);
    if (r.phi > n.lower) {
      n.lower = r.phi;
      n.worst_slot = v;
      if (n.lower > stop && order_pos > 0) {  // move to front: it beat a rival
        order_.erase(order_.begin() + order_pos);
        order_.insert(order_.begin(), v);
        publish_head();
      }
    }
  }
  if (!infeasible) reorder_by_leader(c);
  if (infeasible) {
    drop(n, true);
  } else if (n.solved_count >= evaluate_at && n.lower <= stop) {
    evaluate_in_full(c);
  } else if (n.lower > incumbent_for(n.lower) + eps_) {
    drop(n, false);
  } else {
    heap_.push_back(c);
    std::push_heap(heap_.begin(), heap_.end(), [this](size_t a, size_t b) { return heap_worse(a, b); });
  }
}

// The leader (the candidate solved at the most vertices) is the best guess
// of the optimum: whenever its count doubles, its largest values go first
// in the order, since a rival close to it most likely exceeds it where it
// peaks.
void BranchAndBound::reorder_by_leader(size_t c) {
  const Node& n = nodes_[c];
  if (n.solved_count < 2 * leader_count_ || n.solved_count < kLeaderMinimum) return;
  leader_count_ = n.solved_count;
  std::vector<double> value(all_.size(), -lp::kInfinity);
  for (const auto& sv : n.solved_values) value[sv.first] = sv.second;
  std::stable_sort(order_.begin(), order_.end(), [&](size_t a, size_t b) { return value[a] > value[b]; });
  publish_head();
}

// Steps 5-7, best first.
void BranchAndBound::refine() {
  auto worse = [this](size_t a, size_t b) { return heap_worse(a, b); };
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].alive) heap_.push_back(i);
  std::make_heap(heap_.begin(), heap_.end(), worse);

  // The helper beside the refinement (with two threads or more).
  queue_ = heap_;
  std::sort(queue_.begin(), queue_.end(), [&](size_t a, size_t b) { return worse(b, a); });
  publish_head();
  if (seeded_) start_helper();

  const auto refine_start = Clock::now();
  while (!heap_.empty() && ctx_.progress.poll()) {
    std::pop_heap(heap_.begin(), heap_.end(), worse);
    const size_t c = heap_.back();
    heap_.pop_back();
    Node& n = nodes_[c];
    helper_.refining.store(static_cast<long>(c), std::memory_order_relaxed);
    if (n.lower > incumbent_for(n.lower) + eps_) {  // everyone left is worse than the best
      heap_.push_back(c);
      break;
    }
    const double rival = heap_.empty() ? lp::kInfinity : nodes_[heap_.front()].lower;
    stay(c, std::min(rival, incumbent_for(rival) + eps_));
    if (ctx_.progress.settled() % 256 == 0) ctx_.progress.report();
  }
  // Stopped: the pending candidate keeps its bound (its sweep would take
  // longer than the limit allows), the rest of the heap is not ruled out.
  if (!ctx_.progress.interrupted()) settle_pending();
  beside_.finish();
  ctx_.stats.refine_seconds = since(refine_start);
  if (ctx_.progress.interrupted()) return;
  // What is left unsolved was ruled out by the bound.
  for (size_t c : heap_) {
    if (nodes_[c].alive && !nodes_[c].solved) {
      nodes_[c].alive = false;
      ++ctx_.stats.eliminated;
      ctx_.progress.settle();
    }
  }
}

}  // namespace detail
}  // namespace graspopt
