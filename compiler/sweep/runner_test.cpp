// The runner on local threads: every job once, results in job order for any thread count, a
// failing job recorded beside the others, and the journal: resume without redoing finished jobs,
// a line cut short by a kill dropped, another sweep's journal refused.
#include "sweep/runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ipomdpc::sweep {
namespace {

std::vector<std::string> Keys(size_t n) {
  std::vector<std::string> k;
  for (size_t i = 0; i < n; ++i) k.push_back("x=" + std::to_string(i));
  return k;
}

// Job i: i squared; job 7 fails, job 11 throws.
Outcome Square(size_t i) {
  if (i == 7) return Outcome{false, {}, "seven is bad", 0};
  if (i == 11) throw std::runtime_error("eleven threw");
  return Outcome{true, {std::to_string(i * i)}, {}, 0};
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()))).string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SweepRunner, EveryJobOnceInItsSlotForAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> calls(40);
    RunOptions o;
    o.threads = threads;
    auto r = RunJobs(Keys(40), [&](size_t i) { ++calls[i]; return Square(i); }, o);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->root);
    EXPECT_EQ(r->ran, 40u);
    EXPECT_EQ(r->failed, 2u);
    EXPECT_FALSE(r->stopped);
    for (size_t i = 0; i < 40; ++i) {
      EXPECT_EQ(calls[i].load(), 1) << i;
      EXPECT_TRUE(r->done[i]);
      if (i == 7 || i == 11) {
        EXPECT_FALSE(r->outcomes[i].ok);
        EXPECT_EQ(r->outcomes[i].error, i == 7 ? "seven is bad" : "eleven threw");
      } else {
        ASSERT_TRUE(r->outcomes[i].ok) << i;
        EXPECT_EQ(r->outcomes[i].fields, std::vector<std::string>{std::to_string(i * i)});
      }
    }
  }
}

TEST(SweepRunner, ResumesFromTheJournalWithoutRedoingFinishedJobs) {
  const std::string journal = TempPath("ipomdpc_sweep_journal");
  std::filesystem::remove(journal);
  RunOptions o;
  o.threads = 2;
  o.journal = journal;
  o.fingerprint = "sweep A";
  // The first run stops after about 10 jobs (as a Ctrl-C would).
  std::atomic<int> ran{0};
  o.should_stop = [&] { return ran.load() >= 10; };
  auto first = RunJobs(Keys(30), [&](size_t i) { ++ran; return Square(i); }, o);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_TRUE(first->stopped);
  const size_t done_first = first->ran;
  EXPECT_GE(done_first, 10u);
  EXPECT_LT(done_first, 30u);
  // A kill mid-line: half a line at the end of the journal.
  {
    std::ofstream out(journal, std::ios::app | std::ios::binary);
    out << "{\"index\":29,\"key\":\"x=29\",\"ok\":tr";
  }
  o.should_stop = {};
  std::vector<std::atomic<int>> calls(30);
  auto second = RunJobs(Keys(30), [&](size_t i) { ++calls[i]; return Square(i); }, o);
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(second->resumed, done_first);
  EXPECT_EQ(second->ran, 30u - done_first);
  for (size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(calls[i].load(), first->done[i] ? 0 : 1) << i;
    EXPECT_TRUE(second->done[i]);
  }
  EXPECT_EQ(second->outcomes[7].error, "seven is bad");  // a failure read back from the journal
  EXPECT_EQ(second->outcomes[12].fields, std::vector<std::string>{"144"});
  // Every line of the journal is whole: the header and one per job.
  const std::string text = ReadAll(journal);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 31);
  EXPECT_EQ(text.back(), '\n');
  // A third run finds everything done and runs nothing.
  auto third = RunJobs(Keys(30), [&](size_t) -> Outcome { throw std::logic_error("ran again"); }, o);
  ASSERT_TRUE(third);
  EXPECT_EQ(third->ran, 0u);
  EXPECT_EQ(third->resumed, 30u);
  std::filesystem::remove(journal);
}

TEST(SweepRunner, RefusesTheJournalOfAnotherSweep) {
  const std::string journal = TempPath("ipomdpc_sweep_other");
  std::filesystem::remove(journal);
  RunOptions o;
  o.journal = journal;
  o.fingerprint = "sweep A";
  ASSERT_TRUE(RunJobs(Keys(3), Square, o));
  o.fingerprint = "sweep B";
  auto other = RunJobs(Keys(3), Square, o);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("belongs to another sweep"), std::string::npos) << other.error().message;
  o.fingerprint = "sweep A";
  auto more = RunJobs(Keys(4), Square, o);  // same fingerprint, another grid size
  ASSERT_FALSE(more);
  {
    std::ofstream out(journal, std::ios::trunc);
    out << "not a journal\n";
  }
  auto garbage = RunJobs(Keys(3), Square, o);
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("is not a sweep journal"), std::string::npos);
  std::filesystem::remove(journal);
}

TEST(SweepRunner, DiscardedJobsAreRunAgain) {
  const std::string journal = TempPath("ipomdpc_sweep_discard");
  std::filesystem::remove(journal);
  RunOptions o;
  o.journal = journal;
  o.fingerprint = "d";
  auto first = RunJobs(Keys(4), [](size_t i) {
    Outcome out = Square(i);
    out.discard = i == 2;  // cut by Ctrl-C
    return out;
  }, o);
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->done[2]);
  EXPECT_TRUE(first->stopped);
  std::vector<int> calls(4, 0);
  auto second = RunJobs(Keys(4), [&](size_t i) { ++calls[i]; return Square(i); }, o);
  ASSERT_TRUE(second);
  EXPECT_EQ(calls, (std::vector<int>{0, 0, 1, 0}));
  std::filesystem::remove(journal);
}

}  // namespace
}  // namespace ipomdpc::sweep
