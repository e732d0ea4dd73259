#include "solve/controller/controller_solvers.hpp"

#include <algorithm>

#include "solve/controller/bnb.hpp"
#include "solve/controller/bpi.hpp"
#include "solve/controller/controller_common.hpp"
#include "solve/controller/nlp_controller.hpp"

namespace ipomdpc::solve {

namespace {

// A controller solver's result: its deterministic graph (with exact values) as it is and as a
// closed value function (node i = vector i).
SolveResult Hand(core::PolicyGraph g, double value, double stochastic_value, const std::string& name,
                 int iterations, const StopControl& stop) {
  SolveResult r;
  Eigen::MatrixXd V(g.num_nodes(), g.values.empty() ? 0 : g.values[0].size());
  for (int n = 0; n < g.num_nodes(); ++n) V.row(n) = g.values[n].transpose();
  r.value_function = controller::ToValueFunction(g, V);
  r.stats.solver = name;
  r.stats.iterations = iterations;
  r.stats.converged = !stop.ShouldStop();
  r.stats.lower = value;
  r.stats.seconds = stop.Elapsed();
  r.stats.interrupted = StopControl::Interrupted();
  // A run both interrupted and past its deadline (the SIGINT came during an uninterruptible step
  // that ended after the limit) was stopped by the user: one reason, as the point solvers give.
  r.stats.timed_out = !r.stats.interrupted && stop.TimedOut();
  r.stats.lp_backend = name == "bpi" ? "clp" : "";
  r.stats.peak_vectors = g.num_nodes();
  r.stats.stochastic_value = stochastic_value;
  r.graph = std::move(g);
  return r;
}

class BpiSolver final : public Solver {
 public:
  explicit BpiSolver(SolverOptions o) : opts_(std::move(o)) {}
  diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) override {
    auto r = controller::RunBpi(m, opts_, stop);
    if (!r) return r.take_error();
    return Hand(std::move(r->deterministic), r->deterministic_value, r->stochastic_value, "bpi", r->iterations,
                stop);
  }

 private:
  SolverOptions opts_;
};

class NlpSolver final : public Solver {
 public:
  explicit NlpSolver(SolverOptions o) : opts_(std::move(o)) {}
  diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) override {
    // Restart 0 starts near bounded policy iteration's controller of the same size (the one
    // given, or a BPI run's); the other restarts near belief-grounded and random deterministic
    // controllers (see nlp_controller.hpp).
    SolverOptions bo = opts_;
    bo.controller.max_nodes = opts_.controller.max_nodes.value_or(opts_.controller.nlp_max_nodes);
    std::shared_ptr<const core::PolicyGraph> warm = opts_.controller.warm_start;
    if (!warm) {
      auto bpi = controller::RunBpi(m, bo, stop);
      if (!bpi) return bpi.take_error();
      warm = std::make_shared<const core::PolicyGraph>(std::move(bpi->deterministic));
    }
    auto r = controller::RunNlp(m, bo, stop, warm.get());
    if (!r) return r.take_error();
    SolveResult out = Hand(std::move(r->deterministic), r->deterministic_value, r->stochastic_value, "nlp",
                           r->restarts, stop);
    out.stats.from_warm_start = r->from_warm_start;
    return out;
  }

 private:
  SolverOptions opts_;
};

class BnbSolver final : public Solver {
 public:
  explicit BnbSolver(SolverOptions o) : opts_(std::move(o)) {}
  diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) override {
    // The first incumbent: the graph given (pareto's best so far), else bounded policy
    // iteration's of the same budget (a good incumbent cuts most of the search: tiger.95 with
    // 7 nodes is not finished after 60 s from none, and is at once from BPI's).
    std::shared_ptr<const core::PolicyGraph> warm = opts_.controller.warm_start;
    if (!warm) {
      SolverOptions bo = opts_;
      bo.controller.max_nodes = opts_.controller.max_nodes.value_or(opts_.controller.bnb_max_nodes);
      auto bpi = controller::RunBpi(m, bo, stop);
      if (!bpi) return bpi.take_error();
      warm = std::make_shared<const core::PolicyGraph>(std::move(bpi->deterministic));
    }
    auto r = controller::RunBnb(m, opts_, stop, warm.get());
    if (!r) return r.take_error();
    SolveResult out = Hand(std::move(r->graph), r->value, r->value, "bnb", static_cast<int>(std::min<int64_t>(
                                                                             r->evaluated, 2'000'000'000)),
                           stop);
    out.stats.converged = r->optimal;
    out.stats.controller_bound = r->upper;
    out.stats.upper = r->policy_upper;
    out.stats.stochastic_value.reset();
    return out;
  }

 private:
  SolverOptions opts_;
};

}  // namespace

void RegisterControllerSolvers(SolverRegistry& registry) {
  registry.emplace_back("bpi", [](const SolverOptions& o) -> std::unique_ptr<Solver> {
    return std::make_unique<BpiSolver>(o);
  });
  registry.emplace_back("nlp", [](const SolverOptions& o) -> std::unique_ptr<Solver> {
    return std::make_unique<NlpSolver>(o);
  });
  registry.emplace_back("bnb", [](const SolverOptions& o) -> std::unique_ptr<Solver> {
    return std::make_unique<BnbSolver>(o);
  });
}

}  // namespace ipomdpc::solve
