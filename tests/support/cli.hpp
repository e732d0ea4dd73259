#pragma once
// Running a program (the `ipomdpc` binary) as a user would, for the CLI, golden-adjacent and
// hardening tests: stdout and stderr captured in files of a private temporary folder, no
// standard input, optionally in another working folder, with a SIGINT after some seconds, a kill
// after a bound (a hang fails the test instead of blocking it), and the process tree's CPU time
// sampled at a deadline.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/files.hpp"

namespace ipomdpc::support {

struct CliOptions {
  std::filesystem::path cwd;  ///< working folder; empty: this process's
  double sigint_after = -1;   ///< seconds after the start to send SIGINT (-1: never)
  double kill_after = 600;    ///< seconds after which the run is killed
  double deadline = -1;       ///< seconds after the start at which to sample the CPU time (-1: never)
};

struct CliRun {
  int code = -1;                ///< exit code; -signal when killed by a signal
  std::string out, err;         ///< stdout, stderr
  double seconds = 0;           ///< wall clock, fork to exit
  double cpu_seconds = 0;       ///< user + system CPU time of the process (and of children it reaped)
  double sigint_at = -1;        ///< wall clock at which SIGINT was sent (-1: not sent)
  double deadline = -1;         ///< the deadline given (wall clock after the start); the SIGINT time when sent
  double cpu_at_deadline = -1;  ///< CPU seconds of the process tree at the deadline (or SIGINT)
  long max_rss_kb = 0;          ///< peak resident set size
};

/// Runs `program` with `args` (no shell).
CliRun RunProgram(const std::string& program, const std::vector<std::string>& args, const CliOptions& opts = {});

/// Runs a shell command line (`/bin/sh -c`): for arguments with redirections or globs.
CliRun RunShell(const std::string& command_line, const CliOptions& opts = {});

/// CPU seconds used so far by process `pid` (user + system, with its reaped children) and by its
/// live children (the NLP's Ipopt process), from /proc; -1 when unreadable.
double ProcessTreeCpuSeconds(pid_t pid);

#ifdef IPOMDPC_BINARY
/// Runs `ipomdpc ARGS`, ARGS passed through the shell.
inline CliRun Ipomdpc(const std::string& args) { return RunShell(std::string(IPOMDPC_BINARY) + " " + args); }
#endif

}  // namespace ipomdpc::support
