#pragma once
// The model summary shared by `ipomdpc check` and `ipomdpc info`: a paragraph for people and a
// JSON object for tools. Deterministic (no timestamps, no paths beyond the model's name).

#include <nlohmann/json.hpp>
#include <string>

#include "ir/dbn_choice.hpp"
#include "ir/model.hpp"

namespace ipomdpc::driver {

/// One paragraph: sizes, discount, values, nonzeros, start support, reward range, hash.
std::string SummaryParagraph(const ir::Model& m, const std::string& hash);
/// The factor structure (when present) as indented lines, else "".
std::string StructureText(const ir::Model& m, ir::KernelMode mode = ir::KernelMode::kAuto);
/// Which kernels the point-based solvers and bounds run on the model under `mode` (--kernels,
/// ir/dbn_choice.hpp): one
/// line, "Kernels: T w factored, FIB backup factored, belief update per belief (...)", or all
/// flat for a model without factors (a .POMDP file).
std::string KernelsText(const ir::Model& m, ir::KernelMode mode = ir::KernelMode::kAuto);
/// The same as {transition_product, fib_backup, belief_update}: "flat", "factored", "per belief".
nlohmann::ordered_json KernelsJson(const ir::Model& m, ir::KernelMode mode = ir::KernelMode::kAuto);
/// JSON keys: format, name, states, actions, observations, discount, values, horizon,
/// nonzeros{T,O,R}, start_support, reward_min, reward_max, memory_bytes, model_hash,
/// structure{state_factors, observation_factors, notes} and factored{...} when present,
/// kernels (KernelsJson).
nlohmann::ordered_json SummaryJson(const ir::Model& m, const std::string& hash,
                                   ir::KernelMode mode = ir::KernelMode::kAuto);

}  // namespace ipomdpc::driver
