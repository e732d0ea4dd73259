#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace ipomdpc::core {

bool Progress::StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

void Progress::Report(const std::string& line, bool force) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (!force && printed_ && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  printed_ = true;
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace ipomdpc::core
