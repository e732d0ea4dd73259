#include "driver/solver_flags.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "core/progress.hpp"
#include "driver/commands.hpp"
#include "driver/validators.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::driver {

std::optional<double> TimeLimitFromFlag(double given) {
  if (given < 0) return solve::kDefaultTimeLimitSeconds;
  if (given == 0) return std::nullopt;
  return given;
}

solve::SolverOptions SolverFlags::Options() const {
  solve::SolverOptions o = options;
  if (horizon >= 0) o.horizon = horizon;
  if (auto limit = TimeLimitFromFlag(time_limit)) o.time_limit = limit;
  if (max_nodes >= 0) o.controller.max_nodes = max_nodes;
  if (restarts >= 0) o.controller.nlp.restarts = restarts;
  o.progress = !quiet && (progress || core::Progress::StderrIsTerminal());
  return o;
}

std::optional<double> SolverFlags::MergeTolerance() const {
  if (merge_tolerance <= 0) return std::nullopt;
  return merge_tolerance;
}

std::string SolverFlags::DefaultsNote(const std::string& solver) const {
  const bool default_solver = options.solver.empty(), default_limit = time_limit < 0;
  if (quiet || (!default_solver && !default_limit)) return "";
  std::string s = "ipomdpc: note: ";
  if (default_solver) s += "solver " + solver + " (the default; --solver to choose)";
  if (default_solver && default_limit) s += ", ";
  if (default_limit)
    s += fmt::format("time limit {} s (the default; --time-limit S to change, 0 for none)",
                     solve::kDefaultTimeLimitSeconds);
  return s + "\n";
}

int ReportCut(const SolverFlags& f, const pipeline::Result& r, const ir::Model& m, const std::string& what) {
  if (r.complete) return kExitOk;
  const double sense = m.values == ir::Values::kCost ? -1 : 1;
  std::string cause;
  if (r.cut == pipeline::Cut::kInterrupt) {
    cause = "interrupted (Ctrl-C)";
  } else if (f.time_limit < 0) {
    cause = fmt::format("cut by the default time limit ({} s; --time-limit S for more, 0 for none)",
                        solve::kDefaultTimeLimitSeconds);
  } else {
    cause = fmt::format("cut by --time-limit {}", ir::FormatDouble(f.time_limit));
  }
  std::string worth;
  if (r.certified && r.certified->certified_value)
    worth = "its policy graph is certified (exact value " + ir::FormatDouble(sense * *r.certified->certified_value) +
            " at the start belief) but the solver had not finished";
  else if (r.certified && r.certified->value_bounds)
    worth = "its policy graph's value was not evaluated to the end (it lies in [" +
            ir::FormatDouble(std::min(sense * r.certified->value_bounds->first, sense * r.certified->value_bounds->second)) +
            ", " +
            ir::FormatDouble(std::max(sense * r.certified->value_bounds->first, sense * r.certified->value_bounds->second)) +
            "])";
  else
    worth = "no certified value";
  std::fprintf(stderr, "ipomdpc: warning: the run was %s: %s; %s\n", cause.c_str(), worth.c_str(),
               f.write_partial ? (what + " written as asked (--write-partial), marked partial").c_str()
                               : (what + " not written (--write-partial writes a partial result)").c_str());
  return r.cut == pipeline::Cut::kInterrupt ? kExitInterrupted : kExitPartial;
}

void AddSolverFlags(CLI::App* cmd, SolverFlags& f) {
  solve::SolverOptions& o = f.options;
  std::string names;
  for (const auto& n : solve::SolverNames()) names += (names.empty() ? "" : "|") + n;
  cmd->add_option("--solver", o.solver, "Solver: " + names + " (default: " + solve::DefaultSolverName() + ")")
      ->check(OneOf("solver", solve::SolverNames()));
  cmd->add_option("--horizon", f.horizon, "Finite horizon: exactly N backups (default: the model's, else to convergence)")
      ->check(NonNegative(true));
  cmd->add_option("--epsilon", o.exact.epsilon,
                  "Exact solvers' stopping rule: converge when the weak bound <= E(1-gamma)/(2 gamma) "
                  "(pomdp-solve's stop_delta)")
      ->capture_default_str()
      ->check(Positive());
  cmd->add_option("--precision", o.point.precision, "Point-based solvers: target gap at the start belief")
      ->capture_default_str()
      ->check(Positive());
  cmd->add_option("--time-limit", f.time_limit,
                  fmt::format("Stop after S seconds in all (the solver a little earlier) with the best result so far "
                              "(default {}; 0: no limit). A run cut short exits with status 3 and writes its "
                              "outputs only with --write-partial",
                              solve::kDefaultTimeLimitSeconds))
      ->check(NonNegative());
  cmd->add_option("--seed", o.seed, "Root seed for randomized solvers")->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0: all cores); results never depend on it")
      ->capture_default_str()
      ->check(NonNegative(true));
  cmd->add_option("--kernels", o.point.kernels,
                  "Point-based solvers on a model with factors (.ipomdp): auto (factored T w, FIB and belief "
                  "updates where the operation counts say they are faster; info prints the choice), flat or factored")
      ->capture_default_str()
      ->check(OneOf("kernel choice", {"auto", "flat", "factored"}));
  cmd->add_option("--lp", o.exact.lp,
                  "LP back end for pruning: auto (dense up to 64 states, else clp), clp (COIN-OR CLP), dense (own "
                  "small simplex) or exact (CGAL, exact arithmetic)")
      ->capture_default_str()
      ->check(OneOf("LP back end", {"auto", "clp", "dense", "exact"}));
  cmd->add_option("--prune-tolerance", o.exact.prune_tolerance, "Pruning tolerance (LP margin and pointwise dominance)")
      ->capture_default_str()
      ->check(NonNegative());
  cmd->add_option("--max-nodes", f.max_nodes,
                  "Controller solvers: node budget (default: " + std::to_string(o.controller.bpi_max_nodes) +
                      " for bpi, " + std::to_string(o.controller.nlp_max_nodes) + " for nlp, " +
                      std::to_string(o.controller.bnb_max_nodes) + " for bnb)")
      ->check(Positive(true));
  cmd->add_option("--restarts", f.restarts,
                  "nlp: restarts (default: " + std::to_string(o.controller.nlp.restarts) + ")")
      ->check(Positive(true));
  cmd->add_option("--merge-tolerance", f.merge_tolerance,
                  "Merge policy-graph nodes (same action) whose value vectors differ by at most V (max norm); "
                  "the exact value lost is reported (default: a point-based solver's graph within its final "
                  "gap at the start belief; 0: keep the graph whole)")
      ->type_name("V")
      ->check(NonNegative());
  cmd->add_flag("--write-partial", f.write_partial,
                "Write the outputs of a run cut short by the time limit or Ctrl-C too (its best certified policy; "
                "the exit status is still 3 or 130)");
  cmd->add_flag("--progress", f.progress, "Progress lines on stderr even when it is not a terminal");
  cmd->add_flag("-q,--quiet", f.quiet, "No progress lines");
  cmd->add_flag("--nlp-derivative-test", o.controller.nlp.derivative_test,
                "Debugging: Ipopt's second-order derivative check in every nlp run (printed on stdout)");
}

}  // namespace ipomdpc::driver
