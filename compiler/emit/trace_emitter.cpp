#include "emit/trace_emitter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "core/sample.hpp"

namespace ipomdpc::emit {
namespace {

// Uniform in [0, 1) from the standardized mt19937_64 sequence (same on every platform).
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A column of row `r` of T[a] or O[a]; -1 when the row is empty.
int SampleRow(const ir::SparseMatrix& M, int r, std::mt19937_64& rng) { return core::SampleRow(M, r, Uniform(rng)); }

int SampleStart(const Eigen::VectorXd& b, std::mt19937_64& rng) {
  return std::max(0, core::SampleVector(b, Uniform(rng)));
}

}  // namespace

diag::Expected<std::string> EmitTrace(const ir::Model& m, const core::PolicyGraph& g, const TraceOptions& opts) {
  if (g.num_nodes() == 0 || g.num_observations != m.num_observations()) return diag::Error("trace: graph does not fit the model");
  std::mt19937_64 rng(opts.seed);
  std::string out = fmt::format("# ipomdpc trace: model '{}', {} episodes x {} steps, seed {}, {} observations\n", m.name,
                                opts.episodes, opts.steps, opts.seed, m.num_observations());
  int tick = 0;
  for (int e = 0; e < opts.episodes; ++e) {
    int node = g.start;
    int s = SampleStart(m.start, rng);
    out += fmt::format("{} {}\n", e == 0 ? "start" : "reset", g.action[static_cast<size_t>(node)]);
    for (int t = 0; t < opts.steps; ++t, ++tick) {
      const int a = g.action[static_cast<size_t>(node)];
      if (opts.bad_every > 0 && tick % opts.bad_every == opts.bad_every - 1) {
        // Out of range: node kept, safe action; the world does not move (no action was taken).
        out += fmt::format("{} {}\n", m.num_observations() + tick % 3, opts.safe_action);
        continue;
      }
      int s2 = SampleRow(m.T[static_cast<size_t>(a)], s, rng);
      if (s2 < 0) break;  // absorbing without outgoing mass: end the episode
      int z = SampleRow(m.O[static_cast<size_t>(a)], s2, rng);
      if (z < 0) break;
      s = s2;
      node = g.Next(node, z);
      out += fmt::format("{} {}\n", z, g.action[static_cast<size_t>(node)]);
    }
  }
  return out;
}

}  // namespace ipomdpc::emit
