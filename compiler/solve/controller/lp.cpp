#include "solve/controller/lp.hpp"

#include <ClpEventHandler.hpp>
#include <ClpSimplex.hpp>
#include <cmath>

namespace ipomdpc::solve::controller {

namespace {

// Stops the simplex at the end of an iteration once `stop` says so (status 5, not optimal).
class StopHandler : public ClpEventHandler {
 public:
  explicit StopHandler(const StopControl* stop) : stop_(stop) {}
  int event(Event e) override { return e == endOfIteration && stop_->ShouldStop() ? 0 : -1; }
  ClpEventHandler* clone() const override { return new StopHandler(*this); }

 private:
  const StopControl* stop_;
};

}  // namespace

LpSolution SolveLp(const Lp& lp, const StopControl* stop) {
  auto finite = [](std::vector<double> v) {
    for (double& x : v)
      if (std::isinf(x)) x = x > 0 ? COIN_DBL_MAX : -COIN_DBL_MAX;
    return v;
  };
  ClpSimplex clp;
  clp.setLogLevel(0);
  std::vector<double> obj = lp.obj, col_lo = finite(lp.col_lo), col_hi = finite(lp.col_hi),
                      row_lo = finite(lp.row_lo), row_hi = finite(lp.row_hi);
  std::vector<CoinBigIndex> starts(lp.start.begin(), lp.start.end());
  clp.loadProblem(lp.cols, lp.rows, starts.data(), lp.index.data(), lp.value.data(), col_lo.data(),
                  col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
  clp.setOptimizationDirection(-1);  // maximize
  if (stop) {
    StopHandler handler(stop);
    clp.passInEventHandler(&handler);  // Clp keeps a clone
  }
  clp.dual();
  LpSolution sol;
  sol.optimal = clp.isProvenOptimal();
  if (stop && stop->ShouldStop()) sol.optimal = false;  // cut, or about to be: not trusted
  if (!sol.optimal && !(stop && stop->ShouldStop())) {
    clp.primal();
    sol.optimal = clp.isProvenOptimal();
  }
  sol.objective = clp.objectiveValue();
  const double* x = clp.primalColumnSolution();
  sol.x.assign(x, x + lp.cols);
  const double* d = clp.dualRowSolution();
  sol.row_dual.assign(d, d + lp.rows);
  return sol;
}

}  // namespace ipomdpc::solve::controller
