#pragma once
// The abstract syntax tree of a .ipomdp file: what the parser hands to sema. Every node carries
// the diag::Location of its first byte, so sema can point at it. Nothing is resolved here:
// names are strings, numbers are doubles, expressions are trees.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"

namespace ipomdpc::ast {

using diag::Location;

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

struct Expr {
  enum class Kind {
    kNumber,    ///< number
    kBool,      ///< boolean
    kName,      ///< a name: parameter, let, factor, agent, value
    kNextName,  ///< name' (a factor after the transition)
    kCall,      ///< name(args)
    kUnary,     ///< op is "-" or "not"
    kBinary,    ///< op is one of + - * / == != < <= > >= and or
  };
  Kind kind = Kind::kNumber;
  Location loc;    ///< the operator of a unary or binary expression, else the first byte
  Location begin;  ///< the first byte of the whole expression
  double number = 0.0;
  bool boolean = false;
  std::string name;  ///< kName, kNextName, kCall
  std::string op;    ///< kUnary, kBinary
  std::vector<ExprPtr> args;
  std::string text;  ///< the source text of the expression (for messages)
};

struct Name {
  std::string text;
  Location loc;
};

/// `value` or `value as "display name"`: an enumeration value or an action.
struct ValueDecl {
  Name name;
  std::optional<std::string> display;
};

/// `{v: p, ...}`, `uniform`, or a single value (probability 1).
struct Dist {
  enum class Kind { kUniform, kLiteral, kValue };
  struct Entry {
    ExprPtr value, probability;
    Location loc;
  };
  Kind kind = Kind::kValue;
  Location loc;
  std::vector<Entry> entries;  ///< kLiteral
  ExprPtr value;               ///< kValue
};

struct Rule;

/// A definition: either a block of cases (`{ when c -> body ... otherwise -> body }`) or one
/// distribution (`= dist`, or a case's body).
struct Body {
  Location loc;
  bool is_block = false;
  std::vector<Rule> rules;  ///< is_block
  Dist dist;                ///< !is_block
};

struct Rule {
  Location loc;
  ExprPtr condition;  ///< null for `otherwise`
  Body body;
};

struct Param {
  Location loc;
  Name name;
  ExprPtr value;
  ExprPtr lo, hi;  ///< `in [lo, hi]`, both or neither
};

struct Let {
  Location loc;
  Name name;
  ExprPtr value;
};

struct StateFactor {
  enum class Type { kBool, kRange, kEnum };
  Location loc;
  Name name;
  Type type = Type::kBool;
  ExprPtr lo, hi;                    ///< kRange
  std::vector<ValueDecl> values;     ///< kEnum
  std::optional<std::string> label;  ///< value-name prefix for kBool and kRange
};

/// `plans { ... }`: the agent's own problem, solved by the compiler; its policy is the
/// Boltzmann (softmax) choice over its Q values (sema/planner.hpp).
struct Planner {
  Location loc;
  std::optional<Body> reward;         ///< `reward <definition>`: the agent's own reward
  Location reward_loc;
  ExprPtr rationality;                ///< `rationality <expr>`: the softmax's inverse temperature
  std::optional<Name> assume_agent;   ///< `assume robot <dist>`: the other agent's actions, as it assumes them
  std::optional<Dist> assume;
  ExprPtr discount;                   ///< `discount <expr>`; unset: the model's discount
  std::vector<Name> observes;         ///< `observe a, b`; empty: it sees the whole state
  Location observe_loc;
};

/// `model name [prior p] <definition>`: a stochastic policy P(a' | s, a) of the other agent, or
/// `model name [prior p] plans { ... }`: a planner whose policy the compiler derives.
struct AgentModel {
  Location loc;
  Name name;
  ExprPtr prior;
  Body policy;                     ///< when !planner
  std::optional<Planner> planner;  ///< an intentional model
};

struct Agent {
  Location loc;
  Name name;
  std::vector<ValueDecl> actions;
  Location actions_loc;
  std::vector<AgentModel> models;
};

struct Transition {
  Location loc;
  Name factor;
  Body body;
};

/// `observe a, b` (exact copies) or `observe z of x <definition>` (noisy estimate of x).
struct Observe {
  Location loc;
  Name name;
  std::optional<Name> of;
  Body body;  ///< when `of` is set
};

struct Reward {
  Location loc;
  bool is_cost = false;
  Name name;
  Body body;
};

struct Start {
  Location loc;
  Name target;
  Dist dist;
};

struct File {
  std::shared_ptr<const diag::SourceFile> source;
  std::optional<Name> model_name;
  ExprPtr discount;
  Location discount_loc;
  ExprPtr horizon;
  Location horizon_loc;
  std::vector<Param> params;
  std::vector<Let> lets;
  std::vector<StateFactor> factors;
  std::vector<Agent> agents;
  std::vector<Transition> transitions;
  std::vector<Observe> observes;
  std::vector<Reward> rewards;
  std::vector<Start> starts;
};

}  // namespace ipomdpc::ast
