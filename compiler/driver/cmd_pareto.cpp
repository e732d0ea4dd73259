// `ipomdpc pareto MODEL [--max-nodes 1,2,4,8,16] [--no-nlp] [--time-limit S] [--seed S] [--json] [--timing]`
// Certified value against node budget (pipeline/pareto.hpp): the curve a firmware
// engineer with a flash budget needs. JSON: a list of objects
//   {"max_nodes": N, "nodes": N, "graph_nodes": n, "value": v, "solver": "bpi"|"nlp",
//    "bpi_stochastic_value": w}
// where "nodes" is the budget N and "graph_nodes" the minimized graph's actual node count. The
// output is byte-identical across runs (without --time-limit, whose cut depends on the machine);
// wall-clock seconds per budget only with --timing ("seconds", and a column in the table).

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/progress.hpp"
#include "core/stop.hpp"
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/validators.hpp"
#include "pipeline/pareto.hpp"

namespace ipomdpc::driver {
namespace {

struct ParetoCommand {
  ModelFlags model;
  std::vector<int> budgets{1, 2, 4, 8, 16};
  bool no_nlp = false, json = false, progress = false, timing = false;
  double time_limit = -1;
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
  po.nlp_restarts = c.restarts;
  if (c.time_limit >= 0) po.time_limit_per_point = c.time_limit;
  auto pts = pipeline::ParetoFront(*model, c.budgets, so, po);
  if (!pts) return ReportError(pts.error());
  if (c.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& p : *pts) {
      nlohmann::ordered_json e = {
          {"max_nodes", p.max_nodes}, {"nodes", p.max_nodes},
          {"graph_nodes", p.nodes},   {"value", p.value},
          {"solver", p.solver},       {"bpi_stochastic_value", p.bpi_stochastic_value}};
      if (c.timing) e["seconds"] = p.seconds;
      j.push_back(std::move(e));
    }
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
  } else {
    std::string s =
        fmt::format("{}: certified value (exact, deterministic graph) by node budget\n", model->name);
    s += fmt::format("{:>9} {:>11} {:>14} {:>7}{}\n", "max-nodes", "graph-nodes", "value", "solver",
                     c.timing ? fmt::format(" {:>9}", "seconds") : "");
    for (const auto& p : *pts)
      s += fmt::format("{:>9} {:>11} {:>14.6f} {:>7}{}\n", p.max_nodes, p.nodes, p.value, p.solver,
                       c.timing ? fmt::format(" {:>9.2f}", p.seconds) : "");
    std::fputs(s.c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace

void AddParetoCommand(CLI::App& app) {
  auto c = std::make_shared<ParetoCommand>();
  CLI::App* cmd =
      app.add_subcommand("pareto", "Certified value against policy-graph node budget (BPI + controller NLP)");
  cmd->add_option("--max-nodes", c->budgets, "Node budgets, comma-separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(Positive(true));
  cmd->add_flag("--no-nlp", c->no_nlp, "Bounded policy iteration only (no Ipopt refinement)");
  cmd->add_option("--restarts", c->restarts, "NLP restarts per budget")
      ->capture_default_str()
      ->check(Positive(true));
  cmd->add_option("--time-limit", c->time_limit, "Seconds per budget (best result so far when reached)")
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
