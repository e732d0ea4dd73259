#pragma once
// Running a long computation that cannot poll a deadline itself in a forked child process, so
// that the parent can keep its own: the parent polls the child's pipe and `stop` every 20 ms and,
// once the deadline or Ctrl-C has come, leaves the child a grace period to hand over its result
// and then kills it. Without fork (or a pipe), the work runs in this process.
//
// Used for Ipopt (nlp_problem.cpp): one Ipopt iteration cannot be interrupted, and the MUMPS
// factorization before the first one alone took 30 s on hallway with 8 nodes (7,240 variables).
// Only forks from a single-threaded caller are safe (the controller solvers are).

#include <chrono>
#include <functional>
#include <optional>
#include <vector>

#include "core/stop.hpp"

namespace ipomdpc::solve::controller {

/// What the work hands back: a vector and a number (Ipopt's final iterate and objective).
struct ChildResult {
  std::vector<double> x;
  double value = 0;
};

/// Runs `work` in a child process under `stop`. Returns its result, or nullopt when the child
/// was killed at the deadline (after `grace`) or failed. The child ignores SIGINT (the parent
/// decides) and dies with the parent.
std::optional<ChildResult> RunInChildProcess(const std::function<ChildResult()>& work, const core::StopControl& stop,
                                             std::chrono::milliseconds grace = std::chrono::milliseconds(200));

}  // namespace ipomdpc::solve::controller
