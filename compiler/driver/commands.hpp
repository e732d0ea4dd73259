#pragma once
// Subcommands of `ipomdpc`. Each lives in its own cmd_*.cpp and registers itself on the app.
// A command's callback returns the process exit code: 0 ok (a complete result), 1 bad model or
// failed run, 2 bad usage (CLI11 reports its own usage errors with 2 too), 3 a run cut short by
// its time limit (solve, compile: its best policy is certified, written only with
// --write-partial), 130 interrupted by SIGINT (likewise).

#include <CLI/CLI.hpp>

namespace ipomdpc::driver {

/// Exit codes.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadModel = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitPartial = 3;       ///< the time limit cut the run short
inline constexpr int kExitInterrupted = 130;  ///< SIGINT (128 + 2), as shells expect

/// Sets the exit code a command's callback produced; main returns it.
void SetExitCode(int code);
int ExitCode();

// One declaration per subcommand, e.g. void AddCheckCommand(CLI::App& app);
void AddCheckCommand(CLI::App& app);   // cmd_check.cpp
void AddInfoCommand(CLI::App& app);    // cmd_info.cpp
void AddExportCommand(CLI::App& app);  // cmd_export.cpp
void AddSolveCommand(CLI::App& app);   // cmd_solve.cpp
void AddCompileCommand(CLI::App& app); // cmd_compile.cpp
void AddSimulateCommand(CLI::App& app); // cmd_simulate.cpp
void AddParetoCommand(CLI::App& app);   // cmd_pareto.cpp
void AddBoundsCommand(CLI::App& app);   // cmd_bounds.cpp
void AddSweepCommand(CLI::App& app);    // cmd_sweep.cpp

}  // namespace ipomdpc::driver
