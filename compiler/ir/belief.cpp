#include "ir/belief.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ipomdpc::ir {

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

ObservationSplit::ObservationSplit(const Model& m) : m_(m) {
  bucket_.resize(m.num_observations());
  zmark_.assign(m.num_observations(), 0);
}

void ObservationSplit::Run(const std::vector<int32_t>& states, double* weight, char* mark, int a,
                           std::vector<Successor>* out, double min_probability) const {
  out->clear();
  const auto& O = m_.O[a];
  const auto* oo = O.outerIndexPtr();
  const auto* oi = O.innerIndexPtr();
  const auto* ov = O.valuePtr();
  ztouched_.clear();
  for (int s2 : states) {
    const double t = weight[s2];
    weight[s2] = 0;
    mark[s2] = 0;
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
    if (p > min_probability) {
      Successor s;
      s.z = z;
      s.p = p;
      s.b.idx.reserve(bk.size());
      s.b.val.reserve(bk.size());
      const double inv = 1.0 / p;
      for (auto& e : bk) {
        const double x = e.second * inv;
        if (!(x > 0)) continue;  // underflow: keep supports strictly positive
        s.b.idx.push_back(e.first);
        s.b.val.push_back(x);
      }
      if (!s.b.idx.empty()) out->push_back(std::move(s));
    }
    bk.clear();
  }
  // Observation probabilities summing to 1 up to rounding: renormalise.
  double total = 0;
  for (auto& s : *out) total += s.p;
  if (total > 0)
    for (auto& s : *out) s.p /= total;
}

BeliefUpdater::BeliefUpdater(const Model& m) : m_(m), split_(m) {
  scratch_.assign(m.num_states(), 0.0);
  mark_.assign(m.num_states(), 0);
}

void BeliefUpdater::Predict(const SparseBelief& b, int a) const {
  touched_.clear();
  const auto& T = m_.T[a];
  const auto* outer = T.outerIndexPtr();
  const auto* inner = T.innerIndexPtr();
  const auto* vals = T.valuePtr();
  for (size_t k = 0; k < b.idx.size(); ++k) {
    const int s = b.idx[k];
    const double p = b.val[k];
    for (int j = outer[s]; j < outer[s + 1]; ++j) {
      const int s2 = inner[j];
      if (!mark_[s2]) {
        mark_[s2] = 1;
        touched_.push_back(s2);
      }
      scratch_[s2] += p * vals[j];
    }
  }
  std::sort(touched_.begin(), touched_.end());
}

void BeliefUpdater::Successors(const SparseBelief& b, int a, std::vector<Successor>* out,
                               double min_probability) const {
  Predict(b, a);
  split_.Run(touched_, scratch_.data(), mark_.data(), a, out, min_probability);
}

void BeliefUpdater::Predict(const SparseBelief& b, int a, SparseBelief* out) const {
  Predict(b, a);
  SparseBelief p;
  for (int s2 : touched_) {
    const double t = scratch_[s2];
    scratch_[s2] = 0;
    mark_[s2] = 0;
    if (!(t > 0)) continue;
    p.idx.push_back(s2);
    p.val.push_back(t);
  }
  *out = std::move(p);
}

double BeliefUpdater::Update(const SparseBelief& b, int a, int z, SparseBelief* out) const {
  Predict(b, a);
  const auto& O = m_.O[a];
  const auto* oo = O.outerIndexPtr();
  const auto* oi = O.innerIndexPtr();
  const auto* ov = O.valuePtr();
  SparseBelief nb;
  double p = 0;
  for (int s2 : touched_) {
    const double t = scratch_[s2];
    scratch_[s2] = 0;
    mark_[s2] = 0;
    if (t <= 0) continue;
    const int32_t* row = oi + oo[s2];
    const int32_t* end = oi + oo[s2 + 1];
    const int32_t* it = std::lower_bound(row, end, z);
    if (it == end || *it != z) continue;
    const double w = t * ov[it - oi];
    if (!(w > 0)) continue;
    nb.idx.push_back(s2);
    nb.val.push_back(w);
    p += w;
  }
  if (!(p > 0)) return 0;
  const double inv = 1.0 / p;
  for (double& x : nb.val) x *= inv;
  *out = std::move(nb);
  return p;
}

}  // namespace ipomdpc::ir
