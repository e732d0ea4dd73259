#include "pipeline/pareto.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "pipeline/pipeline.hpp"

namespace ipomdpc::pipeline {

diag::Expected<std::vector<ParetoPoint>> ParetoFront(const ir::Model& m, std::vector<int> budgets,
                                                     const solve::SolverOptions& base, const ParetoOptions& popts) {
  std::sort(budgets.begin(), budgets.end());
  budgets.erase(std::unique(budgets.begin(), budgets.end()), budgets.end());
  std::vector<ParetoPoint> out;
  core::PolicyGraph best_graph;
  double best_value = -std::numeric_limits<double>::infinity();
  std::string best_solver;
  for (int n : budgets) {
    if (n < 1) return diag::Error("node budgets must be at least 1");
    const core::StopControl stop(popts.time_limit_per_point);
    Options o;
    o.solver = base;
    o.solver.time_limit.reset();
    o.solver.controller.max_nodes = n;
    o.solver.controller.nlp.restarts = popts.nlp_restarts;
    o.budget = &stop;
    ParetoPoint p;
    p.max_nodes = n;
    // A certified graph replaces the best so far when it is worth more.
    auto consider = [&](const Result& r) -> std::optional<diag::Diagnostic> {
      if (!r.certified->certified_value)
        return diag::Error(r.solver + " with " + std::to_string(n) + " nodes: " + r.certified->notes);
      if (*r.certified->certified_value > best_value) {
        best_value = *r.certified->certified_value;
        best_graph = r.certified->graph;
        best_solver = r.solver;
      }
      return std::nullopt;
    };
    o.solver.solver = "bpi";
    auto bpi = Run(m, o);
    if (!bpi) return bpi.take_error();
    p.bpi_stochastic_value = bpi->solved.stats.stochastic_value.value_or(0.0);
    if (auto e = consider(*bpi)) return *e;
    if (popts.use_nlp && !stop.ShouldStop()) {
      o.solver.solver = "nlp";
      o.solver.controller.warm_start = std::make_shared<const core::PolicyGraph>(*bpi->solved.graph);
      auto nlp = Run(m, o);
      if (!nlp) return nlp.take_error();
      if (!nlp->solved.stats.from_warm_start)
        if (auto e = consider(*nlp)) return *e;
    }
    p.nodes = best_graph.num_nodes();
    p.value = best_value;
    p.solver = best_solver;
    p.seconds = stop.Elapsed();
    p.graph = best_graph;
    out.push_back(std::move(p));
    if (core::StopControl::Interrupted()) break;
  }
  return out;
}

}  // namespace ipomdpc::pipeline
