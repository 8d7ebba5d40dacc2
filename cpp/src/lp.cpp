// graspopt: a dense bounded-variable simplex for small LPs (see docs/lp.md).
//
// Every row gets a logical (slack) column: A_eq x + s = b_eq with s fixed at
// 0, A_ub x + s = b_ub with s >= 0.  The columns are [A I], so the all-slack
// basis always exists and is the cold start.  The solver keeps the full dense
// tableau T = B^-1 [A I] (rows scaled by powers of two), the values of all
// variables and the reduced costs, and updates them by Gauss-Jordan pivots.
//
//   * dual simplex (dual steepest edge, Harris ratio test) whenever the basis
//     is dual feasible: the cold start of min-cost LPs whose costs point to a
//     finite bound, and every warm start after a right-hand-side change.  Its
//     objective is a monotone lower bound: the cut-off test.
//   * primal simplex, phase 1 (composite: minimise the sum of
//     infeasibilities) and phase 2 (Dantzig pricing, Harris ratio test)
//     otherwise.
//   * Bland's rule after kDegenerateBeforeBland consecutive degenerate pivots
//     (both simplexes), until the next non-degenerate pivot.
//   * redundant equality rows need no detection: their fixed slack stays
//     basic at 0 (consistent) or can never leave (inconsistent: infeasible).
#include "graspopt/lp.hpp"

#include "graspopt/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace graspopt {
namespace lp {

namespace {

// ---- Tolerances (scaled space: every row of [A_eq; A_ub] has max |a_ij| in [1, 2)).
/// A basic variable may violate its bounds by this much and count as feasible.
constexpr double kPrimalTolerance = 1e-9;
/// A reduced cost may have the wrong sign by this much and count as optimal.
constexpr double kDualTolerance = 1e-9;
/// Smallest |tableau entry| accepted as a pivot (and as a non-zero in ratio tests).
constexpr double kPivotTolerance = 1e-9;
/// Row residual |b - A x - s| accepted at the end, relative to 1 + |b_i| + max|x|.
constexpr double kResidualTolerance = 1e-9;
/// The dual bound must exceed the cut-off by this much (relative to max(1,|cutoff|)).
constexpr double kCutoffMargin = 1e-9;
/// A primal step (or dual step) at most this long is degenerate.
constexpr double kDegenerateStep = 1e-12;
/// Consecutive degenerate pivots before switching to Bland's rule.
constexpr int kDegenerateBeforeBland = 20;
/// Refactor (rebuild the tableau from the basis) after this many pivots.
constexpr int kRefactorInterval = 100;

constexpr signed char kBasic = 0;
constexpr signed char kLower = -1;
constexpr signed char kUpper = 1;
constexpr signed char kFree = 2;

enum class Phase { Feasible, Done, Infeasible, Unbounded, CutOff, IterationLimit };

void fail(const std::string& message) { throw std::invalid_argument(message); }

/// 2^−ilogb(mx): the power of two that brings a row's largest |a_ij| = mx into
/// [1, 2). Built from mx's exponent bits (ldexp and ilogb are library calls,
/// and every new matrix scales each of its rows); the same value.
double row_scale_for(double mx) {
  if (!(mx > 0.0) || !std::isfinite(mx)) return 1.0;
  std::uint64_t bits;
  std::memcpy(&bits, &mx, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);  // mx = 1.f × 2^(biased − 1023) when normal
  if (biased == 0 || biased >= 2046) return std::ldexp(1.0, -std::ilogb(mx));  // the scale or mx subnormal
  const std::uint64_t scale = static_cast<std::uint64_t>(2046 - biased) << 52;     // 2^(1023 − biased)
  double out;
  std::memcpy(&out, &scale, sizeof out);
  return out;
}

void validate(const Problem& p) {
  const Eigen::Index n = p.c.size();
  auto rows_ok = [n](const Eigen::MatrixXd& a) { return a.cols() == n || (a.rows() == 0 && a.cols() == 0); };
  if (!rows_ok(p.A_eq)) check::size(p.A_eq, p.A_eq.rows(), n, "lp::Problem.A_eq");
  if (!rows_ok(p.A_ub)) check::size(p.A_ub, p.A_ub.rows(), n, "lp::Problem.A_ub");
  if (p.b_eq.size() != p.A_eq.rows()) check::size(p.b_eq, p.A_eq.rows(), "lp::Problem.b_eq");
  if (p.b_ub.size() != p.A_ub.rows()) check::size(p.b_ub, p.A_ub.rows(), "lp::Problem.b_ub");
  if (p.lower.size() != n) check::size(p.lower, n, "lp::Problem.lower");
  if (p.upper.size() != n) check::size(p.upper, n, "lp::Problem.upper");
  if (!p.c.allFinite()) fail("lp::Problem.c: must contain only finite numbers");
  if (!p.A_eq.allFinite()) fail("lp::Problem.A_eq: must contain only finite numbers");
  if (!p.b_eq.allFinite()) fail("lp::Problem.b_eq: must contain only finite numbers");
  if (!p.A_ub.allFinite()) fail("lp::Problem.A_ub: must contain only finite numbers");
  if (!p.b_ub.allFinite()) fail("lp::Problem.b_ub: must contain only finite numbers");
  for (Eigen::Index j = 0; j < n; ++j) {
    const double l = p.lower[j], u = p.upper[j];
    if (std::isnan(l) || l == kInfinity)
      fail("lp::Problem.lower: component " + std::to_string(j) + " must be a number below +inf");
    if (std::isnan(u) || u == -kInfinity)
      fail("lp::Problem.upper: component " + std::to_string(j) + " must be a number above -inf");
  }
}

// Only the right-hand side of a problem whose matrix the workspace already holds.
void validate_rhs(const Problem& p) {
  if (p.b_eq.size() != p.A_eq.rows()) check::size(p.b_eq, p.A_eq.rows(), "lp::Problem.b_eq");
  if (p.b_ub.size() != p.A_ub.rows()) check::size(p.b_ub, p.A_ub.rows(), "lp::Problem.b_ub");
  if (!p.b_eq.allFinite()) fail("lp::Problem.b_eq: must contain only finite numbers");
  if (!p.b_ub.allFinite()) fail("lp::Problem.b_ub: must contain only finite numbers");
}

}  // namespace

const char* to_string(Status status) {
  switch (status) {
    case Status::Optimal: return "optimal";
    case Status::Infeasible: return "infeasible";
    case Status::Unbounded: return "unbounded";
    case Status::CutOff: return "cutoff";
    case Status::IterationLimit: return "iteration_limit";
    case Status::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

struct Workspace::Impl {
  // Shape and the matrix the tableau was built from (for change detection).
  int n = 0, me = 0, mu = 0, m = 0, N = 0;
  bool has_tableau = false;  // T, basis, state describe a basis of (A_eq, A_ub)
  int since_refactor = 0;
  Eigen::MatrixXd A_eq, A_ub;
  Eigen::VectorXd row_scale;
  Eigen::MatrixXd Ahat;  // m x n, scaled rows
  // m x N tableau B^-1 [Ahat I], row-major: the dual simplex reads rows.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> T;

  // Per-solve data (scaled space), all length N unless noted.
  Eigen::VectorXd bhat;  // m
  Eigen::VectorXd lo, up, cost, x, d;
  // Scratch.
  Eigen::VectorXd colv, work, cb, y;  // m
  Eigen::VectorXd rowv, dd;           // N
  std::vector<int> basis;             // row -> variable
  std::vector<int> where;             // variable -> row or -1
  std::vector<signed char> state, desire;
  std::vector<char> locked, rejected;
  std::vector<int> target;
  Basis optimal;

  // ------------------------------------------------------------------ setup
  void setup_matrix(const Problem& p) {
    n = p.variables();
    me = static_cast<int>(p.A_eq.rows());
    mu = static_cast<int>(p.A_ub.rows());
    m = me + mu;
    N = n + m;
    A_eq = p.A_eq;
    A_ub = p.A_ub;
    row_scale.resize(m);
    Ahat.resize(m, n);
    for (int i = 0; i < m; ++i) {
      if (i < me)
        Ahat.row(i) = p.A_eq.row(i);
      else
        Ahat.row(i) = p.A_ub.row(i - me);
      const double mx = n > 0 ? Ahat.row(i).cwiseAbs().maxCoeff() : 0.0;
      const double s = row_scale_for(mx);
      row_scale[i] = s;
      Ahat.row(i) *= s;
    }
    T.resize(m, N);
    bhat.resize(m);
    colv.resize(m);
    work.resize(m);
    cb.resize(m);
    y.resize(m);
    lo.resize(N);
    up.resize(N);
    cost.resize(N);
    x.resize(N);
    d.resize(N);
    rowv.resize(N);
    dd.resize(N);
    basis.assign(m, 0);
    where.assign(N, -1);
    state.assign(N, kLower);
    desire.assign(N, kLower);
    locked.assign(m, 0);
    rejected.assign(N, 0);
    target.reserve(m);
    has_tableau = false;
  }

  bool same_matrix(const Problem& p) const {
    return has_tableau && p.variables() == n && p.A_eq.rows() == me && p.A_ub.rows() == mu &&
           p.A_eq.cols() == A_eq.cols() && p.A_ub.cols() == A_ub.cols() && p.A_eq == A_eq && p.A_ub == A_ub;
  }

  bool same_shape(const Problem& p) const {
    return has_tableau && p.variables() == n && p.A_eq.rows() == me && p.A_ub.rows() == mu;
  }

  void setup_data(const Problem& p) {
    cost.head(n) = p.c;
    cost.tail(m).setZero();
    lo.head(n) = p.lower;
    up.head(n) = p.upper;
    for (int i = 0; i < m; ++i) {
      lo[n + i] = 0.0;
      up[n + i] = i < me ? 0.0 : kInfinity;
      bhat[i] = row_scale[i] * (i < me ? p.b_eq[i] : p.b_ub[i - me]);
    }
  }

  // --------------------------------------------------------------- tableau
  void reset_slack_tableau() {
    T.leftCols(n) = Ahat;
    T.rightCols(m).setIdentity();
    for (int j = 0; j < n; ++j) where[j] = -1;
    for (int i = 0; i < m; ++i) {
      basis[i] = n + i;
      where[n + i] = i;
      state[n + i] = kBasic;
    }
    since_refactor = 0;
  }

  /// Put nonbasic j at a bound: `want` (kLower/kUpper/kFree) if that bound exists.
  void place(int j, signed char want) {
    const bool lf = std::isfinite(lo[j]), uf = std::isfinite(up[j]);
    signed char s;
    if (!lf && !uf)
      s = kFree;
    else if (lf && uf) {
      if (want == kFree || want == kBasic) want = cost[j] < 0.0 ? kUpper : kLower;
      s = (want == kUpper && lo[j] != up[j]) ? kUpper : kLower;
    } else
      s = lf ? kLower : kUpper;
    state[j] = s;
    x[j] = s == kLower ? lo[j] : (s == kUpper ? up[j] : 0.0);
  }

  /// Gauss-Jordan pivot: variable q enters in row r. Updates T, d, basis.
  void pivot(int r, int q) {
    // Plain loops over the row-major tableau: at these sizes (tens of
    // columns) Eigen's dynamic outer product costs more in set-up than in
    // arithmetic. Rows whose entry in column q is 0 are left as they are
    // (subtracting 0 · x changes nothing).
    const double piv = T(r, q);
    double* const pivot_row = T.row(r).data();
    for (int j = 0; j < N; ++j) rowv[j] = pivot_row[j] / piv;
    for (int i = 0; i < m; ++i) {
      const double c = T(i, q);
      if (i == r || c == 0.0) continue;
      double* const row = T.row(i).data();
      for (int j = 0; j < N; ++j) row[j] -= c * rowv[j];
    }
    for (int j = 0; j < N; ++j) pivot_row[j] = rowv[j];
    T.col(q).setZero();
    T(r, q) = 1.0;
    const double dq = d[q];
    if (dq != 0.0)
      for (int j = 0; j < N; ++j) d[j] -= dq * rowv[j];
    d[q] = 0.0;
    const int p = basis[r];
    where[p] = -1;
    basis[r] = q;
    where[q] = r;
    state[q] = kBasic;
    ++since_refactor;
  }

  /// Rebuild the tableau from [Ahat I] for the basic set `target`; columns
  /// that turn out (numerically) dependent are replaced by slacks.
  /// Nonbasic variables keep their `desire`d bound where it exists.
  void refactor_to(const std::vector<int>& tgt) {
    for (int j = 0; j < N; ++j) desire[j] = state[j];
    reset_slack_tableau();
    std::fill(locked.begin(), locked.end(), 0);
    for (int v : tgt)
      if (v >= n) locked[v - n] = 1;
    for (int v : tgt) {
      if (v >= n) continue;
      int best = -1;
      double big = kPivotTolerance;
      for (int i = 0; i < m; ++i) {
        if (locked[i]) continue;
        const double a = std::abs(T(i, v));
        if (a > big) {
          big = a;
          best = i;
        }
      }
      if (best < 0) continue;  // dependent column: stays nonbasic
      pivot(best, v);
      locked[best] = 1;
    }
    since_refactor = 0;
    for (int j = 0; j < N; ++j)
      if (where[j] < 0) place(j, desire[j]);
  }

  void refactor_current() {
    target.assign(basis.begin(), basis.end());
    refactor_to(target);
    compute_primal();
    compute_dual();
  }

  /// x_B = B^-1 (bhat - N x_N), from the original (scaled) matrix.
  void compute_primal() {
    work = bhat;
    for (int j = 0; j < n; ++j)
      if (where[j] < 0 && x[j] != 0.0) work.noalias() -= Ahat.col(j) * x[j];
    for (int i = 0; i < m; ++i)
      if (where[n + i] < 0) work[i] -= x[n + i];
    colv.noalias() = T.rightCols(m) * work;
    for (int i = 0; i < m; ++i) x[basis[i]] = colv[i];
  }

  /// d = cost - T^T c_B.
  void compute_dual() {
    for (int i = 0; i < m; ++i) cb[i] = cost[basis[i]];
    d = cost;
    d.noalias() -= T.transpose() * cb;
    for (int i = 0; i < m; ++i) d[basis[i]] = 0.0;
  }

  double objective() const { return cost.head(n).dot(x.head(n)); }

  double infeasibility(int j) const {
    if (x[j] < lo[j] - kPrimalTolerance) return lo[j] - x[j];
    if (x[j] > up[j] + kPrimalTolerance) return x[j] - up[j];
    return 0.0;
  }

  bool primal_infeasible() const {
    for (int i = 0; i < m; ++i)
      if (infeasibility(basis[i]) > 0.0) return true;
    return false;
  }

  /// 0: dual feasible; 1: only boxed variables on the wrong bound; 2: not fixable by flips.
  int dual_infeasibility() const {
    int worst = 0;
    for (int j = 0; j < N; ++j) {
      const signed char s = state[j];
      if (s == kBasic || lo[j] == up[j]) continue;
      bool bad = (s == kLower && d[j] < -kDualTolerance) || (s == kUpper && d[j] > kDualTolerance) ||
                 (s == kFree && std::abs(d[j]) > kDualTolerance);
      if (!bad) continue;
      if (s != kFree && std::isfinite(lo[j]) && std::isfinite(up[j]))
        worst = std::max(worst, 1);
      else
        return 2;
    }
    return worst;
  }

  void flip_boxed() {
    for (int j = 0; j < N; ++j) {
      const signed char s = state[j];
      if (s == kLower && d[j] < -kDualTolerance && std::isfinite(up[j]) && lo[j] != up[j]) {
        state[j] = kUpper;
        x[j] = up[j];
      } else if (s == kUpper && d[j] > kDualTolerance && std::isfinite(lo[j])) {
        state[j] = kLower;
        x[j] = lo[j];
      }
    }
    compute_primal();
  }

  /// Move nonbasic q by t: x_q += t, x_B -= t T(:, q).
  void move(int q, double t) {
    x[q] += t;
    for (int i = 0; i < m; ++i) x[basis[i]] -= t * T(i, q);
  }

  // ---------------------------------------------------------- dual simplex
  /// Can nonbasic column j enter when row r's basic variable leaves toward
  /// its violated bound (`below`: its lower one)? If so, |T(r, j)| and the
  /// reduced cost signed for the ratio test.
  bool entering_candidate(int r, int j, bool below, double& aa, double& dj) const {
    const signed char s = state[j];
    if (s == kBasic || lo[j] == up[j]) return false;
    const double a = T(r, j);
    aa = std::abs(a);
    if (aa <= kPivotTolerance) return false;
    if (s == kFree) {
      dj = 0.0;
      return true;
    }
    const bool ok = below ? ((s == kLower && a < 0.0) || (s == kUpper && a > 0.0))
                          : ((s == kLower && a > 0.0) || (s == kUpper && a < 0.0));
    dj = s == kLower ? d[j] : -d[j];
    return ok;
  }

  Phase dual_simplex(const Options& o, int& iterations, double& bound) {
    int degenerate = 0;
    bool bland = false;
    const bool use_cutoff = o.cutoff < kInfinity;
    const double cutoff_level = o.cutoff + kCutoffMargin * std::max(1.0, std::abs(o.cutoff));
    for (;;) {
      if (use_cutoff) {
        const double obj = objective();
        if (obj > cutoff_level) {
          bound = obj;
          return Phase::CutOff;
        }
      }
      if (iterations >= o.max_iterations) return Phase::IterationLimit;
      if (since_refactor >= kRefactorInterval) refactor_current();
      // Leaving row: dual steepest edge (exact weights ||row of B^-1||^2), or Bland.
      int r = -1;
      double best = 0.0;
      for (int i = 0; i < m; ++i) {
        const int p = basis[i];
        const double inf = infeasibility(p);
        if (inf <= 0.0) continue;
        if (bland) {
          if (r < 0 || p < basis[r]) r = i;
          continue;
        }
        const double w = std::max(T.row(i).tail(m).squaredNorm(), 1e-12);
        const double score = inf * inf / w;
        if (score > best) {
          best = score;
          r = i;
        }
      }
      if (r < 0) return Phase::Feasible;
      const int p = basis[r];
      const bool below = x[p] < lo[p];
      // Ratio test over the nonbasic columns (Harris two-pass, or Bland).
      int q = -1;
      double theta_max = kInfinity;
      double aa, dj;
      for (int j = 0; j < N; ++j) {
        if (!entering_candidate(r, j, below, aa, dj)) continue;
        if (bland) {
          const double ratio = std::max(dj, 0.0) / aa;
          if (q < 0 || ratio < theta_max - kDegenerateStep) {
            theta_max = ratio;
            q = j;
          }
        } else {
          const double ratio = (std::max(dj, 0.0) + kDualTolerance) / aa;
          if (ratio < theta_max) theta_max = ratio;
          q = 0;  // some candidate exists
        }
      }
      if (q < 0) return Phase::Infeasible;
      if (!bland) {
        q = -1;
        double big = 0.0;
        for (int j = 0; j < N; ++j) {
          if (!entering_candidate(r, j, below, aa, dj)) continue;
          if (std::max(dj, 0.0) / aa <= theta_max && aa > big) {
            big = aa;
            q = j;
          }
        }
      }
      const double dual_step = std::abs(d[q] / T(r, q));
      const double target_value = below ? lo[p] : up[p];
      const double t = (x[p] - target_value) / T(r, q);
      move(q, t);
      x[p] = target_value;
      pivot(r, q);
      state[p] = below ? kLower : kUpper;
      if (lo[p] == up[p]) state[p] = kLower;
      ++iterations;
      if (dual_step <= kDegenerateStep) {
        if (++degenerate > kDegenerateBeforeBland) bland = true;
      } else {
        degenerate = 0;
        bland = false;
      }
    }
  }

  // -------------------------------------------------------- primal simplex
  Phase primal_simplex(bool phase1, const Options& o, int& iterations) {
    int degenerate = 0;
    bool bland = false;
    std::fill(rejected.begin(), rejected.end(), 0);
    for (;;) {
      if (iterations >= o.max_iterations) return Phase::IterationLimit;
      if (since_refactor >= kRefactorInterval) refactor_current();
      const Eigen::VectorXd* price = &d;
      if (phase1) {
        // Phase-1 costs of basics: -1 below lower, +1 above upper.
        bool any = false;
        for (int i = 0; i < m; ++i) {
          const int p = basis[i];
          cb[i] = x[p] < lo[p] - kPrimalTolerance ? -1.0 : (x[p] > up[p] + kPrimalTolerance ? 1.0 : 0.0);
          any = any || cb[i] != 0.0;
        }
        if (!any) return Phase::Feasible;
        dd.setZero();
        dd.noalias() -= T.transpose() * cb;
        price = &dd;
      }
      const Eigen::VectorXd& pr = *price;
      // Pricing: Dantzig, or Bland (smallest index).
      int q = -1;
      double best = 0.0;
      int dir = 0;
      for (int j = 0; j < N; ++j) {
        const signed char s = state[j];
        if (s == kBasic || lo[j] == up[j] || rejected[j]) continue;
        const double dj = pr[j];
        int sj = 0;
        if ((s == kLower || s == kFree) && dj < -kDualTolerance)
          sj = 1;
        else if ((s == kUpper || s == kFree) && dj > kDualTolerance)
          sj = -1;
        if (sj == 0) continue;
        if (bland) {
          q = j;
          dir = sj;
          break;
        }
        if (std::abs(dj) > best) {
          best = std::abs(dj);
          q = j;
          dir = sj;
        }
      }
      if (q < 0) return phase1 ? Phase::Infeasible : Phase::Done;
      // Ratio test: basic i moves by -theta * alpha_i. An entry below
      // kPivotTolerance relative to the column's largest is cancelled rounding,
      // not a breakpoint: on a near-singular basis a column can hold entries of
      // 1e5 beside rounding of 1e-9, and pivoting on that rounding "blocks" a
      // true ray at |x| ~ 1e12 (bench/lp_crosscheck.py --replay unbounded 0 6226).
      double column_max = 1.0;
      for (int i = 0; i < m; ++i) column_max = std::max(column_max, std::abs(T(i, q)));
      const double pivot_tolerance = kPivotTolerance * column_max;
      double theta_max = kInfinity;
      auto limits = [&](int i, double alpha, double& exact, double& relaxed, signed char& bound) -> bool {
        const int p = basis[i];
        const double v = x[p];
        if (phase1 && v < lo[p] - kPrimalTolerance) {
          if (alpha >= 0.0) return false;
          exact = (lo[p] - v) / -alpha;
          relaxed = exact;
          bound = kLower;
          return true;
        }
        if (phase1 && v > up[p] + kPrimalTolerance) {
          if (alpha <= 0.0) return false;
          exact = (v - up[p]) / alpha;
          relaxed = exact;
          bound = kUpper;
          return true;
        }
        if (alpha > 0.0) {
          if (!std::isfinite(lo[p])) return false;
          exact = (v - lo[p]) / alpha;
          relaxed = (v - lo[p] + kPrimalTolerance) / alpha;
          bound = kLower;
          return true;
        }
        if (!std::isfinite(up[p])) return false;
        exact = (up[p] - v) / -alpha;
        relaxed = (up[p] - v + kPrimalTolerance) / -alpha;
        bound = kUpper;
        return true;
      };
      int r = -1;
      signed char r_bound = kLower;
      double exact = 0.0, relaxed = 0.0;
      signed char bnd = kLower;
      if (bland) {
        double best_ratio = kInfinity;
        for (int i = 0; i < m; ++i) {
          const double alpha = dir * T(i, q);
          if (std::abs(alpha) <= pivot_tolerance) continue;
          if (!limits(i, alpha, exact, relaxed, bnd)) continue;
          exact = std::max(exact, 0.0);
          if (r < 0 || exact < best_ratio - kDegenerateStep ||
              (exact <= best_ratio + kDegenerateStep && basis[i] < basis[r])) {
            if (r < 0 || exact < best_ratio - kDegenerateStep) best_ratio = exact;
            r = i;
            r_bound = bnd;
          }
        }
        theta_max = best_ratio;
      } else {
        for (int i = 0; i < m; ++i) {
          const double alpha = dir * T(i, q);
          if (std::abs(alpha) <= pivot_tolerance) continue;
          if (limits(i, alpha, exact, relaxed, bnd) && relaxed < theta_max) theta_max = relaxed;
        }
        double big = 0.0;
        for (int i = 0; i < m; ++i) {
          const double alpha = dir * T(i, q);
          const double aa = std::abs(alpha);
          if (aa <= pivot_tolerance) continue;
          if (!limits(i, alpha, exact, relaxed, bnd)) continue;
          if (exact <= theta_max && aa > big) {
            big = aa;
            r = i;
            r_bound = bnd;
          }
        }
      }
      double theta = 0.0;
      if (r >= 0) {
        limits(r, dir * T(r, q), exact, relaxed, bnd);
        theta = std::max(exact, 0.0);
      }
      const double range = up[q] - lo[q];  // inf unless boxed
      const bool boxed = std::isfinite(range);
      if (r < 0 && !boxed) {
        if (!phase1) return Phase::Unbounded;
        rejected[q] = 1;  // numerically no breakpoint: try another column
        continue;
      }
      if (boxed && (r < 0 || range <= theta)) {
        move(q, dir * range);
        state[q] = state[q] == kLower ? kUpper : kLower;
        x[q] = state[q] == kLower ? lo[q] : up[q];
        ++iterations;
        degenerate = 0;
        bland = false;
        std::fill(rejected.begin(), rejected.end(), 0);
        continue;
      }
      const int p = basis[r];
      move(q, dir * theta);
      x[p] = r_bound == kLower ? lo[p] : up[p];
      pivot(r, q);
      state[p] = (r_bound == kUpper && lo[p] != up[p]) ? kUpper : kLower;
      ++iterations;
      std::fill(rejected.begin(), rejected.end(), 0);
      if (theta <= kDegenerateStep) {
        if (++degenerate > kDegenerateBeforeBland) bland = true;
      } else {
        degenerate = 0;
        bland = false;
      }
    }
  }

  // ------------------------------------------------------------ final check
  /// The basic solution satisfies the original rows and the reduced costs
  /// recomputed from y = B^-T c_B are dual feasible.
  bool verified() {
    double xmax = 0.0;
    for (int j = 0; j < N; ++j) xmax = std::max(xmax, std::abs(x[j]));
    work = bhat;
    work.noalias() -= Ahat * x.head(n);
    work -= x.tail(m);
    for (int i = 0; i < m; ++i)
      if (std::abs(work[i]) > kResidualTolerance * (1.0 + std::abs(bhat[i]) + xmax)) return false;
    for (int i = 0; i < m; ++i) cb[i] = cost[basis[i]];
    y.noalias() = T.rightCols(m).transpose() * cb;
    const double tol = 10.0 * kDualTolerance;
    for (int j = 0; j < N; ++j) {
      const signed char s = state[j];
      if (s == kBasic || lo[j] == up[j]) continue;
      const double dj = j < n ? cost[j] - Ahat.col(j).dot(y) : -y[j - n];
      if ((s == kLower && dj < -tol) || (s == kUpper && dj > tol) || (s == kFree && std::abs(dj) > tol))
        return false;
    }
    return true;
  }

  void store_basis() {
    optimal.rows = m;
    optimal.columns = N;
    optimal.basic.assign(basis.begin(), basis.end());
    optimal.at.assign(state.begin(), state.end());
  }
};

Workspace::Workspace() : impl_(new Impl) {}
Workspace::~Workspace() { delete impl_; }
Workspace::Workspace(Workspace&& other) noexcept : impl_(other.impl_) { other.impl_ = new Impl; }
Workspace& Workspace::operator=(Workspace&& other) noexcept {
  std::swap(impl_, other.impl_);
  return *this;
}
const Basis& Workspace::basis() const { return impl_->optimal; }
void Workspace::clear() {
  impl_->has_tableau = false;
  impl_->optimal = Basis{};
}

Solution solve(const Problem& problem, Workspace& workspace, const Options& options) {
  Workspace::Impl& S = *workspace.impl_;
  // With the caller's promise that only b changed, the matrix is neither
  // checked nor compared again (the search solves many vertices per matrix).
  const bool rhs_only = options.rhs_only && S.same_shape(problem);
  if (rhs_only) {
    validate_rhs(problem);
  } else {
    validate(problem);
  }
  Solution sol;
  for (Eigen::Index j = 0; j < problem.c.size(); ++j)
    if (problem.lower[j] > problem.upper[j]) {
      sol.status = Status::Infeasible;
      return sol;
    }
  const bool same_matrix = rhs_only || S.same_matrix(problem);
  const bool warm = options.warm_start && S.same_shape(problem);
  if (warm && !same_matrix) S.target.assign(S.basis.begin(), S.basis.end());
  if (!same_matrix) {
    // Keep the old basis' bounds through setup_matrix (it resets state).
    std::vector<signed char> old_state;
    if (warm) old_state = S.state;
    S.setup_matrix(problem);
    S.setup_data(problem);
    if (warm) {
      S.state = old_state;
      S.refactor_to(S.target);  // singular columns become slacks
    } else {
      S.reset_slack_tableau();
      for (int j = 0; j < S.n; ++j) S.place(j, S.cost[j] < 0.0 ? kUpper : kLower);
    }
  } else {
    S.setup_data(problem);
    if (warm) {
      for (int j = 0; j < S.N; ++j)
        if (S.where[j] < 0) S.place(j, S.state[j]);
    } else {
      S.reset_slack_tableau();
      for (int j = 0; j < S.n; ++j) S.place(j, S.cost[j] < 0.0 ? kUpper : kLower);
    }
  }
  for (int i = 0; i < S.m; ++i)
    if (S.where[S.n + i] < 0) S.place(S.n + i, S.state[S.n + i]);
  S.has_tableau = true;
  S.compute_primal();
  S.compute_dual();
  sol.warm_started = warm;

  int iterations = 0;
  bool confirmed = false;  // a fresh refactor preceded the current conclusion
  auto conclude = [&](Status status) {
    sol.status = status;
    sol.iterations = iterations;
    return std::move(sol);
  };
  for (int round = 0;; ++round) {
    if (iterations >= options.max_iterations || round > 4 * options.max_iterations + 16)
      return conclude(Status::IterationLimit);
    const bool pinf = S.primal_infeasible();
    const int dinf = S.dual_infeasibility();
    Phase phase;
    double bound = -kInfinity;
    if (!pinf && dinf == 0) {
      if (!S.verified()) {
        if (S.since_refactor > 0) {
          S.refactor_current();
          continue;
        }
        // A freshly refactored basis whose solution misses the rows or whose
        // reduced costs are not dual feasible: the basis is too ill-conditioned
        // to certify anything, so no "optimal" (docs/lp.md, "Final check").
        return conclude(Status::NumericalFailure);
      }
      S.store_basis();
      const double obj = problem.c.dot(S.x.head(S.n));
      if (obj > options.cutoff + kCutoffMargin * std::max(1.0, std::abs(options.cutoff))) {
        sol.objective = obj;
        return conclude(Status::CutOff);
      }
      sol.x = S.x.head(S.n).cwiseMax(problem.lower).cwiseMin(problem.upper);
      sol.objective = problem.c.dot(sol.x);
      // y = B^-T c_B of the scaled rows; row i was multiplied by
      // row_scale[i], so its dual in the caller's units is y_i·s_i.
      if (options.duals) {
        for (int i = 0; i < S.m; ++i) S.cb[i] = S.cost[S.basis[i]];
        sol.duals = (S.T.rightCols(S.m).transpose() * S.cb).cwiseProduct(S.row_scale);
      }
      return conclude(Status::Optimal);
    }
    if (!pinf) {
      phase = S.primal_simplex(false, options, iterations);
    } else if (dinf <= 1) {
      if (dinf == 1) S.flip_boxed();
      phase = S.dual_simplex(options, iterations, bound);
    } else {
      phase = S.primal_simplex(true, options, iterations);
    }
    switch (phase) {
      case Phase::Feasible:
      case Phase::Done:
        break;
      case Phase::CutOff:
        sol.objective = bound;
        return conclude(Status::CutOff);
      case Phase::IterationLimit:
        return conclude(Status::IterationLimit);
      case Phase::Infeasible:
      case Phase::Unbounded:
        if (S.since_refactor > 0 && !confirmed) {
          S.refactor_current();
          confirmed = true;
          break;
        }
        if (phase == Phase::Unbounded) sol.objective = -kInfinity;
        return conclude(phase == Phase::Infeasible ? Status::Infeasible : Status::Unbounded);
    }
  }
}

Solution solve(const Problem& problem, const Options& options) {
  Workspace workspace;
  Options cold = options;
  cold.warm_start = false;
  return solve(problem, workspace, cold);
}

}  // namespace lp
}  // namespace graspopt
