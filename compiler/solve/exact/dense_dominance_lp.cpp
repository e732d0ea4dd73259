// DominanceLp as a small dense primal simplex, specialised to this one LP. The LP has |S| + 1
// variables and one row per competitor; CLP's per-solve set-up (rim, scaling, factorisation)
// costs far more than the few pivots such an LP needs, so for the sizes exact value iteration
// reaches (|S| <= a few dozen) a dictionary simplex is much faster.
//
// Substitutions make the all-slack basis feasible:
//   b_0 = 1 - sum_{s>=1} b_s,   t = T - u  with T = max_i max_s w_i(s) >= the optimal t, u >= 0
// giving, with x = (b_1..b_{S-1}, u) >= 0,
//   maximise  c_0 - T + sum_s (c_s - c_0) b_s + u
//   s.t.      sum_s (w_i(s) - w_i(0)) b_s + u <= T - w_i(0)   (>= 0)   for each competitor i
//             sum_s b_s <= 1
// Dantzig pricing, Bland's rule after degenerate pivots (no cycling). The solve stops early when
// a relaxation's optimum is at most the tolerance (an upper bound: c does not beat). A candidate
// that beats is solved to the optimum, so its witness is the belief where it leads most: the
// best candidate there, which the filter keeps next, then does not depend on how the LP got
// there (stopping at the first belief where c leads changed which vectors an epsilon-pruned
// 4x3.95 kept, and it no longer converged). A competitor added during
// constraint generation becomes a new dictionary row at the current optimum and a few dual
// simplex pivots restore feasibility, instead of a new solve from scratch. Region rows are not
// supported by this back end (nothing in the exact solvers uses them).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "solve/exact/dominance_lp.hpp"

namespace ipomdpc::solve::exact {
namespace {

class DenseDominanceLp final : public DominanceLp {
 public:
  void Reset(int num_states) override {
    n_ = num_states;
    m_ = 0;
    cols_.assign(n_, {});
    colmax_.assign(n_, -std::numeric_limits<double>::infinity());
    w_.clear();
    warm_.clear();
  }
  void AddCompetitor(const double* u) override {
    w_.insert(w_.end(), u, u + n_);
    for (int s = 0; s < n_; ++s) {
      cols_[s].push_back(u[s]);
      colmax_[s] = std::max(colmax_[s], u[s]);
    }
    ++m_;
  }
  void AddRegionConstraint(const double*) override {
    std::fprintf(stderr, "ipomdpc: internal error: the dense LP back end has no region rows\n");
    std::abort();
  }

  // Constraint generation: solve the LP over an active subset of the competitors, add the
  // competitor that is highest at the relaxed optimum, repeat until none is above it. Each
  // relaxed LP is tiny, so the work is O(m |S|) per round and a few rounds, instead of a primal
  // walk along the whole upper surface (one pivot per facet). The rows binding at the previous
  // solve's optimum start the next solve (consecutive candidates have nearby optima), which
  // usually leaves one or two rounds.
  LpResult Maximize(const double* c, double tolerance) override {
    ++solves_;
    LpResult r;
    r.belief = Eigen::VectorXd::Zero(n_);
    if (m_ == 0) {
      r.margin = std::numeric_limits<double>::infinity();
      r.beats = true;
      r.belief.setConstant(1.0 / n_);
      return r;
    }
    active_.clear();
    in_active_.assign(m_, 0);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n_);
    double z = 0.0;
    for (int i : warm_) {
      in_active_[i] = 1;
      active_.push_back(i);
    }
    if (active_.empty()) {
      // Start at the corner where c is furthest above the competitors' maximum.
      int best_s = 0;
      double best_gap = -std::numeric_limits<double>::infinity();
      for (int s = 0; s < n_; ++s)
        if (c[s] - colmax_[s] > best_gap) best_gap = c[s] - colmax_[s], best_s = s;
      b[best_s] = 1.0;
    } else {
      z = SolveRelaxed(c, &b);
    }
    bool solved = !active_.empty();
    values_.resize(m_);
    for (int round = 0; round <= m_; ++round) {
      // The competitor highest at b: values_ = W b, one column pass per state in b's support.
      bool first = true;
      for (int s = 0; s < n_; ++s) {
        const double bs = b[s];
        if (bs == 0.0) continue;
        const double* col = cols_[s].data();
        double* v = values_.data();
        if (first) {
          for (int i = 0; i < m_; ++i) v[i] = bs * col[i];
          first = false;
        } else {
          for (int i = 0; i < m_; ++i) v[i] += bs * col[i];
        }
      }
      if (first) std::fill(values_.begin(), values_.end(), 0.0);
      int arg = 0;
      double top = values_[0];
      for (int i = 1; i < m_; ++i)
        if (values_[i] > top) top = values_[i], arg = i;
      double cb = 0.0;
      for (int s = 0; s < n_; ++s) cb += c[s] * b[s];
      if (solved && (in_active_[arg] || cb - top >= z - 1e-13 * (1.0 + std::abs(z)))) {
        z = cb - top;  // the relaxed optimum is feasible for the full LP
        break;
      }
      if (in_active_[arg]) break;
      in_active_[arg] = 1;
      active_.push_back(arg);
      if (solved && AddRow(arg)) {
        z = z0_;
        ReadBelief(&b);
      } else {
        z = SolveRelaxed(c, &b);
      }
      solved = true;
      if (z <= tolerance) break;  // the relaxed optimum bounds the margin: decided
    }
    // Keep the rows binding at the optimum for the next solve.
    warm_.clear();
    double top = -std::numeric_limits<double>::infinity();
    for (int i : active_) top = std::max(top, Value(i, b));
    const double slack = 1e-9 * (1.0 + std::abs(top));
    for (int i : active_)
      if (Value(i, b) >= top - slack && warm_.size() < static_cast<size_t>(2 * n_ + 2)) warm_.push_back(i);
    r.belief = b;
    r.margin = z;
    r.beats = r.margin > tolerance;
    return r;
  }

  bool exact() const override { return false; }

 private:
  double Value(int i, const Eigen::VectorXd& b) const {
    const double* w = &w_[static_cast<size_t>(i) * n_];
    double v = 0.0;
    for (int s = 0; s < n_; ++s) v += w[s] * b[s];
    return v;
  }

  // max c.b - t over b in the simplex, t >= w_i.b for i in active_. Returns the optimum and b.
  double SolveRelaxed(const double* c, Eigen::VectorXd* out) {
    const int m = static_cast<int>(active_.size());
    nv_ = n_;  // structural variables: b_1..b_{n-1}, u (index n-1)
    rows_ = 0;
    width_ = nv_ + 1;  // coefficients, then rhs
    T_ = -std::numeric_limits<double>::infinity();
    for (int s = 0; s < n_; ++s) T_ = std::max(T_, colmax_[s]);
    tab_.clear();
    basic_.clear();
    // Dictionary: basic_r = rhs_r - sum_j a_rj x_j (x_j nonbasic). Row 0: sum_s b_s <= 1.
    tab_.assign(width_, 0.0);
    for (int s = 1; s < n_; ++s) tab_[s - 1] = 1.0;
    tab_[nv_] = 1.0;
    basic_.push_back(nv_);
    ++rows_;
    nonbasic_.resize(nv_);
    for (int j = 0; j < nv_; ++j) nonbasic_[j] = j;
    for (int k = 0; k < m; ++k) AppendRow(active_[k]);
    // Objective: z = z0 + sum_j d_j x_j.
    obj_.assign(width_, 0.0);
    for (int s = 1; s < n_; ++s) obj_[s - 1] = c[s] - c[0];
    obj_[nv_ - 1] = 1.0;
    z0_ = c[0] - T_;

    const double eps = 1e-12;
    bool bland = false;
    for (int iter = 0; iter < 50 * (rows_ + nv_); ++iter) {
      // Entering: largest reduced gain (Dantzig) or lowest id with positive gain (Bland).
      int enter = -1;
      double best = eps;
      for (int j = 0; j < nv_; ++j) {
        if (obj_[j] > eps) {
          if (bland) {
            if (enter < 0 || nonbasic_[j] < nonbasic_[enter]) enter = j;
          } else if (obj_[j] > best) {
            best = obj_[j];
            enter = j;
          }
        }
      }
      if (enter < 0) break;  // optimal
      // Leaving: min ratio rhs / a over a > 0 (ties: lowest id, as Bland).
      int leave = -1;
      double ratio = std::numeric_limits<double>::infinity();
      for (int i = 0; i < rows_; ++i) {
        double a = tab_[static_cast<size_t>(i) * width_ + enter];
        if (a <= eps) continue;
        double q = std::max(0.0, tab_[static_cast<size_t>(i) * width_ + nv_]) / a;
        if (leave < 0 || q < ratio - 1e-15) {
          leave = i;
          ratio = q;
        } else if (q <= ratio + 1e-15 && basic_[i] < basic_[leave]) {
          leave = i;
          ratio = std::min(ratio, q);
        }
      }
      if (leave < 0) break;  // unbounded: cannot happen (the feasible set is bounded)
      bland = ratio <= 1e-15;  // degenerate step: switch to Bland's rule
      Pivot(leave, enter);
    }
    ReadBelief(out);
    return z0_;
  }

  // Appends competitor i's row, t >= w_i.b, written over the current nonbasic variables:
  //   sum_{s>=1} (w(s) - w(0)) b_s + u + slack = T - w(0).
  void AppendRow(int i) {
    const double* w = &w_[static_cast<size_t>(i) * n_];
    coef_.assign(nv_, 0.0);
    for (int s = 1; s < n_; ++s) coef_[s - 1] = w[s] - w[0];
    coef_[nv_ - 1] = 1.0;
    const size_t off = tab_.size();
    tab_.resize(off + width_, 0.0);
    double* row = &tab_[off];
    row[nv_] = T_ - w[0];
    for (int j = 0; j < nv_; ++j)
      if (nonbasic_[j] < nv_) row[j] += coef_[nonbasic_[j]];
    for (int r = 0; r < rows_; ++r) {
      if (basic_[r] >= nv_) continue;
      const double k = coef_[basic_[r]];
      if (k == 0.0) continue;
      const double* br = &tab_[static_cast<size_t>(r) * width_];
      row[nv_] -= k * br[nv_];
      for (int j = 0; j < nv_; ++j) row[j] -= k * br[j];
    }
    basic_.push_back(nv_ + rows_);
    ++rows_;
  }

  // Adds competitor i at the current optimum and restores primal feasibility with dual simplex
  // pivots. False when that fails numerically (the caller then solves from scratch).
  bool AddRow(int i) {
    AppendRow(i);
    const double eps = 1e-12;
    for (int iter = 0; iter < 4 * (rows_ + nv_); ++iter) {
      int leave = -1;
      double worst = -1e-11;
      for (int r = 0; r < rows_; ++r) {
        const double v = tab_[static_cast<size_t>(r) * width_ + nv_];
        if (v < worst) worst = v, leave = r;
      }
      if (leave < 0) return true;
      const double* row = &tab_[static_cast<size_t>(leave) * width_];
      int enter = -1;
      double ratio = std::numeric_limits<double>::infinity();
      for (int j = 0; j < nv_; ++j) {
        if (row[j] >= -eps) continue;
        const double q = std::max(0.0, -obj_[j]) / -row[j];
        if (enter < 0 || q < ratio - 1e-15 || (q <= ratio + 1e-15 && nonbasic_[j] < nonbasic_[enter])) {
          enter = j;
          ratio = std::min(ratio, q);
        }
      }
      if (enter < 0) return false;
      Pivot(leave, enter);
    }
    return false;
  }

  void ReadBelief(Eigen::VectorXd* out) {
    // Nonbasic variables are 0.
    x_.assign(nv_, 0.0);
    for (int i = 0; i < rows_; ++i)
      if (basic_[i] < nv_) x_[basic_[i]] = tab_[static_cast<size_t>(i) * width_ + nv_];
    Eigen::VectorXd& b = *out;
    double rest = 1.0;
    for (int s = 1; s < n_; ++s) {
      b[s] = std::max(0.0, x_[s - 1]);
      rest -= b[s];
    }
    b[0] = std::max(0.0, rest);
    double sum = b.sum();
    if (sum > 0) b /= sum;
  }

  void Pivot(int leave, int enter) {
    const int width = width_;
    double* prow = &tab_[static_cast<size_t>(leave) * width];
    const double p = prow[enter];
    // New row for the entering variable: x_e = rhs/p - sum_{j!=e} (a_j/p) x_j - (1/p) x_leave.
    for (int j = 0; j < width; ++j) prow[j] /= p;
    prow[enter] = 1.0 / p;
    for (int i = 0; i < rows_; ++i) {
      if (i == leave) continue;
      double* row = &tab_[static_cast<size_t>(i) * width];
      const double f = row[enter];
      if (f == 0.0) continue;
      for (int j = 0; j < width; ++j) row[j] -= f * prow[j];
      row[enter] = -f * prow[enter];
    }
    const double f = obj_[enter];
    z0_ += f * prow[width - 1];
    for (int j = 0; j < width - 1; ++j) obj_[j] -= f * prow[j];
    obj_[enter] = -f * prow[enter];
    std::swap(basic_[leave], nonbasic_[enter]);
  }

  int n_ = 0, m_ = 0;
  std::vector<double> w_;                  ///< competitor i at w_[i * n_ ...]
  std::vector<std::vector<double>> cols_;  ///< the same values by state: cols_[s][i]
  std::vector<double> colmax_;             ///< max_i cols_[s][i]
  std::vector<double> values_;             ///< W b, scratch
  std::vector<int> warm_;                  ///< rows binding at the previous optimum
  // The relaxed LP's dictionary (rows_ x width_), its objective row and bookkeeping.
  std::vector<double> tab_, obj_, coef_, x_;
  std::vector<int> basic_, nonbasic_;
  int nv_ = 0, rows_ = 0, width_ = 0;
  double T_ = 0.0, z0_ = 0.0;
  std::vector<int> active_;
  std::vector<char> in_active_;
};

}  // namespace

std::unique_ptr<DominanceLp> MakeDenseDominanceLp() { return std::make_unique<DenseDominanceLp>(); }

}  // namespace ipomdpc::solve::exact
