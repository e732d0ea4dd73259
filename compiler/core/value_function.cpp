#include "core/value_function.hpp"

#include <limits>

namespace ipomdpc::core {

int ValueFunction::BestAt(const Eigen::VectorXd& b) const {
  int best = -1;
  double best_v = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < vectors.size(); ++i) {
    double v = vectors[i].values.dot(b);
    if (v > best_v) {
      best_v = v;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int ValueFunction::BestAt(const ir::SparseBelief& b) const {
  int best = -1;
  double best_v = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < vectors.size(); ++i) {
    const double v = b.Dot(vectors[i].values);
    if (v > best_v) {
      best_v = v;
      best = static_cast<int>(i);
    }
  }
  return best;
}

double ValueFunction::ValueAt(const Eigen::VectorXd& b) const {
  int i = BestAt(b);
  return i < 0 ? -std::numeric_limits<double>::infinity() : vectors[i].values.dot(b);
}

}  // namespace ipomdpc::core
