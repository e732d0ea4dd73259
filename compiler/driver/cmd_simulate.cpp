// `ipomdpc simulate MODEL --policy FILE [--runs N] [--steps T] [--seed S] [--threads K] [--json]`
// Monte Carlo discounted return of a policy graph (.json graph, pomdp-solve .pg) or an
// alpha-vector policy (.json vectors, pomdp-solve .alpha, SARSOP .policy; belief tracking), with a 95% confidence
// interval. The same seed gives the same numbers for every --threads. For a graph, the exact
// values (infinite horizon, and over exactly T steps) are printed beside it.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/validators.hpp"
#include "ir/model.hpp"
#include "core/evaluate.hpp"
#include "policy/policy_file.hpp"
#include "policy/simulate.hpp"

namespace ipomdpc::driver {
namespace {

struct SimulateCommand {
  ModelFlags model;
  std::string policy_path;
  policy::SimulateOptions sim;
  bool json = false;
};

int Run(SimulateCommand& c) {
  int exit_code = kExitOk;
  auto model = LoadForCommand(c.model, &exit_code);
  if (!model) return exit_code;
  auto pol = policy::ReadPolicyFile(c.policy_path, *model);
  if (!pol) return ReportError(pol.error());
  auto res = pol->is_graph ? policy::Simulate(*model, pol->graph, c.sim)
                           : policy::Simulate(*model, pol->vectors, c.sim);
  if (!res) return ReportError(res.error());
  std::optional<double> exact, exact_steps;
  if (pol->is_graph) {
    if (auto ev = core::Evaluate(*model, pol->graph)) exact = ev->value_at_start;
    core::EvaluateOptions fo;
    fo.horizon = c.sim.steps;
    if (auto ev = core::Evaluate(*model, pol->graph, fo)) exact_steps = ev->value_at_start;
  }
  if (c.json) {
    nlohmann::ordered_json j;
    j["model"] = model->name;
    j["model_hash"] = ir::ModelHash(*model);
    j["policy"] = c.policy_path;
    j["policy_kind"] = pol->is_graph ? "graph" : "alpha";
    if (pol->is_graph) j["nodes"] = pol->graph.num_nodes();
    j["runs"] = res->runs;
    j["steps"] = res->steps;
    j["seed"] = c.sim.seed;
    j["mean"] = res->mean;
    j["stddev"] = res->stddev;
    j["ci95"] = {res->ci_low, res->ci_high};
    if (exact) j["exact_value"] = *exact;
    if (exact_steps) j["exact_value_steps"] = *exact_steps;
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
  } else {
    std::string s =
        fmt::format("{}: {} policy, {} runs of {} steps, seed {}\n", model->name,
                    pol->is_graph ? fmt::format("graph ({} nodes)", pol->graph.num_nodes()) : "alpha-vector",
                    res->runs, res->steps, c.sim.seed);
    s += fmt::format("mean discounted return {:.6f}, 95% CI [{:.6f}, {:.6f}], stddev {:.6f}\n", res->mean,
                     res->ci_low, res->ci_high, res->stddev);
    if (exact) s += fmt::format("exact value at the start belief {:.6f}", *exact);
    if (exact_steps) s += fmt::format(" ({:.6f} over {} steps)", *exact_steps, res->steps);
    if (exact) s += "\n";
    std::fputs(s.c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto c = std::make_shared<SimulateCommand>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "Monte Carlo return of a policy with a 95% confidence interval");
  cmd->add_option("--policy", c->policy_path,
                  "Policy: .json (graph or alpha vectors), .alpha, .pg (with its .alpha) or SARSOP .policy")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--runs", c->sim.runs, "Number of runs")->capture_default_str()->check(Positive(true));
  cmd->add_option("--steps", c->sim.steps, "Steps per run")
      ->capture_default_str()
      ->check(NonNegative(true));
  cmd->add_option("--seed", c->sim.seed, "Root seed (run i uses a seed derived from it)")
      ->capture_default_str();
  cmd->add_option("--threads", c->sim.threads, "Worker threads (0: all cores); results do not depend on it")
      ->capture_default_str()
      ->check(NonNegative(true));
  cmd->add_flag("--json", c->json, "Print JSON");
  AddModelFlags(cmd, c->model, "model");
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
