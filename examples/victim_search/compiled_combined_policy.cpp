// Both initiatives from one policy, compiled from models/search_and_safety.ipomdp by
// ipomdpc_compile at build time (examples/victim_search/CMakeLists.txt, -D distances=4 for the
// simulator's four clearance levels).
#include <memory>

#include "combined.hpp"
#include "search_and_safety.hpp"  // generated, namespace vs_combined

namespace victim_search {
namespace {

namespace gen = vs_combined;
namespace of = gen::observation_factors;
static_assert(gen::kNumObservations == 2 * 10 * 2 * 4 * 4 * 4,
              "the combined model must observe human x explored (10) x victim x joystick x obstacle x distance (4)");
static_assert(static_cast<int>(of::human::explore) == static_cast<int>(HumanAction::kExplore) &&
                  static_cast<int>(of::victim::victim1) == 1 &&
                  static_cast<int>(of::joystick::right) == static_cast<int>(DriveDirection::kRight) &&
                  static_cast<int>(of::obstacle::right_side) == static_cast<int>(ObstacleBearing::kRightSide) &&
                  static_cast<int>(of::distance::dist3) == 3,
              "the combined model's observation factors must follow policy.hpp's and safety.hpp's value order");
static_assert(static_cast<int>(gen::Action::seize) == static_cast<int>(CombinedAction::kSeize) &&
                  static_cast<int>(gen::Action::avoid) == static_cast<int>(CombinedAction::kAvoid),
              "the combined model's actions must be (follow, seize, avoid)");

class CompiledCombinedPolicy final : public CombinedPolicy {
 public:
  void Reset() override { runtime_.reset(); }
  CombinedAction Decide(const CombinedObservation& z) override {
    const gen::Observation o = gen::encode_observation(
        static_cast<of::human>(z.search.a_h), static_cast<of::explored>(z.search.s_e),
        z.search.s_v ? of::victim::victim1 : of::victim::victim0, static_cast<of::joystick>(z.safety.command),
        static_cast<of::obstacle>(z.safety.obstacle), static_cast<of::distance>(z.safety.distance));
    return static_cast<CombinedAction>(static_cast<int>(runtime_.step(o)));
  }

 private:
  gen::Runtime runtime_;
};

}  // namespace

std::unique_ptr<CombinedPolicy> MakeCompiledCombinedPolicy() { return std::make_unique<CompiledCombinedPolicy>(); }

}  // namespace victim_search
