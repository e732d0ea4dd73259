#pragma once
// sema's middle form of a .ipomdp model: every name resolved, every expression typed and
// compiled to a small tree over slots, parameters folded to constants. Resolve() builds it from
// an ast::File; Lower() evaluates it over every interactive state to produce the ir::Model.

#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "parse/ipomdp/ast.hpp"

namespace ipomdpc::sema {

/// A value type. kEnum values are indices into an EnumSet (an enumerated factor, the robot's
/// actions, the human's actions, or the human's models).
struct Type {
  enum Kind { kBool, kInt, kReal, kEnum } kind = kReal;
  int enum_set = -1;  ///< kEnum
  bool numeric() const { return kind == kInt || kind == kReal; }
  bool operator==(const Type& o) const { return kind == o.kind && enum_set == o.enum_set; }
  bool operator!=(const Type& o) const { return !(*this == o); }
};

struct EnumSet {
  std::string what;                 ///< "values of factor 'tiger'", "actions of robot", ...
  std::vector<std::string> idents;  ///< names as written in the source
};

/// A compiled expression. Evaluates to a double (bools are 0/1, enum values their index).
struct CExpr {
  enum Op {
    kConst,
    kCur,
    kNext,
    kAction,  // leaves: constant, component value now/after, robot action
    kNeg,
    kNot,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kEq,
    kNe,
    kLt,
    kLe,
    kGt,
    kGe,
    kAnd,
    kOr,
    kMin,
    kMax,
    kAbs,
    kIf,
    kClamp,  // clamp(x, lo, hi)
  };
  Op op = kConst;
  double value = 0.0;  ///< kConst: the constant; kCur/kNext: the offset added to the index
  int slot = -1;       ///< kCur/kNext: the component
  std::vector<CExpr> args;
  Type type;
  bool uses_next = false;  ///< this tree reads a value after the transition
};

/// Where a body comes from, for messages: "transition of 'victim'".
struct Origin {
  std::string what;
};

struct CBody;
struct CRule {
  ast::Location loc;
  std::optional<CExpr> condition;  ///< empty for `otherwise`
  std::string condition_text;
  std::vector<CBody> body;  ///< exactly one element (a vector to allow the recursive type)
};

struct CDist {
  enum Kind { kUniform, kLiteral, kValue } kind = kValue;
  ast::Location loc;
  struct Entry {
    CExpr value, probability;
    ast::Location value_loc, loc;
  };
  std::vector<Entry> entries;  ///< kLiteral
  CExpr value;                 ///< kValue
  ast::Location value_loc;
};

struct CBody {
  ast::Location loc;
  bool is_block = false;
  std::vector<CRule> rules;
  CDist dist;
  bool uses_next = false;
};

/// One component of the interactive state IS = [M_j x] A_H x [N_H x] S_1 x ... x S_n (N_H: the
/// controller node of the planners that see part of the state, sema/planner.hpp).
struct Component {
  enum Kind { kModel, kHumanAction, kHumanNode, kFactor } kind = kFactor;
  std::string name;
  ast::Location loc;
  Type type;                        ///< bool, int (range lo..hi) or enum
  int lo = 0;                       ///< value of index 0 (int ranges), 0 otherwise
  std::vector<std::string> labels;  ///< names in the IR ("level3", "victim0", "exploit")
  /// An int range's labels (label prefix + value) are made by NameRangeValues only once the
  /// model's size is checked: a range may declare millions of values. Until then: its size.
  int range_size = 0;
  std::string range_prefix;
  int size() const { return labels.empty() ? range_size : static_cast<int>(labels.size()); }
};

struct ObsComponent {
  std::string name;
  ast::Location loc;
  int of = -1;                 ///< the observed component
  std::optional<CBody> noise;  ///< empty for an exact copy
};

struct RewardTerm {
  std::string name;
  ast::Location loc;
  double sign = 1.0;  ///< -1 for costs
  CBody body;
};

/// A model that plans (`model m plans { ... }`, an intentional model): the human's own problem
/// over the task state with the robot's action as the human assumes it, solved before lowering
/// (sema/planner.hpp). A planner that sees the whole state solves an MDP, and its policy is
/// P(a_H' | s) proportional to exp(rationality * Q_H(s, a_H')); one that sees part of it (`observe`)
/// solves a POMDP, and its policy is a controller whose node joins the interactive state.
struct PlannerModel {
  ast::Location loc;
  std::vector<RewardTerm> rewards;  ///< the human's own reward (never reads the robot's action)
  double rationality = 1.0;         ///< the softmax's inverse temperature (0: uniform)
  double discount = 0.95;           ///< the human's discount (below 1)
  std::vector<double> assume;       ///< P(robot action) as the human assumes it, per robot action
  /// The factors the human sees (`observe`, in component order); empty: every factor.
  std::vector<int> observes;
  ast::Location observe_loc;
  /// True when `observes` leaves out a factor of more than one value: the human's problem is a
  /// POMDP and its policy a controller (the fields below the line).
  bool partial = false;

  /// Filled by PlanHumanModels. Task states: the factors' values, mixed radix in component
  /// order (the interactive state without the human's action, node and model).
  int task_states = 0;
  /// Sees everything: P(a_H' | task state), row-major (task states x human actions).
  std::vector<double> task_policy;
  int iterations = 0;    ///< value-iteration sweeps
  double residual = 0;   ///< the last sweep's max change of V_H
  /// Both kinds: the human's softmax policy (or controller) evaluated exactly in its own problem
  /// at its start belief, beside the optimum V_H there (sees everything: value iteration's; sees
  /// part: the solver's bounds lower and upper below).
  double policy_value = 0;
  double optimal_value = 0;

  /// Sees part: the controller. Node n holds a belief b_n of the human over task states (n = 0:
  /// its start belief); the human's next action is drawn from node_policy[n'] once it moves to
  /// n' = node_next[(n * |A_H| + a_H) * |Z_H| + z_H], its action and what it sees (z_H: the
  /// observed factors' values, mixed radix in `observes` order).
  int nodes = 1;
  int human_observations = 1;          ///< |Z_H|
  std::vector<double> node_policy;     ///< nodes x human actions
  std::vector<int> node_next;          ///< nodes x human actions x |Z_H|
  std::string solver;                  ///< the solver of the human's POMDP, as the pipeline ran it
  double lower = 0, upper = 0;         ///< its bounds at the human's start belief
  int beliefs_reached = 0;             ///< distinct beliefs reached from the start (before the cap)
  int nodes_before_merging = 1;        ///< the beliefs kept, before equivalent nodes are merged
  double merge_distance = 0;           ///< largest L1 distance of a belief sent to a kept node
};

struct Program {
  std::string name;
  std::shared_ptr<const diag::SourceFile> source;
  ast::Location model_loc;
  double discount = 1.0;
  std::optional<int> horizon;
  std::vector<EnumSet> enum_sets;
  std::vector<Component> comps;
  int model_comp = -1, human_comp = -1;
  int node_comp = -1;  ///< the human's controller node (kHumanNode), when a planner sees part of the state
  std::string robot_name, human_name;
  std::vector<std::string> robot_actions;  ///< IR action names
  /// Per component: how it changes. For factors: the transition (empty = keeps its value).
  std::vector<std::optional<CBody>> transitions;
  std::vector<Origin> transition_origin;
  /// The human's models: one policy P(a_H' | s, a_H) each, with its prior.
  std::vector<CBody> policies;
  /// Per model: set for a planner. Its entry in `policies` is the uniform choice, with which
  /// PlanHumanModels lowers the human's own problem; once the planner is solved (its
  /// task_policy or controller), lowering uses that instead.
  std::vector<std::optional<PlannerModel>> planners;
  std::vector<std::string> model_names;
  std::vector<double> model_priors;
  std::vector<ObsComponent> observations;
  std::vector<RewardTerm> rewards;
  /// Start distribution per factor and human-action component (the start belief is their
  /// product with the model priors); constant bodies.
  std::vector<std::optional<CBody>> start;
};

/// -D name=value overrides, in command-line order (a later one wins).
struct Define {
  std::string name;
  std::string value;
};

/// Resolves names, checks types, folds parameters (with -D overrides applied). Warnings
/// (unused parameters) go to `sink`; the first error is returned.
diag::Expected<Program> Resolve(const ast::File& file, const std::vector<Define>& defines, diag::Sink& sink);

/// Makes the labels of the int ranges (Component::range_size) before lowering; Lower calls it
/// after CheckModelSize.
void NameRangeValues(Program& program);

}  // namespace ipomdpc::sema
