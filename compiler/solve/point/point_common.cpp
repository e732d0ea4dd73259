#include "solve/point/point_common.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::point {

double TrialEpsilon(double gap, const PointOptions& o, int trial) {
  if (o.trial_ratios.empty()) return o.precision;
  return std::max(o.precision, o.trial_ratios[static_cast<size_t>(trial) % o.trial_ratios.size()] * gap);
}

bool FinishReserve::OutOfTime(const StopControl& stop, size_t vectors) {
  if (stop.ShouldStop()) return true;
  if (!seconds_ || !stop.HasDeadline()) return false;
  if (stop.Remaining() >= seconds_(static_cast<int64_t>(vectors))) return false;
  hit_ = true;
  return true;
}

SolveResult FinishRun(ValueFunction vf, const std::string& solver, int iterations, bool converged, double lower,
                      double upper, int64_t peak_vectors, const StopControl& stop, const FinishReserve& finish,
                      const std::function<void()>& report) {
  SolveResult res;
  res.value_function = std::move(vf);
  res.stats.solver = solver;
  res.stats.iterations = iterations;
  res.stats.converged = converged;
  res.stats.seconds = stop.Elapsed();
  res.stats.lower = lower;
  res.stats.upper = upper;
  res.stats.interrupted = StopControl::Interrupted();
  res.stats.timed_out = !converged && !res.stats.interrupted && (stop.TimedOut() || finish.hit());
  res.stats.peak_vectors = peak_vectors;
  report();
  if (res.stats.interrupted)  // said even without progress lines
    std::fprintf(stderr, "%s: interrupted; returning the best policy so far (lower %.9g, upper %.9g)\n",
                 solver.c_str(), lower, upper);
  return res;
}

int PointThreads(const SolverOptions& opts) {
  return ResolveThreads(opts.threads);
}

ir::KernelMode PointKernels(const SolverOptions& opts) {
  return ir::ParseKernelMode(opts.point.kernels).value_or(ir::KernelMode::kAuto);
}

std::optional<diag::Diagnostic> CheckPointModel(const ir::Model& m) {
  if (!(m.discount < 1.0))
    return diag::Error("the point-based solvers need a discount below 1 (model '" + m.name +
                       "' has " + ir::FormatDouble(m.discount) + ")");
  if (m.num_states() == 0 || m.num_actions() == 0 || m.num_observations() == 0)
    return diag::Error("model '" + m.name + "' has no states, actions or observations");
  return std::nullopt;
}

}  // namespace ipomdpc::solve::point
