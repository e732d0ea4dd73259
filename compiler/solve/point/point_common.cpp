#include "solve/point/point_common.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::point {

double TrialEpsilon(double gap, double precision, int trial) {
  static const std::vector<double> ratios = [] {
    std::vector<double> r;
    if (const char* e = std::getenv("IPOMDPC_TRIAL_RATIO")) {
      std::string s(e);
      size_t pos = 0;
      while (pos < s.size()) {
        size_t end = s.find(',', pos);
        if (end == std::string::npos) end = s.size();
        r.push_back(std::atof(s.substr(pos, end - pos).c_str()));
        pos = end + 1;
      }
    }
    if (r.empty()) r = {0.7, 0.35};
    return r;
  }();
  return std::max(precision, ratios[static_cast<size_t>(trial) % ratios.size()] * gap);
}

bool FinishReserve::OutOfTime(const StopControl& stop, size_t vectors) {
  if (stop.ShouldStop()) return true;
  if (!seconds_ || !stop.HasDeadline()) return false;
  if (stop.Remaining() >= seconds_(static_cast<int64_t>(vectors))) return false;
  hit_ = true;
  return true;
}

int PointThreads(const SolverOptions& opts) {
  return ResolveThreads(opts.threads);
}

std::optional<diag::Diagnostic> CheckPointModel(const ir::Model& m) {
  if (!(m.discount < 1.0))
    return diag::Error("the point-based solvers need a discount below 1 (model '" + m.name +
                       "' has " + ir::FormatDouble(m.discount) + ")");
  if (m.num_states() == 0 || m.num_actions() == 0 || m.num_observations() == 0)
    return diag::Error("model '" + m.name + "' has no states, actions or observations");
  return std::nullopt;
}

}  // namespace ipomdpc::solve::point
