// What the controller NLP's restarts achieve without a warm start (issue 6): for each seed, two
// restarts of solve::controller::RunNlp (a belief-grounded start and a purely random one), each
// restart's certified deterministic value and the stochastic local optimum's exact value. Usage:
//   nlp_restarts MODEL NODES SEEDS [REFERENCE]
// Prints one line per restart and a summary per kind of start: best, median, worst, and (with
// REFERENCE, e.g. the exact optimum) how many restarts come within 1% of it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "pipeline/load.hpp"
#include "solve/controller/nlp_controller.hpp"

using namespace ipomdpc;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: nlp_restarts MODEL NODES SEEDS [REFERENCE]\n");
    return 2;
  }
  diag::Sink sink;
  auto m = pipeline::LoadModel(argv[1], {}, sink);
  if (!m) {
    std::fprintf(stderr, "%s\n", m.error().message.c_str());
    return 1;
  }
  const int nodes = std::atoi(argv[2]), seeds = std::atoi(argv[3]);
  const bool has_ref = argc > 4;
  const double ref = has_ref ? std::atof(argv[4]) : 0;
  // Per kind of start: the deterministic values reached.
  std::map<std::string, std::vector<double>> by_kind;
  const auto t0 = std::chrono::steady_clock::now();
  int total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    solve::SolverOptions o;
    o.controller.max_nodes = nodes;
    o.seed = static_cast<uint64_t>(seed);
    core::StopControl stop(120.0);
    o.controller.nlp.restarts = 2;  // one belief-grounded, one random start
    auto r = solve::controller::RunNlp(*m, o, stop);
    if (!r) {
      std::printf("seed %d: %s\n", seed, r.error().message.c_str());
      continue;
    }
    for (const auto& rec : r->log) {
      std::printf("seed %3d %-6s: start %12s  stochastic %12.6f  deterministic %12.6f\n", seed,
                  rec.kind.c_str(), rec.start_value ? std::to_string(*rec.start_value).c_str() : "-",
                  rec.stochastic_value, rec.deterministic_value);
      by_kind[rec.kind].push_back(std::max(rec.deterministic_value, rec.start_value.value_or(-1e300)));
      ++total;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (auto& [kind, v] : by_kind) {
    std::sort(v.begin(), v.end());
    std::printf("%s, %d nodes, %s starts (%zu): best %.6f, median %.6f, worst %.6f", m->name.c_str(), nodes,
                kind.c_str(), v.size(), v.back(), v[v.size() / 2], v.front());
    if (has_ref) {
      int within = 0;
      for (double x : v) within += x >= ref - 0.01 * std::abs(ref);
      std::printf("; within 1%% of %.6f: %d", ref, within);
    }
    std::printf("\n");
  }
  if (total > 0) std::printf("%.2f s per restart\n", secs / total);
  return 0;
}
