// ipomdp::belief_runtime: belief tracking with alpha vectors, for `ipomdpc compile --runtime belief`.
//
//   victim_search::BeliefRuntime robot;      // = ipomdp::belief_runtime<victim_search::BeliefPolicy>
//   act(robot.action());
//   for (;;) act(robot.step(observe()));
//
// Each step: b'(s') ~ P(z | s', a) * sum_s P(s' | s, a) b(s) over the sparse tables, then the
// action of the best alpha vector at b'. Work per tick is bounded by the table sizes
// (nnz(T_a) + nnz(O_a,z) + vectors x states), with no heap, exceptions or recursion. The scalar
// is float (fraction_bits == 0) or a Q(31-F).F fixed-point value in std::int32_t (fraction_bits F).
//
// Fallback: an out-of-range observation, or one the model gives probability 0 after the last
// action, keeps the belief and returns the safe action (with IPOMDP_FALLBACK_KEEP_ACTION the
// current action), which becomes action(): the next update is computed for the action that was
// executed. last_step_ok() reports false.
#ifndef IPOMDP_BELIEF_HPP_INCLUDED
#define IPOMDP_BELIEF_HPP_INCLUDED

#include <cstdint>

#include "ipomdp/abi.hpp"
#include "ipomdp/config.hpp"

namespace ipomdp {

namespace detail {

/// Arithmetic on the belief scalar: float, or fixed point with F fraction bits.
template <typename T, unsigned F>
struct scalar_ops {
  static_assert(sizeof(T) == 4, "belief scalars are float or std::int32_t");
  using acc = T;
  static constexpr acc mul(T a, T b) noexcept { return a * b; }
  static constexpr T narrow(acc a) noexcept { return a; }
  static constexpr T div(acc a, acc b) noexcept { return a / b; }
  static constexpr acc zero() noexcept { return acc(0); }
};

template <unsigned F>
struct scalar_ops<std::int32_t, F> {
  static_assert(F > 0 && F < 31, "fixed-point fraction bits");
  using acc = std::int64_t;  // products and sums in Q(63-2F).2F; narrowed back to Q.F
  static constexpr acc mul(std::int32_t a, std::int32_t b) noexcept { return static_cast<acc>(a) * b; }
  static constexpr std::int32_t narrow(acc a) noexcept {
    // Arithmetic shift of a negative value is implementation-defined before C++20; divide instead.
    return static_cast<std::int32_t>(a >= 0 ? (a >> F) : -((-a) >> F));
  }
  /// (a / b) in Q.F for a, b in Q.2F with 0 <= a <= b, b > 0 (normalization).
  static constexpr std::int32_t div(acc a, acc b) noexcept { return static_cast<std::int32_t>((a << F) / b); }
  static constexpr acc zero() noexcept { return 0; }
};

}  // namespace detail

template <typename P>
class belief_runtime {
  static_assert(P::abi == IPOMDP_ABI, "generated header is for another runtime ABI: regenerate it with ipomdpc");
  static_assert(P::num_states > 0 && P::num_actions > 0 && P::num_observations > 0 && P::num_vectors > 0,
                "empty belief tables");
#ifdef IPOMDP_NO_FLOAT
  static_assert(P::fraction_bits > 0, "IPOMDP_NO_FLOAT: generate fixed-point tables (--belief-scalar fixed)");
#endif

 public:
  using action_type = typename P::action_type;
  using observation_type = typename P::observation_type;
  using scalar_type = typename P::scalar_type;

  belief_runtime() noexcept { reset(); }

  /// Back to the model's start belief.
  void reset() noexcept {
    for (std::uint32_t s = 0; s < P::num_states; ++s) belief_[s] = P::start_belief[s];
    ok_ = true;
    choose();
  }

  action_type step(observation_type z) noexcept { return step_index(static_cast<std::uint32_t>(z)); }

  /// One tick on a raw observation index.
  action_type step_index(std::uint32_t z) noexcept {
    if (z >= P::num_observations) return fail();
    const std::uint32_t a = static_cast<std::uint32_t>(action_);
    for (std::uint32_t s = 0; s < P::num_states; ++s) predicted_[s] = ops::zero();
    for (std::uint32_t s = 0; s < P::num_states; ++s) {
      const std::uint32_t row = a * P::num_states + s;
      for (std::uint32_t k = P::transition_row[row]; k < P::transition_row[row + 1]; ++k)
        predicted_[P::transition_col[k]] += ops::mul(belief_[s], P::transition_val[k]);
    }
    const std::uint32_t orow = a * P::num_observations + z;
    acc total = ops::zero();
    for (std::uint32_t k = P::observation_row[orow]; k < P::observation_row[orow + 1]; ++k)
      total += ops::mul(ops::narrow(predicted_[P::observation_col[k]]), P::observation_val[k]);
    if (!(total > ops::zero())) return fail();
    for (std::uint32_t s = 0; s < P::num_states; ++s) belief_[s] = scalar_type(0);
    for (std::uint32_t k = P::observation_row[orow]; k < P::observation_row[orow + 1]; ++k)
      belief_[P::observation_col[k]] = ops::div(ops::mul(ops::narrow(predicted_[P::observation_col[k]]), P::observation_val[k]), total);
    ok_ = true;
    return choose();
  }

  /// The action of the best alpha vector at the current belief.
  action_type action() const noexcept { return action_; }
  /// The current belief, num_states entries.
  const scalar_type* belief() const noexcept { return belief_; }
  /// Index of the alpha vector chosen at the current belief.
  /// The vector chosen at the last successful step (after a failed one, action() is the returned
  /// action, not this vector's).
  std::uint32_t vector() const noexcept { return vector_; }
  bool last_step_ok() const noexcept { return ok_; }

 private:
  using ops = detail::scalar_ops<scalar_type, P::fraction_bits>;
  using acc = typename ops::acc;

  // The returned action is the one the caller executes: the next belief update assumes it.
  action_type fail() noexcept {
    ok_ = false;
#ifndef IPOMDP_FALLBACK_KEEP_ACTION
    action_ = P::safe_action;
#endif
    return action_;
  }

  action_type choose() noexcept {
    std::uint32_t best = 0;
    acc best_value = ops::zero();
    for (std::uint32_t v = 0; v < P::num_vectors; ++v) {
      acc value = ops::zero();
      for (std::uint32_t s = 0; s < P::num_states; ++s) value += ops::mul(P::alpha[v * P::num_states + s], belief_[s]);
      if (v == 0 || value > best_value) {
        best = v;
        best_value = value;
      }
    }
    vector_ = best;
    action_ = static_cast<action_type>(P::alpha_action[best]);
    return action_;
  }

  scalar_type belief_[P::num_states] = {};
  acc predicted_[P::num_states] = {};
  std::uint32_t vector_ = 0;
  action_type action_ = P::safe_action;
  bool ok_ = true;
};

}  // namespace ipomdp

#endif  // IPOMDP_BELIEF_HPP_INCLUDED
