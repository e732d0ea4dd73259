#pragma once
// Lowering of a .ipomdp model to the IR: ast::File -> (Resolve) -> Program -> ir::Model.
//
// The interactive state is IS = [M_j x] A_H x [N_H x] S_1 x ... x S_n (mixed radix, first most
// significant); its names join the value labels with '/', e.g. "exploit/level3/victim0".
// Lowering evaluates every rule at every interactive state and robot action, so the checks
// that depend on values are exhaustive: outcomes outside a factor's domain, probabilities that
// do not sum to 1, overlapping and missing cases (each names the rule and an example state).
// Warnings (to the sink): unused-parameter, unused-let, unreachable-state, never-observed.

#include <cstdint>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "parse/ipomdp/ast.hpp"
#include "sema/dbn_builder.hpp"
#include "sema/planner.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

struct LowerOptions {
  std::vector<Define> defines;  ///< -D name=value, in command-line order
  uint64_t max_memory = 0;      ///< --max-memory in bytes (0: sema::DefaultMaxMemory()); see size_limit.hpp
  /// The IR checks every front end ends with (ir::Validate: --tolerance, --renormalize); a row
  /// that fails points at the declaration that defines it (the first transition, observation,
  /// reward or start of the model).
  ir::ValidateOptions validate;
  /// Solves the POMDP of a planner that sees part of the state (sema/planner.hpp); the pipeline
  /// sets it. Unset: its controller comes from the QMDP vectors (sema/planner.hpp).
  PlannerSolver solve_planner;
};

/// Resolves, lowers and validates a parsed file. Returns the first error; warnings go to `sink`.
diag::Expected<ir::Model> Lower(const ast::File& file, const LowerOptions& opts, diag::Sink& sink);

/// Lowers an already resolved program (the second half of Lower). The model's `dbn` holds the
/// per-component distributions, with the parents AnalyzeReads finds (sema/dbn_builder.hpp).
diag::Expected<ir::Model> LowerProgram(const Program& program, diag::Sink& sink);
/// The same with given parents (tests: parents that are too few must be refuted).
diag::Expected<ir::Model> LowerProgram(const Program& program, DbnReads reads, diag::Sink& sink);

/// Reads, parses and lowers a .ipomdp file.
diag::Expected<ir::Model> LoadIpomdpFile(const std::string& path, const LowerOptions& opts, diag::Sink& sink);

/// Splits "name=value" (the argument of -D). Errors name the argument.
diag::Expected<Define> ParseDefine(const std::string& arg);

}  // namespace ipomdpc::sema
