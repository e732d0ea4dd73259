// `ipomdpc sweep MODEL -D name=v1,v2,... -D name=lo:hi:n [-D name=v] [--solver S] [--time-limit T]
//                 [--runs N] [--out DIR] [-j K]`
// The model compiled over the grid of its -D values (sweep/model_sweep.hpp): for every point,
// load, solve, certify (extract, minimize, evaluate exactly) and simulate; sweep.csv, timings.csv
// and the plots in DIR. A -D with one value is fixed for every point. Started by an MPI launcher
// (`mpirun -np 4 ipomdpc sweep ...`, `srun`), the points are spread over the ranks; otherwise
// over K local threads. A killed sweep run again with the same command resumes from DIR's journal.
// Exit status: 0 every point complete, 1 a point failed (its row says why; the others ran),
// 3 a point's solve was cut by --time-limit, 130 interrupted (the journal keeps what finished).

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "core/progress.hpp"
#include "core/stop.hpp"
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/solver_flags.hpp"
#include "driver/validators.hpp"
#include "sweep/model_sweep.hpp"

namespace ipomdpc::driver {
namespace {

struct SweepCommand {
  ModelFlags model;
  SolverFlags solver;
  std::string out_dir;
  policy::SimulateOptions sim;
  int jobs = 0;
  bool no_plots = false;
  bool fresh = false;
  const CLI::Option* threads = nullptr;
};

int Run(SweepCommand& c) {
  sweep::ModelSweepOptions o;
  o.model_path = c.model.path;
  o.load = c.model.load;
  // -D with several values (a list or a range) are the grid; the others are fixed.
  std::vector<std::string> specs;
  o.load.defines.clear();
  for (const auto& [name, value] : c.model.load.defines) {
    auto dim = sweep::ParseDimension(name + "=" + value);
    if (!dim) {
      diag::Diagnostic d = dim.error();
      d.usage = true;
      return ReportError(d);
    }
    if (dim->values.size() == 1 && value.find(':') == std::string::npos)
      o.load.defines.emplace_back(name, value);
    else
      specs.push_back(name + "=" + value);
  }
  auto grid = sweep::ParseGrid(specs);
  if (!grid) {
    diag::Diagnostic d = grid.error();
    d.usage = true;
    return ReportError(d);
  }
  o.grid = std::move(*grid);
  const bool mpi = sweep::LaunchedByMpi() && sweep::BuiltWithMpi();
  if (sweep::LaunchedByMpi() && !sweep::BuiltWithMpi())
    std::fprintf(stderr, "ipomdpc: warning: started by an MPI launcher, but this ipomdpc is built without MPI: "
                         "every rank runs the whole sweep on its own\n");
  // One point per worker; each point's solver on one thread unless --threads says otherwise.
  o.run.solver = c.solver.Options();
  if (c.threads->count() == 0) o.run.solver.threads = 1;
  o.run.solver.progress = false;
  o.run.merge_tolerance = c.solver.MergeTolerance();
  o.run.merge_within_gap = c.solver.MergeWithinGap();
  o.run.max_memory = o.load.max_memory;
  o.sim = c.sim;
  o.out_dir = c.out_dir.empty() ? "sweep-" + std::filesystem::path(c.model.path).stem().string() : c.out_dir;
  o.plots = !c.no_plots;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  o.runner.threads = c.jobs > 0 ? c.jobs : mpi ? 1 : static_cast<int>(cores);
  o.runner.progress = !c.solver.quiet && (c.solver.progress || core::Progress::StderrIsTerminal());
  core::StopControl::InstallSignalHandler();
  o.runner.should_stop = [] { return core::StopControl::Interrupted(); };
  // The process that will hold the results (rank 0, or the only one) reports a missing model
  // once and, with --fresh, removes the journal before any rank starts.
  const bool root = sweep::LauncherRank() == 0;
  if (!std::filesystem::exists(c.model.path))
    return root ? ReportError(diag::Error(fmt::format("cannot read '{}': no such file", c.model.path)))
                : kExitBadModel;
  if (c.fresh && root) std::filesystem::remove(o.out_dir + "/journal.jsonl");
  auto r = sweep::RunModelSweep(o);
  if (!r) return ReportError(r.error());
  if (!r->run.root) return kExitOk;  // another rank: rank 0 reports
  if (r->run.stopped) {
    size_t done = 0;
    for (bool d : r->run.done) done += d;
    std::fprintf(stderr,
                 "ipomdpc: sweep interrupted: %zu of %zu points done, kept in %s/journal.jsonl; the same command "
                 "resumes it\n",
                 done, r->run.done.size(), o.out_dir.c_str());
    return kExitInterrupted;
  }
  if (!c.solver.quiet)
    std::fprintf(stderr, "ipomdpc: sweep of %zu points (%zu resumed from the journal, %zu run on %d rank%s x %d thread%s): "
                         "%s/sweep.csv%s\n",
                 r->rows.size(), r->run.resumed, r->run.ran, r->run.ranks, r->run.ranks == 1 ? "" : "s",
                 r->run.threads, r->run.threads == 1 ? "" : "s", o.out_dir.c_str(),
                 o.plots ? " and its plots (fig_*.png, .svg)" : "");
  int status = kExitOk;
  if (!r->plots_ok) {
    std::fprintf(stderr, "ipomdpc: error: %s\n", r->plot_error.c_str());
    status = kExitBadModel;
  }
  for (size_t i = 0; i < r->rows.size(); ++i) {
    const sweep::Outcome& out = r->run.outcomes[i];
    if (!out.ok) {
      std::fprintf(stderr, "ipomdpc: error: sweep point %zu (%s): %s\n", i, o.grid.Key(i).c_str(), out.error.c_str());
      status = kExitBadModel;
    }
  }
  if (status == kExitOk && r->cut > 0) {
    std::fprintf(stderr,
                 "ipomdpc: note: the time limit cut %zu of %zu points' solves (complete = time-limit in sweep.csv): "
                 "their policies are certified, but depend on the machine's speed\n",
                 r->cut, r->rows.size());
    status = kExitPartial;
  }
  return status;
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto c = std::make_shared<SweepCommand>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Compile, certify and simulate a model over a grid of -D values (local threads or MPI ranks)");
  cmd->footer(
      "  -D name=v1,v2,...  or  -D name=lo:hi:n  adds a grid dimension; -D name=v fixes a parameter.\n"
      "  Under mpirun/srun the points are spread over the ranks (rank 0 writes the files). Run again to resume.");
  cmd->add_option("--out", c->out_dir, "Output folder (default: sweep-MODEL beside the working directory)")
      ->type_name("DIR");
  cmd->add_option("--runs", c->sim.runs, "Monte Carlo runs per point (0: no simulation)")
      ->capture_default_str()
      ->check(NonNegative(true));
  cmd->add_option("--steps", c->sim.steps, "Steps per simulated run")->capture_default_str()->check(NonNegative(true));
  cmd->add_option("-j,--jobs", c->jobs,
                  "Points run at once per process (default: one per core; one per rank under MPI)")
      ->check(NonNegative(true));
  cmd->add_flag("--no-plots", c->no_plots, "Write the gnuplot scripts and data but do not run gnuplot");
  cmd->add_flag("--fresh", c->fresh, "Ignore an earlier run's journal in the output folder (start afresh)");
  AddSolverFlags(cmd, c->solver);
  c->threads = cmd->get_option("--threads");
  AddModelFlags(cmd, c->model, "model");
  cmd->callback([c] {
    c->sim.seed = c->solver.options.seed;
    SetExitCode(Run(*c));
  });
}

}  // namespace ipomdpc::driver
