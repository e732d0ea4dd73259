#include "core/stop.hpp"

#include <csignal>
#include <limits>

namespace ipomdpc::core {

std::atomic<bool> StopControl::interrupted_{false};

double StopControl::Remaining() const {
  if (!deadline_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(*deadline_ - Clock::now()).count();
}

namespace {
extern "C" void OnSigint(int) {
  StopControl::Interrupt();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process
}
}  // namespace

void StopControl::InstallSignalHandler() { std::signal(SIGINT, OnSigint); }

}  // namespace ipomdpc::core
