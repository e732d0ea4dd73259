#pragma once
// --solver mdp: fully observable models, solved exactly as the MDP they are.
//
// A model is fully observable when every observation names at most one next state: for each
// action a and observation z at most one s' has O_a(s', z) > 0 (e.g. every factor observed
// exactly, as models/safety_initiative.ipomdp and models/search_and_safety.ipomdp with
// -D joystick_accuracy=1). After the first observation the belief is then a point mass, so
// V*(b) = max_a Q*(., a) . b with Q* the MDP's action values: |A| alpha vectors are the whole
// optimal value function, and the vector of action a continues, after z, with the vector of the
// action best at the state z names. That is a closed policy graph of at most |A| nodes, optimal
// from every belief (not only from b0, unlike a point-based solver's rooted graph, which sends
// an observation its plans never reached to the start node). Value iteration on the |S| states
// (cost O(sum_a nnz T_a) per sweep, deterministic) to the exact solvers' stopping rule: a
// sup-norm change of at most epsilon (1 - gamma) / (2 gamma), which makes the greedy policy
// epsilon-optimal. The policy stage then evaluates the graph exactly.

#include <optional>
#include <string>

#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::exact {

/// Why `m` is not fully observable (an action, an observation and two states it leaves open),
/// or nothing when it is.
std::optional<std::string> NotFullyObservable(const ir::Model& m);

/// The solver behind --solver mdp; an error for a model that is not fully observable, has a
/// finite horizon or is undiscounted.
diag::Expected<SolveResult> SolveFullyObservable(const ir::Model& m, const SolverOptions& opts,
                                                 const StopControl& stop);

}  // namespace ipomdpc::solve::exact
