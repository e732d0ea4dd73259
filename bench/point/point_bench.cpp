// point_bench MODEL SOLVER SECONDS [PRECISION] [-D NAME=VALUE ...]
// Runs one point-based solver on one model (.pomdp/.POMDP, or .ipomdp with -D parameters) for
// SECONDS of *CPU time* of this process (or until the gap at b0 is below PRECISION, default
// 1e-3) and prints one JSON line: the bounds at b0 after 1, 10 and 60 CPU seconds and after a
// quarter of SECONDS (the last values reported before each mark), the CPU time at which the gap first fell below 5% and 1% of
// |upper| (null if never), the final bounds, the number of vectors and the peak resident memory
// of the process (VmHWM), plus the model's size and load time (CPU) and the memory after loading.
// CPU time, not wall time, because the benchmark machine is shared: on a loaded 2-core machine
// the wall clock says little about the solver (set POINT_BENCH_WALL=1 for wall-clock marks; with
// more than one thread, POINT_BENCH_THREADS, the CPU time counts every thread).
// POINT_BENCH_TRACE=FILE writes the bounds over time (CPU seconds, lower, upper; one line per
// reported trial, thinned to about 20 lines per tenfold of time). POINT_BENCH_STOP_GAP=R stops
// once the gap is at most R |upper| (e.g. 0.01: the run ends at the 1% mark).
// POINT_BENCH_MAX_RSS_MIB=M stops the solver (as Ctrl-C would) after the first trial that leaves
// the process above M MiB resident ("stopped_by": "memory"; the JSON says when).
// POINT_BENCH_TRIAL_RATIOS=R1,R2,... replaces the trials' schedule (PointOptions::trial_ratios).

#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "pipeline/load.hpp"
#include "solve/point/belief_tree.hpp"
#include "solve/solver.hpp"

namespace {
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
long StatusKiB(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = key;
  while (std::getline(f, line))
    if (line.rfind(k, 0) == 0) return std::stol(line.substr(k.size()));
  return -1;
}
long PeakRssKiB() { return StatusKiB("VmHWM:"); }
double RssMiB() { return ipomdpc::solve::point::ResidentBytes() / (1 << 20); }

}  // namespace

int main(int argc, char** argv) {
  using namespace ipomdpc;
  std::vector<std::string> args;
  pipeline::LoadOptions load;  // .ipomdp models take the -D parameters
  nlohmann::json params = nlohmann::json::object();
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-D" && i + 1 < argc) a = "-D" + std::string(argv[++i]);
    if (a.rfind("-D", 0) != 0) {
      args.push_back(a);
      continue;
    }
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 2) {
      std::fprintf(stderr, "point_bench: -D takes NAME=VALUE, not '%s'\n", a.c_str() + 2);
      return 2;
    }
    params[a.substr(2, eq - 2)] = a.substr(eq + 1);
    load.defines.emplace_back(a.substr(2, eq - 2), a.substr(eq + 1));
  }
  if (args.size() < 3) {
    std::fprintf(stderr, "usage: point_bench MODEL SOLVER SECONDS [PRECISION] [-D NAME=VALUE ...]\n");
    return 2;
  }
  std::string path = args[0];
  solve::SolverOptions opts;
  opts.solver = args[1];
  const double budget = std::stod(args[2]);
  const bool wall = std::getenv("POINT_BENCH_WALL") != nullptr;
  // The wall-clock limit is a safety net; the CPU budget stops the solver (as Ctrl-C would).
  opts.time_limit = wall ? budget : 20 * budget + 10;
  opts.point.precision = args.size() > 3 ? std::stod(args[3]) : 1e-3;
  const char* stop_gap_env = std::getenv("POINT_BENCH_STOP_GAP");
  const double stop_gap = stop_gap_env ? std::stod(stop_gap_env) : -1.0;
  const char* max_rss_env = std::getenv("POINT_BENCH_MAX_RSS_MIB");
  const double max_rss = max_rss_env ? std::stod(max_rss_env) : -1.0;
  std::optional<double> memory_stop;  // CPU (or wall) seconds at which the memory cap stopped the run
  bool gap_stop = false;
  std::unique_ptr<std::ofstream> trace;
  if (const char* t = std::getenv("POINT_BENCH_TRACE")) {
    trace = std::make_unique<std::ofstream>(t);
    *trace << "# cpu_seconds lower upper\n";
  }
  opts.progress = std::getenv("POINT_BENCH_PROGRESS") != nullptr;
  if (const char* t = std::getenv("POINT_BENCH_THREADS")) opts.threads = std::atoi(t);  // default: every core
  if (const char* t = std::getenv("POINT_BENCH_TRIAL_RATIOS")) {
    opts.point.trial_ratios.clear();
    for (std::string r = t; !r.empty();) {
      const size_t c = r.find(',');
      opts.point.trial_ratios.push_back(std::stod(r.substr(0, c)));
      r = c == std::string::npos ? "" : r.substr(c + 1);
    }
  }
  const double load_cpu0 = CpuSeconds();
  core::StopControl load_clock;
  diag::Sink sink;
  auto model = pipeline::LoadModel(path, load, sink);
  if (!model) {
    std::fprintf(stderr, "point_bench: cannot load %s: %s\n", path.c_str(), model.error().message.c_str());
    return 1;
  }
  const double load_seconds = load_clock.Elapsed(), load_cpu = CpuSeconds() - load_cpu0;
  const long rss_loaded = StatusKiB("VmRSS:"), peak_loaded = PeakRssKiB();
  const double marks[] = {1, 10, 60};
  std::optional<std::pair<double, double>> at_mark[3], at_quarter;
  std::pair<double, double> last{NAN, NAN};
  std::optional<double> time_to_1pct, time_to_5pct, first_report;
  double cpu0 = 0;
  double last_t = 0, next_trace = 0;
  int reports = 0;
  opts.point.observer = [&](double wall_t, double lo, double up) {
    double t = wall ? wall_t : CpuSeconds() - cpu0;
    last_t = t;
    ++reports;
    if (!first_report) first_report = t;
    if (!wall && t >= budget) core::StopControl::Interrupt();
    for (int i = 0; i < 3; ++i)
      if (t <= marks[i]) at_mark[i] = std::make_pair(lo, up);
    if (t <= budget / 4) at_quarter = std::make_pair(lo, up);
    last = {lo, up};
    const double gap = up - lo;
    if (!time_to_1pct && gap <= 0.01 * std::abs(up)) time_to_1pct = t;
    if (!time_to_5pct && gap <= 0.05 * std::abs(up)) time_to_5pct = t;
    if (stop_gap >= 0 && gap <= stop_gap * std::abs(up)) {
      gap_stop = true;
      core::StopControl::Interrupt();
    }
    if (max_rss > 0 && !memory_stop && RssMiB() > max_rss) {
      memory_stop = t;
      core::StopControl::Interrupt();
    }
    if (trace && t >= next_trace) {
      char line[96];
      std::snprintf(line, sizeof line, "%.3f %.6f %.6f\n", t, lo, up);
      *trace << line;
      next_trace = std::max(t * 1.12, t + 0.01);  // ~20 lines per tenfold of time
    }
  };
  auto solver = solve::MakeSolver(opts);
  if (!solver) {
    std::fprintf(stderr, "point_bench: %s\n", solver.error().message.c_str());
    return 2;
  }
  core::StopControl stop(opts.time_limit);
  cpu0 = CpuSeconds();
  auto res = (**solver)(*model, stop);
  if (!res) {
    std::fprintf(stderr, "point_bench: %s\n", res.error().message.c_str());
    return 1;
  }
  if (trace) {
    char line[96];
    std::snprintf(line, sizeof line, "%.3f %.6f %.6f\n", last_t, *res->stats.lower, *res->stats.upper);
    *trace << line;
  }
  nlohmann::json j;
  j["model"] = path.substr(path.find_last_of('/') + 1);
  if (!load.defines.empty()) j["params"] = params;
  j["states"] = model->num_states();
  j["actions"] = model->num_actions();
  j["observations"] = model->num_observations();
  j["nonzeros_T"] = model->TransitionNonzeros();
  j["nonzeros_O"] = model->ObservationNonzeros();
  j["model_mib"] = static_cast<double>(model->MemoryBytes()) / (1 << 20);
  j["solver"] = opts.solver;
  j["load_seconds"] = load_seconds;
  j["load_cpu_seconds"] = load_cpu;
  j["rss_after_load_mib"] = rss_loaded / 1024.0;
  j["peak_rss_load_mib"] = peak_loaded / 1024.0;
  j["first_report_seconds"] = first_report ? nlohmann::json(*first_report) : nlohmann::json(nullptr);
  j["reports"] = reports;
  for (int i = 0; i < 3; ++i) {
    std::string k = "bounds_at_" + std::to_string(static_cast<int>(marks[i])) + "s";
    if (at_mark[i] && last_t >= marks[i])
      j[k] = {at_mark[i]->first, at_mark[i]->second};
    else
      j[k] = nullptr;
  }
  // The trace is thinned (a row up to 12% of the time before the mark); this is the last report.
  if (at_quarter && last_t >= budget / 4)
    j["bounds_at_quarter"] = {at_quarter->first, at_quarter->second};
  else
    j["bounds_at_quarter"] = nullptr;
  j["time_to_5pct_gap"] = time_to_5pct ? nlohmann::json(*time_to_5pct) : nlohmann::json(nullptr);
  j["time_to_1pct_gap"] = time_to_1pct ? nlohmann::json(*time_to_1pct) : nlohmann::json(nullptr);
  j["seconds"] = last_t;
  j["stopped_by"] = memory_stop ? "memory" : gap_stop ? "gap" : last_t >= budget ? "budget" : "solver";
  if (max_rss > 0) j["max_rss_mib"] = max_rss;
  j["clock"] = wall ? "wall" : "cpu";
  j["wall_seconds"] = res->stats.seconds;
  j["lower"] = *res->stats.lower;
  j["upper"] = *res->stats.upper;
  j["gap"] = *res->stats.upper - *res->stats.lower;
  j["converged"] = res->stats.converged;
  j["iterations"] = res->stats.iterations;
  j["vectors"] = res->value_function.vectors.size();
  j["peak_rss_mib"] = PeakRssKiB() / 1024.0;
  std::cout << j.dump() << "\n";
  return 0;
}
