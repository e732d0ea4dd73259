#pragma once
// Plans for alpha vectors that come without them (a SARSOP .policy, a pomdp-solve .alpha): the
// vectors say what their policy is worth, but a policy graph extracted from them node per vector
// is often worth less (hallway, pomdpsol 5 s: vectors 0.955 at b0, their graph 0.819), because a
// vector's successors are chosen at one belief and used at every belief the node is reached at.
//
// ImproveAtBeliefs starts from a closed controller that is worth exactly its vectors (the
// extracted graph with its exact values) and runs point-based policy improvement (Ji et al.,
// AAAI 2007) at the beliefs the vectors' own policy reaches from b0: the beliefs are collected
// best first by discounted reach probability, following at each the action of the best vector,
// then swept deepest first with point backups over the controller's vectors. Every vector added
// is a backup of vectors with plans, so the result is a closed, rooted value function (as the
// point-based solvers hand over) whose graph is worth at least its value at b0; the value at
// every collected belief never decreases. Deterministic: no sampling, one thread.

#include <cstdint>
#include <limits>

#include "ir/model.hpp"
#include "core/stop.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::solve::point {

struct ImproveOptions {
  int max_beliefs = 500;        ///< beliefs collected from b0
  int64_t max_belief_nonzeros = int64_t{1} << 24;  ///< ... and their successors' nonzeros in all
  int max_sweeps = 30;          ///< backup sweeps over the beliefs
  size_t max_vectors = 10000;   ///< no sweep starts with more vectors than this
  /// A sweep that raises no collected belief's value by more than this (relative to 1 + |value|)
  /// ends the improvement.
  double tolerance = 1e-9;
  /// Stop after the sweep that brings the value at b0 to this (the guide's value there: what
  /// the vectors promise).
  double target = std::numeric_limits<double>::infinity();
  const core::StopControl* stop = nullptr;
};

struct ImproveReport {
  int beliefs = 0;
  int sweeps = 0;
  int vectors_added = 0;
  double start_value = 0;  ///< the seed's value at b0
  double value = 0;        ///< the result's value at b0
};

/// `seed`: a closed value function (every successor an index into it, -1 where the observation
/// cannot occur) whose vectors are its graph's values, or lower bounds on them; `guide`: the
/// vectors whose policy picks the beliefs (any set). Returns a closed, rooted value function.
/// Requires discount < 1.
core::ValueFunction ImproveAtBeliefs(const ir::Model& m, const core::ValueFunction& seed,
                                     const core::ValueFunction& guide,
                                     const ImproveOptions& opts = {}, ImproveReport* report = nullptr);

}  // namespace ipomdpc::solve::point
