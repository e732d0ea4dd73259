#include "pipeline/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "pipeline/pipeline.hpp"
#include "solve/point/bounds.hpp"

namespace ipomdpc::pipeline {

namespace {
// Relative margin within which a value that meets its bound counts as proven (the search's own).
constexpr double kProvenTolerance = 1e-9;
}  // namespace

diag::Expected<std::vector<ParetoPoint>> ParetoFront(const ir::Model& m, std::vector<int> budgets,
                                                     const solve::SolverOptions& base, const ParetoOptions& popts) {
  std::sort(budgets.begin(), budgets.end());
  budgets.erase(std::unique(budgets.begin(), budgets.end()), budgets.end());
  std::vector<ParetoPoint> out;
  core::PolicyGraph best_graph;
  double best_value = -std::numeric_limits<double>::infinity();
  std::string best_solver;
  bool bnb_finishes = popts.use_bnb;  // until a search does not finish within its limit
  std::optional<double> fib;          // the fast informed bound at b0, when needed
  std::optional<double> upper;        // the search's upper bound on V*(b0), once it ran
  for (int n : budgets) {
    if (n < 1) return diag::Error("node budgets must be at least 1");
    // BPI, the search and the NLP share the budget's limit: the search gets kParetoBnbShare of
    // what BPI left (at most popts.bnb_time_limit), the NLP the rest.
    const core::StopControl stop(popts.time_limit_per_point);
    Options o;
    o.solver = base;
    o.solver.time_limit.reset();
    o.solver.controller.max_nodes = n;
    o.solver.controller.nlp.restarts = popts.nlp_restarts;
    o.budget = &stop;
    ParetoPoint p;
    p.max_nodes = n;
    // A certified graph replaces the best so far when it is worth more (beyond rounding: on a tie
    // the smaller, earlier graph stays).
    auto consider = [&](const Result& r) -> std::optional<diag::Diagnostic> {
      if (!r.certified->certified_value)
        return diag::Error(r.solver + " with " + std::to_string(n) + " nodes: " + r.certified->notes);
      const double v = *r.certified->certified_value;
      if (best_graph.num_nodes() == 0 || v > best_value + kProvenTolerance * std::max(1.0, std::abs(best_value))) {
        best_value = v;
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
    if (!bpi->complete) p.complete = false;
    if (bnb_finishes && !core::StopControl::Interrupted()) {
      // Seeded with the best graph so far (at most n nodes: minimized, from this budget or a
      // smaller one), on its share of the limit.
      std::optional<double> bnb_limit = popts.bnb_time_limit;
      if (stop.HasDeadline()) {
        const double share = std::max(0.0, stop.Remaining()) * (popts.use_nlp ? kParetoBnbShare : 1.0);
        bnb_limit = std::min(bnb_limit.value_or(share), share);
      }
      const core::StopControl bstop(bnb_limit);
      Options b = o;
      b.budget = &bstop;
      b.solver.solver = "bnb";
      b.solver.controller.warm_start = std::make_shared<const core::PolicyGraph>(best_graph);
      auto bnb = Run(m, b);
      if (!bnb) return bnb.take_error();
      if (auto e = consider(*bnb)) return *e;
      p.optimal = bnb->solved.stats.converged;
      p.bound = bnb->solved.stats.controller_bound.value_or(best_value);
      p.bound_source = "bnb";
      if (bnb->solved.stats.upper) upper = std::min(upper.value_or(*bnb->solved.stats.upper), *bnb->solved.stats.upper);
      if (!p.optimal) bnb_finishes = false;
      if (bnb->cut == Cut::kInterrupt) p.complete = false;
    }
    if (p.bound_source.empty() && upper) {
      p.bound = *upper;
      p.bound_source = "sawtooth";
    }
    // The fast informed bound holds for every policy: it replaces a looser bound (a search cut
    // before its upper bound was tightened).
    if (!fib) fib = solve::point::ComputeInitialBounds(m).fib;
    if (p.bound_source.empty() || *fib < p.bound) {
      p.bound = *fib;
      p.bound_source = "fib";
    }
    if (popts.use_nlp && !stop.ShouldStop()) {
      o.solver.solver = "nlp";
      o.solver.controller.warm_start = std::make_shared<const core::PolicyGraph>(best_graph);
      auto nlp = Run(m, o);
      if (!nlp) return nlp.take_error();
      if (!nlp->complete) p.complete = false;
      if (!nlp->solved.stats.from_warm_start)
        if (auto e = consider(*nlp)) return *e;
    }
    p.bound = std::max(p.bound, best_value);
    p.nodes = best_graph.num_nodes();
    p.value = best_value;
    p.solver = best_solver;
    p.seconds = stop.Elapsed();
    p.graph = best_graph;
    out.push_back(std::move(p));
    if (core::StopControl::Interrupted()) break;
  }
  // A graph found at a larger budget that fits a smaller one (the NLP at 6 nodes may find a
  // 4-node graph better than budget 4's) is that budget's point too.
  for (auto& p : out)
    for (const auto& q : out)
      if (q.nodes <= p.max_nodes && q.value > p.value + kProvenTolerance * std::max(1.0, std::abs(p.value))) {
        p.value = q.value;
        p.nodes = q.nodes;
        p.graph = q.graph;
        p.solver = q.solver;
        p.bound = std::max(p.bound, p.value);
      }
  // A value that reaches an upper bound on every policy (sawtooth, fib) is optimal outright.
  for (auto& p : out)
    if (p.value >= p.bound - kProvenTolerance * std::max(1.0, std::abs(p.value))) p.optimal = true;
  return out;
}

}  // namespace ipomdpc::pipeline
