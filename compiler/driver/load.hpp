#pragma once
// Loading a model file for any subcommand: the front end is chosen by the extension, the model
// is validated, and diagnostics are printed the one shared way. Typical use in a command:
//
//   LoadOptions load;
//   AddModelOptions(cmd, load);                   // --tolerance, --renormalize, -D name=value
//   cmd->callback([&] {
//     diag::Sink sink;
//     auto model = LoadModel(path, load, sink);
//     PrintDiagnostics(sink);                     // warnings (and errors) to stderr
//     if (!model) return SetExitCode(ReportError(model.error()));   // prints, returns 1
//     ...
//   });

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"

namespace ipomdpc::driver {

struct LoadOptions {
  double tolerance = 1e-5;   ///< probability rows must sum to 1 within this (pomdp-solve's 1e-5)
  bool renormalize = false;  ///< rescale rows off by at most 1e-2, with a warning per row
  /// `-D name=value` definitions for the .ipomdp language (ignored by .POMDP files).
  std::vector<std::pair<std::string, std::string>> defines;
  /// `-W` flags, as gcc's: "error" (every warning is an error), "error=NAME", "no-NAME".
  std::vector<std::string> warning_flags;
  /// --max-memory: a model whose declared sizes need more fails before allocating (0: 80% of RAM).
  uint64_t max_memory = 0;
};

/// Reads, checks and validates a model. `.pomdp`/`.POMDP` (any case): Cassandra's format,
/// streamed. `.pomdpx`: APPL's factored XML. `.ipomdp`: our language. Warnings go to `sink`; the first error comes back.
diag::Expected<ir::Model> LoadModel(const std::string& path, const LoadOptions& opts, diag::Sink& sink);

/// Adds --tolerance, --renormalize, -D name=value and -W flags to a subcommand.
void AddModelOptions(CLI::App* cmd, LoadOptions& opts);

/// Prints every diagnostic in `sink` to stderr (diag::Render) and clears nothing.
void PrintDiagnostics(const diag::Sink& sink);
/// Prints one error to stderr and returns kExitBadModel, for `return SetExitCode(...)`.
int ReportError(const diag::Diagnostic& d);

}  // namespace ipomdpc::driver
