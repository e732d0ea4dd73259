#include "solve/point/sawtooth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipomdpc::solve::point {

SawtoothUpperBound::SawtoothUpperBound(Eigen::VectorXd corners, std::vector<Eigen::VectorXd> vectors)
    : corners_(std::move(corners)), vectors_(std::move(vectors)) {
  // The corners of the vector bound are at least as good as the given corners.
  if (!vectors_.empty()) {
    Eigen::VectorXd vc = vectors_[0];
    for (const auto& v : vectors_) vc = vc.cwiseMax(v);
    corners_ = corners_.cwiseMin(vc);
  }
  dense_.assign(1, std::vector<double>(corners_.size(), 0.0));
}

void SawtoothUpperBound::SetWorkers(int n) {
  dense_.resize(std::max(1, n), std::vector<double>(corners_.size(), 0.0));
}

uint64_t SawtoothUpperBound::SupportBits(const SparseBelief& b) {
  uint64_t bits = 0;
  for (int32_t s : b.idx) bits |= uint64_t{1} << (s & 63);
  return bits;
}

double SawtoothUpperBound::MinTerm(size_t from, int skip, double best, const double* dense, uint64_t bits) const {
  for (size_t i = from; i < points_.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    // A state of supp(b_i) outside supp(b) makes the ratio 0: the point gives nothing. The
    // 64-bit support signatures find most such points without touching their entries, and the
    // lowest state of supp(b_i) most others: RockSample's points at another cell of the grid
    // (95% of the points scanned on RockSample[7,8], where supports of 256 states fill every
    // bit of a signature).
    const Probe& q = probes_[i];
    if ((q.support_bits & ~bits) || dense[q.first] == 0) continue;
    const Point& p = points_[i];
    double ratio = std::numeric_limits<double>::infinity();
    const size_t n = p.b.idx.size();
    const int32_t* idx = p.b.idx.data();
    const double* val = p.b.val.data();
    for (size_t k = 0; k < n; ++k) {
      double r = dense[idx[k]] / val[k];
      if (r < ratio) {
        ratio = r;
        if (p.excess * ratio >= best) break;  // cannot beat the best any more
      }
    }
    double t = p.excess * ratio;
    if (t < best) best = t;
  }
  return best;
}

double SawtoothUpperBound::SawtoothOnly(const SparseBelief& b, int skip) const {
  std::vector<double>& dense = dense_[0];
  for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = b.val[k];
  double best = MinTerm(0, skip, 0.0, dense.data(), SupportBits(b));
  for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = 0;
  return b.Dot(corners_) + best;
}

double SawtoothUpperBound::Value(const SparseBelief& b, Cache* cache, int worker) const {
  if (!cache->has_vectors_value) {
    double m = std::numeric_limits<double>::infinity();
    if (!vectors_.empty()) {
      m = -std::numeric_limits<double>::infinity();
      for (const auto& vec : vectors_) m = std::max(m, b.Dot(vec));
    }
    cache->vectors_value = m;
    cache->has_vectors_value = true;
  }
  size_t from = 0;
  double best = 0;
  if (cache->corner_version == corner_version_) {
    best = cache->best_term;
    auto it = std::upper_bound(points_.begin(), points_.end(), cache->scanned_upto,
                               [](int64_t x, const Point& p) { return x < p.id; });
    from = static_cast<size_t>(it - points_.begin());
  }
  if (from < points_.size()) {
    std::vector<double>& dense = dense_[worker];
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = b.val[k];
    best = MinTerm(from, -1, best, dense.data(), SupportBits(b));
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = 0;
  }
  cache->best_term = best;
  cache->corner_version = corner_version_;
  cache->scanned_upto = next_id_ - 1;
  return std::min(b.Dot(corners_) + best, cache->vectors_value);
}

double SawtoothUpperBound::Value(const SparseBelief& b) const {
  double v = SawtoothOnly(b, -1);
  if (!vectors_.empty()) {
    double m = -std::numeric_limits<double>::infinity();
    for (const auto& vec : vectors_) {
      m = std::max(m, b.Dot(vec));
      if (m >= v) break;
    }
    v = std::min(v, m);
  }
  return v;
}

void SawtoothUpperBound::RecomputeExcess() {
  for (auto& p : points_) p.excess = p.v - p.b.Dot(corners_);
  points_.erase(std::remove_if(points_.begin(), points_.end(),
                               [](const Point& p) { return p.excess >= 0; }),
                points_.end());
  RebuildProbes();
}

void SawtoothUpperBound::RebuildProbes() {
  probes_.clear();
  for (const auto& p : points_) probes_.push_back(ProbeOf(p.b));
}

bool SawtoothUpperBound::Update(const SparseBelief& b, double v, Cache* cache) {
  if (b.nnz() == 1) {
    int s = b.idx[0];
    if (v < corners_[s]) {
      corners_[s] = v;
      RecomputeExcess();
      ++version_;
      ++corner_version_;
      return true;
    }
    return false;
  }
  double cur = cache ? Value(b, cache) : Value(b);
  if (v >= cur - 1e-12 * (1 + std::abs(cur))) return false;
  Point p{b, v, v - b.Dot(corners_), next_id_++};
  if (p.excess >= 0) return false;
  probes_.push_back(ProbeOf(b));
  points_.push_back(std::move(p));
  ++version_;
  if (points_.size() > 2 * pruned_size_ + 64) Prune();
  return true;
}

double SawtoothUpperBound::Backup(const PointModel& pm, const SparseBelief& b,
                                  const std::vector<std::vector<Successor>>& succ,
                                  std::vector<double>* q) const {
  const int A = pm.num_actions();
  const double g = pm.discount();
  q->assign(A, 0.0);
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    double v = pm.Reward(b, a);
    for (const auto& s : succ[a]) v += g * s.p * Value(s.b);
    (*q)[a] = v;
    best = std::max(best, v);
  }
  return best;
}

void SawtoothUpperBound::Prune() {
  // A point is redundant when the others already give a bound at least as low at it.
  // Newer points tend to be tighter: test from the oldest, and drop as we go.
  std::vector<char> keep(points_.size(), 1);
  std::vector<Point> kept;
  for (size_t i = 0; i < points_.size(); ++i) {
    double others = SawtoothOnly(points_[i].b, static_cast<int>(i));
    if (others <= points_[i].v + 1e-12) {
      // Remove i now so that later tests do not rely on it.
      points_[i].excess = 0;  // excess 0 contributes nothing
      keep[i] = 0;
    }
  }
  size_t w = 0;
  for (size_t i = 0; i < points_.size(); ++i)
    if (keep[i]) {
      if (w != i) points_[w] = std::move(points_[i]);
      ++w;
    }
  points_.resize(w);
  RebuildProbes();
  pruned_size_ = points_.size();
}

}  // namespace ipomdpc::solve::point
