#pragma once
// Intentional models of the human (`model m plans { ... }`, docs/language.md section 4): the
// human as a planner at level 0. Its problem is over the task state (every interactive-state
// component but its own action, controller node and latent model): the same transitions, with
// the robot's action drawn as the human assumes it (`assume`), the human's own reward and
// discount.
//
// A planner that sees the whole state solves that MDP by value iteration; its policy is the
// Boltzmann choice
//
//   P(a_H' | s) = exp(rationality * Q_H(s, a_H')) / sum_a exp(rationality * Q_H(s, a)),
//
// (rationality 0: uniform; growing: the optimum, ties split evenly), which lowering then writes
// into the interactive state's transitions in place of a hand-written table.
//
// A planner that sees only some factors (`observe a, b`) has a POMDP instead, with those factors'
// values as its observation. The pipeline solves it (PlannerSolver: the compiler's own solvers,
// which sema cannot call); BuildController turns the value function into a finite controller:
// node 0 is the human's start belief, and each node's successor after its action a and what it
// sees z is the node of the updated belief tau(b_n, a, z), breadth first, beliefs equal to 1e-9
// (L1) sharing a node, at most kMaxControllerNodes nodes (later beliefs go to the nearest kept
// one). The softmax runs over each node's Q values at its belief:
//
//   Q_H(n, a) = R_H(b_n, a) + discount * sum_z P(z | b_n, a) V_H(tau(b_n, a, z)).
//
// The node joins the interactive state (IS = [M_j x] A_H x N_H x S): from IS state (s, a_H, n)
// the human moves to n' = next(n, a_H, z_H(s)) and draws a_H' from node n', so its next action
// reacts to what it sees of the current state, with the one tick of delay every model of the
// human in the language has (P(a_H' | s, a_H)). The robot does not see n; it infers it from the
// actions and the state it observes. Doshi et al.'s interactive BPI keeps IS finite the same way.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

/// Controller nodes at most per planner that sees part of the state.
inline constexpr int kMaxControllerNodes = 64;

/// A planner's POMDP solved: value vectors over its states (a lower bound on V_H), and how.
struct PlannerSolution {
  std::vector<Eigen::VectorXd> vectors;
  std::string solver;          ///< e.g. "sarsop, gap 0.004 at the start belief"
  double lower = 0, upper = 0; ///< bounds at the start belief
};

/// Solves a planner's POMDP (`what` names it for messages). The pipeline provides one that runs
/// the compiler's point-based solver; without one (sema on its own: tests, fuzzing) the
/// controller is built from the QMDP vectors of the human's POMDP, and `info` says so.
using PlannerSolver = std::function<diag::Expected<PlannerSolution>(const ir::Model& pomdp, const std::string& what)>;

/// Solves every planner model's problem and fills its PlannerModel fields (policy or controller,
/// statistics), then sizes the controller-node component. The human's transitions and reward
/// come from lowering `p` with the human's reward in place of the robot's (sema::LowerProgram).
/// Errors: that lowering's or the solver's.
std::optional<diag::Diagnostic> PlanHumanModels(Program& p, const PlannerSolver& solve = {});

/// The controller of a planner that sees part of the state, from the value function of its
/// POMDP `h` (BuildHumanPomdp): fills pm.nodes, node_policy, node_next, human_observations,
/// beliefs_reached and merge_distance. `z_of[t]` is the observation task state t emits.
void BuildController(const ir::Model& h, const std::vector<int>& z_of, int num_z,
                     const std::vector<Eigen::VectorXd>& vectors, PlannerModel& pm);

/// The task-state index of interactive state `idx` (one value per component): the factors'
/// values, mixed radix in component order.
int TaskIndex(const Program& p, const int* idx);
/// What planner pm sees at interactive state `idx`: its observed factors' values, mixed radix.
int HumanObservation(const Program& p, const PlannerModel& pm, const int* idx);

/// The Boltzmann policy over `q` (one value per action) at inverse temperature `rationality`.
std::vector<double> Softmax(const std::vector<double>& q, double rationality);

}  // namespace ipomdpc::sema
