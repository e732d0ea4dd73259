#pragma once
// Inside the runner (runner.cpp, mpi_jobs.cpp): the state every worker of one RunJobs call
// shares, local threads and (on rank 0) the MPI dispatcher alike. Not for other callers.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sweep/runner.hpp"

namespace ipomdpc::sweep::detail {

/// Job `index`'s outcome as one JSON line (no newline): the journal's and MPI's message format.
std::string OutcomeLine(size_t index, const std::string& key, const Outcome& o);
/// The inverse; false on a malformed line.
bool ParseOutcomeLine(const std::string& line, size_t* index, std::string* key, Outcome* o);

struct Shared {
  const std::vector<std::string>& keys;
  const JobFunction& job;
  const RunOptions& options;
  RunReport& report;
  std::vector<size_t> pending;  ///< jobs to run, ascending
  std::atomic<size_t> next{0};
  std::atomic<bool> stopped{false};
  std::mutex mu;  ///< guards report, journal, progress
  std::FILE* journal = nullptr;
  std::string journal_error;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last_progress{};

  Shared(const std::vector<std::string>& k, const JobFunction& j, const RunOptions& o, RunReport& r)
      : keys(k), job(j), options(o), report(r) {}
  /// The next job to run, or none (all handed out, or should_stop said stop).
  std::optional<size_t> Take();
  /// Runs job `index` here, catching what it throws and timing it.
  Outcome RunOne(size_t index) const;
  /// Stores a finished job's outcome, appends it to the journal, reports progress.
  void Record(size_t index, Outcome o);
  void Progress(bool force);
};

/// This process's rank and the number of ranks, initializing MPI on the first call (and
/// finalizing it at exit). Only in a build with MPI (mpi_jobs.cpp); {0, 1} without it.
struct MpiWorld {
  int rank = 0, ranks = 1;
};
MpiWorld StartMpi();

/// Rank 0 under MPI: dispatches `shared.pending` to the other ranks while `threads` local threads
/// work too (an empty list stops every rank). Other ranks: run what rank 0 hands out.
void RunOverMpi(Shared& shared, const MpiWorld& world, int threads);

/// Runs `shared.pending` on `threads` local threads, the caller's among them.
void RunLocally(Shared& shared, int threads);

}  // namespace ipomdpc::sweep::detail
