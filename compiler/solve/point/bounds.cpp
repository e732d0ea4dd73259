#include "solve/point/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipomdpc::solve::point {

namespace {
double UpperConstant(const PointModel& pm) {
  double g = pm.discount();
  return g < 1 ? pm.MaxReward() / (1 - g) : 0;
}
double LowerConstant(const PointModel& pm) {
  double g = pm.discount();
  return g < 1 ? pm.MinReward() / (1 - g) : 0;
}
}  // namespace

double ActionVectors::ValueAt(const SparseBelief& b) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : vectors) best = std::max(best, b.Dot(v));
  return best;
}
double ActionVectors::ValueAt(const Eigen::VectorXd& b) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : vectors) best = std::max(best, v.dot(b));
  return best;
}

Eigen::VectorXd MdpValues(const PointModel& pm, const BoundOptions& opts, const StopControl* stop) {
  const int S = pm.num_states(), A = pm.num_actions();
  const double g = pm.discount();
  Eigen::VectorXd v = Eigen::VectorXd::Constant(S, UpperConstant(pm));
  Eigen::VectorXd next(S), q(S);
  for (int it = 0; it < opts.max_iterations; ++it) {
    next.setConstant(-std::numeric_limits<double>::infinity());
    for (int a = 0; a < A; ++a) {
      q = pm.RewardVector(a) + g * (pm.T(a) * v);
      next = next.cwiseMax(q);
    }
    double res = (next - v).lpNorm<Eigen::Infinity>();
    v.swap(next);
    if (res <= opts.tolerance || (stop && stop->ShouldStop())) break;
  }
  return v;
}

ActionVectors QmdpVectors(const PointModel& pm, const Eigen::VectorXd& v_mdp) {
  ActionVectors out;
  for (int a = 0; a < pm.num_actions(); ++a)
    out.vectors.push_back(pm.RewardVector(a) + pm.discount() * (pm.T(a) * v_mdp));
  out.iterations = 1;
  return out;
}

ActionVectors FibVectors(const PointModel& pm, const BoundOptions& opts, const StopControl* stop) {
  const int S = pm.num_states(), A = pm.num_actions(), Z = pm.num_observations();
  const double g = pm.discount();
  ActionVectors out;
  out.vectors.assign(A, Eigen::VectorXd::Constant(S, UpperConstant(pm)));
  Eigen::MatrixXd alpha(S, A), w(S, A), tw(S, A);
  std::vector<Eigen::VectorXd> next(A);
  for (int it = 0; it < opts.max_iterations; ++it) {
    for (int a = 0; a < A; ++a) alpha.col(a) = out.vectors[a];
    double res = 0;
    // One sweep costs Z sparse-dense products per action (seconds on search_and_safety, 1920
    // observations): the stop is polled per observation, and a cut sweep is dropped (the vectors
    // of the last whole sweep, or the initial constant, are an upper bound).
    bool cut = false;
    for (int a = 0; a < A && !cut; ++a) {
      Eigen::VectorXd acc = Eigen::VectorXd::Zero(S);
      const auto& O = pm.O(a);
      for (int z = 0; z < Z; ++z) {
        if (stop && stop->ShouldStop()) {
          cut = true;
          break;
        }
        // w(s', a') = O_a(s', z) alpha_a'(s'); skip observations that never occur after a.
        w.setZero();
        bool any = false;
        for (int s2 = 0; s2 < S; ++s2)
          for (ir::SparseMatrix::InnerIterator it2(O, s2); it2; ++it2)
            if (it2.col() == z && it2.value() != 0) {
              w.row(s2) = it2.value() * alpha.row(s2);
              any = true;
            }
        if (!any) continue;
        tw.noalias() = pm.T(a) * w;
        acc += tw.rowwise().maxCoeff();
      }
      if (cut) break;
      next[a] = pm.RewardVector(a) + g * acc;
      res = std::max(res, (next[a] - out.vectors[a]).lpNorm<Eigen::Infinity>());
    }
    if (cut) break;
    // Keep the pointwise minimum so the sequence never rises (it is monotone anyway).
    for (int a = 0; a < A; ++a) out.vectors[a] = next[a].cwiseMin(out.vectors[a]);
    out.iterations = it + 1;
    out.residual = res;
    if (res <= opts.tolerance || (stop && stop->ShouldStop())) break;
  }
  return out;
}

ActionVectors BlindPolicyVectors(const PointModel& pm, const BoundOptions& opts,
                                 const StopControl* stop) {
  const int S = pm.num_states(), A = pm.num_actions();
  const double g = pm.discount();
  ActionVectors out;
  double res_all = 0;
  int it_all = 0;
  for (int a = 0; a < A; ++a) {
    Eigen::VectorXd v = Eigen::VectorXd::Constant(S, LowerConstant(pm));
    int it = 0;
    double res = 0;
    for (; it < opts.max_iterations; ++it) {
      Eigen::VectorXd next = pm.RewardVector(a) + g * (pm.T(a) * v);
      next = next.cwiseMax(v);  // monotone from below; guards against rounding
      res = (next - v).lpNorm<Eigen::Infinity>();
      v.swap(next);
      if (res <= opts.tolerance || (stop && stop->ShouldStop())) break;
    }
    res_all = std::max(res_all, res);
    it_all = std::max(it_all, it + 1);
    out.vectors.push_back(std::move(v));
  }
  out.iterations = it_all;
  out.residual = res_all;
  return out;
}

InitialBounds ComputeInitialBounds(const ir::Model& m, const StopControl* stop) {
  PointModel pm(m);
  InitialBounds out;
  SparseBelief b0 = SparseBelief::FromDense(m.start);
  BoundOptions bo;
  bo.tolerance = 1e-10 * std::max(1.0, std::abs(pm.MaxReward()) + std::abs(pm.MinReward()));
  Eigen::VectorXd v = MdpValues(pm, bo, stop);
  out.mdp = b0.Dot(v);
  out.qmdp = QmdpVectors(pm, v).ValueAt(b0);
  ActionVectors fib = FibVectors(pm, bo, stop);
  out.fib = fib.ValueAt(b0);
  out.fib_iterations = fib.iterations;
  out.fib_residual = fib.residual;
  ActionVectors blind = BlindPolicyVectors(pm, bo, stop);
  out.blind = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < pm.num_actions(); ++a) {
    double x = b0.Dot(blind.vectors[a]);
    if (x > out.blind) {
      out.blind = x;
      out.blind_action = a;
    }
  }
  out.blind_iterations = blind.iterations;
  out.blind_residual = blind.residual;
  return out;
}

}  // namespace ipomdpc::solve::point
