#include "solve/point/belief.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ipomdpc::solve::point {

PointModel::PointModel(const ir::Model& m, int threads, ir::KernelMode kernels)
    : m_(m), S_(m.num_states()), A_(m.num_actions()), Z_(m.num_observations()), gamma_(m.discount),
      updater_(m, kernels), kernels_(kernels) {
  r_.resize(A_);
  for (int a = 0; a < A_; ++a) r_[a] = m.R.col(a);
  r_min_ = m.R.size() ? m.R.minCoeff() : 0;
  r_max_ = m.R.size() ? m.R.maxCoeff() : 0;
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads);
  slot_.assign(Z_, -1);
  w_.resize(S_);
  product_ = ir::MakeTransitionProduct(m, kernels);
  t_mass_.assign(A_, 1.0);
  for (int a = 0; a < A_; ++a) {
    const auto& T = m.T[a];
    for (int s = 0; s < S_; ++s) {
      double r = 0;
      for (int j = T.outerIndexPtr()[s]; j < T.outerIndexPtr()[s + 1]; ++j) r += T.valuePtr()[j];
      t_mass_[a] = std::max(t_mass_[a], r);
    }
  }
}

PointModel::~PointModel() = default;

void PointModel::ForRows(int n, int64_t work, const std::function<void(int, int, int)>& fn) const {
  // A wake-up of the pool costs some microseconds: below ~10^5 operations one thread is faster.
  constexpr int64_t kParallelWork = int64_t{1} << 17;
  if (!pool_ || work < kParallelWork || n < 2) {
    fn(0, n, 0);
    return;
  }
  const int tasks = std::min(n, 4 * pool_->size());
  pool_->Run(tasks, [&](int task, int worker) {
    const int begin = static_cast<int>(static_cast<int64_t>(n) * task / tasks);
    const int end = static_cast<int>(static_cast<int64_t>(n) * (task + 1) / tasks);
    fn(begin, end, worker);
  });
}

void PointModel::RunTasks(int n, int64_t work, const std::function<void(int, int)>& fn) const {
  constexpr int64_t kParallelWork = int64_t{1} << 17;
  if (!pool_ || work < kParallelWork || n < 2) {
    for (int t = 0; t < n; ++t) fn(t, 0);
    return;
  }
  pool_->Run(n, fn);
}

ir::RangeRunner PointModel::Runner() const {
  return [this](int64_t n, int64_t work, const std::function<void(int64_t, int64_t)>& fn) {
    ForRows(static_cast<int>(n), work, [&](int begin, int end, int) { fn(begin, end); });
  };
}

const ir::DbnFibBackup* PointModel::fib() const {
  if (!fib_chosen_) {
    fib_ = ir::MakeFibBackup(m_, kernels_);
    fib_chosen_ = true;
  }
  return fib_.get();
}

void PointModel::ReportKernels(SolveStats* st) const {
  st->transition_kernel = product_ ? "factored" : "flat";
  st->fib_kernel = fib() ? "factored" : "flat";
  st->flat_belief_updates = updater_.flat_calls();
  st->factored_belief_updates = updater_.factored_calls();
}

void PointModel::MultiplyT(int a, const Eigen::VectorXd& v, Eigen::VectorXd* out) const {
  out->resize(S_);
  if (product_) {
    // Each entry of every stage computed by the same code whatever the split: the same bytes
    // for any number of workers.
    product_->Multiply(a, v.data(), out->data(), Runner());
    return;
  }
  const auto& T = m_.T[a];
  const auto* outer = T.outerIndexPtr();
  const auto* inner = T.innerIndexPtr();
  const auto* vals = T.valuePtr();
  const double* x = v.data();
  double* y = out->data();
  // Each row summed in its stored order, as Eigen's sparse * dense product does.
  ForRows(S_, T.nonZeros(), [&](int begin, int end, int) {
    for (int s = begin; s < end; ++s) {
      double acc = 0;
      for (int j = outer[s]; j < outer[s + 1]; ++j) acc += vals[j] * x[inner[j]];
      y[s] = acc;
    }
  });
}

void PointModel::MultiplyPolicy(const std::vector<int>& pi, const Eigen::VectorXd& v, Eigen::VectorXd* out) const {
  out->resize(S_);
  double* y = out->data();
  if (product_) {
    policy_scratch_.resize(A_);
    std::vector<char> used(A_, 0);
    for (int a : pi) used[a] = 1;
    for (int a = 0; a < A_; ++a)
      if (used[a]) MultiplyT(a, v, &policy_scratch_[a]);
    for (int s = 0; s < S_; ++s) y[s] = policy_scratch_[pi[s]][s];
    return;
  }
  const double* x = v.data();
  int64_t work = 0;
  for (int a = 0; a < A_; ++a) work += m_.T[a].nonZeros() / A_;
  ForRows(S_, work, [&](int begin, int end, int) {
    for (int s = begin; s < end; ++s) {
      const auto& T = m_.T[pi[s]];
      double acc = 0;
      for (int j = T.outerIndexPtr()[s]; j < T.outerIndexPtr()[s + 1]; ++j) acc += T.valuePtr()[j] * x[T.innerIndexPtr()[j]];
      y[s] = acc;
    }
  });
}

void PointModel::Successors(const SparseBelief& b, int a, std::vector<Successor>* out) const {
  updater_.Successors(b, a, out, kMinObservationProbability);
}

Eigen::VectorXd PointModel::BackupVector(int a, const Eigen::VectorXd& fallback,
                                         const std::vector<ObservationChoice>& chosen) const {
  for (size_t k = 0; k < chosen.size(); ++k) slot_[chosen[k].z] = static_cast<int32_t>(k);
  const auto& O = m_.O[a];
  const auto* oo = O.outerIndexPtr();
  const auto* oi = O.innerIndexPtr();
  const auto* ov = O.valuePtr();
  const double* f = fallback.data();
  for (int s2 = 0; s2 < S_; ++s2) {
    double w = 0;
    for (int j = oo[s2]; j < oo[s2 + 1]; ++j) {
      const int32_t k = slot_[oi[j]];
      w += ov[j] * (k < 0 ? f[s2] : (*chosen[k].alpha)[s2]);
    }
    w_[s2] = w;
  }
  for (const auto& c : chosen) slot_[c.z] = -1;
  Eigen::VectorXd g;
  MultiplyT(a, w_, &g);
  g *= gamma_;
  g += r_[a];
  return g;
}

}  // namespace ipomdpc::solve::point
