#include "core/worker_pool.hpp"

#include <algorithm>
#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define IPOMDPC_PAUSE() _mm_pause()
#else
#define IPOMDPC_PAUSE() std::this_thread::yield()
#endif

namespace ipomdpc::core {

namespace {
// How long a worker spins for the next job before it sleeps.
constexpr auto kSpin = std::chrono::microseconds(50);
}  // namespace

int ResolveThreads(int requested) {
  return requested > 0 ? requested : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

WorkerPool::WorkerPool(int threads) {
  for (int w = 1; w < threads; ++w) helpers_.push_back(std::make_unique<Helper>());
  for (int w = 1; w < threads; ++w) helpers_[w - 1]->thread = std::thread([this, w] { Work(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  wake_.notify_all();
  for (auto& h : helpers_) h->thread.join();
}

void WorkerPool::Run(int n, const std::function<void(int, int)>& fn) {
  if (n <= 0) return;
  if (size() == 1 || n == 1) {
    for (int i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  // Every helper has finished the previous job (Run waited for them): the job fields are ours.
  fn_ = &fn;
  tasks_ = n;
  next_.store(0, std::memory_order_relaxed);
  const uint64_t job = job_.load(std::memory_order_relaxed) + 1;
  // Sequentially consistent with the helpers' "sleeping" store and job re-check: either this
  // sees a helper asleep and wakes it, or the helper's re-check sees the job.
  job_.store(job);
  bool any_sleeping = false;
  for (auto& h : helpers_) any_sleeping |= h->sleeping.load();
  if (any_sleeping) {
    std::lock_guard<std::mutex> lock(mu_);
    wake_.notify_all();
  }
  for (int t; (t = next_.fetch_add(1, std::memory_order_relaxed)) < n;) fn(t, 0);
  auto all_done = [&] {
    for (auto& h : helpers_)
      if (h->done.load() != job) return false;
    return true;
  };
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int spins = 1; !all_done(); ++spins) {
    IPOMDPC_PAUSE();
    if (spins % 64 == 0 && std::chrono::steady_clock::now() >= until) {
      // Sequentially consistent with the helpers' "done" store and their read of this flag:
      // either the re-check under the lock sees every helper done, or the last one to finish
      // sees the flag and notifies (under the lock, so not before this waits).
      std::unique_lock<std::mutex> lock(mu_);
      caller_sleeping_.store(true);
      finished_.wait(lock, all_done);
      caller_sleeping_.store(false, std::memory_order_relaxed);
      break;
    }
  }
}

void WorkerPool::Work(int worker) {
  Helper& me = *helpers_[worker - 1];
  uint64_t seen = 0;
  while (true) {
    uint64_t job = job_.load(std::memory_order_acquire);
    if (job == seen) {
      const auto until = std::chrono::steady_clock::now() + kSpin;
      int spins = 0;
      while ((job = job_.load(std::memory_order_acquire)) == seen && !quit_.load(std::memory_order_relaxed)) {
        IPOMDPC_PAUSE();
        if (++spins % 64 == 0 && std::chrono::steady_clock::now() >= until) break;
      }
      if (job == seen) {
        std::unique_lock<std::mutex> lock(mu_);
        me.sleeping.store(true);
        // Re-checked under the lock after announcing the sleep: a job published before the
        // announcement is seen here, one published after it is notified.
        wake_.wait(lock, [&] {
          return quit_.load(std::memory_order_relaxed) || job_.load() != seen;
        });
        me.sleeping.store(false, std::memory_order_relaxed);
        if (quit_.load(std::memory_order_relaxed)) return;
        job = job_.load(std::memory_order_acquire);
      }
    }
    if (quit_.load(std::memory_order_relaxed)) return;
    for (int t; (t = next_.fetch_add(1, std::memory_order_relaxed)) < tasks_;) (*fn_)(t, worker);
    seen = job;
    me.done.store(job);
    if (caller_sleeping_.load()) {
      std::lock_guard<std::mutex> lock(mu_);
      finished_.notify_one();
    }
  }
}

}  // namespace ipomdpc::core
