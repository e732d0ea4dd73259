#pragma once
// What the emitters take: the model, its minimized policy graph and the facts stamped into the
// generated file. Emitters return text and never open files; the driver writes it.

#include <optional>
#include <string>
#include <utility>

#include "ir/model.hpp"
#include "core/policy_graph.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::emit {

enum class Format { kCpp, kC, kJson, kDot };
enum class RuntimeKind { kGraph, kBelief };
/// Table layout: kAligned always uses the smallest fitting unsigned type; kPacked bit-packs an
/// entry width other than 8, 16 or 32 bits contiguously; kRows packs too but starts each
/// successor row on a byte (faster per tick); kAuto takes the fastest layout whose successor
/// table is within 1.2 x the information bound + kFixedHeaderBytes (emit/table_layout.hpp).
enum class Layout { kAuto, kAligned, kPacked, kRows };
enum class BeliefScalar { kFloat, kFixed };
/// Which alpha vectors --runtime belief carries: the policy graph's node values (one per node of
/// the certified, merged graph: its value at every belief is a lower bound on the belief
/// runtime's, which re-chooses the best vector each tick) or the solver's whole vector set
/// (tighter, and often thousands of vectors for a point-based solver).
enum class BeliefVectors { kGraph, kSolver };

struct EmitOptions {
  std::string name_space;        ///< C++ namespace (may contain ::); empty = from the model name
  std::string compiler_version;  ///< ipomdpc version
  std::string solver;            ///< solver that produced the value function
  /// Canonical text of every option that affects the output (one "key=value" per line); hashed
  /// together with ir::ModelHash into kModelHash.
  std::string options_text;
  int safe_action = 0;  ///< action returned for out-of-range observations
  RuntimeKind runtime = RuntimeKind::kGraph;
  Layout layout = Layout::kAuto;
  BeliefScalar belief_scalar = BeliefScalar::kFloat;
  BeliefVectors belief_vectors = BeliefVectors::kGraph;
};

struct Artifact {
  const ir::Model* model = nullptr;
  const core::PolicyGraph* graph = nullptr;
  /// The value function (alpha vectors) for --runtime belief; may be null for the graph runtime.
  const core::ValueFunction* value_function = nullptr;
  std::optional<double> certified_value;  ///< exact evaluation of the graph at b0
  /// Set when certified_value is a finite-horizon value (over this many steps), not discounted.
  std::optional<int> certified_horizon;
  /// When the exact evaluation was cut by the time limit: [lower, upper] on the graph's value at
  /// b0 (policy::Certified::value_bounds), certified_value unset: the JSON keeps both ends, a header
  /// labels the lower one a certified lower bound (kCertifiedLowerBound).
  std::optional<std::pair<double, double>> certified_value_bounds;
  /// The run ended on its own (pipeline::Result::complete); else `cut_by` says what stopped it
  /// ("the time limit", "an interrupt"). Every output records it.
  bool complete = true;
  std::string cut_by;
  EmitOptions options;
};

}  // namespace ipomdpc::emit
