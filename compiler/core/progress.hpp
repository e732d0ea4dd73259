#pragma once
// Progress lines on stderr for long work, only when stderr is a terminal (or when forced),
// at most a few lines a second.

#include <chrono>
#include <string>

namespace ipomdpc::core {

class Progress {
 public:
  /// `enabled`: print at all (the driver passes isatty(stderr) or --progress).
  explicit Progress(bool enabled, double min_interval_seconds = 0.25)
      : enabled_(enabled), interval_(min_interval_seconds) {}
  /// Prints `line` unless a line was printed less than the interval ago (`force` overrides).
  void Report(const std::string& line, bool force = false);
  bool enabled() const { return enabled_; }
  static bool StderrIsTerminal();

 private:
  bool enabled_;
  double interval_;
  std::chrono::steady_clock::time_point last_{};
  bool printed_ = false;
};

}  // namespace ipomdpc::core
