#pragma once
// Cooperative stopping for long work: a wall-clock deadline (--time-limit) and Ctrl-C.
// Solvers poll ShouldStop() between units of work and return their best complete result.

#include <atomic>
#include <chrono>
#include <optional>

namespace ipomdpc::core {

class StopControl {
 public:
  using Clock = std::chrono::steady_clock;
  StopControl() : start_(Clock::now()) {}
  explicit StopControl(std::optional<double> time_limit_seconds) : StopControl(Clock::now(), time_limit_seconds) {}
  /// A limit counted from `start` (e.g. when the command started, so that loading counts too).
  StopControl(Clock::time_point start, std::optional<double> time_limit_seconds) : start_(start) {
    if (time_limit_seconds) deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(*time_limit_seconds));
  }
  /// A control that stops at its deadline only: the work after the solver (extraction,
  /// certification) runs on after the first Ctrl-C, which stopped the solver; the second one
  /// ends the process (InstallSignalHandler).
  static StopControl DeadlineOnly(Clock::time_point start, std::optional<double> time_limit_seconds) {
    StopControl s(start, time_limit_seconds);
    s.heeds_interrupt_ = false;
    return s;
  }
  bool ShouldStop() const { return (heeds_interrupt_ && Interrupted()) || TimedOut(); }
  bool HeedsInterrupt() const { return heeds_interrupt_; }
  /// What stopped work polling `stop` (null: none given): "an interrupt" or "the time limit".
  static const char* CauseOf(const StopControl* stop) {
    return (!stop || stop->heeds_interrupt_) && Interrupted() ? "an interrupt" : "the time limit";
  }
  bool TimedOut() const { return deadline_ && Clock::now() >= *deadline_; }
  bool HasDeadline() const { return deadline_.has_value(); }
  static bool Interrupted() { return interrupted_.load(std::memory_order_relaxed); }
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  /// Seconds left before the deadline (infinity when there is none).
  double Remaining() const;

  /// Installs a SIGINT handler that sets the interrupted flag (a second Ctrl-C kills as usual).
  static void InstallSignalHandler();
  static void Interrupt() { interrupted_.store(true); }  // for tests and the handler
  static void ResetInterrupt() { interrupted_.store(false); }

 private:
  Clock::time_point start_;
  std::optional<Clock::time_point> deadline_;
  bool heeds_interrupt_ = true;
  static std::atomic<bool> interrupted_;
};

}  // namespace ipomdpc::core
