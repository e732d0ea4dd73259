// AlphaSet's bookkeeping against a plain list: pointwise-dominance pruning on insertion (with
// its shortcuts: the sums and the witness entries compared first), Retain (compacted in place,
// or rebuilt when the set shrank past half its copy), and the transposed copy read by Value.
#include "solve/point/alpha_set.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace ipomdpc::solve::point {
namespace {

struct Lcg {  // a fixed generator: the same cases on every machine
  uint64_t x = 7;
  double Uniform() {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  }
  int Below(int n) { return static_cast<int>(Uniform() * n); }
};

bool Geq(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (a[i] < b[i]) return false;
  return true;
}

// Vectors that agree on most states (as RockSample's do) and differ on a few, some by exactly
// nothing, so that dominance both ways and ties occur.
Alpha RandomAlpha(Lcg& rng, int S) {
  Alpha a;
  a.v = Eigen::VectorXd::Constant(S, 1.0);
  for (int k = 0; k < 4; ++k) a.v[rng.Below(S)] = static_cast<double>(rng.Below(5));
  a.action = rng.Below(3);
  const int s = rng.Below(S);
  a.witness.idx = {static_cast<int32_t>(s)};
  a.witness.val = {1.0};
  return a;
}

double BruteValue(const std::vector<Eigen::VectorXd>& kept, const SparseBelief& b) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : kept) best = std::max(best, b.Dot(v));
  return best;
}

TEST(AlphaSet, AddRetainAndValueAgreeWithAPlainList) {
  const int S = 40;
  Lcg rng;
  AlphaSet set;
  std::vector<Eigen::VectorXd> kept;  // the reference, in insertion order
  int dominated = 0, removals = 0, retains = 0;
  for (int step = 0; step < 3000; ++step) {
    if (step % 97 == 96 && !kept.empty()) {
      // Keep a random part: sometimes most (compacted in place), sometimes very little (rebuilt).
      const double share = (step / 97) % 2 ? 0.9 : 0.1;
      std::vector<char> keep(kept.size());
      std::vector<Eigen::VectorXd> next;
      for (size_t i = 0; i < kept.size(); ++i) {
        keep[i] = rng.Uniform() < share;
        if (keep[i]) next.push_back(kept[i]);
      }
      set.Retain(keep);
      kept = std::move(next);
      ++retains;
    } else {
      Alpha a = RandomAlpha(rng, S);
      bool is_dominated = false;
      for (const auto& v : kept) is_dominated = is_dominated || Geq(v, a.v);
      const Eigen::VectorXd v = a.v;
      ASSERT_EQ(set.Add(std::move(a)), !is_dominated) << "step " << step;
      if (is_dominated) {
        ++dominated;
      } else {
        std::vector<Eigen::VectorXd> next;
        for (const auto& old : kept)
          if (!Geq(v, old)) next.push_back(old);
        removals += static_cast<int>(kept.size() - next.size());
        next.push_back(v);
        kept = std::move(next);
      }
    }
    ASSERT_EQ(set.size(), kept.size()) << "step " << step;
    for (size_t i = 0; i < kept.size(); ++i) ASSERT_EQ(set.alphas()[i].v, kept[i]) << "step " << step;
    if (step % 10 == 0) {
      SparseBelief b;
      for (int s = 0; s < S; s += 1 + rng.Below(6)) {
        b.idx.push_back(s);
        b.val.push_back(rng.Uniform());
      }
      ASSERT_NEAR(set.Value(b), BruteValue(kept, b), 1e-12) << "step " << step;
    }
  }
  // The cases the shortcuts must get right did occur.
  EXPECT_GT(dominated, 100);
  EXPECT_GT(removals, 100);
  EXPECT_GT(retains, 20);
}

}  // namespace
}  // namespace ipomdpc::solve::point
