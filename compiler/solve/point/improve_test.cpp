// ImproveAtBeliefs (plans for vectors that have none) on hallway: from the blind policy's
// controller (about 0.05 at b0), guided by sarsop's vectors, a few sweeps reach the vectors'
// value at b0 (about 0.9), and the result is a closed, rooted value function whose extracted
// graph is worth at least that; the same bytes on every run.

#include <gtest/gtest.h>

#include <string>

#include "policy/certify.hpp"
#include "solve/point/belief.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/improve.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve::point {
namespace {

TEST(ImproveAtBeliefs, GivesClosedPlansWorthTheirValueFromTheBlindController) {
  const ir::Model hallway = support::LoadModel("hallway.POMDP");
  const ir::Model* m = &hallway;
  ASSERT_GT(m->num_states(), 0);
  // The seed: one node per action, each its own successor for every observation, valued by
  // the blind iteration (a lower bound on each self-loop's value).
  PointModel pm(*m);
  const ActionVectors blind = BlindPolicyVectors(pm);
  ValueFunction seed;
  seed.closed = true;
  for (int a = 0; a < m->num_actions(); ++a) {
    AlphaVector v;
    v.values = blind.vectors[static_cast<size_t>(a)];
    v.action = a;
    v.successor.assign(static_cast<size_t>(m->num_observations()), a);
    seed.vectors.push_back(std::move(v));
  }
  SolverOptions so;
  so.solver = "sarsop";
  so.point.precision = 0.3;
  auto solver = MakeSolver(so);
  ASSERT_TRUE(solver.ok());
  StopControl stop(std::nullopt);
  auto guide = (**solver)(*m, stop);
  ASSERT_TRUE(guide.ok());

  ImproveReport r;
  ImproveOptions io;
  io.target = guide->value_function.ValueAt(m->start);  // sarsop's lower bound there, about 0.9
  const ValueFunction plans = ImproveAtBeliefs(*m, seed, guide->value_function, io, &r);
  EXPECT_TRUE(plans.closed);
  EXPECT_TRUE(plans.rooted);
  EXPECT_GT(r.beliefs, 100);
  EXPECT_NEAR(r.start_value, seed.ValueAt(m->start), 1e-12);
  EXPECT_GE(r.value, io.target);  // from the blind value, about 0.05
  EXPECT_LT(r.sweeps, 10);
  EXPECT_NEAR(plans.ValueAt(m->start), r.value, 1e-12);
  auto certified = policy::Certify(*m, plans);
  ASSERT_TRUE(certified.ok());
  ASSERT_TRUE(certified->certified_value);
  EXPECT_GE(*certified->certified_value, r.value - 1e-9);

  const ValueFunction again = ImproveAtBeliefs(*m, seed, guide->value_function, io);
  ASSERT_EQ(again.vectors.size(), plans.vectors.size());
  for (size_t i = 0; i < plans.vectors.size(); ++i) {
    EXPECT_EQ(again.vectors[i].values, plans.vectors[i].values);
    EXPECT_EQ(again.vectors[i].successor, plans.vectors[i].successor);
  }
}

}  // namespace
}  // namespace ipomdpc::solve::point
