#pragma once
// The settings of every solver: the ones all solvers share, then one struct per family, each
// setting named here with its default and nowhere else. CanonicalSettings() renders those that
// change results for the generated header's input hash.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/policy_graph.hpp"

namespace ipomdpc::solve {

/// Exact value iteration: enum, witness, incprune (docs/solvers.md).
struct ExactOptions {
  /// Stopping rule: converged when the weak bound on the Bellman residual is at most
  /// epsilon (1 - gamma) / (2 gamma) (pomdp-solve's stop_delta).
  double epsilon = 1e-9;
  std::string lp = "auto";        ///< pruning LP back end: "auto", "clp", "dense" or "exact" (CGAL)
  double prune_tolerance = 1e-9;  ///< LP margin and pointwise dominance when pruning
  /// Stop (not converged) after an epoch whose set holds more vectors than this (0: no limit):
  /// a bound on the work by a count, the same on every machine, where a time limit is not.
  int64_t max_vectors = 0;
};

/// Point-based solvers: pbvi, perseus, hsvi2, sarsop (docs/point-solvers.md).
struct PointOptions {
  double precision = 1e-3;  ///< target gap between the bounds at the start belief
  /// HSVI2 and SARSOP: trial k aims at trial_ratios[k mod size] times the current gap at b0,
  /// never below `precision` (docs/point-solvers.md, "Trial precision"); empty: every trial
  /// aims at `precision`.
  std::vector<double> trial_ratios = {0.9, 0.6, 0.9, 0.35};
  /// Called after every trial / sweep with (seconds, lower, upper) at the start belief (for
  /// benchmarks: time to a gap, bounds over time). Optional; never changes results.
  std::function<void(double, double, double)> observer;
  /// Seconds the stages after the solver (extraction, evaluation, output) will need for a value
  /// function of this many vectors, as the pipeline estimates them
  /// (pipeline::FinishSecondsEstimate): with a deadline the solver stops that much before it, so
  /// that the whole command keeps its time limit. Optional; does not change results without a
  /// deadline.
  std::function<double(int64_t vectors)> finish_seconds;
  /// "auto", "flat" or "factored": how T_a w, the FIB backup and the belief updates of a model
  /// with factors run (ir/dbn_choice.hpp; docs/point-solvers.md, "Factored models"). The
  /// results agree to rounding.
  std::string kernels = "auto";
  /// Bytes the whole process may hold (--max-memory; 0: no limit). HSVI2 and SARSOP keep their
  /// vectors within it: a vector is added only while the process's resident memory (read each
  /// trial), the vector set's growth and the copies the stages after the solver make of the
  /// vectors fit; when full, SARSOP prunes, and both keep backing up without adding (the upper
  /// bound keeps improving); resident memory past 97% ends the run. Does not change results
  /// away from the limit.
  uint64_t max_memory = 0;
};

/// Bounded policy iteration's schedule (solve/controller/bpi.hpp). Tolerances are relative to
/// the controller's largest |value|.
struct BpiSchedule {
  int max_iterations = 2000;           ///< improvement iterations at most
  double time_share = 0.5;             ///< of a time limit for BPI proper; the deterministic finish gets the rest
  double improve_tolerance = 1e-9;     ///< a node's LP improves it when it lifts the node by more
  double progress_tolerance = 1e-7;    ///< the value at b0 progressed when it rose by more
  int stall_iterations = 3;            ///< iterations without progress before escape nodes are added
  int escape_depth = 4;                ///< escape beliefs: reached from b0 within this many steps,
  int escape_beliefs = 64;             ///< at most this many (plus the LPs' tangent beliefs)
  double escape_gain_tolerance = 1e-7; ///< a backup becomes an escape node when it gains more
};

/// The deterministic local search both controller solvers end with (controller_common.hpp).
struct PolishSchedule {
  int rounds = 30;           ///< Polish: passes over the nodes at most
  int grow_beliefs = 128;    ///< Grow: candidate beliefs reached from b0, at most
  int grow_candidates = 8;   ///< Grow: best backups tried per added node
};

/// The fixed-size controller NLP (solve/controller/nlp_controller.hpp) and its Ipopt run.
struct NlpSettings {
  int restarts = 5;                    ///< starts (warm, then belief-grounded and random ones alternating)
  int ipopt_max_iterations = 3000;     ///< Ipopt's max_iter
  double ipopt_tolerance = 1e-9;       ///< Ipopt's tol
  double ipopt_mu_init = 1e-4;         ///< Ipopt's mu_init (monotone barrier strategy)
  double ipopt_bound_push = 1e-8;      ///< Ipopt's bound_push and bound_frac: start where we put it
  double random_peak = 0.95;           ///< a random or warm start's mass on its chosen action and successors
  double belief_peak = 0.99;           ///< the same for a belief-grounded start
  int belief_walks_per_node = 200;     ///< random-walk steps per node when sampling the start's beliefs
  /// Debugging: Ipopt's second-order derivative checker on every run (prints its report to
  /// stdout at print level 5; results do not change).
  bool derivative_test = false;
};

/// Controller solvers: bpi, nlp and bnb (docs/policy.md).
struct ControllerOptions {
  std::optional<int> max_nodes;  ///< --max-nodes; unset: the solver's default below
  int bpi_max_nodes = 16;        ///< bpi's node budget when max_nodes is unset
  int nlp_max_nodes = 4;         ///< nlp's (the NLP's size grows with N^2 |A| |Z|)
  int bnb_max_nodes = 3;         ///< bnb's (the search space grows like (|A| N^|Z|)^N / N!)
  BpiSchedule bpi;
  PolishSchedule polish;
  NlpSettings nlp;
  /// nlp: restart 0 starts near this graph instead of near a BPI run of its own (pareto hands
  /// over the better of the BPI and branch-and-bound graphs it has just certified). bnb: the
  /// first incumbent (a finished search's result does not depend on it). Not a setting.
  std::shared_ptr<const core::PolicyGraph> warm_start;
};

/// The time budget of `ipomdpc solve` and `compile` without --time-limit (seconds): a first run
/// always ends (`--time-limit 0`: no limit). A run that reaches it keeps its best certified
/// policy but is not complete (the driver's exit status 3).
inline constexpr double kDefaultTimeLimitSeconds = 60;

/// NLP restarts per budget in `ipomdpc pareto`: fewer than the solver's, as it runs one NLP per
/// budget.
inline constexpr int kParetoNlpRestarts = 3;

/// Every solver's settings: `solver` picks one, which reads the shared settings and its
/// family's struct.
struct SolverOptions {
  std::string solver;                ///< "enum", "witness", "incprune", "pbvi", ...
  std::optional<int> horizon;        ///< finite horizon; otherwise run to convergence
  std::optional<double> time_limit;  ///< seconds
  int threads = 0;                   ///< 0 = hardware concurrency; results never depend on it
  uint64_t seed = 1;                 ///< root seed for every random choice
  bool progress = false;             ///< progress lines on stderr
  ExactOptions exact;
  PointOptions point;
  ControllerOptions controller;
};

/// Canonical "key=value" lines of the settings that change a solver's result, for the input
/// hash: horizon (when set), epsilon, precision, seed, lp, prune-tolerance, max-nodes (when set),
/// then every controller setting that is not at its default. time_limit, threads, progress, the
/// observer and the derivative test are left out: they do not change a converged result.
std::string CanonicalSettings(const SolverOptions& o);

}  // namespace ipomdpc::solve
