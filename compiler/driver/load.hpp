#pragma once
// What every command that reads a model shares: the flags that govern reading it (--tolerance,
// --renormalize, -D, --max-memory, -W, --dump) and the one way a model is loaded and its
// diagnostics reported. Typical use in a command:
//
//   ModelFlags model;
//   AddModelFlags(cmd, model, "model");             // the positional MODEL and the flags
//   cmd->callback([&] {
//     int exit_code = kExitOk;
//     auto m = LoadForCommand(model, &exit_code);   // warnings and the error printed
//     if (!m) return SetExitCode(exit_code);         // an error, or --dump ended the run
//     ...
//   });

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/stop.hpp"
#include "pipeline/load.hpp"
#include "pipeline/pipeline.hpp"

namespace ipomdpc::driver {

struct ModelFlags {
  std::string path;
  pipeline::LoadOptions load;
  std::vector<std::string> dump;  ///< --dump stages: "ast", "ir", "policy"
};

/// Adds the positional model file (named `positional` in the usage line), --tolerance,
/// --renormalize, -D name=value, --max-memory, -W and --dump (ast and ir; with `policy_dump` also
/// policy, for the commands that certify a policy graph).
void AddModelFlags(CLI::App* cmd, ModelFlags& flags, const std::string& positional, bool policy_dump = false);

/// A command that reads one model and prints a report, as text or (--json) as JSON: info, bounds.
struct ReportFlags {
  ModelFlags model;
  bool json = false;
  std::string kernels = "auto";  ///< --kernels (ir/dbn_choice.hpp): what info reports, what bounds runs
};
/// AddModelFlags (positional MODEL), --json and --kernels.
void AddReportFlags(CLI::App* cmd, ReportFlags& flags);

/// The dump hook of --dump: each stage's text to stdout.
pipeline::Dumps DumpsOf(const ModelFlags& flags);

/// When the command started (static initialisation, before main): --time-limit counts from here.
core::StopControl::Clock::time_point CommandStart();

/// Loads the model (pipeline::LoadModel) with the diagnostics printed to stderr. Returns nullopt
/// when the command ends here: on an error (`*exit_code` = kExitBadModel) or when --dump asked
/// for nothing after the IR (`*exit_code` = kExitOk).
std::optional<ir::Model> LoadForCommand(const ModelFlags& flags, int* exit_code);

/// Prints every diagnostic in `sink` to stderr (diag::Render).
void PrintDiagnostics(const diag::Sink& sink);
/// Prints one error to stderr and returns its exit code, for `return SetExitCode(...)`:
/// kExitUsage for a usage error (diag::Diagnostic::usage), else kExitBadModel.
int ReportError(const diag::Diagnostic& d);

}  // namespace ipomdpc::driver
