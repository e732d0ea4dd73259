#include "solve/exact/prune.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ipomdpc::solve::exact {
namespace {

Eigen::MatrixXd Cols(std::initializer_list<std::initializer_list<double>> cols) {
  int n = static_cast<int>(cols.size());
  int s = static_cast<int>(cols.begin()->size());
  Eigen::MatrixXd m(s, n);
  int j = 0;
  for (auto c : cols) {
    int i = 0;
    for (double x : c) m(i++, j) = x;
    ++j;
  }
  return m;
}

class PruneTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PruneTest, KeepsExactlyTheUpperSurface) {
  // Two states: lines over b in [0, 1]. (0,1) and (1,0) cross at 0.5 with value 0.5;
  // (0.6, 0.6) beats both there; (0.4, 0.4) is below the surface everywhere; (0, 0.9) is
  // pointwise dominated by (0, 1).
  Eigen::MatrixXd v = Cols({{0, 1}, {0.4, 0.4}, {1, 0}, {0, 0.9}, {0.6, 0.6}});
  auto lp = MakeDominanceLp(GetParam());
  PruneContext ctx;
  ctx.lp = lp.get();
  PruneResult r = Prune(v, {}, ctx);
  EXPECT_EQ(r.kept, (std::vector<int>{0, 2, 4}));
  ASSERT_EQ(r.witnesses.size(), 3u);
  // Each witness really is a belief where its vector is best.
  for (size_t k = 0; k < r.kept.size(); ++k) {
    EXPECT_EQ(LexBestAt(v, r.witnesses[k]), r.kept[k]);
    EXPECT_NEAR(r.witnesses[k].sum(), 1.0, 1e-12);
  }
}

TEST_P(PruneTest, VectorBestOnlyInsideNeedsTheLp) {
  // Three states: corners are won by the unit vectors; (0.4, 0.4, 0.4) wins only at the centre.
  Eigen::MatrixXd v = Cols({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.4, 0.4, 0.4}, {0.3, 0.3, 0.3}});
  auto lp = MakeDominanceLp(GetParam());
  PruneContext ctx;
  ctx.lp = lp.get();
  PruneResult r = Prune(v, {}, ctx);
  EXPECT_EQ(r.kept, (std::vector<int>{0, 1, 2, 3}));
}

TEST_P(PruneTest, RandomSetsAgreeWithDenseSampling) {
  // Check against an independent oracle: a vector is useful iff it is the strict best at some
  // sampled belief (dense grid, 3 states). Vectors whose margin is tiny could be missed by the
  // grid, so the sets are drawn to make that unlikely; the check is kept ⊇ grid winners and
  // every kept vector beats the others by > 0 at its witness.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixXd v(3, 30);
    for (int j = 0; j < 30; ++j)
      for (int s = 0; s < 3; ++s) v(s, j) = u(rng);
    auto lp = MakeDominanceLp(GetParam());
    PruneContext ctx;
    ctx.lp = lp.get();
    PruneResult r = Prune(v, {}, ctx);
    std::vector<char> kept(30, 0);
    for (int k : r.kept) kept[k] = 1;
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        Eigen::Vector3d b(i, j, n - i - j);
        b /= n;
        EXPECT_TRUE(kept[LexBestAt(v, b)]) << "grid winner pruned";
      }
    for (size_t k = 0; k < r.kept.size(); ++k) {
      const auto& b = r.witnesses[k];
      double mine = v.col(r.kept[k]).dot(b);
      for (int j = 0; j < 30; ++j)
        if (j != r.kept[k] && kept[j]) {
          EXPECT_GT(mine, v.col(j).dot(b) - 1e-9);
        }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, PruneTest, ::testing::Values("clp", "exact", "dense"));

// Prunes of at least kSplitPrune candidates run as two halves and a final prune of their union.
// Oracle: the same dense-grid winners as above (3 states), for a plain set and a cross-sum, each
// large enough to split; and the split must keep what the unsplit filter keeps.
class SplitPruneTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SplitPruneTest, SplitPruneKeepsEveryGridWinnerAndMatchesTheUnsplitFilter) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd plain(3, 2400), a(3, 48), b(3, 45);
  for (int j = 0; j < plain.cols(); ++j)
    for (int s = 0; s < 3; ++s) plain(s, j) = u(rng);
  // Parts with many useful vectors: points on a sphere cap (each is best somewhere).
  auto cap = [&](Eigen::MatrixXd& m) {
    for (int j = 0; j < m.cols(); ++j) {
      Eigen::Vector3d x(u(rng), u(rng), u(rng));
      m.col(j) = x.normalized();
    }
  };
  cap(a);
  cap(b);
  Eigen::MatrixXd sums(3, a.cols() * b.cols());
  for (int i = 0; i < a.cols(); ++i)
    for (int j = 0; j < b.cols(); ++j) sums.col(i * b.cols() + j) = a.col(i) + b.col(j);
  MatrixCandidates plain_c(plain);
  CrossSumCandidates cross_c(a, b);
  ASSERT_GE(plain_c.size(), kSplitPrune);
  ASSERT_GE(cross_c.size(), kSplitPrune);
  for (int which = 0; which < 2; ++which) {
    const Candidates& cand = which == 0 ? static_cast<const Candidates&>(plain_c) : cross_c;
    const Eigen::MatrixXd& all = which == 0 ? plain : sums;
    auto lp = MakeDominanceLp(GetParam());
    PruneContext split, whole;
    split.lp = whole.lp = lp.get();
    whole.split = false;
    PruneResult r = Prune(cand, {}, split);
    PruneResult w = Prune(cand, {}, whole);
    EXPECT_EQ(r.kept, w.kept) << (which ? "cross-sum" : "plain");
    EXPECT_GE(r.kept.size(), which == 0 ? 5u : 40u) << "too few useful vectors for a meaningful check";
    std::vector<char> kept(all.cols(), 0);
    for (int k : r.kept) kept[k] = 1;
    const int n = 60;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        Eigen::Vector3d bel(i, j, n - i - j);
        bel /= n;
        EXPECT_TRUE(kept[LexBestAt(all, bel)]) << "grid winner pruned";
      }
    for (size_t k = 0; k < r.kept.size(); ++k)
      EXPECT_EQ(LexBestAt(all, r.witnesses[k]), r.kept[k]) << "witness is not where the vector wins";
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, SplitPruneTest, ::testing::Values("clp", "dense"));

// Two states take the upper-envelope path (no LP) unless --lp exact. Oracle: CGAL's exact Lark
// filter (the exact back end never takes the envelope path) on the same candidates, the kept
// sets compared index for index. Integer lines in a small range make ties common: parallel
// lines, copies, three lines through one point, lines touching the envelope at one point.
TEST(TwoStatePrune, EnvelopeKeepsWhatTheExactFilterKeeps) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(-6, 6);
  auto exact = MakeDominanceLp("exact");
  auto fast = MakeDominanceLp("dense");
  ASSERT_TRUE(exact->exact());
  int useful = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int na = 3 + trial % 9, nb = 2 + trial % 5;
    Eigen::MatrixXd a(2, na), b(2, nb);
    for (int j = 0; j < na; ++j) a.col(j) << u(rng), u(rng);
    for (int j = 0; j < nb; ++j) b.col(j) << u(rng) * 0.5, u(rng) * 0.5;
    if (trial % 4 == 0) a.col(na - 1) = a.col(0);  // a copy: the lower index stays
    Eigen::MatrixXd sums(2, na * nb);
    for (int i = 0; i < na; ++i)
      for (int j = 0; j < nb; ++j) sums.col(i * nb + j) = a.col(i) + b.col(j);
    for (const Eigen::MatrixXd* m : {&a, &sums}) {
      PruneContext ce, cf;
      ce.lp = exact.get();
      cf.lp = fast.get();
      const PruneResult want = Prune(*m, {}, ce);
      const PruneResult got = Prune(*m, {}, cf);
      EXPECT_EQ(got.kept, want.kept) << "trial " << trial << (m == &a ? " plain" : " sums");
      EXPECT_EQ(cf.lps, 0) << "two states need no LP";
      for (size_t k = 0; k < got.kept.size(); ++k)
        EXPECT_EQ(LexBestAt(*m, got.witnesses[k]), got.kept[k]) << "witness is not where it wins";
      useful += static_cast<int>(want.kept.size());
    }
    // The cross-sum read as parts (envelopes merged) keeps the same sums.
    PruneContext cc, ce;
    cc.lp = fast.get();
    ce.lp = exact.get();
    EXPECT_EQ(Prune(CrossSumCandidates(a, b), {}, cc).kept, Prune(sums, {}, ce).kept) << "trial " << trial;
  }
  EXPECT_GT(useful, 150) << "too few useful vectors for a meaningful check";
}

TEST(TwoStatePrune, TheToleranceDropsWhatAddsLessThanIt) {
  // (0,1) and (1,0) cross at p = 0.5 with value 0.5; (0.5 + h, 0.5 + h) peaks h above them there.
  auto fast = MakeDominanceLp("clp");
  for (double h : {1e-11, 1e-7}) {
    Eigen::MatrixXd v = Cols({{0, 1}, {1, 0}, {0.5 + h, 0.5 + h}});
    PruneContext ctx;
    ctx.lp = fast.get();
    ctx.tolerance = 1e-9;
    const PruneResult r = Prune(v, {}, ctx);
    EXPECT_EQ(r.kept, h < ctx.tolerance ? (std::vector<int>{0, 1}) : (std::vector<int>{0, 1, 2})) << h;
  }
  // A run of near-ties: each of the five middle lines adds 0.6e-9 over its neighbours, but
  // dropping them all would lose more than the tolerance; what remains stays within it.
  Eigen::MatrixXd v(2, 12);
  for (int j = 0; j < 12; ++j) {
    const double p = j / 11.0;  // the tangent lines of a parabola, nearly flat
    const double f = -1e-8 * (p - 0.5) * (p - 0.5), df = -2e-8 * (p - 0.5);
    v.col(j) << f - df * p, f + df * (1 - p);
  }
  PruneContext ctx;
  ctx.lp = fast.get();
  ctx.tolerance = 1e-9;
  const PruneResult r = Prune(v, {}, ctx);
  ASSERT_GE(r.kept.size(), 2u);
  for (int i = 0; i <= 1000; ++i) {
    const Eigen::Vector2d b(1 - i / 1000.0, i / 1000.0);
    double all = -1e300, kept = -1e300;
    for (int j = 0; j < 12; ++j) all = std::max(all, v.col(j).dot(b));
    for (int j : r.kept) kept = std::max(kept, v.col(j).dot(b));
    EXPECT_LE(all - kept, ctx.tolerance * (1 + 1e-6)) << "at p = " << b[1];
  }
}

TEST(LexBestAtCorner, SameAsLexBestAtTheCornerBelief) {
  // Small integers: ties in a row are common, so the lexicographic tie-breaking is exercised.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd m(4, 1 + trial % 13);
    for (int j = 0; j < m.cols(); ++j)
      for (int s = 0; s < 4; ++s) m(s, j) = u(rng);
    for (int s = 0; s < 4; ++s)
      EXPECT_EQ(LexBestAtCorner(m, s), LexBestAt(m, Eigen::VectorXd::Unit(4, s))) << trial << " " << s;
  }
}

TEST(CrossSumCandidates, BestIsSumOfBests) {
  Eigen::MatrixXd a = Cols({{0, 1}, {1, 0}});
  Eigen::MatrixXd b = Cols({{0, 2}, {2, 0}, {0.9, 0.9}});
  CrossSumCandidates c(a, b);
  Eigen::Vector2d belief(0.7, 0.3);
  int best = c.BestAt(belief);
  double best_v = -1e9;
  std::vector<double> buf(2);
  int arg = -1;
  for (int i = 0; i < c.size(); ++i) {
    c.Get(i, buf.data());
    double val = buf[0] * belief[0] + buf[1] * belief[1];
    if (val > best_v) best_v = val, arg = i;
  }
  EXPECT_EQ(best, arg);
}

}  // namespace
}  // namespace ipomdpc::solve::exact
