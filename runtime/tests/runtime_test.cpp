// Behaviour of the runtimes on hand-written tables (fixture_policy.hpp): the documented
// fallbacks and the belief update, in float and fixed point.
#include <gtest/gtest.h>

#include "fixture_policy.hpp"

namespace {

using fixture::Action;
using fixture::Observation;

#ifndef IPOMDP_FALLBACK_KEEP_ACTION
TEST(GraphRuntime, StepsAndFallsBack) {
  ipomdp::graph_runtime<fixture::Policy> r;
  EXPECT_EQ(r.node(), 0);
  EXPECT_EQ(r.action(), Action::follow);
  EXPECT_EQ(r.step(Observation::alarm), Action::seize);  // 0 -> 1
  EXPECT_EQ(r.node(), 1);
  EXPECT_TRUE(r.last_step_ok());
  EXPECT_EQ(r.step(static_cast<Observation>(3)), Action::follow);  // out of range: safe action
  EXPECT_EQ(r.node(), 1);                                          // node kept
  EXPECT_FALSE(r.last_step_ok());
  EXPECT_EQ(r.action(), Action::seize);
  EXPECT_EQ(r.step_index(0xffffffffu), Action::follow);
  EXPECT_EQ(r.step(Observation::quiet), Action::follow);  // 1 -> 0
  EXPECT_TRUE(r.last_step_ok());
  EXPECT_FALSE(r.set_node(3));
  EXPECT_TRUE(r.set_node(2));
  EXPECT_EQ(r.step(Observation::quiet), Action::seize);  // 2 -> 2
  r.reset();
  EXPECT_EQ(r.node(), 0);
  EXPECT_EQ(ipomdp::graph_runtime<fixture::Policy>::successor(9, 0), 9);
  EXPECT_EQ(ipomdp::graph_runtime<fixture::Policy>::action_of(9), Action::follow);
}
#endif

template <typename B>
void CheckBelief(double one) {
  ipomdp::belief_runtime<B> r;
  EXPECT_EQ(r.action(), Action::follow);  // b0 = (1, 0): vector 0 (follow) is best
  EXPECT_EQ(r.step(Observation::alarm), Action::follow);  // P(alarm | s0, follow) = 0 -> impossible
  EXPECT_FALSE(r.last_step_ok());
  EXPECT_EQ(r.belief()[0] / one, 1.0);
  // Under follow, observation 'quiet' reveals state 0 and 'alarm' state 1, from a uniform belief.
  EXPECT_EQ(r.step(Observation::quiet), Action::follow);
  EXPECT_TRUE(r.last_step_ok());
  EXPECT_EQ(r.step(Observation::unknown), Action::follow);  // no row for (follow, unknown)
  EXPECT_FALSE(r.last_step_ok());
  EXPECT_EQ(r.step_index(77), Action::follow);
  EXPECT_FALSE(r.last_step_ok());
}

TEST(BeliefRuntime, FloatAndFixed) {
  CheckBelief<fixture::Belief<float, 0>>(1.0);
  CheckBelief<fixture::Belief<std::int32_t, 16>>(65536.0);
}

// The fixture started in state 1, where vector 1 (seize) is best.
template <typename Scalar, unsigned F>
struct StartsInState1 : fixture::Belief<Scalar, F> {
  using Base = fixture::Belief<Scalar, F>;
  static constexpr Scalar kStart1[2] = {Scalar(0), Base::kOne};
  static constexpr const Scalar* start_belief = kStart1;
};

// A failed step returns an action, which the caller executes: action() must be that action,
// since the next update is computed for action() (before the fix, action() stayed seize while
// step() had returned follow).
template <typename B>
void CheckFailedStepAction() {
  ipomdp::belief_runtime<B> r;
  ASSERT_EQ(r.action(), Action::seize);
  const Action returned = r.step_index(77);  // out of range
  EXPECT_FALSE(r.last_step_ok());
  EXPECT_EQ(r.action(), returned);
#ifdef IPOMDP_FALLBACK_KEEP_ACTION
  EXPECT_EQ(returned, Action::seize);  // the current action, kept
#else
  EXPECT_EQ(returned, Action::follow);  // the safe action
  EXPECT_EQ(r.step(Observation::alarm), Action::seize);  // the belief was kept: state 1
  EXPECT_TRUE(r.last_step_ok());
#endif
  r.reset();
  const Action impossible = r.step(Observation::unknown);  // probability 0: the same rule
  EXPECT_FALSE(r.last_step_ok());
  EXPECT_EQ(r.action(), impossible);
}

TEST(BeliefRuntime, FailedStepBecomesTheAction) {
  CheckFailedStepAction<StartsInState1<float, 0>>();
  CheckFailedStepAction<StartsInState1<std::int32_t, 16>>();
}

#ifdef IPOMDP_FALLBACK_KEEP_ACTION
TEST(GraphRuntime, FallbackKeepsTheAction) {
  ipomdp::graph_runtime<fixture::Policy> r;
  EXPECT_EQ(r.step(Observation::alarm), Action::seize);  // 0 -> 1
  EXPECT_EQ(r.step_index(200), Action::seize);           // kept, not the safe action (follow)
  EXPECT_FALSE(r.last_step_ok());
}
#endif

}  // namespace
