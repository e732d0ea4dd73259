#pragma once
// Bayesian belief update for a flat POMDP (ir::Model):
//   b'(s') = O[a](s', z) * sum_s b(s) T[a](s, s') / P(z | b, a)

#include <Eigen/Core>

#include "ir/model.hpp"

namespace ipomdpc::core {

/// Predicted state distribution after action a: (b^T T[a])^T.
Eigen::VectorXd Predict(const ir::Model& m, const Eigen::VectorXd& b, int a);

/// P(z | b, a) for every z, from a predicted distribution.
Eigen::VectorXd ObservationProbabilities(const ir::Model& m, const Eigen::VectorXd& predicted, int a);

/// Updated belief after observing z, given the predicted distribution; returns P(z | b, a) and
/// leaves `out` unchanged when it is zero.
double Update(const ir::Model& m, const Eigen::VectorXd& predicted, int a, int z, Eigen::VectorXd* out);

}  // namespace ipomdpc::core
