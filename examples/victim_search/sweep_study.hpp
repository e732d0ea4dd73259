#pragma once
// The experiment over a grid of simulator choices (victim_search_experiment --sweep, the study
// "Where the findings hold" in docs/victim_search.md). Every cell of the grid is the paper's
// experiment (3 operators x {teleoperation, mixed-initiative} x runs, the same seeds in every
// condition and cell); each mission is one job of the sweep runner (compiler/sweep/runner.hpp:
// local threads, or MPI ranks under mpirun), which keeps a journal so that a killed run resumes.
// Per cell the paper's three findings are tested with Welch's t-test on victims found, corrected
// for multiple comparisons across the cells (Holm-Bonferroni, per finding). Every file is a
// function of the results by job index, so the bytes do not depend on ranks or threads.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "experiment.hpp"
#include "sweep/grid.hpp"
#include "sweep/runner.hpp"
#include "welch_t_test.hpp"

namespace victim_search {

/// A name --sweep accepts and what it sets.
struct SweepName {
  const char* name;
  const char* what;
};
const std::vector<SweepName>& SweepNames();

/// Sets one simulator choice in `config` (its mission, or for `policy` the mixed-initiative
/// condition's policy, condition 1). The error names the setting and what it accepts.
std::optional<std::string> ApplySetting(const std::string& name, const std::string& value, ExperimentConfig& config);

/// A grid of experiments: one ExperimentConfig per grid point, in the grid's order.
struct SweepPlan {
  ipomdpc::sweep::Grid grid;
  std::vector<ExperimentConfig> cells;
};

/// Parses the --sweep specs (ipomdpc::sweep::ParseGrid) and applies each point's values to a copy
/// of `base` (whose conditions are teleoperation and mixed-initiative). Errors are usage errors:
/// a bad spec, an unknown name, a bad value, block_min above block_max in some cell.
ipomdpc::diag::Expected<SweepPlan> PlanSweep(const std::vector<std::string>& specs, const ExperimentConfig& base);

/// The runs of a list of experiments, gathered on the root process.
struct CellsRun {
  ipomdpc::sweep::RunReport report;
  std::vector<ExperimentResults> results;  ///< root: per experiment, [operator][condition][run]
  std::vector<bool> complete;              ///< root: every mission of the experiment has a result
  std::vector<std::string> failures;       ///< root: "key: error" of each failed or missing job
};

/// Runs every mission of every experiment as one job of ipomdpc::sweep::RunJobs (job keys:
/// "<key of the experiment> operator=O condition=C run=R"). A mission's result travels (and sits
/// in the journal) as text fields that read back to the same bits (MissionToFields).
ipomdpc::diag::Expected<CellsRun> RunCells(const std::vector<ExperimentConfig>& cells,
                                           const std::vector<std::string>& cell_keys,
                                           const ipomdpc::sweep::RunOptions& options);

/// A mission's result as text fields and back (find times and the like in shortest round-trip
/// form; trajectories and logs are not carried). nullopt: fields that are not a mission's.
std::vector<std::string> MissionToFields(const MissionResult& r);
std::optional<MissionResult> MissionFromFields(const std::vector<std::string>& fields);

// ---- The findings ---------------------------------------------------------------------------

/// Holm-Bonferroni adjusted p-values (Holm 1979), in the input's order: sort ascending, the k-th
/// smallest (1-based, ties in input order) gets min(1, max over j <= k of (m - j + 1) p_(j)).
/// Rejecting where the adjusted p is below alpha keeps the family-wise error rate at alpha.
std::vector<double> HolmAdjust(const std::vector<double>& p);

enum class FindingKind {
  kGain,          ///< mixed-initiative finds more than teleoperation: one-sided, rejected H0 = holds
  kNoDifference,  ///< no difference: two-sided, H0 not rejected = holds (not proven equal)
};

struct Finding {
  const char* name;  ///< column prefix and map name: "novice", "intermediate", "expert"
  OperatorKind op;
  FindingKind kind;
  const char* text;  ///< "novice gains", ...
};
/// The paper's three findings: the novice gains, the intermediate gains, the expert no difference.
const std::vector<Finding>& PaperFindings();

struct FindingTest {
  bool tested = false;   ///< the cell's missions all ran
  WelchResult welch;     ///< a = mixed-initiative, b = teleoperation (victims found)
  double p = 1;          ///< one-sided (gain) or two-sided (no difference)
  double p_holm = 1;     ///< adjusted over the tested cells, per finding
  bool holds = false;    ///< gain: p_holm < alpha; no difference: p_holm >= alpha
};

/// tests[cell][finding] for PaperFindings(); condition 0 is teleoperation, 1 mixed-initiative.
std::vector<std::vector<FindingTest>> TestFindings(const SweepPlan& plan, const CellsRun& run, double alpha);

/// sweep_cells.csv: one row per cell (its values, then per finding the two means, t, df, p,
/// Holm-adjusted p and holds 0/1; empty fields for a cell that did not run completely).
std::string SweepCellsCsv(const ipomdpc::sweep::Grid& grid, const std::vector<std::vector<FindingTest>>& tests);

/// The text summary (stdout and sweep_summary.txt): the correction, per finding the cells where
/// it holds, and a line per cell.
std::string FormatSweepSummary(const SweepPlan& plan, const std::vector<std::vector<FindingTest>>& tests,
                               double alpha);

/// The two dimensions the maps' axes show (the others are facets): `spec` "x,y" names them;
/// empty: the first two. Error: a name not in the grid.
ipomdpc::diag::Expected<std::pair<int, int>> MapAxes(const ipomdpc::sweep::Grid& grid, const std::string& spec);

/// A heat map per finding (map_<finding>.{gp,dat} and with gnuplot .png, .svg): the mean victims
/// gained (mixed-initiative - teleoperation) over the two axis dimensions, one panel per
/// combination of the other dimensions, each cell labelled with the gain and whether the finding
/// holds. Returns false when gnuplot failed.
bool WriteSweepMaps(const std::string& dir, const SweepPlan& plan, const std::vector<std::vector<FindingTest>>& tests,
                    std::pair<int, int> axes, double alpha, bool run_gnuplot);

// ---- The command ------------------------------------------------------------------------------

struct SweepCommand {
  std::vector<std::string> specs;  ///< --sweep, in order
  ExperimentConfig base;           ///< teleoperation + mixed-initiative, runs, seed, threads, mission
  std::string policy = "paper";    ///< the mixed-initiative condition's policy (in the fingerprint)
  std::string out_dir;
  std::string map;  ///< --map x,y
  double alpha = 0.05;
  bool fresh = false;  ///< discard the journal instead of resuming from it
  bool plots = true;
  bool quiet = false;  ///< no progress on stderr (the summary is still printed)
};

/// victim_search_experiment --sweep: plans, runs (resuming from out_dir/sweep_journal.jsonl when it
/// holds this sweep), tests and writes sweep_cells.csv, sweep_summary.txt and the maps. Returns
/// the exit status: 0, 1 (jobs failed, gnuplot failed, files), 2 (a bad command line or a journal
/// of another sweep), 130 (interrupted; the journal keeps the finished missions). Non-root MPI
/// ranks return 0 and write nothing.
int RunSweepCommand(const SweepCommand& command);

/// The journal's fingerprint: everything the missions' results depend on, as one line.
std::string SweepFingerprint(const std::string& mode, const std::vector<std::string>& specs,
                             const ExperimentConfig& base, const std::vector<std::string>& policies);

/// Installs SIGINT/SIGTERM handlers that ask a running sweep to stop between jobs; the returned
/// function polls them (RunOptions::should_stop).
std::function<bool()> StopOnSignal();

}  // namespace victim_search
