#pragma once
// Small helpers shared by the point-based solvers.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "core/random.hpp"
#include "diag/diagnostic.hpp"
#include "ir/dbn_choice.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::point {

/// Worker threads for the point-based solvers' kernels: --threads, 0 meaning every core.
int PointThreads(const SolverOptions& opts);
/// The kernel choice of --kernels (PointOptions::kernels; anything unknown: auto).
ir::KernelMode PointKernels(const SolverOptions& opts);

/// An error when the model does not suit the point-based solvers (discount must be < 1).
std::optional<diag::Diagnostic> CheckPointModel(const ir::Model& m);

/// The precision a trial aims at: a fraction of the current gap at b0 (o.trial_ratios, in
/// turn), never below the target precision. Trials for the full precision from the start go
/// ~log(gap/precision)/log(1/gamma) levels deep, and their cost grows with the square of the
/// depth (every node on the path rescans the vectors and points added since the last trial);
/// shallow trials first close the gap near b0 quickly. Alternating fractions: shallow trials
/// tighten the upper bound, deeper ones the lower.
double TrialEpsilon(double gap, const PointOptions& o, int trial);

/// The solvers' stopping test under a time limit: at the limit or Ctrl-C, or when less time is
/// left than the stages after the solver need for the vectors found so far
/// (PointOptions::finish_seconds; the stats then say timed_out).
///
/// The estimates are seconds of an unloaded core; they are scaled by the slowdown this thread
/// has seen since the first call (wall-clock over its CPU time, 1 to 8, and a quarter more: on a loaded machine the
/// stages after the solver get as little of a core as the solver did). `extra_seconds`: the
/// solver's own teardown (the belief tree's nodes), which also comes before the deadline.
class FinishReserve {
 public:
  explicit FinishReserve(std::function<double(int64_t)> seconds) : seconds_(std::move(seconds)) {}
  bool OutOfTime(const StopControl& stop, size_t vectors, double extra_seconds = 0);
  /// OutOfTime stopped the solver for the reserve (before the limit itself).
  bool hit() const { return hit_; }

 private:
  double Slowdown();
  std::function<double(int64_t)> seconds_;
  bool hit_ = false;
  double wall0_ = -1, cpu0_ = 0, slowdown_ = 1, measured_at_ = 0;
};

/// Seconds (unloaded) to free a belief tree of this many nodes (their beliefs, edges and
/// caches: about ten allocations each; search_and_safety, 1.4 M nodes: 3.1 s at load 6).
double TreeTeardownSeconds(size_t nodes);

/// The end of a point-based run: the lower bound's vectors with the stats at b0 (the bounds,
/// converged, timed out at the limit or for the reserve, or interrupted; the peak vector count).
/// `report` writes the final progress line; an interrupt is then said on stderr even without
/// progress lines. `take_vectors` is called last (the export empties the solver's set).
SolveResult FinishRun(const std::function<ValueFunction()>& take_vectors, const std::string& solver, int iterations,
                      bool converged, double lower, double upper, int64_t peak_vectors, const StopControl& stop,
                      const FinishReserve& finish, const std::function<void()>& report);

/// The point-based solvers' random generator: core's SplitMix64 (the same stream on every
/// platform and library, unlike std::uniform_real_distribution).
using Rng = core::SplitMix64;

}  // namespace ipomdpc::solve::point
