#include "policy/simulate.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <thread>
#include <vector>

#include "core/belief_update.hpp"
#include "core/random.hpp"
#include "core/sample.hpp"

namespace ipomdpc::policy {

namespace {

// A small, portable generator (xoshiro256**, seeded by SplitMix64 as its authors advise): the
// same stream on every platform, unlike the std:: distributions.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    core::SplitMix64 init(seed);
    for (auto& w : s_) w = init.Next();
  }
  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

int SampleRow(const ir::SparseMatrix& M, int row, Rng& rng) { return core::SampleRow(M, row, rng.Uniform()); }
int SampleDense(const Eigen::VectorXd& p, Rng& rng) { return core::SampleVector(p, rng.Uniform()); }

// Runs `one_run(run, rng) -> return` for every run over threads; statistics in run order.
template <typename OneRun>
SimulationResult RunAll(const SimulateOptions& opts, OneRun one_run) {
  std::vector<double> returns(opts.runs);
  int threads = opts.threads > 0 ? opts.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, opts.runs));
  auto work = [&](int t) {
    for (int r = t; r < opts.runs; r += threads) {
      Rng rng(RunSeed(opts.seed, static_cast<uint64_t>(r)));
      returns[r] = one_run(rng);
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
  }
  SimulationResult res;
  res.runs = opts.runs;
  res.steps = opts.steps;
  double sum = 0;
  for (double x : returns) sum += x;
  res.mean = sum / opts.runs;
  double ss = 0;
  for (double x : returns) ss += (x - res.mean) * (x - res.mean);
  res.stddev = opts.runs > 1 ? std::sqrt(ss / (opts.runs - 1)) : 0.0;
  double half = 0;
  if (opts.runs > 1) {
    boost::math::students_t dist(opts.runs - 1);
    half = boost::math::quantile(boost::math::complement(dist, 0.025)) * res.stddev / std::sqrt(opts.runs);
  }
  res.ci_low = res.mean - half;
  res.ci_high = res.mean + half;
  return res;
}

std::optional<diag::Diagnostic> CheckOptions(const SimulateOptions& o) {
  if (o.runs < 1) return diag::Error("--runs must be at least 1");
  if (o.steps < 0) return diag::Error("--steps must not be negative");
  return std::nullopt;
}

}  // namespace

uint64_t RunSeed(uint64_t root, uint64_t run) {
  core::SplitMix64 mixed(core::SplitMix64(root).Next() ^ run);
  mixed.Next();
  return mixed.Next();
}

diag::Expected<SimulationResult> Simulate(const ir::Model& m, const core::PolicyGraph& g,
                                          const SimulateOptions& opts) {
  if (auto e = CheckOptions(opts)) return *e;
  if (g.num_nodes() == 0 || g.num_observations != m.num_observations())
    return diag::Error("policy graph does not fit the model");
  for (int a : g.action)
    if (a < 0 || a >= m.num_actions()) return diag::Error("policy graph action out of range");
  for (int x : g.next)
    if (x < 0 || x >= g.num_nodes()) return diag::Error("policy graph successor out of range");
  return RunAll(opts, [&](Rng& rng) {
    int s = SampleDense(m.start, rng);
    int node = g.start;
    double ret = 0, disc = 1;
    for (int t = 0; t < opts.steps; ++t) {
      const int a = g.action[node];
      ret += disc * m.R(s, a);
      disc *= m.discount;
      s = SampleRow(m.T[a], s, rng);
      const int z = SampleRow(m.O[a], s, rng);
      node = g.Next(node, z);
    }
    return ret;
  });
}

diag::Expected<SimulationResult> Simulate(const ir::Model& m, const core::ValueFunction& vf,
                                          const SimulateOptions& opts) {
  if (auto e = CheckOptions(opts)) return *e;
  if (vf.vectors.empty()) return diag::Error("no alpha vectors");
  for (const auto& v : vf.vectors)
    if (v.values.size() != m.num_states() || v.action < 0 || v.action >= m.num_actions())
      return diag::Error("alpha vectors do not fit the model");
  return RunAll(opts, [&](Rng& rng) {
    int s = SampleDense(m.start, rng);
    Eigen::VectorXd b = m.start;
    double ret = 0, disc = 1;
    for (int t = 0; t < opts.steps; ++t) {
      const int a = vf.vectors[vf.BestAt(b)].action;
      ret += disc * m.R(s, a);
      disc *= m.discount;
      s = SampleRow(m.T[a], s, rng);
      const int z = SampleRow(m.O[a], s, rng);
      Eigen::VectorXd pred = core::Predict(m, b, a);
      core::Update(m, pred, a, z, &b);  // P(z) > 0 since z was drawn from the true state
    }
    return ret;
  });
}

}  // namespace ipomdpc::policy
