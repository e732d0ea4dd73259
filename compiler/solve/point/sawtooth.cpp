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

double SawtoothUpperBound::MinTerm(size_t from, double best, const double* dense, uint64_t bits, int64_t* arg) const {
  for (size_t i = from; i < points_.size(); ++i) {
    // A state of supp(b_i) outside supp(b) makes the ratio 0: the point gives nothing. The
    // 64-bit support signatures find most such points without touching their entries, and the
    // state of the first entry most others: RockSample's points at another cell of the grid
    // (95% of the points scanned on RockSample[7,8], where supports of 256 states fill every
    // bit of a signature).
    const Probe& q = probes_[i];
    if ((q.support_bits & ~bits) || dense[q.first] == 0) continue;
    if (Lowers(i, dense, &best) && arg) *arg = points_[i].id;
  }
  return best;
}

bool SawtoothUpperBound::Lowers(size_t i, const double* dense, double* best) const {
  const Probe& q = probes_[i];
  double ratio = std::numeric_limits<double>::infinity();
  // Folds n entries into the ratio; false as soon as the point cannot beat the best any more.
  auto fold = [&](size_t n, const auto& state, const auto& value) {
    for (size_t k = 0; k < n; ++k) {
      const double r = dense[state(k)] / value(k);
      if (r < ratio) {
        ratio = r;
        if (q.excess * ratio >= *best) return false;
      }
    }
    return true;
  };
  const Entry* e = entries_.data() + q.begin;
  if (!fold(q.size, [e](size_t k) { return e[k].s; }, [e](size_t k) { return e[k].v; })) return false;
  if (q.whole) {  // the rest, in state order (the prefix again: the minimum is the same)
    const SparseBelief& pb = points_[i].b;
    if (!fold(pb.idx.size(), [&pb](size_t k) { return pb.idx[k]; }, [&pb](size_t k) { return pb.val[k]; }))
      return false;
  }
  const double t = q.excess * ratio;
  if (!(t < *best)) return false;
  *best = t;
  return true;
}

bool SawtoothUpperBound::BestSurvivesCorners(const Cache& cache) const {
  // A long run of changes since: scanning the points is about as cheap as checking them all.
  constexpr uint64_t kMaxChanges = 64;
  if (cache.corner_version > corner_version_ || corner_version_ - cache.corner_version > kMaxChanges)
    return false;
  if (cache.best_point < 0) return true;  // no term below 0, and terms only went up
  auto it = std::lower_bound(points_.begin(), points_.end(), cache.best_point,
                             [](const Point& p, int64_t id) { return p.id < id; });
  if (it == points_.end() || it->id != cache.best_point) return false;  // removed since
  const auto& idx = it->b.idx;
  for (uint64_t v = cache.corner_version; v < corner_version_; ++v)
    if (std::binary_search(idx.begin(), idx.end(), corner_changes_[v])) return false;
  return true;
}

double SawtoothUpperBound::SawtoothOnly(const SparseBelief& b) const {
  std::vector<double>& dense = dense_[0];
  for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = b.val[k];
  double best = MinTerm(0, 0.0, dense.data(), SupportBits(b));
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
  int64_t arg = -1;
  if (cache->corner_version == corner_version_ || BestSurvivesCorners(*cache)) {
    best = cache->best_term;
    arg = cache->best_point;
    auto it = std::upper_bound(points_.begin(), points_.end(), cache->scanned_upto,
                               [](int64_t x, const Point& p) { return x < p.id; });
    from = static_cast<size_t>(it - points_.begin());
  }
  if (from < points_.size()) {
    std::vector<double>& dense = dense_[worker];
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = b.val[k];
    best = MinTerm(from, best, dense.data(), SupportBits(b), &arg);
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = 0;
  }
  cache->best_term = best;
  cache->best_point = arg;
  cache->corner_version = corner_version_;
  cache->scanned_upto = next_id_ - 1;
  return std::min(b.Dot(corners_) + best, cache->vectors_value);
}

double SawtoothUpperBound::Value(const SparseBelief& b) const {
  double v = SawtoothOnly(b);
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
  std::vector<char> keep(points_.size(), 1);
  bool removed = false;
  for (size_t i = 0; i < points_.size(); ++i) {
    probes_[i].excess = points_[i].v - points_[i].b.Dot(corners_);
    if (probes_[i].excess >= 0) {
      keep[i] = 0;
      removed = true;
    }
  }
  if (removed) Compact(keep);
}

void SawtoothUpperBound::Compact(const std::vector<char>& keep) {
  size_t w = 0, live = 0;
  for (size_t i = 0; i < points_.size(); ++i)
    if (keep[i]) {
      if (w != i) {
        points_[w] = std::move(points_[i]);
        probes_[w] = probes_[i];
      }
      live += probes_[w].size;
      ++w;
    }
  points_.resize(w);
  probes_.resize(w);
  // The removed points' entries stay in place until they are most of the array.
  if (entries_.size() <= 2 * live + 1024) return;
  std::vector<Entry> kept;
  kept.reserve(live);
  for (Probe& q : probes_) {
    const uint64_t begin = kept.size();
    kept.insert(kept.end(), entries_.begin() + static_cast<std::ptrdiff_t>(q.begin),
                entries_.begin() + static_cast<std::ptrdiff_t>(q.begin + q.size));
    q.begin = begin;
  }
  entries_.swap(kept);
}

void SawtoothUpperBound::AddProbe(const Point& p, double excess) {
  const size_t n = p.b.idx.size(), k = std::min<size_t>(n, kPrefix);
  Probe q{SupportBits(p.b), excess, entries_.size(), static_cast<uint32_t>(k), 0, n > k};
  std::vector<Entry>& all = add_scratch_;
  all.clear();
  for (size_t j = 0; j < n; ++j) all.push_back({p.b.val[j], p.b.idx[j]});
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end(),
                    [](const Entry& x, const Entry& y) { return x.v > y.v || (x.v == y.v && x.s < y.s); });
  entries_.insert(entries_.end(), all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k));
  if (k > 0) q.first = all[0].s;
  probes_.push_back(q);
}

bool SawtoothUpperBound::Update(const SparseBelief& b, double v, Cache* cache) {
  if (b.nnz() == 1) {
    int s = b.idx[0];
    if (v < corners_[s]) {
      corners_[s] = v;
      corner_changes_.push_back(s);
      RecomputeExcess();
      ++version_;
      ++corner_version_;
      return true;
    }
    return false;
  }
  double cur = cache ? Value(b, cache) : Value(b);
  if (v >= cur - 1e-12 * (1 + std::abs(cur))) return false;
  const double excess = v - b.Dot(corners_);
  if (excess >= 0) return false;
  points_.push_back({b, v, next_id_++});
  AddProbe(points_.back(), excess);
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
  // Newer points tend to be tighter: test from the oldest, and drop as we go. Only the points
  // whose first entry's state is in supp(b_i) can give anything at b_i (MinTerm skips the
  // others), so the candidates are read off a list of the points by that state: on TagAvoid,
  // 47,000 points were 2.2e9 probes, 14 s with the solver's clock stopped.
  const size_t n = points_.size();
  const size_t S = static_cast<size_t>(corners_.size());
  std::vector<uint32_t> start(S + 1, 0), by_first(n);
  for (const Probe& q : probes_) ++start[static_cast<size_t>(q.first) + 1];
  for (size_t s = 0; s < S; ++s) start[s + 1] += start[s];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < n; ++i) by_first[fill[static_cast<size_t>(probes_[i].first)]++] = static_cast<uint32_t>(i);
  }
  std::vector<char> keep(n, 1);
  std::vector<double>& dense = dense_[0];
  for (size_t i = 0; i < n; ++i) {
    // Cut by the clock, the points not yet tested are kept, which is always sound.
    if (interrupt_ && i % 64 == 63 && interrupt_()) break;
    const SparseBelief& b = points_[i].b;
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = b.val[k];
    const uint64_t bits = probes_[i].support_bits;
    double best = 0;
    for (int32_t s : b.idx)
      for (uint32_t c = start[static_cast<size_t>(s)]; c < start[static_cast<size_t>(s) + 1]; ++c) {
        const uint32_t j = by_first[c];
        if (j != i && !(probes_[j].support_bits & ~bits)) Lowers(j, dense.data(), &best);
      }
    for (size_t k = 0; k < b.idx.size(); ++k) dense[b.idx[k]] = 0;
    if (b.Dot(corners_) + best <= points_[i].v + 1e-12) {
      // Removed now so that later tests do not rely on it (excess 0 contributes nothing).
      probes_[i].excess = 0;
      keep[i] = 0;
    }
  }
  Compact(keep);
  pruned_size_ = points_.size();
}

}  // namespace ipomdpc::solve::point
