#pragma once
// A fixed set of worker threads that stays alive across value-iteration epochs, so that the many
// small parallel steps of a backup (two halves of each large prune) cost a wake-up, not a thread
// start. Run() hands out task indices; the caller's thread works too (as worker 0).

#include <condition_variable>
#include <functional>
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

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  /// Runs fn(task, worker) for every task in [0, n) and returns when all are done. Tasks must
  /// write only their own results, so the outcome never depends on the number of workers.
  /// Not reentrant: fn must not call Run.
  void Run(int n, const std::function<void(int task, int worker)>& fn);

 private:
  void Work(int worker);
  void Drain(int worker);

  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* fn_ = nullptr;
  int tasks_ = 0;
  int next_ = 0;      // next task to hand out
  int finished_ = 0;  // tasks done in this run
  long long generation_ = 0;
  bool quit_ = false;
};

}  // namespace ipomdpc::core
