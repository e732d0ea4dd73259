#include "solve/point/point_common.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <utility>

#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::point {

double TrialEpsilon(double gap, const PointOptions& o, int trial) {
  if (o.trial_ratios.empty()) return o.precision;
  return std::max(o.precision, o.trial_ratios[static_cast<size_t>(trial) % o.trial_ratios.size()] * gap);
}

namespace {
double ThreadCpuSeconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

double FinishReserve::Slowdown() {
  const double wall = WallSeconds();
  if (wall0_ < 0) {
    wall0_ = wall;
    cpu0_ = ThreadCpuSeconds();
    measured_at_ = wall;
    return slowdown_;
  }
  if (wall - measured_at_ < 0.05) return slowdown_;  // a system call at most every 50 ms
  measured_at_ = wall;
  const double cpu = ThreadCpuSeconds() - cpu0_;
  if (wall - wall0_ >= 0.5 && cpu > 0) slowdown_ = std::clamp((wall - wall0_) / cpu, 1.0, 8.0);
  return slowdown_;
}

bool FinishReserve::OutOfTime(const StopControl& stop, size_t vectors, double extra_seconds) {
  if (stop.ShouldStop()) return true;
  if (!seconds_ || !stop.HasDeadline()) return false;
  // A quarter more: the stages after the solver share the cores with its own workers' teardown
  // and run partly on one thread (search_and_safety, solve --time-limit 60 at load 10: 29 s after
  // a 41-s solve).
  const double need = 1.25 * (seconds_(static_cast<int64_t>(vectors)) + extra_seconds) * Slowdown();
  if (stop.Remaining() >= need) return false;
  hit_ = true;
  return true;
}

double TreeTeardownSeconds(size_t nodes) { return 1.2e-6 * static_cast<double>(nodes); }

SolveResult FinishRun(const std::function<ValueFunction()>& take_vectors, const std::string& solver, int iterations,
                      bool converged, double lower, double upper, int64_t peak_vectors, const StopControl& stop,
                      const FinishReserve& finish, const std::function<void()>& report) {
  SolveResult res;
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
  res.value_function = take_vectors();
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
