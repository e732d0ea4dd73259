// victim_search_experiment: the paper's experiment (section 3.3). Three simulated operators x
// {teleoperation, mixed-initiative} x N runs with the same seeds across conditions; prints the
// table and Welch's t-tests, writes CSV files and gnuplot plots. See docs/victim_search.md.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "calibration.hpp"
#include "combined.hpp"
#include "experiment.hpp"
#include "policy_registry.hpp"
#include "report.hpp"
#include "safety.hpp"
#include "sweep_study.hpp"

using namespace victim_search;

int main(int argc, char** argv) {
  CLI::App app{"The search-and-rescue experiment: teleoperation vs mixed-initiative (docs/victim_search.md)"};
  ExperimentConfig config;
  std::string out_dir = "build/victim_search_results";
  std::string policy_name = "paper";
  std::vector<std::string> compare;
  bool no_plots = false, list = false, quiet = false, calibrate = false, sweep = false, safety = false,
       combined = false;
  int picture_operator = 0, picture_run = 0;
  std::vector<std::string> sweep_specs;
  std::string map_axes;
  double alpha = 0.05;
  bool fresh = false;
  config.threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  app.add_option("--runs", config.runs, "Monte Carlo runs per operator and condition")
      ->check(CLI::Range(2, 100000));
  app.add_option("--seed", config.seed, "root seed (run r uses seed*1000 + r, the same in every condition)");
  app.add_option("--mission-time", config.mission.mission_time, "mission length, seconds")
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--threads", config.threads, "worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 256));
  app.add_option("--out", out_dir, "output folder for CSV files and plots");
  app.add_option("--policy", policy_name,
                 "compiled policy for the mixed-initiative condition (--list-policies)");
  app.add_option("--compare", compare, "further compiled policies, each run as one more condition");
  app.add_option("--picture-operator", picture_operator,
                 "operator of the pictured run: 0 novice, 1 intermediate, 2 expert")
      ->check(CLI::Range(0, 2));
  app.add_option("--picture-run", picture_run, "run index of the pictured run")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-plots", no_plots, "write the gnuplot scripts but do not run gnuplot");
  app.add_flag("--sweep-cost", sweep,
               "intervention-cost sweep: run every compiled cost_* policy (-D seize_cost=...) as a condition "
               "and plot seizures against victims found (fig_cost_sweep)");
  app.add_flag(
      "--safety", safety,
      "also run the mixed-initiative policy with the safety initiative (models/safety_initiative.ipomdp) "
      "as one more condition, and report collisions");
  app.add_flag("--combined", combined,
               "also run both initiatives from one policy (models/search_and_safety.ipomdp, compiled at build "
               "time) as one more condition, beside the two separate policies (implies --safety)");
  std::string sweep_help = "a grid of simulator choices, repeatable: name=v1,v2,... or name=lo:hi:n; every cell runs "
                           "the experiment (3 operators x teleoperation/mixed-initiative x --runs) and tests the paper's "
                           "three findings (sweep_cells.csv, map_*.png; docs/victim_search.md). Names:";
  for (const SweepName& n : SweepNames()) sweep_help += fmt::format("\n  {:<16} {}", n.name, n.what);
  app.add_option("--sweep", sweep_specs, sweep_help);
  app.add_option("--map", map_axes, "--sweep: the two names on the maps' axes 'x,y' (default the first two); the "
                                    "other names are panels");
  app.add_option("--alpha", alpha, "--sweep: family-wise significance level per finding (Holm-Bonferroni)")
      ->check(CLI::Range(1e-12, 0.5));
  app.add_flag("--fresh", fresh,
               "--sweep, --sweep-cost: discard the output folder's journal (sweep_journal.jsonl) instead of resuming "
               "from it");
  app.add_flag("--list-policies", list, "list the compiled policies and exit");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  app.add_flag("--calibrate", calibrate,
               "estimate the model's parameters from teleoperation (3 operators) and autonomy runs and print "
               "them as -D flags for ipomdpc compile");
  CLI11_PARSE(app, argc, argv);

  if (list) {
    for (const PolicyChoice& p : CompiledPolicies()) fmt::print("{:<16} {}\n", p.name, p.description);
    for (const char* name : {"autonomy", "oracle"}) {
      const PolicyChoice* p = FindPolicy(name);
      fmt::print("{:<16} {}\n", p->name, p->description);
    }
    return 0;
  }
  config.conditions.push_back({"teleoperation", [] { return std::make_unique<AlwaysFollow>(); }});
  if (!sweep_specs.empty()) {
    if (sweep || calibrate || safety || combined || !compare.empty()) {
      fmt::print(stderr, "victim_search_experiment: error: --sweep runs teleoperation and mixed-initiative alone "
                         "(not with --sweep-cost, --calibrate, --safety, --combined or --compare)\n");
      return 2;
    }
    const PolicyChoice* p = FindPolicy(policy_name);
    if (!p) {
      fmt::print(stderr, "victim_search_experiment: error: no compiled policy '{}' (see --list-policies)\n",
                 policy_name);
      return 2;
    }
    config.conditions.push_back({"mixed-initiative", p->make});
    SweepCommand command;
    command.specs = sweep_specs;
    command.base = config;
    command.policy = policy_name;
    command.out_dir = out_dir == "build/victim_search_results" ? "build/victim_search_cells" : out_dir;
    command.map = map_axes;
    command.alpha = alpha;
    command.fresh = fresh;
    command.plots = !no_plots;
    command.quiet = quiet;
    return RunSweepCommand(command);
  }
  if (calibrate) {
    // Teleoperation shows what each operator mode does; autonomy shows what seizing does.
    config.conditions.push_back({"autonomy", [] { return std::make_unique<AlwaysSeize>(); }});
    // The safety initiative's model: teleoperation shows what following does, teleoperation with
    // a safety initiative that steers away at random shows what steering away does.
    config.conditions.push_back({"teleoperation+random-avoid", [] { return std::make_unique<AlwaysFollow>(); },
                                 [] { return MakeRandomAvoidPolicy(0x5afe); }});
    config.mission.record_trajectory = true;
    const ExperimentResults results = RunExperiment(config);
    std::vector<MissionResult> all, safety_runs;
    for (const auto& op : results.results) {
      for (size_t c = 0; c < 2; ++c) all.insert(all.end(), op[c].begin(), op[c].end());
      safety_runs.insert(safety_runs.end(), op[0].begin(), op[0].end());
      safety_runs.insert(safety_runs.end(), op[2].begin(), op[2].end());
    }
    const Calibration c = Calibrate(all);
    fmt::print(stderr,
               "calibration: {} runs per cell, seed {}, decision period {} s; steps: exploit {}, explore {}, "
               "seize {}\n",
               config.runs, config.seed, config.mission.decision_period, c.steps_exploit, c.steps_explore,
               c.steps_seize);
    std::string flags;
    for (const std::string& d : c.Defines()) flags += (flags.empty() ? "" : " ") + d;
    fmt::print("{}\n", flags);
    // The latent-type model (models/victim_search_operators.ipomdp): how often the simulated
    // novice's estimated mode persists, from its teleoperation runs alone, and S_e's moves against
    // the mode and its jumps, from all runs.
    std::string latent;
    for (size_t o = 0; o < config.operators.size(); ++o) {
      if (config.operators[o] != OperatorKind::kNovice) continue;
      const Calibration n = Calibrate(results.results[o][0]);
      latent = fmt::format("-Dnovice_persist={:.4g}", n.persist);
    }
    for (const std::string& d : c.LatentDefines()) latent += (latent.empty() ? "" : " ") + d;
    fmt::print("{}\n", latent);
    // The safety initiative's model (models/safety_initiative.ipomdp).
    const SafetyCalibration sc = CalibrateSafety(safety_runs);
    fmt::print(stderr, "safety calibration: ticks towards {}, away {}, steering away {}, other {}\n", sc.steps_towards,
               sc.steps_away, sc.steps_avoid, sc.steps_other);
    std::string safety_flags;
    for (const std::string& d : sc.Defines()) safety_flags += (safety_flags.empty() ? "" : " ") + d;
    fmt::print("{}\n", safety_flags);
    // The combined model (models/search_and_safety.ipomdp), per tick, from all three conditions.
    std::vector<MissionResult> every;
    for (const auto& op : results.results)
      for (const auto& cell : op) every.insert(every.end(), cell.begin(), cell.end());
    const CombinedCalibration cc = CalibrateCombined(every);
    fmt::print(stderr, "combined calibration: {} tick pairs; exploit {}, explore {}, seize {}\n", cc.ticks,
               cc.search.steps_exploit, cc.search.steps_explore, cc.search.steps_seize);
    std::string combined_flags;
    for (const std::string& d : cc.Defines()) combined_flags += (combined_flags.empty() ? "" : " ") + d;
    fmt::print("{}\n", combined_flags);
    return 0;
  }
  std::vector<std::string> names{policy_name};
  names.insert(names.end(), compare.begin(), compare.end());
  std::vector<std::string> costs;
  if (sweep) {
    names.clear();
    for (const PolicyChoice& p : CompiledPolicies()) {
      if (p.name.rfind("cost_", 0) != 0) continue;
      names.push_back(p.name);
      std::string c = p.name.substr(5);
      std::replace(c.begin(), c.end(), '_', '.');
      costs.push_back(c);
    }
    if (out_dir == "build/victim_search_results") out_dir = "build/victim_search_sweep";
  }
  for (const std::string& name : names) {
    const PolicyChoice* p = FindPolicy(name);
    if (!p) {
      fmt::print(stderr, "victim_search_experiment: error: no compiled policy '{}' (see --list-policies)\n",
                 name);
      return 2;
    }
    config.conditions.push_back({sweep ? "cost " + costs[config.conditions.size() - 1]
                                 : config.conditions.size() == 1 ? std::string("mixed-initiative")
                                                                 : "mi:" + name,
                                 p->make});
  }
  if (safety || combined) {
    const PolicyChoice* p = FindPolicy(names.front());
    config.conditions.push_back(
        {"teleop+safety", [] { return std::make_unique<AlwaysFollow>(); }, [] { return MakeCompiledSafetyPolicy(); }});
    config.conditions.push_back({"mi+safety", p->make, [] { return MakeCompiledSafetyPolicy(); }});
  }
  if (combined) {
    config.conditions.push_back({"combined", [] { return std::make_unique<AlwaysFollow>(); }, {},
                                 [] { return MakeCompiledCombinedPolicy(); }});
  }
  if (picture_run >= config.runs) picture_run = 0;

  ExperimentResults results;
  if (sweep) {
    // The cost sweep's missions are jobs of the sweep runner (one experiment whose conditions are
    // the cost policies), journalled in the output folder: mpirun spreads them over ranks, and a
    // killed run resumes. Only the root process writes the outputs.
    const std::string journal = out_dir + "/sweep_journal.jsonl";
    if (ipomdpc::sweep::LauncherRank() == 0) {
      std::filesystem::create_directories(out_dir);
      if (fresh) std::filesystem::remove(journal);
    }
    ipomdpc::sweep::RunOptions options;
    options.threads = config.threads;
    options.journal = journal;
    options.fingerprint = SweepFingerprint("--sweep-cost", {}, config, names);
    options.progress = !quiet;
    options.should_stop = StopOnSignal();
    auto run = RunCells({config}, {""}, options);
    if (!run) {
      fmt::print(stderr, "victim_search_experiment: error: {}\n", run.error().message);
      fmt::print(stderr, "victim_search_experiment: note: --fresh discards the journal and starts again\n");
      return 2;
    }
    if (!run->report.root) return 0;
    if (run->report.stopped) {
      fmt::print(stderr, "victim_search_experiment: interrupted; {} keeps the finished missions and the same command "
                         "resumes\n", journal);
      return 130;
    }
    for (const std::string& f : run->failures) fmt::print(stderr, "victim_search_experiment: job failed: {}\n", f);
    if (!run->complete[0]) return 1;
    results = std::move(run->results[0]);
  } else {
    std::filesystem::create_directories(out_dir);
    if (!quiet)
      fmt::print(stderr, "running {} missions on {} threads...\n", 3 * config.conditions.size() * config.runs,
                 config.threads);
    results = RunExperiment(config);
  }
  const std::vector<OperatorTest> tests = TestVictimsFound(config, results);
  std::string table = FormatTable(config, results, tests);
  if (safety || combined) {
    table +=
        "\nCollisions (ticks bumping into an obstacle; 'operator' while the operator held the robot, where the safety "
        "initiative acts) and safety takeovers per run:\n";
    table += fmt::format("{:<14}{:<20}{:>10}{:>10}{:>12}{:>14}\n", "operator", "condition", "bumps", "operator",
                         "avoidances", "avoiding (s)");
    for (size_t o = 0; o < config.operators.size(); ++o) {
      for (size_t c = 0; c < config.conditions.size(); ++c) {
        double bumps = 0, operator_bumps = 0, avoid = 0, avoid_time = 0;
        for (const MissionResult& r : results.results[o][c]) {
          bumps += r.bumps;
          operator_bumps += r.operator_bumps;
          avoid += r.avoidances;
          avoid_time += r.avoid_time;
        }
        const double n = static_cast<double>(config.runs);
        table += fmt::format("{:<14}{:<20}{:>10.1f}{:>10.1f}{:>12.1f}{:>14.1f}\n", Name(config.operators[o]),
                             config.conditions[c].name, bumps / n, operator_bumps / n, avoid / n, avoid_time / n);
      }
    }
  }
  fmt::print("{}", table);
  WriteFile(out_dir + "/table.txt", table);
  WriteCsvFiles(out_dir, config, results, tests);

  // The pictured run, recorded again (it is deterministic).
  {
    MissionConfig m = config.mission;
    m.record_trajectory = true;
    const uint64_t seed = RunSeed(config.seed, picture_run);
    const World world = GenerateWorld(m.world, seed);
    const OperatorKind kind = config.operators[picture_operator];
    std::unique_ptr<Operator> op = MakeOperator(kind, world, m.robot, DeriveSeed(seed, 0x0e), m.operators);
    std::unique_ptr<Policy> policy = config.conditions[1].make_policy();
    Mission mission(m, world, *op, *policy);
    while (mission.Step()) {
    }
    const MissionResult& r = mission.result();
    WriteRunPicture(out_dir, world, r, mission.seen(),
                    fmt::format("{} operator, {}, seed {}: {} of {} victims, {} seizures", Name(kind),
                                config.conditions[1].name, seed, r.found(), r.victims, r.seizures));
  }
  if (sweep) WriteCostSweep(out_dir, config, results, costs, !no_plots);
  const bool plots_ok = WritePlots(out_dir, config, !no_plots);
  if (!quiet) {
    fmt::print(stderr, "wrote {}/{{table.txt,runs.csv,finds.csv,curves.csv,seizures.csv,ttests.csv}}{}\n",
               out_dir,
               no_plots ? "" : " and fig4_victims_over_time, fig5_seizures, run_picture (.png, .svg)");
  }
  if (!plots_ok) {
    fmt::print(stderr, "victim_search_experiment: error: gnuplot failed (see {}/*.gnuplot.log)\n", out_dir);
    return 1;
  }
  return 0;
}
