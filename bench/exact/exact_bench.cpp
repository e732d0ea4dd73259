// exact_bench MODEL SOLVER [--lp auto|clp|dense|exact] [--threads N] [--epsilon E] [--horizon N]
//             [--time-limit S] [--progress]
// Solves one model (Cassandra .POMDP, or .ipomdp through the language front end) with one registered solver and prints a one-line JSON record
// (solver, model, value_at_start, vectors, iterations, converged, seconds, peak RSS in KiB).
// Used by bench/exact/run_exact_bench.sh; the model is loaded as `ipomdpc` loads it
// (pipeline::LoadModel) and the solver run directly, without the policy stage.

#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "pipeline/load.hpp"
#include "solve/solver.hpp"

using namespace ipomdpc;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: exact_bench MODEL SOLVER [options]\n");
    return 2;
  }
  solve::SolverOptions opts;
  opts.solver = argv[2];
  for (int i = 3; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--lp") opts.exact.lp = next();
    else if (a == "--threads") opts.threads = std::stoi(next());
    else if (a == "--epsilon") opts.exact.epsilon = std::stod(next());
    else if (a == "--horizon") opts.horizon = std::stoi(next());
    else if (a == "--time-limit") opts.time_limit = std::stod(next());
    else if (a == "--progress") opts.progress = true;
    else if (a == "--prune-tolerance") opts.exact.prune_tolerance = std::stod(next());
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  diag::Sink sink;
  const std::string path = argv[1];
  auto m = pipeline::LoadModel(path, {}, sink);
  if (!m) {
    std::fprintf(stderr, "%s", diag::Render(m.error()).c_str());
    return 1;
  }
  auto solver = solve::MakeSolver(opts);
  if (!solver) {
    std::fprintf(stderr, "%s", diag::Render(solver.error()).c_str());
    return 1;
  }
  core::StopControl stop(opts.time_limit);
  core::StopControl::InstallSignalHandler();
  auto r = (**solver)(*m, stop);
  if (!r) {
    std::fprintf(stderr, "%s", diag::Render(r.error()).c_str());
    return 1;
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  const auto& st = r->stats;
  std::printf(
      "{\"solver\": \"%s\", \"model\": \"%s\", \"value_at_start\": %.9f, \"alpha_vectors\": %zu, "
      "\"iterations\": %d, \"converged\": %s, \"bellman_residual\": %.3e, \"seconds\": %.4f, "
      "\"cpu_seconds\": %.4f, \"peak_rss_kib\": %ld, \"threads\": %d, \"lp\": \"%s\"}\n",
      st.solver.c_str(), m->name.c_str(), r->value_function.ValueAt(m->start),
      r->value_function.vectors.size(), st.iterations, st.converged ? "true" : "false",
      st.bellman_residual, st.seconds,
      ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec),
      ru.ru_maxrss, opts.threads, st.lp_backend.c_str());
  return 0;
}
