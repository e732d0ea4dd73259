#pragma once
// `ipomdpc sweep`: a model compiled over a grid of -D values. Every grid point is one job of the
// runner (runner.hpp): load the model with the point's definitions, solve, certify (extract,
// minimize, evaluate exactly), simulate the certified graph; one CSV row per point. The files,
// written by the process that holds the results (rank 0 under MPI) into the output folder:
//
//   sweep.csv      parameters, status, sizes, nodes, certified value, bounds, simulated return
//                  with its 95% interval: the same bytes for any number of ranks and threads
//                  (when every point's solver ends by its own rule; a point cut by its time
//                  limit says so in `complete` and depends on the machine's speed)
//   timings.csv    seconds per point (never the same twice: kept out of sweep.csv)
//   journal.jsonl  one line per finished point: a killed sweep run again resumes from it
//   fig_value_<p>, fig_nodes_<p>  (.dat .gp .png .svg): value and nodes over each parameter p
//   fig_heatmap_<x>_<y>           certified value over two parameters (the first two; with
//                                 more, one map per value of the others, up to kMaxHeatMaps)

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "diag/diagnostic.hpp"
#include "pipeline/load.hpp"
#include "pipeline/pipeline.hpp"
#include "policy/simulate.hpp"
#include "sweep/grid.hpp"
#include "sweep/runner.hpp"

namespace ipomdpc::sweep {

inline constexpr int kMaxHeatMaps = 6;

struct ModelSweepOptions {
  std::string model_path;
  pipeline::LoadOptions load;  ///< load.defines: the fixed definitions (a grid point's are added)
  Grid grid;                   ///< the -D dimensions with several values
  pipeline::Options run;       ///< solver settings (solver.time_limit: per point), merging
  policy::SimulateOptions sim; ///< runs 0: no simulation
  std::string out_dir;
  RunOptions runner;           ///< threads, progress, stop; journal and fingerprint are set here
  bool plots = true;           ///< run gnuplot (the .dat and .gp files are written either way)
};

struct ModelSweepReport {
  RunReport run;
  std::vector<std::string> header;       ///< sweep.csv's columns
  std::vector<std::vector<std::string>> rows;  ///< by point
  size_t cut = 0;                        ///< points whose solve a time limit or Ctrl-C cut
  std::string model_name;                ///< the model file's stem (plot titles)
  bool plots_ok = true;
  std::string plot_error;
};

/// The sweep's identity: model bytes, grid, fixed definitions and every setting that changes a
/// row (the journal's fingerprint).
std::string SweepFingerprint(const ModelSweepOptions& o);

/// Runs the sweep and (on the root) writes its files. Errors: the output folder or the journal.
/// A point that fails is a row with status "error" and its message, not an error of the sweep.
diag::Expected<ModelSweepReport> RunModelSweep(const ModelSweepOptions& o);

/// One CSV field: quoted when it holds a comma, quote or newline.
std::string CsvField(const std::string& s);

}  // namespace ipomdpc::sweep
