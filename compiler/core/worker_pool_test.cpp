// The worker pool: every task runs once, whatever the thread count; and a caller whose share is
// done waits for a slow helper asleep, not spinning (a spinning caller burned CPU time that a
// time limit counts, on a loaded machine where helpers wait for a core).
#include "core/worker_pool.hpp"

#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace ipomdpc::core {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

TEST(WorkerPool, EveryTaskRunsOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 5}) {
    WorkerPool pool(threads);
    for (int n : {1, 2, 7, 100}) {
      std::vector<std::atomic<int>> runs(n);
      for (int round = 0; round < 50; ++round)
        pool.Run(n, [&](int task, int worker) {
          EXPECT_GE(worker, 0);
          EXPECT_LT(worker, threads);
          runs[task].fetch_add(1);
        });
      for (int t = 0; t < n; ++t) EXPECT_EQ(runs[t].load(), 50) << threads << " threads, " << n << " tasks";
    }
  }
}

TEST(WorkerPool, CallerSleepsWhileAHelperIsSlow) {
  WorkerPool pool(2);
  const double cpu0 = ThreadCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  // Each task waits (asleep) until both have started, so they run on different workers; the
  // helper's then sleeps 300 ms, and the caller's returns at once.
  std::atomic<int> started{0};
  pool.Run(2, [&](int, int worker) {
    started.fetch_add(1);
    while (started.load() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (worker != 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = ThreadCpuSeconds() - cpu0;
  EXPECT_GE(wall, 0.3);  // Run returned after the helper's task
  // Spinning would have used about 0.3 s of the caller's CPU; asleep it uses the 50-us spin and
  // the hand-over (a few milliseconds at most under the sanitizers).
  EXPECT_LT(cpu, 0.05) << "the caller spent " << cpu << " CPU s of " << wall << " s waiting";
}

}  // namespace
}  // namespace ipomdpc::core
