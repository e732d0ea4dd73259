#include "solve/exact/exact_solvers.hpp"

#include "solve/exact/enumeration.hpp"
#include "solve/exact/incremental_pruning.hpp"
#include "solve/exact/mdp.hpp"
#include "solve/exact/value_iteration.hpp"
#include "solve/exact/witness.hpp"

namespace ipomdpc::solve {

namespace {

class ExactSolver final : public Solver {
 public:
  ExactSolver(SolverOptions opts, exact::BackupFn backup)
      : opts_(std::move(opts)), backup_(std::move(backup)) {}
  diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) override {
    return exact::RunValueIteration(m, opts_, stop, backup_);
  }

 private:
  SolverOptions opts_;
  exact::BackupFn backup_;
};

class FullyObservableSolver final : public Solver {
 public:
  explicit FullyObservableSolver(SolverOptions opts) : opts_(std::move(opts)) {}
  diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) override {
    return exact::SolveFullyObservable(m, opts_, stop);
  }

 private:
  SolverOptions opts_;
};

SolverFactory Factory(exact::BackupFn backup) {
  return [backup](const SolverOptions& opts) -> std::unique_ptr<Solver> {
    return std::make_unique<ExactSolver>(opts, backup);
  };
}

}  // namespace

void RegisterExactSolvers(SolverRegistry& registry) {
  registry.emplace_back("incprune", Factory(exact::IncrementalPruningBackup));
  registry.emplace_back("witness", Factory(exact::WitnessBackup));
  registry.emplace_back("enum", Factory(exact::EnumerationBackup));
  registry.emplace_back("mdp", [](const SolverOptions& opts) -> std::unique_ptr<Solver> {
    return std::make_unique<FullyObservableSolver>(opts);
  });
}

}  // namespace ipomdpc::solve
