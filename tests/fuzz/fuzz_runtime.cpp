// libFuzzer target: the firmware runtime's step() on arbitrary observation streams over tables
// emitted by `ipomdpc compile` (generated at build time, see CMakeLists.txt). Byte 0 picks the
// model; each further byte is a raw observation index (out of range too), 0xff is reset().
// Checks, at every tick: the packed and the aligned graph tables give the same node and action;
// node and action are in range; an out-of-range observation keeps the node and returns the safe
// action; the float and fixed-point belief runtimes keep a finite, non-negative belief that sums
// to 1 and act by their chosen vector (by the safe action after a failed step).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_model0_a/tiger.hpp"
#include "fuzz_model0_b/tiger.hpp"
#include "fuzz_model1_a/cheese.hpp"
#include "fuzz_model1_b/cheese.hpp"

namespace {

#define FUZZ_CHECK(cond) \
  do {                   \
    if (!(cond)) std::abort(); \
  } while (0)

template <typename P>
void CheckBelief(const ipomdp::belief_runtime<P>& r, bool fixed) {
  FUZZ_CHECK(static_cast<std::uint32_t>(r.action()) < P::num_actions);
  FUZZ_CHECK(r.vector() < P::num_vectors);
  // After a failed step the action is the one returned (the safe action, which the next update
  // assumes), not the vector's.
  FUZZ_CHECK(r.last_step_ok() ? P::alpha_action[r.vector()] == static_cast<std::uint32_t>(r.action())
                              : r.action() == P::safe_action);
  double sum = 0;
  for (std::uint32_t s = 0; s < P::num_states; ++s) {
    const double b = fixed ? static_cast<double>(r.belief()[s]) / (1 << P::fraction_bits) : static_cast<double>(r.belief()[s]);
    FUZZ_CHECK(std::isfinite(b) && b >= 0);
    sum += b;
  }
  // fixed point truncates each entry: at most one unit in the last place per state below 1.
  const double slack = fixed ? (P::num_states + 1.0) / (1 << P::fraction_bits) + 1e-9 : 1e-4;
  FUZZ_CHECK(std::fabs(sum - 1.0) <= slack);
}

template <typename GA, typename GB, typename BF, typename BX>
void Run(const std::uint8_t* data, std::size_t size) {
  using P = typename GA::policy_type;
  static_assert(P::num_nodes == GB::policy_type::num_nodes, "same graph");
  GA a;
  GB b;
  a.reset();
  b.reset();
  BF bf;
  BX bx;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0xff) {
      a.reset();
      b.reset();
      bf.reset();
      bx.reset();
    } else {
      const auto node_before = a.node();
      const auto act_a = a.step_index(data[i]);
      const auto act_b = b.step_index(data[i]);
      FUZZ_CHECK(static_cast<std::uint32_t>(act_a) == static_cast<std::uint32_t>(act_b));
      FUZZ_CHECK(a.last_step_ok() == (data[i] < P::num_observations));
      FUZZ_CHECK(b.last_step_ok() == a.last_step_ok());
      if (!a.last_step_ok()) {
        FUZZ_CHECK(a.node() == node_before);
        FUZZ_CHECK(act_a == P::safe_action);
      }
      bf.step_index(data[i]);
      bx.step_index(data[i]);
      if (data[i] >= P::num_observations) FUZZ_CHECK(!bf.last_step_ok() && !bx.last_step_ok());
    }
    FUZZ_CHECK(static_cast<std::uint32_t>(a.node()) < P::num_nodes);
    FUZZ_CHECK(a.node() == b.node());
    FUZZ_CHECK(static_cast<std::uint32_t>(a.action()) < P::num_actions);
    FUZZ_CHECK(a.action() == a.action_of(a.node()));
    CheckBelief(bf, false);
    CheckBelief(bx, true);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if (data[0] % 2 == 0)
    Run<fuzz_model0_a::Runtime, fuzz_model0_b::Runtime, fuzz_model0_a::BeliefRuntime, fuzz_model0_b::BeliefRuntime>(data + 1, size - 1);
  else
    Run<fuzz_model1_a::Runtime, fuzz_model1_b::Runtime, fuzz_model1_a::BeliefRuntime, fuzz_model1_b::BeliefRuntime>(data + 1, size - 1);
  return 0;
}
