#include "exhaustive.hpp"

#include "lp_block_cache.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspopt {
namespace detail {

MethodResult solve_exhaustive(SearchContext& ctx) {
  const std::vector<FeasibleCandidate>& candidates = ctx.candidates;
  const long n = static_cast<long>(candidates.size());
  for (int p = 0; p < static_cast<int>(ctx.scenario.poses.size()); ++p) ctx.blocks.make_all(ctx.workers, p);
  std::vector<Subproblem1Result> results(candidates.size());
  std::vector<char> ran(candidates.size(), 0);
  // In blocks, so that progress is told and a stop is heard between them.
  const long block = 256;
  for (long begin = 0; begin < n && ctx.progress.report(); begin += block) {
    const long end = std::min<long>(begin + block, n);
    ctx.workers.parallel_for(end - begin, [&](long i, int thread) {
      ThreadState& t = ctx.per_thread[thread];
      results[begin + i] = solve_subproblem1(ctx.scenario, candidates[begin + i].fingers, t.sp1);
      t.solves += results[begin + i].lp_solves;
      ran[begin + i] = 1;
    }, 1);
    for (long i = begin; i < end; ++i)
      if (results[i].status == Subproblem1Status::Optimal) ctx.progress.improve(results[i].rho);
    ctx.progress.settled_up_to(end);
  }
  MethodResult out;
  out.rho.assign(candidates.size(), std::numeric_limits<double>::quiet_NaN());
  out.infeasible.assign(candidates.size(), 0);
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (ran[i] && results[i].status == Subproblem1Status::Optimal) {
      out.rho[i] = results[i].rho;
    } else if (ran[i]) {
      out.infeasible[i] = 1;
      ++ctx.stats.lp_infeasible;
    }
  }
  out.lower = out.rho;
  return out;
}

}  // namespace detail
}  // namespace graspopt
