#pragma once
// The model IR: the one data type every front end produces and every solver consumes.
//
// A flat (possibly interactive) POMDP <S, A, Z, T, O, R, gamma, b0>:
//   T[a](s, s')  = P(s' | s, a)           sparse |S| x |S|, row-major
//   O[a](s', z)  = P(z | s', a)           sparse |S| x |Z|, row-major
//   R(s, a)      = E[r | s, a]            dense  |S| x |A|, already reduced from R(a, s, s', z)
//   start        = b0                     dense  |S|
// R is always in the reward sense (solvers maximise). A model read with `values: cost` keeps
// `values == Values::kCost` and stores R = -cost, so writers can give the user back costs.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"

namespace ipomdpc::ir {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;
using Triplet = Eigen::Triplet<double, int32_t>;

enum class Values { kReward, kCost };

struct Dbn;  // ir/dbn.hpp

/// A finite factor of a factored model (state or observation): a name and its value names.
struct Factor {
  std::string name;
  std::vector<std::string> values;
};

/// Optional factor structure of a model lowered from a factored language. Flat index of a
/// tuple = mixed radix with the first factor most significant.
struct Structure {
  std::vector<Factor> state_factors;
  std::vector<Factor> observation_factors;
  /// Human-readable description lines printed by `ipomdpc info` (agents, models M_j, ...).
  std::vector<std::string> notes;
};

struct Model {
  std::string name;    ///< from the file name or the model's own `model` line
  std::string format;  ///< "pomdp" or "ipomdp"
  double discount = 1.0;
  Values values = Values::kReward;
  std::optional<int> horizon;  ///< finite horizon when the model gives one
  std::vector<std::string> states, actions, observations;
  std::vector<SparseMatrix> T;  ///< per action, |S| x |S|
  std::vector<SparseMatrix> O;  ///< per action, |S| x |Z|
  Eigen::MatrixXd R;            ///< |S| x |A|
  Eigen::VectorXd start;        ///< |S|
  std::optional<Structure> structure;
  /// The factored T and O when the front end knows them (ir/dbn.hpp; .ipomdp lowering), else
  /// null. Shared by copies; not part of ModelHash (it describes the same T and O).
  std::shared_ptr<const Dbn> dbn;

  int num_states() const { return static_cast<int>(states.size()); }
  int num_actions() const { return static_cast<int>(actions.size()); }
  int num_observations() const { return static_cast<int>(observations.size()); }
  int64_t TransitionNonzeros() const;
  int64_t ObservationNonzeros() const;
  int64_t RewardNonzeros() const;
  /// Bytes held by the sparse and dense arrays (for memory reports).
  int64_t MemoryBytes() const;
};

/// Options for Validate.
struct ValidateOptions {
  double tolerance = 1e-5;  ///< a probability row must sum to 1 within this (pomdp-solve's 1e-5)
  /// When > tolerance, rows off by at most this much are rescaled to sum to 1 and a warning
  /// names each one; rows further off are still errors.
  double renormalize_tolerance = 0.0;
};

/// What a probability row or entry is, for error messages and for front ends to locate it.
struct RowRef {
  enum Kind { kTransition, kObservation, kStart, kReward } kind;
  int action = -1;  ///< -1 for start
  int state = -1;   ///< s for T, s' for O
};

/// Maps a row to the place in the source that defined it last (front ends provide this).
using LocateFn = std::function<diag::Location(const RowRef&)>;

/// Checks sizes, non-negative finite probabilities, rows summing to 1, a finite R and a
/// discount in (0, 1]. Renormalizes rows in place when allowed. Reports every problem to `sink`
/// (errors name the action and state, e.g. "T: action 'listen' from state 'tiger-left' sums to
/// 0.97"); returns false when there was an error.
bool Validate(Model& m, const ValidateOptions& opts, diag::Sink& sink, const LocateFn& locate = {});

/// Validate as a front end reports it: warnings (renormalized rows) go to `sink`, the first error
/// comes back (nullopt when the model is valid).
std::optional<diag::Diagnostic> FirstValidationError(Model& m, const ValidateOptions& opts, diag::Sink& sink,
                                                     const LocateFn& locate = {});

/// SHA-256 of the model's canonical form (names, sizes, discount, values, every nonzero in
/// row-major order with exact doubles, start belief, horizon), as 64 lowercase hex digits.
/// Two models have the same hash exactly when they are the same IR.
std::string ModelHash(const Model& m);

/// SHA-256 of arbitrary bytes, as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

/// Formats a double so it reads back exactly (shortest round-trip form).
std::string FormatDouble(double v);

}  // namespace ipomdpc::ir
