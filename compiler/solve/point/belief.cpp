#include "solve/point/belief.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ipomdpc::solve::point {

Eigen::VectorXd SparseBelief::Dense(int n) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < idx.size(); ++k) d[idx[k]] = val[k];
  return d;
}

SparseBelief SparseBelief::FromDense(const Eigen::VectorXd& b) {
  SparseBelief s;
  for (int i = 0; i < b.size(); ++i)
    if (b[i] > 0) {
      s.idx.push_back(i);
      s.val.push_back(b[i]);
    }
  return s;
}

uint64_t SparseBelief::Hash() const {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h *= 1099511628211ULL;
  };
  for (size_t k = 0; k < idx.size(); ++k) {
    uint64_t bits;
    std::memcpy(&bits, &val[k], sizeof bits);
    mix(static_cast<uint64_t>(idx[k]));
    mix(bits);
  }
  return h;
}

double SparseBelief::L1(const SparseBelief& o) const {
  double d = 0;
  size_t i = 0, j = 0;
  while (i < idx.size() || j < o.idx.size()) {
    if (j == o.idx.size() || (i < idx.size() && idx[i] < o.idx[j])) {
      d += val[i++];
    } else if (i == idx.size() || o.idx[j] < idx[i]) {
      d += o.val[j++];
    } else {
      d += std::abs(val[i++] - o.val[j++]);
    }
  }
  return d;
}

PointModel::PointModel(const ir::Model& m, int threads)
    : m_(m), S_(m.num_states()), A_(m.num_actions()), Z_(m.num_observations()), gamma_(m.discount) {
  r_.resize(A_);
  for (int a = 0; a < A_; ++a) r_[a] = m.R.col(a);
  r_min_ = m.R.size() ? m.R.minCoeff() : 0;
  r_max_ = m.R.size() ? m.R.maxCoeff() : 0;
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads);
  scratch_.assign(S_, 0.0);
  mark_.assign(S_, 0);
  bucket_.resize(Z_);
  zmark_.assign(Z_, 0);
  slot_.assign(Z_, -1);
  w_.resize(S_);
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

void PointModel::MultiplyT(int a, const Eigen::VectorXd& v, Eigen::VectorXd* out) const {
  const auto& T = m_.T[a];
  out->resize(S_);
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

void PointModel::Successors(const SparseBelief& b, int a, std::vector<Successor>* out) const {
  out->clear();
  touched_.clear();
  const auto& T = m_.T[a];
  const auto* outer = T.outerIndexPtr();
  const auto* inner = T.innerIndexPtr();
  const auto* vals = T.valuePtr();
  for (size_t k = 0; k < b.idx.size(); ++k) {
    int s = b.idx[k];
    double p = b.val[k];
    for (int j = outer[s]; j < outer[s + 1]; ++j) {
      int s2 = inner[j];
      if (!mark_[s2]) {
        mark_[s2] = 1;
        touched_.push_back(s2);
      }
      scratch_[s2] += p * vals[j];
    }
  }
  std::sort(touched_.begin(), touched_.end());
  const auto& O = m_.O[a];
  const auto* oo = O.outerIndexPtr();
  const auto* oi = O.innerIndexPtr();
  const auto* ov = O.valuePtr();
  ztouched_.clear();
  for (int s2 : touched_) {
    double t = scratch_[s2];
    scratch_[s2] = 0;
    mark_[s2] = 0;
    if (t <= 0) continue;
    for (int j = oo[s2]; j < oo[s2 + 1]; ++j)
      if (ov[j] > 0) {
        const int z = oi[j];
        if (!zmark_[z]) {
          zmark_[z] = 1;
          ztouched_.push_back(z);
        }
        bucket_[z].emplace_back(s2, t * ov[j]);
      }
  }
  std::sort(ztouched_.begin(), ztouched_.end());
  for (int z : ztouched_) {
    auto& bk = bucket_[z];
    zmark_[z] = 0;
    double p = 0;
    for (auto& e : bk) p += e.second;
    if (p > 1e-14) {
      Successor s;
      s.z = z;
      s.p = p;
      s.b.idx.reserve(bk.size());
      s.b.val.reserve(bk.size());
      double inv = 1.0 / p;
      for (auto& e : bk) {
        double x = e.second * inv;
        if (!(x > 0)) continue;  // underflow: keep supports strictly positive
        s.b.idx.push_back(e.first);
        s.b.val.push_back(x);
      }
      out->push_back(std::move(s));
    }
    bk.clear();
  }
  // Observation probabilities summing to 1 up to rounding: renormalise.
  double total = 0;
  for (auto& s : *out) total += s.p;
  if (total > 0)
    for (auto& s : *out) s.p /= total;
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
