#include "core/belief_update.hpp"

namespace ipomdpc::core {

Eigen::VectorXd Predict(const ir::Model& m, const Eigen::VectorXd& b, int a) {
  return m.T[a].transpose() * b;
}

Eigen::VectorXd ObservationProbabilities(const ir::Model& m, const Eigen::VectorXd& predicted, int a) {
  return m.O[a].transpose() * predicted;
}

double Update(const ir::Model& m, const Eigen::VectorXd& predicted, int a, int z, Eigen::VectorXd* out) {
  const int S = m.num_states();
  Eigen::VectorXd nb = Eigen::VectorXd::Zero(S);
  const auto& O = m.O[a];
  for (int s = 0; s < S; ++s) {
    if (predicted[s] == 0) continue;
    for (ir::SparseMatrix::InnerIterator o(O, s); o; ++o)
      if (o.col() == z) nb[s] = predicted[s] * o.value();
  }
  const double p = nb.sum();
  if (p > 0) *out = nb / p;
  return p;
}

}  // namespace ipomdpc::core
