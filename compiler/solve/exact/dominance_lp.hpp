#pragma once
// The one LP that pruning and the witness algorithm need (Lark's filter, White 1991):
//
//   maximise  c.b - t   over beliefs b (b >= 0, sum b = 1) and a free t
//   s.t.      t >= w.b  for every competitor w added so far
//             d.b >= 0  for every region constraint d added so far
//
// The optimum is the largest margin by which c beats every competitor somewhere in the region;
// b is that belief (the witness). Competitors and region rows only accumulate, so a back end can
// warm-start each solve from the previous basis (only the objective changes between solves).
//
// Back ends, each in its own translation unit: COIN-OR CLP (floating point), CGAL's exact solver
// (exact rational arithmetic on the double inputs) and a small dense simplex specialised to this
// LP (floating point; see dense_dominance_lp.cpp for why).

#include <Eigen/Core>
#include <memory>
#include <string>

namespace ipomdpc::solve::exact {

struct LpResult {
  bool feasible = true;       ///< false when the region is empty
  bool beats = false;         ///< margin > tolerance, decided in the back end's arithmetic
  /// Optimum of c.b - t (+inf when there are no competitors); when c does not beat, the dense
  /// back end may stop at an upper bound of it that is at most the tolerance.
  double margin = 0.0;
  Eigen::VectorXd belief;     ///< the optimal b (a witness when it beats)
};

class DominanceLp {
 public:
  virtual ~DominanceLp() = default;
  /// Empties the LP for beliefs over `num_states` states.
  virtual void Reset(int num_states) = 0;
  /// Adds the row t >= u.b (u has num_states entries).
  virtual void AddCompetitor(const double* u) = 0;
  /// Adds the row d.b >= 0.
  virtual void AddRegionConstraint(const double* d) = 0;
  /// Solves for objective c (num_states entries) and decides whether the optimum exceeds
  /// `tolerance`. With no competitors, margin is +inf and the belief is any feasible one.
  virtual LpResult Maximize(const double* c, double tolerance) = 0;
  /// True when decisions are exact (margins computed in exact arithmetic).
  virtual bool exact() const = 0;
  /// Number of LPs solved so far.
  long long solves() const { return solves_; }

 protected:
  long long solves_ = 0;
};

/// "clp", "exact" or "dense"; nullptr for an unknown name.
std::unique_ptr<DominanceLp> MakeDominanceLp(const std::string& backend);

std::unique_ptr<DominanceLp> MakeClpDominanceLp();    // clp_dominance_lp.cpp
std::unique_ptr<DominanceLp> MakeExactDominanceLp();  // cgal_dominance_lp.cpp
std::unique_ptr<DominanceLp> MakeDenseDominanceLp();  // dense_dominance_lp.cpp

}  // namespace ipomdpc::solve::exact
