#include "solve/options.hpp"

#include <type_traits>

#include "ir/model.hpp"

namespace ipomdpc::solve {

namespace {

// "key=value\n" when `value` differs from `standard`.
template <typename T>
void IfChanged(std::string& t, const char* key, const T& value, const T& standard) {
  if (value == standard) return;
  if constexpr (std::is_floating_point_v<T>)
    t += std::string(key) + "=" + ir::FormatDouble(value) + "\n";
  else
    t += std::string(key) + "=" + std::to_string(value) + "\n";
}

}  // namespace

std::string CanonicalSettings(const SolverOptions& o) {
  std::string t;
  if (o.horizon) t += "horizon=" + std::to_string(*o.horizon) + "\n";
  t += "epsilon=" + ir::FormatDouble(o.exact.epsilon) + "\n";
  t += "precision=" + ir::FormatDouble(o.point.precision) + "\n";
  t += "seed=" + std::to_string(o.seed) + "\n";
  t += "lp=" + o.exact.lp + "\n";
  t += "prune-tolerance=" + ir::FormatDouble(o.exact.prune_tolerance) + "\n";
  if (o.point.trial_ratios != PointOptions{}.trial_ratios) {
    t += "trial-ratios=";
    for (size_t i = 0; i < o.point.trial_ratios.size(); ++i)
      t += (i ? "," : "") + ir::FormatDouble(o.point.trial_ratios[i]);
    t += "\n";
  }
  if (o.point.kernels != PointOptions{}.kernels) t += "kernels=" + o.point.kernels + "\n";
  const ControllerOptions& c = o.controller;
  const ControllerOptions d;
  if (c.max_nodes) t += "max-nodes=" + std::to_string(*c.max_nodes) + "\n";
  // Settings added after the hash was first defined: only when changed, so that a default run
  // keeps the hash it always had.
  IfChanged(t, "bpi-max-nodes", c.bpi_max_nodes, d.bpi_max_nodes);
  IfChanged(t, "nlp-max-nodes", c.nlp_max_nodes, d.nlp_max_nodes);
  IfChanged(t, "bnb-max-nodes", c.bnb_max_nodes, d.bnb_max_nodes);
  IfChanged(t, "bpi-max-iterations", c.bpi.max_iterations, d.bpi.max_iterations);
  IfChanged(t, "bpi-time-share", c.bpi.time_share, d.bpi.time_share);
  IfChanged(t, "bpi-improve-tolerance", c.bpi.improve_tolerance, d.bpi.improve_tolerance);
  IfChanged(t, "bpi-progress-tolerance", c.bpi.progress_tolerance, d.bpi.progress_tolerance);
  IfChanged(t, "bpi-stall-iterations", c.bpi.stall_iterations, d.bpi.stall_iterations);
  IfChanged(t, "bpi-escape-depth", c.bpi.escape_depth, d.bpi.escape_depth);
  IfChanged(t, "bpi-escape-beliefs", c.bpi.escape_beliefs, d.bpi.escape_beliefs);
  IfChanged(t, "bpi-escape-gain-tolerance", c.bpi.escape_gain_tolerance, d.bpi.escape_gain_tolerance);
  IfChanged(t, "polish-rounds", c.polish.rounds, d.polish.rounds);
  IfChanged(t, "grow-beliefs", c.polish.grow_beliefs, d.polish.grow_beliefs);
  IfChanged(t, "grow-candidates", c.polish.grow_candidates, d.polish.grow_candidates);
  IfChanged(t, "nlp-restarts", c.nlp.restarts, d.nlp.restarts);
  IfChanged(t, "nlp-ipopt-max-iterations", c.nlp.ipopt_max_iterations, d.nlp.ipopt_max_iterations);
  IfChanged(t, "nlp-ipopt-tolerance", c.nlp.ipopt_tolerance, d.nlp.ipopt_tolerance);
  IfChanged(t, "nlp-ipopt-mu-init", c.nlp.ipopt_mu_init, d.nlp.ipopt_mu_init);
  IfChanged(t, "nlp-ipopt-bound-push", c.nlp.ipopt_bound_push, d.nlp.ipopt_bound_push);
  IfChanged(t, "nlp-random-peak", c.nlp.random_peak, d.nlp.random_peak);
  IfChanged(t, "nlp-belief-peak", c.nlp.belief_peak, d.nlp.belief_peak);
  IfChanged(t, "nlp-belief-walks-per-node", c.nlp.belief_walks_per_node, d.nlp.belief_walks_per_node);
  return t;
}

}  // namespace ipomdpc::solve
