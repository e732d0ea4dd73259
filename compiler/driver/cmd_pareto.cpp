// `ipomdpc pareto MODEL [--max-nodes 1,2,4,8,16] [--no-nlp] [--no-bnb] [--time-limit S]
//                 [--bnb-time-limit S] [--seed S] [--json] [--timing]`
// Certified value against node budget (pipeline/pareto.hpp): the curve a firmware engineer with
// a flash budget needs, with what is proven. JSON: a list of objects
//   {"max_nodes": N, "nodes": N, "graph_nodes": n, "value": v, "solver": "bpi"|"bnb"|"nlp",
//    "optimal": bool, "bound": u, "bound_source": "bnb"|"sawtooth"|"fib", "complete": bool,
//    "bpi_stochastic_value": w}
// where "nodes" is the budget N, "graph_nodes" the minimized graph's actual node count, "optimal"
// whether the branch and bound proved v the best value of a deterministic controller of at most N
// nodes, "bound" a value no such controller exceeds. Each budget has a time limit (default
// solve::kDefaultTimeLimitSeconds for BPI, the search and the NLP together); a budget whose BPI
// or NLP it cut makes the exit status 3 (130 for Ctrl-C). The output is
// byte-identical across runs when no limit cut anything (the search's included: its cut shows as
// "optimal": false); wall-clock seconds per budget only with --timing ("seconds", and a column
// in the table).

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/progress.hpp"
#include "core/stop.hpp"
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/solver_flags.hpp"
#include "driver/validators.hpp"
#include "pipeline/pareto.hpp"

namespace ipomdpc::driver {
namespace {

struct ParetoCommand {
  ModelFlags model;
  std::vector<int> budgets{1, 2, 4, 8, 16};
  bool no_nlp = false, no_bnb = false, json = false, progress = false, timing = false;
  double time_limit = -1;      ///< not given: solve::kDefaultTimeLimitSeconds; 0: none
  double bnb_time_limit = 0;   ///< 0: no cap of its own (its share of --time-limit)
  uint64_t seed = 1;
  int restarts = solve::kParetoNlpRestarts;
};

int Run(ParetoCommand& c) {
  int exit_code = kExitOk;
  auto model = LoadForCommand(c.model, &exit_code);
  if (!model) return exit_code;
  core::StopControl::InstallSignalHandler();
  solve::SolverOptions so;
  so.seed = c.seed;
  so.progress = c.progress || core::Progress::StderrIsTerminal();
  pipeline::ParetoOptions po;
  po.use_nlp = !c.no_nlp;
  po.use_bnb = !c.no_bnb;
  po.nlp_restarts = c.restarts;
  po.time_limit_per_point = TimeLimitFromFlag(c.time_limit);
  if (c.bnb_time_limit > 0) po.bnb_time_limit = c.bnb_time_limit;
  auto pts = pipeline::ParetoFront(*model, c.budgets, so, po);
  if (!pts) return ReportError(pts.error());
  if (c.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& p : *pts) {
      nlohmann::ordered_json e = {{"max_nodes", p.max_nodes},
                                  {"nodes", p.max_nodes},
                                  {"graph_nodes", p.nodes},
                                  {"value", p.value},
                                  {"solver", p.solver},
                                  {"optimal", p.optimal},
                                  {"bound", p.bound},
                                  {"bound_source", p.bound_source},
                                  {"complete", p.complete},
                                  {"bpi_stochastic_value", p.bpi_stochastic_value}};
      if (c.timing) e["seconds"] = p.seconds;
      j.push_back(std::move(e));
    }
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
  } else {
    std::string s =
        fmt::format("{}: certified value (exact, deterministic graph) by node budget\n", model->name);
    s += fmt::format("{:>9} {:>11} {:>14} {:>7} {:>8} {:>14} {:>8}{}\n", "max-nodes", "graph-nodes", "value",
                     "solver", "optimal", "bound", "from", c.timing ? fmt::format(" {:>9}", "seconds") : "");
    for (const auto& p : *pts)
      s += fmt::format("{:>9} {:>11} {:>14.6f} {:>7} {:>8} {:>14.6f} {:>8}{}{}\n", p.max_nodes, p.nodes, p.value,
                       p.solver, p.optimal ? "yes" : "no", p.bound, p.bound_source,
                       c.timing ? fmt::format(" {:>9.2f}", p.seconds) : "", p.complete ? "" : "  (cut)");
    s += "optimal: proven best among deterministic controllers of at most max-nodes nodes (branch and bound); "
         "bound: none of them is worth more (from: bnb, the search; sawtooth or fib, an upper bound on every "
         "policy)\n";
    std::fputs(s.c_str(), stdout);
  }
  if (core::StopControl::Interrupted()) {
    std::fputs("ipomdpc: warning: interrupted (Ctrl-C): the budgets printed are certified, the last one "
               "is not complete\n",
               stderr);
    return kExitInterrupted;
  }
  for (const auto& p : *pts)
    if (!p.complete) {
      std::fputs(fmt::format("ipomdpc: warning: the time limit ({}) cut budget {}: its point is certified but "
                             "BPI or the NLP had not finished\n",
                             c.time_limit < 0 ? fmt::format("the default {} s per budget; --time-limit S for more, "
                                                            "0 for none",
                                                            solve::kDefaultTimeLimitSeconds)
                                              : "--time-limit " + ir::FormatDouble(c.time_limit),
                             p.max_nodes)
                     .c_str(),
                 stderr);
      return kExitPartial;
    }
  return kExitOk;
}

}  // namespace

void AddParetoCommand(CLI::App& app) {
  auto c = std::make_shared<ParetoCommand>();
  CLI::App* cmd =
      app.add_subcommand("pareto",
                         "Certified value against policy-graph node budget (BPI, branch and bound, controller NLP)");
  cmd->add_option("--max-nodes", c->budgets, "Node budgets, comma-separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(Positive(true));
  cmd->add_flag("--no-nlp", c->no_nlp, "No Ipopt refinement (BPI and the branch and bound only)");
  cmd->add_flag("--no-bnb", c->no_bnb,
                "No branch and bound over deterministic controllers (no proof of optimality; bound: the FIB)");
  cmd->add_option("--restarts", c->restarts, "NLP restarts per budget")
      ->capture_default_str()
      ->check(Positive(true));
  cmd->add_option("--time-limit", c->time_limit,
                  fmt::format("Seconds per budget for BPI, the branch and bound ({:.0f}% of what BPI leaves) and "
                              "the NLP together (default {}; 0: none). A budget whose BPI or NLP it cuts is "
                              "certified but the exit status is 3; a search it cuts gives its best controller "
                              "and bound (optimal: no) and the larger budgets skip the search",
                              100 * pipeline::kParetoBnbShare, solve::kDefaultTimeLimitSeconds))
      ->check(NonNegative());
  cmd->add_option("--bnb-time-limit", c->bnb_time_limit,
                  "At most S seconds per budget for the branch and bound (default: its share of --time-limit)")
      ->check(NonNegative());
  cmd->add_option("--seed", c->seed, "Root seed (NLP restarts)")->capture_default_str();
  cmd->add_flag("--progress", c->progress, "Progress lines on stderr even when it is not a terminal");
  cmd->add_flag("--json", c->json, "Print JSON: a list of {nodes, value, ...}");
  cmd->add_flag("--timing", c->timing,
                "Also print wall-clock seconds per budget (output no longer deterministic)");
  AddModelFlags(cmd, c->model, "model");
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
