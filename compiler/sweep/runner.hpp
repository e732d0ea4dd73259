#pragma once
// Runs a sweep's independent jobs and gathers their results: over MPI ranks when the process was
// started by an MPI launcher (mpirun, mpiexec, srun), otherwise on local threads. Under MPI, rank 0
// hands out job indices one at a time as ranks ask for work (it works too, on its own threads,
// while it waits), and gathers every result; the other ranks run jobs and return with no results.
//
// Results never depend on the number of ranks or threads: each lands in its job's slot, and the
// caller writes its files from the slots in job order. A job that fails (an error outcome, or an
// exception) is recorded with its error and the others go on.
//
// The journal: with RunOptions::journal, rank 0 appends one line per finished job (JSON: index,
// key, ok, fields, error, seconds) and flushes it. A later run with the same journal and
// fingerprint reads it back and runs only the jobs it does not hold (a line cut short by a kill
// is dropped); a journal of another sweep (fingerprint or keys differ) is an error.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"

namespace ipomdpc::sweep {

/// A job's result: the CSV cells it adds to its row (ok), or why it failed.
struct Outcome {
  bool ok = true;
  std::vector<std::string> fields;
  std::string error;   ///< when !ok: one line
  double seconds = 0;  ///< wall clock of the job (never in a deterministic file)
  /// The job did not finish (Ctrl-C cut it): nothing is recorded, and a resumed run runs it again.
  bool discard = false;
};

/// Runs job `index` (0-based, < the number of keys). May be called on several threads at once.
using JobFunction = std::function<Outcome(size_t index)>;

struct RunOptions {
  int threads = 1;          ///< local worker threads per process (per rank under MPI)
  std::string journal;      ///< results journal to append to and resume from; empty: none
  std::string fingerprint;  ///< the sweep's identity (say, a hash of its command): the journal's first line
  bool progress = false;    ///< "sweep: k/n jobs, f failed, elapsed" lines on stderr (rank 0)
  /// Polled between jobs: true stops handing out new ones (running jobs finish and are recorded).
  std::function<bool()> should_stop;
};

struct RunReport {
  bool root = true;  ///< this process holds the results (rank 0, or no MPI): it writes the files
  int ranks = 1;     ///< MPI ranks (1 without MPI)
  int threads = 1;   ///< worker threads per rank
  std::vector<Outcome> outcomes;  ///< root: one per job, by index (a job not run: ok false, error "not run")
  std::vector<bool> done;         ///< root: job i has a result (read from the journal or run now)
  size_t resumed = 0;             ///< jobs read from the journal
  size_t ran = 0;                 ///< jobs run now
  size_t failed = 0;              ///< of all done jobs, those that failed
  bool stopped = false;           ///< should_stop ended the run before every job was done
};

/// Runs one job per key (keys[i] identifies job i in the journal). Errors: the journal cannot be
/// read or written, or holds another sweep.
diag::Expected<RunReport> RunJobs(const std::vector<std::string>& keys, const JobFunction& job,
                                  const RunOptions& options);

/// This process's rank as its launcher set it in the environment (0 when none did), known
/// before RunJobs: the process that will hold the results (rank 0) may prepare the output folder.
int LauncherRank();

/// Built with MPI support (the optional component; find_package(MPI) found it).
bool BuiltWithMpi();
/// The environment says an MPI launcher started this process (OMPI_COMM_WORLD_SIZE, PMI_SIZE,
/// PMIX_RANK, ...), so RunJobs uses MPI; a plain start never initializes MPI.
bool LaunchedByMpi();

}  // namespace ipomdpc::sweep
