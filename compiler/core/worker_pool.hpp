#pragma once
// A fixed set of worker threads that stays alive across a solver's run, so that the many small
// parallel steps (two halves of each large prune, the children of a belief-tree node, the rows of
// a bound sweep) cost a hand-over, not a thread start. Run() hands its tasks out in order, each
// to the next worker free (the caller's thread is worker 0): tasks of uneven cost keep both cores
// busy (the children of a RockSample[7,8] node: 443 -> 500 trials in 7.5 s). A worker spins
// briefly for the next job before it sleeps, so back-to-back jobs are handed over in well under a
// microsecond and an idle pool costs no CPU; the caller, done with its share, spins as briefly
// for the helpers to finish theirs and then sleeps too (on a loaded machine a helper may wait
// milliseconds for a core, and a caller spinning all that time burned CPU time that a time
// limit counts: hallway's policy evaluation under load, about 0.5 s in a second).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace ipomdpc::core {

/// --threads: a positive count as given, 0 for every core.
int ResolveThreads(int requested);

class WorkerPool {
 public:
  /// `threads` workers in all, counting the calling thread (so threads - 1 are started).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(helpers_.size()) + 1; }

  /// Runs fn(task, worker) for every task in [0, n) and returns when all are done. Which worker
  /// runs a task depends on timing: tasks must write only their own results (`worker` names
  /// scratch), so the outcome never depends on the number of workers or on the machine's load.
  /// Not reentrant: fn must not call Run.
  void Run(int n, const std::function<void(int task, int worker)>& fn);

 private:
  struct Helper {
    std::thread thread;
    std::atomic<uint64_t> done{0};     ///< the last job this helper finished
    std::atomic<bool> sleeping{false};
  };
  void Work(int worker);

  std::vector<std::unique_ptr<Helper>> helpers_;
  std::atomic<uint64_t> job_{0};  ///< sequence number of the job published last
  const std::function<void(int, int)>* fn_ = nullptr;
  int tasks_ = 0;
  std::atomic<int> next_{0};  ///< the next task to take
  std::atomic<bool> quit_{false};
  std::atomic<bool> caller_sleeping_{false};
  std::mutex mu_;
  std::condition_variable wake_;      ///< helpers: a job or quit
  std::condition_variable finished_;  ///< the caller: every helper is done
};

}  // namespace ipomdpc::core
