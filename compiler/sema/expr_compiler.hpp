#pragma once
// sema's expression compiler (internal to sema/): ast::Expr and ast::Body -> the typed trees of
// program.hpp (CExpr over slots, CBody), with parameters and lets folded to constants and
// enumeration values typed by their context. It reads the names Resolve (resolve.cpp) has
// declared so far through a Scope, and stops at the first error: a ResolveError, which Resolve
// turns into the stage's diagnostic (it never leaves sema).

#include <map>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "parse/ipomdp/ast.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

/// The first error of Resolve, carried as an exception inside sema only.
struct ResolveError {
  diag::Diagnostic d;
};
[[noreturn]] void Fail(const ast::Location& loc, std::string message);
[[noreturn]] void FailWithNote(const ast::Location& loc, std::string message, const ast::Location& note_loc,
                               std::string note);
/// "unknown WHAT 'name'", with a "did you mean" among `candidates`.
[[noreturn]] void FailUnknown(const ast::Name& n, const char* what, const std::vector<std::string>& candidates);

/// A number that is an integer exactly (and small enough to be used as one).
bool IsIntegral(double v);

/// Where an expression is evaluated, which decides what it may read.
enum class Ctx {
  kConst,     ///< parameters, domains, discount, priors, start distributions
  kDynamics,  ///< transitions and human policies: the state now and the joint action
  kObserve,   ///< observations: the state entered (names mean values after the transition)
  kReward,    ///< rewards: the state now, x' after the transition, the robot's action
};

/// The names an expression may use, as Resolve has declared them so far.
struct Scope {
  struct Param {
    const ast::Param* decl = nullptr;
    double value = 0;
    Type type;
    bool used = false;
  };
  struct Let {
    const ast::Let* decl = nullptr;
    bool used = false;
    bool compiling = false;  ///< being compiled: a use now is a cycle
  };
  Scope(const ast::File& f, Program& p) : file(f), program(p) {}
  const ast::File& file;
  Program& program;  ///< components, enumeration sets, the robot's name
  std::map<std::string, ast::Location> globals;
  std::map<std::string, Param> params;
  std::map<std::string, Let> lets;
  int robot_set = -1;  ///< the enumeration set of the robot's actions
  /// Set while compiling what may not read the robot's action (a planner's reward: the human
  /// plans with the robot's action fixed by `assume`): the reason, for the error.
  const char* robot_action_forbidden = nullptr;

  /// A state component (not the latent model) by name, or -1.
  int ComponentByName(const std::string& name) const;
  std::vector<std::string> ComponentNames() const;
  /// Every declared name and enumeration value, for "did you mean".
  std::vector<std::string> AllNames() const;
  std::string TypeName(const Type& t) const;
};

class ExprCompiler {
 public:
  explicit ExprCompiler(Scope& scope) : s_(scope) {}
  /// A rule block or a distribution. `target`: the component whose values the distributions
  /// range over (-1 with `reward`: a number).
  CBody CompileBody(const ast::Body& b, Ctx ctx, int target, bool reward);
  /// One expression; `hint` types an enumeration value written alone (`left` for a factor).
  CExpr Compile(const ast::Expr& e, Ctx ctx, const Type* hint);

 private:
  CExpr CompileValue(const ast::Expr& e, Ctx ctx, const Component& tc);
  CExpr CompileName(const ast::Expr& e, Ctx ctx, const Type* hint);
  CExpr CompileBinary(const ast::Expr& e, Ctx ctx);
  CExpr CompileCall(const ast::Expr& e, Ctx ctx, const Type* hint);
  CExpr Fold(CExpr x);
  bool IsVariable(const ast::Expr& e) const;
  void CheckCtxState(const ast::Expr& e, Ctx ctx);

  Scope& s_;
  const Component* target_ = nullptr;  ///< the distribution's component, for clamp(x)
};

}  // namespace ipomdpc::sema
