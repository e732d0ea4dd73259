// point_bench MODEL.pomdp SOLVER SECONDS [PRECISION]
// Runs one point-based solver on one model for SECONDS of *CPU time* of this process (or until
// the gap at b0 is below PRECISION, default 1e-3) and prints one JSON line: the bounds at b0
// after 1, 10 and 60 CPU seconds (the last values reported before each mark), the CPU time at
// which the gap first fell below 1% of |upper| (null if never), the final bounds, the number of
// vectors and the peak resident memory of the process (VmHWM), plus the model load time.
// CPU time, not wall time, because the benchmark machine is shared: on a loaded 2-core machine
// the wall clock says little about the solver (set POINT_BENCH_WALL=1 for wall-clock marks; with
// more than one thread, POINT_BENCH_THREADS, the CPU time counts every thread).

#include <time.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "pipeline/load.hpp"
#include "solve/solver.hpp"
#include "core/stop.hpp"

namespace {
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
long PeakRssKiB() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ipomdpc;
  if (argc < 4) {
    std::fprintf(stderr, "usage: point_bench MODEL SOLVER SECONDS [PRECISION]\n");
    return 2;
  }
  std::string path = argv[1];
  solve::SolverOptions opts;
  opts.solver = argv[2];
  const double budget = std::stod(argv[3]);
  const bool wall = std::getenv("POINT_BENCH_WALL") != nullptr;
  // The wall-clock limit is a safety net; the CPU budget stops the solver (as Ctrl-C would).
  opts.time_limit = wall ? budget : 20 * budget + 10;
  opts.point.precision = argc > 4 ? std::stod(argv[4]) : 1e-3;
  opts.progress = std::getenv("POINT_BENCH_PROGRESS") != nullptr;
  if (const char* t = std::getenv("POINT_BENCH_THREADS")) opts.threads = std::atoi(t);  // default: every core
  core::StopControl load_clock;
  diag::Sink sink;
  auto model = pipeline::LoadModel(path, {}, sink);
  if (!model) {
    std::fprintf(stderr, "point_bench: cannot load %s: %s\n", path.c_str(), model.error().message.c_str());
    return 1;
  }
  double load_seconds = load_clock.Elapsed();
  const double marks[] = {1, 10, 60};
  std::optional<std::pair<double, double>> at_mark[3];
  std::pair<double, double> last{NAN, NAN};
  std::optional<double> time_to_1pct;
  double cpu0 = 0;
  double last_t = 0;
  opts.point.observer = [&](double wall_t, double lo, double up) {
    double t = wall ? wall_t : CpuSeconds() - cpu0;
    last_t = t;
    if (!wall && t >= budget) core::StopControl::Interrupt();
    for (int i = 0; i < 3; ++i)
      if (t <= marks[i]) at_mark[i] = std::make_pair(lo, up);
    last = {lo, up};
    if (!time_to_1pct && up - lo <= 0.01 * std::abs(up)) time_to_1pct = t;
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
  nlohmann::json j;
  j["model"] = path.substr(path.find_last_of('/') + 1);
  j["states"] = model->num_states();
  j["solver"] = opts.solver;
  j["load_seconds"] = load_seconds;
  for (int i = 0; i < 3; ++i) {
    std::string k = "bounds_at_" + std::to_string(static_cast<int>(marks[i])) + "s";
    if (at_mark[i] && last_t >= marks[i])
      j[k] = {at_mark[i]->first, at_mark[i]->second};
    else
      j[k] = nullptr;
  }
  j["time_to_1pct_gap"] = time_to_1pct ? nlohmann::json(*time_to_1pct) : nlohmann::json(nullptr);
  j["seconds"] = last_t;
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
