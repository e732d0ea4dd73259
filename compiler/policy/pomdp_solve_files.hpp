#pragma once
// pomdp-solve's policy files (Cassandra's pomdp-solve 5.x):
//   .alpha  per vector: the action index, then |S| values (whitespace-separated; blank lines between)
//   .pg     per line: node-id action-index next-node-per-observation ('-' when undefined)
// A .pg refers to the vectors of the .alpha of the same stem (node i = vector i).

#include <memory>
#include <string>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::policy {

/// Reads an .alpha file's vectors (closed = false, no successors).
diag::Expected<core::ValueFunction> ReadAlphaFile(const std::shared_ptr<const diag::SourceFile>& file,
                                                   const ir::Model& m);

/// Adds a .pg's successors to the vectors read from its .alpha (closed = true). Errors when the
/// node count or a successor does not match.
std::optional<diag::Diagnostic> ReadPgFile(const std::shared_ptr<const diag::SourceFile>& file,
                                           const ir::Model& m, core::ValueFunction* vf);

/// Writes pomdp-solve's formats (for interoperability and tests).
std::string WriteAlphaFile(const core::ValueFunction& vf);

}  // namespace ipomdpc::policy
