// Branch and bound over deterministic controllers (bnb.hpp) against an independent brute force:
// every deterministic controller of exactly N nodes (every labeling, every start node: which
// covers every controller of at most N nodes), each evaluated by a plain dense linear solve
// written here, the best value at b0 compared with the search's optimum per size.

#include "solve/controller/bnb.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "core/evaluate.hpp"
#include "solve/controller/controller_solvers.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve {
namespace {

// tiger.95's optimal value at the uniform belief (pomdp-solve; the literature value).
constexpr double kTigerExact = 19.371368;

// max over start nodes of b0 . V_n for the controller (action, next) of N nodes, V from
//   V(n, s) = R(s, a_n) + gamma sum_s' T[a_n](s, s') sum_z O[a_n](s', z) V(next(n, z), s').
struct BruteForce {
  explicit BruteForce(const ir::Model& model) : m(model) {
    S = m.num_states();
    A = m.num_actions();
    Z = m.num_observations();
    for (int a = 0; a < A; ++a) {
      T.push_back(Eigen::MatrixXd(m.T[a]));
      O.push_back(Eigen::MatrixXd(m.O[a]));
    }
  }
  double Value(const std::vector<int>& action, const std::vector<int>& next, int N) const {
    Eigen::MatrixXd L = Eigen::MatrixXd::Identity(N * S, N * S);
    Eigen::VectorXd r(N * S);
    for (int n = 0; n < N; ++n)
      for (int s = 0; s < S; ++s) {
        const int a = action[n];
        r(n * S + s) = m.R(s, a);
        for (int s2 = 0; s2 < S; ++s2)
          for (int z = 0; z < Z; ++z)
            L(n * S + s, next[n * Z + z] * S + s2) -= m.discount * T[a](s, s2) * O[a](s2, z);
      }
    Eigen::VectorXd v = L.fullPivLu().solve(r);
    double best = -1e300;
    for (int n = 0; n < N; ++n) best = std::max(best, v.segment(n * S, S).dot(m.start));
    return best;
  }
  // Every assignment of actions (A^N) and successors (N^(N Z)), as one mixed-radix counter.
  double Best(int N) const {
    std::vector<int> action(N, 0), next(static_cast<size_t>(N) * Z, 0);
    double best = -1e300;
    while (true) {
      best = std::max(best, Value(action, next, N));
      int i = 0;
      for (; i < N * Z; ++i) {
        if (++next[i] < N) break;
        next[i] = 0;
      }
      if (i < N * Z) continue;
      int k = 0;
      for (; k < N; ++k) {
        if (++action[k] < A) break;
        action[k] = 0;
      }
      if (k == N) break;
    }
    return best;
  }
  const ir::Model& m;
  int S = 0, A = 0, Z = 0;
  std::vector<Eigen::MatrixXd> T, O;
};

controller::BnbResult Bnb(const ir::Model& m, int N, std::optional<double> limit = std::nullopt,
                          const core::PolicyGraph* incumbent = nullptr) {
  SolverOptions o;
  o.controller.max_nodes = N;
  StopControl stop(limit);
  auto r = controller::RunBnb(m, o, stop, incumbent);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : controller::BnbResult{};
}

// The search's graph is what it says: its exact value (the project's sparse evaluation), at most
// N nodes.
void ExpectConsistent(const ir::Model& m, const controller::BnbResult& r, int N) {
  EXPECT_LE(r.graph.num_nodes(), N);
  auto ev = core::Evaluate(m, r.graph);
  ASSERT_TRUE(ev.ok()) << ev.error().message;
  EXPECT_NEAR(ev->value_at_start, r.value, 1e-8);
  EXPECT_GE(r.upper, r.value - 1e-12);
}

void CompareWithBruteForce(const ir::Model& m, int max_n) {
  BruteForce bf(m);
  for (int N = 1; N <= max_n; ++N) {
    SCOPED_TRACE(N);
    const double expected = bf.Best(N);
    const auto r = Bnb(m, N);
    EXPECT_TRUE(r.optimal);
    EXPECT_NEAR(r.value, expected, 1e-7 * std::max(1.0, std::abs(expected)));
    ExpectConsistent(m, r, N);
    std::printf("N=%d: brute force %.9f, bnb %.9f (%lld bounded, %lld evaluated)\n", N, expected, r.value,
                static_cast<long long>(r.bounded), static_cast<long long>(r.evaluated));
  }
}

TEST(Bnb, TigerMatchesBruteForceUpToThreeNodes) { CompareWithBruteForce(support::Tiger95(), 3); }

TEST(Bnb, CheeseMatchesBruteForceUpToTwoNodes) {
  CompareWithBruteForce(support::LoadModel("cheese.95.POMDP"), 2);
}

TEST(Bnb, OneDMatchesBruteForceUpToThreeNodes) { CompareWithBruteForce(support::LoadModel("1d.POMDP"), 3); }

// At 5 nodes (the size of tiger.95's minimized exact policy graph) the optimum is the exact
// optimal value.
TEST(Bnb, TigerFiveNodesReachTheExactOptimum) {
  const auto m = support::Tiger95();
  const auto r = Bnb(m, 5, 120.0);
  EXPECT_TRUE(r.optimal);
  EXPECT_NEAR(r.value, kTigerExact, 1e-6);
  ExpectConsistent(m, r, 5);
  // The search's upper bound on V*(b0) is one.
  EXPECT_GE(r.policy_upper, kTigerExact - 1e-6);
  std::printf("U(b0) = %.9f\n", r.policy_upper);
}

// Stopped at once, the search keeps the incumbent it was given and certifies a bound that is at
// least the true optimum (brute force).
TEST(Bnb, StoppedSearchKeepsTheIncumbentAndAValidBound) {
  const auto m = support::Tiger95();
  core::PolicyGraph listen;  // always listen: -20
  listen.num_observations = 2;
  listen.action = {0};
  listen.next = {0, 0};
  const auto r = Bnb(m, 3, 0.0, &listen);
  EXPECT_FALSE(r.optimal);
  EXPECT_NEAR(r.value, -20.0, 1e-9);
  EXPECT_GE(r.upper, BruteForce(m).Best(3) - 1e-9);
  EXPECT_GE(r.upper, r.value);
}

// `--solver bnb` is registered and hands its graph over with the search's bound.
TEST(Bnb, RegisteredSolverReportsItsBound) {
  const auto m = support::Tiger95();
  SolverOptions o;
  o.solver = "bnb";
  o.controller.max_nodes = 2;
  auto solver = MakeSolver(o);
  ASSERT_TRUE(solver.ok());
  StopControl stop;
  auto r = (**solver)(m, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->graph.has_value());
  EXPECT_TRUE(r->stats.converged);
  ASSERT_TRUE(r->stats.controller_bound.has_value());
  EXPECT_NEAR(*r->stats.controller_bound, *r->stats.lower, 1e-12);
  EXPECT_NEAR(*r->stats.lower, BruteForce(m).Best(2), 1e-7);
  ASSERT_TRUE(r->stats.upper.has_value());  // U(b0), a bound on every policy
  EXPECT_GE(*r->stats.upper, kTigerExact - 1e-6);
}

}  // namespace
}  // namespace ipomdpc::solve
