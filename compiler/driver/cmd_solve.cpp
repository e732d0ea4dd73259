// `ipomdpc solve MODEL --solver S [--horizon N] [--epsilon E] [--time-limit S] [--lp clp|exact]
//                     [--threads N] [--max-nodes N] [--merge-tolerance V] [--json] [-o PREFIX]`
// Runs any registered solver on a model and reports its value function, then the policy stage
// (policy/certify.hpp: extract, minimize, evaluate exactly): the minimized graph's node count and
// its certified value; with --merge-tolerance also the exact value lost by merging. -o writes
// PREFIX.alpha, PREFIX.pg (pomdp-solve's formats, the solver's own vectors) and PREFIX.json.

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "diag/diagnostic.hpp"
#include "driver/commands.hpp"
#include "driver/compile.hpp"
#include "driver/load.hpp"
#include "emit/alpha_writer.hpp"
#include "policy/certify.hpp"
#include "solve/progress.hpp"
#include "solve/solver.hpp"
#include "solve/stop.hpp"
#include "solve/worker_pool.hpp"

namespace ipomdpc::driver {

namespace {

struct SolveCommand {
  std::string model_path;
  LoadOptions load;
  solve::SolverOptions opts;
  int horizon = -1;
  double time_limit = -1;
  int max_nodes = -1;
  double merge_tolerance = -1;
  bool json = false;
  bool progress = false;
  bool quiet = false;
  std::string output_prefix;
};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "|") + x;
  return s;
}

int Run(SolveCommand& c) {
  diag::Sink sink;
  auto model = LoadModel(c.model_path, c.load, sink);
  PrintDiagnostics(sink);
  if (!model) return ReportError(model.error());
  const ir::Model& m = *model;

  solve::SolverOptions opts = c.opts;
  if (opts.solver.empty()) opts.solver = solve::DefaultSolverFor(m);
  if (c.horizon >= 0) opts.horizon = c.horizon;
  if (c.time_limit >= 0) opts.time_limit = c.time_limit;
  if (c.max_nodes >= 0) opts.max_nodes = c.max_nodes;
  opts.progress = !c.quiet && (c.progress || solve::Progress::StderrIsTerminal());

  const bool writes_vectors = !c.output_prefix.empty();
  opts.finish_seconds = [&m, writes_vectors](int64_t vectors) {
    return FinishSecondsEstimate(m, vectors, writes_vectors);
  };
  auto solver = solve::MakeSolver(opts);
  if (!solver) return ReportError(solver.error());
  // As in `compile`: --time-limit bounds solve and policy stage together (driver/compile.hpp).
  const solve::StopControl budget(opts.time_limit);
  std::optional<double> solver_limit = opts.time_limit;
  if (solver_limit) solver_limit = std::max(0.0, *solver_limit - PostSolveReserve(*solver_limit));
  solve::StopControl stop(solver_limit);
  solve::StopControl::InstallSignalHandler();
  auto result = (**solver)(m, stop);
  if (!result) return ReportError(result.error());
  const solve::SolveResult& r = *result;

  // The policy stage: the minimized graph and its exact value at the start belief.
  std::optional<policy::Certified> cert;
  if (!r.value_function.vectors.empty()) {
    policy::CertifyOptions co;
    if (c.merge_tolerance >= 0) co.merge_tolerance = c.merge_tolerance;
    co.eval.horizon = opts.horizon ? opts.horizon : m.horizon;
    co.eval.stop = &budget;
    co.eval.threads = solve::ResolveThreads(opts.threads);
    auto certified = policy::Certify(m, r.value_function, co);
    if (!certified) return ReportError(certified.error());
    // In text mode the summary's "merge:" line below says what Certify's merge note says: the
    // note is left out there, so the merge is reported once.
    std::istringstream notes(certified->notes);
    for (std::string line; std::getline(notes, line);)
      if (c.json || !certified->value_lost || line.rfind("ipomdpc: note: --merge-tolerance ", 0) != 0)
        std::fprintf(stderr, "%s\n", line.c_str());
    cert = std::move(*certified);
  }
  const double sense = m.values == ir::Values::kCost ? -1 : 1;

  if (!c.output_prefix.empty()) {
    const std::pair<std::string, std::string> files[] = {
        {c.output_prefix + ".alpha", emit::WriteAlpha(r.value_function, m)},
        {c.output_prefix + ".pg", emit::WritePolicyGraph(r.value_function)},
        {c.output_prefix + ".json", emit::WriteValueFunctionJson(r, m)},
    };
    for (const auto& [path, text] : files)
      if (auto err = diag::WriteFileAtomically(path, text)) return ReportError(*err);
  }

  if (c.json) {
    nlohmann::ordered_json j = emit::SolveSummaryJson(r, m, true);
    if (cert) {
      // policy_graph_nodes: after minimization (SolveSummaryJson counts the solver's vectors).
      j["policy_graph_nodes"] = cert->graph.num_nodes();
      j["policy_graph_extracted_nodes"] = cert->extracted_nodes;
      j["certified_value"] = cert->certified_value ? nlohmann::ordered_json(sense * *cert->certified_value)
                                                   : nlohmann::ordered_json(nullptr);
      if (cert->value_bounds) {  // evaluation cut by the limit: bounds on the certified value
        const double a = sense * cert->value_bounds->first, b = sense * cert->value_bounds->second;
        j["certified_value_bounds"] = {std::min(a, b), std::max(a, b)};
      }
      if (cert->certified_value) {
        // Gaps in the maximization sense (>= 0 when the solver's claims hold).
        j["value_at_start_minus_certified"] = r.value_function.ValueAt(m.start) - *cert->certified_value;
        if (r.stats.upper) j["upper_minus_certified"] = *r.stats.upper - *cert->certified_value;
      }
      if (cert->value_before_merge || c.merge_tolerance >= 0) {
        j["merge_tolerance"] = c.merge_tolerance;
        j["policy_graph_nodes_before_merge"] = cert->minimized_nodes;
        j["certified_value_before_merge"] = cert->value_before_merge
                                                ? nlohmann::ordered_json(sense * *cert->value_before_merge)
                                                : nlohmann::ordered_json(nullptr);
        j["value_lost_by_merge"] =
            cert->value_lost ? nlohmann::ordered_json(*cert->value_lost) : nlohmann::ordered_json(nullptr);
      }
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    const auto& st = r.stats;
    std::printf("solver:          %s\n", st.solver.c_str());
    if (!r.value_function.vectors.empty())
      std::printf("value at start:  %s\n", ir::FormatDouble(
          (m.values == ir::Values::kCost ? -1 : 1) * r.value_function.ValueAt(m.start)).c_str());
    if (st.lower && st.upper)
      std::printf("bounds:          [%.9g, %.9g], gap %.3g\n", *st.lower, *st.upper, *st.upper - *st.lower);
    std::printf("alpha vectors:   %zu\n", r.value_function.vectors.size());
    if (cert) {
      std::printf("policy graph:    %d nodes minimized (%d extracted)\n", cert->graph.num_nodes(),
                  cert->extracted_nodes);
      if (cert->certified_value)
        std::printf("certified value: %s\n", ir::FormatDouble(sense * *cert->certified_value).c_str());
      if (cert->value_bounds) {
        const double a = sense * cert->value_bounds->first, b = sense * cert->value_bounds->second;
        std::printf("certified value: in [%s, %s] (evaluation cut by the limit)\n",
                    ir::FormatDouble(std::min(a, b)).c_str(), ir::FormatDouble(std::max(a, b)).c_str());
      }
      if (cert->value_lost)
        std::printf("merge:           tolerance %s, %d -> %d nodes, value lost %s\n",
                    ir::FormatDouble(c.merge_tolerance).c_str(), cert->minimized_nodes, cert->graph.num_nodes(),
                    ir::FormatDouble(*cert->value_lost).c_str());
    }
    std::printf("iterations:      %d (%s)\n", st.iterations,
                st.converged ? "converged" : st.timed_out ? "time limit" : st.interrupted ? "interrupted" : "not converged");
    std::printf("residual:        %.3e\n", st.bellman_residual);
    if (!st.lp_backend.empty())
      std::printf("pruning:         lp %s, tolerance %g\n", st.lp_backend.c_str(), st.prune_tolerance);
    std::printf("seconds:         %.3f\n", st.seconds);
  }
  return kExitOk;
}

}  // namespace

void AddSolveCommand(CLI::App& app) {
  auto c = std::make_shared<SolveCommand>();
  CLI::App* cmd = app.add_subcommand("solve", "Solve a model and report its value function (alpha vectors, policy graph)");
  cmd->add_option("model", c->model_path, "Model file (.pomdp/.POMDP or .ipomdp)")->required();
  cmd->add_option("--solver", c->opts.solver, "Solver: " + Join(solve::SolverNames()) + " (default: by model size)")
      ->check(CLI::IsMember(solve::SolverNames()));
  cmd->add_option("--horizon", c->horizon, "Finite horizon: exactly N backups (default: to convergence)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--epsilon", c->opts.epsilon,
                  "Stopping rule: converge when the weak bound <= E(1-gamma)/(2 gamma) (pomdp-solve's stop_delta)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--precision", c->opts.precision, "Point-based solvers: target gap at the start belief")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-limit", c->time_limit, "Stop after S seconds with the last complete result")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lp", c->opts.lp, "LP back end for pruning: auto (dense up to 64 states, else clp), clp (COIN-OR CLP), dense (own small simplex) or exact (CGAL, exact arithmetic)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "clp", "dense", "exact"}));
  cmd->add_option("--prune-tolerance", c->opts.prune_tolerance, "Pruning tolerance (LP margin and pointwise dominance)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", c->opts.threads, "Worker threads (0: all cores); results never depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", c->opts.seed, "Root seed for randomized solvers")->capture_default_str();
  cmd->add_option("--max-nodes", c->max_nodes, "Controller solvers: node budget")->check(CLI::PositiveNumber);
  cmd->add_option("--merge-tolerance", c->merge_tolerance,
                  "Merge policy-graph nodes (same action) whose value vectors differ by at most V (max norm); "
                  "the exact value lost is reported")
      ->type_name("V")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", c->json, "Print the summary as JSON");
  cmd->add_flag("--progress", c->progress, "Progress lines on stderr even when it is not a terminal");
  cmd->add_flag("-q,--quiet", c->quiet, "No progress lines");
  cmd->add_option("-o,--output", c->output_prefix, "Write PREFIX.alpha, PREFIX.pg and PREFIX.json")->type_name("PREFIX");
  AddModelOptions(cmd, c->load);
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
