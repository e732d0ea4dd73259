#include "driver/solver_flags.hpp"

#include "core/progress.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::driver {

solve::SolverOptions SolverFlags::Options() const {
  solve::SolverOptions o = options;
  if (horizon >= 0) o.horizon = horizon;
  if (time_limit >= 0) o.time_limit = time_limit;
  if (max_nodes >= 0) o.controller.max_nodes = max_nodes;
  if (restarts >= 0) o.controller.nlp.restarts = restarts;
  o.progress = !quiet && (progress || core::Progress::StderrIsTerminal());
  return o;
}

std::optional<double> SolverFlags::MergeTolerance() const {
  if (merge_tolerance < 0) return std::nullopt;
  return merge_tolerance;
}

void AddSolverFlags(CLI::App* cmd, SolverFlags& f) {
  solve::SolverOptions& o = f.options;
  std::string names;
  for (const auto& n : solve::SolverNames()) names += (names.empty() ? "" : "|") + n;
  cmd->add_option("--solver", o.solver, "Solver: " + names + " (default: by model size)")
      ->check(CLI::IsMember(solve::SolverNames()));
  cmd->add_option("--horizon", f.horizon, "Finite horizon: exactly N backups (default: the model's, else to convergence)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--epsilon", o.exact.epsilon,
                  "Exact solvers' stopping rule: converge when the weak bound <= E(1-gamma)/(2 gamma) "
                  "(pomdp-solve's stop_delta)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--precision", o.point.precision, "Point-based solvers: target gap at the start belief")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-limit", f.time_limit,
                  "Stop after S seconds in all (the solver a little earlier) with the best result so far")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o.seed, "Root seed for randomized solvers")->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0: all cores); results never depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--kernels", o.point.kernels,
                  "Point-based solvers on a model with factors (.ipomdp): auto (factored T w, FIB and belief "
                  "updates where the operation counts say they are faster; info prints the choice), flat or factored")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "flat", "factored"}));
  cmd->add_option("--lp", o.exact.lp,
                  "LP back end for pruning: auto (dense up to 64 states, else clp), clp (COIN-OR CLP), dense (own "
                  "small simplex) or exact (CGAL, exact arithmetic)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "clp", "dense", "exact"}));
  cmd->add_option("--prune-tolerance", o.exact.prune_tolerance, "Pruning tolerance (LP margin and pointwise dominance)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-nodes", f.max_nodes,
                  "Controller solvers: node budget (default: " + std::to_string(o.controller.bpi_max_nodes) +
                      " for bpi, " + std::to_string(o.controller.nlp_max_nodes) + " for nlp)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--restarts", f.restarts,
                  "nlp: restarts (default: " + std::to_string(o.controller.nlp.restarts) + ")")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--merge-tolerance", f.merge_tolerance,
                  "Merge policy-graph nodes (same action) whose value vectors differ by at most V (max norm); "
                  "the exact value lost is reported")
      ->type_name("V")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--progress", f.progress, "Progress lines on stderr even when it is not a terminal");
  cmd->add_flag("-q,--quiet", f.quiet, "No progress lines");
  cmd->add_flag("--nlp-derivative-test", o.controller.nlp.derivative_test,
                "Debugging: Ipopt's second-order derivative check in every nlp run (printed on stdout)");
}

}  // namespace ipomdpc::driver
