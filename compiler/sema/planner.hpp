#pragma once
// Intentional models of the human (`model m plans { ... }`, docs/language.md section 4): the
// human as a planner at level 0. Its problem is a fully observed MDP over the task state (every
// interactive-state component but its own action and the latent model): the same transitions,
// with the robot's action drawn as the human assumes it (`assume`), the human's own reward and
// discount. Value iteration gives Q_H(s, a); the human's policy is the Boltzmann choice
//
//   P(a_H' | s) = exp(rationality * Q_H(s, a_H')) / sum_a exp(rationality * Q_H(s, a)),
//
// (rationality 0: uniform; growing: the optimum, ties split evenly), which lowering then writes
// into the interactive state's transitions in place of a hand-written table.

#include <optional>

#include "diag/diagnostic.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

/// Solves every planner model's problem and fills its PlannerModel::policy (and its statistics).
/// The human's transitions and reward come from lowering `p` with the human's reward and
/// discount in place of the robot's (sema::LowerProgram). Errors: that lowering's.
std::optional<diag::Diagnostic> PlanHumanModels(Program& p);

/// The Boltzmann policy over `q` (one value per action) at inverse temperature `rationality`.
std::vector<double> Softmax(const std::vector<double>& q, double rationality);

}  // namespace ipomdpc::sema
