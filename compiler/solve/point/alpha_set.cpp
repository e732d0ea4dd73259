#include "solve/point/alpha_set.hpp"

#include <algorithm>
#include <limits>

namespace ipomdpc::solve::point {

namespace {
// True when a >= b pointwise. The entries at `first` (the support of a witness, where the two
// usually differ) are compared before the rest: the same answer, usually after a few entries
// (vectors agree on long runs of states, e.g. RockSample's, and a plain scan read them all).
bool Dominates(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<int32_t>& first) {
  const double* pa = a.data();
  const double* pb = b.data();
  for (int32_t i : first)
    if (pa[i] < pb[i]) return false;
  for (Eigen::Index i = 0, n = a.size(); i < n; ++i)
    if (pa[i] < pb[i]) return false;
  return true;
}

// The entries summed in index order: a >= b pointwise implies Sum(a) >= Sum(b) (rounding is
// monotone), so a smaller sum rules dominance out without a scan.
double Sum(const Eigen::VectorXd& v) {
  double t = 0;
  for (Eigen::Index i = 0, n = v.size(); i < n; ++i) t += v[i];
  return t;
}

// Floats hold values up to about 3.4e38; a set with entries near that keeps exact scans only.
constexpr double kMaxScreened = 1e36;
// The copy's entry: clamped first, since a double beyond float's range does not convert (its
// value is never read then: the set scans exactly).
float ToFloat(double x) { return static_cast<float>(std::max(-3e38, std::min(3e38, x))); }
}  // namespace

std::vector<std::vector<SuccessorRef>> MakeRefs(const std::vector<std::vector<Successor>>& succ) {
  std::vector<std::vector<SuccessorRef>> refs(succ.size());
  for (size_t a = 0; a < succ.size(); ++a)
    for (const auto& s : succ[a]) refs[a].push_back({s.z, s.p, &s.b, nullptr});
  return refs;
}

bool AlphaSet::Add(Alpha a) {
  a.sum = Sum(a.v);
  max_abs_ = std::max(max_abs_, a.v.size() ? a.v.cwiseAbs().maxCoeff() : 0.0);
  for (const auto& old : alphas_)
    if (old.sum >= a.sum && Dominates(old.v, a.v, a.witness.idx)) return false;
  // The vectors a dominates go to the archive (RemoveUnkept).
  keep_.assign(alphas_.size(), 1);
  bool removed = false;
  for (size_t i = 0; i < alphas_.size(); ++i)
    if (a.sum >= alphas_[i].sum && Dominates(a.v, alphas_[i].v, alphas_[i].witness.idx)) {
      keep_[i] = 0;
      removed = true;
    }
  if (removed) RemoveUnkept(keep_);
  a.id = next_id_++;
  if (num_states_ == 0) num_states_ = static_cast<int>(a.v.size());
  alphas_.push_back(std::move(a));
  if (archive_.size() > 2 * archive_collected_ + 64) CollectArchive();
  const size_t k = alphas_.size();
  if (k > capacity_ || 2 * k + 32 < capacity_) {
    RebuildRows();
  } else {
    const size_t j = alphas_.size() - 1;
    const double* v = alphas_.back().v.data();
    for (int s = 0; s < num_states_; ++s) rows_[static_cast<size_t>(s) * capacity_ + j] = ToFloat(v[s]);
  }
  return true;
}

double AlphaSet::Bytes() const {
  double b = static_cast<double>(capacity_) * num_states_ * sizeof(float);
  auto one = [](const Alpha& a) {
    return static_cast<double>(a.v.size()) * sizeof(double) + 12.0 * a.witness.idx.size() +
           16.0 * a.next.size() + sizeof(Alpha);
  };
  for (const auto& a : alphas_) b += one(a);
  for (const auto& a : archive_) b += one(a);
  return b;
}

double AlphaSet::BytesOfAdd() const {
  const double vec = static_cast<double>(num_states_) * sizeof(double);
  double b = vec + sizeof(Alpha) + 1024;
  const size_t k = alphas_.size() + 1;
  if (k > capacity_) b += static_cast<double>(k + k / 4 + 16 - capacity_) * num_states_ * sizeof(float);
  return b;
}

void AlphaSet::RebuildRows() {
  // Room for a quarter more (the copy is |S| x capacity doubles: on RockSample[7,8], 12,545
  // states, doubling made the vectors cost three times their size); shrunk after a large prune.
  const size_t k = alphas_.size();
  if (k > capacity_ || 2 * k + 32 < capacity_) capacity_ = k + k / 4 + 16;
  // Freed first: the copy is rebuilt from the vectors, and holding the old and the new copy at
  // once costs their sum (10^5 states, 1,500 vectors: 1.5 GB more at the peak). Not zeroed: only
  // the first size() entries of a row are ever read, and each is written below.
  rows_.reset();
  rows_.reset(new float[static_cast<size_t>(num_states_) * capacity_]);
  // In tiles of 64 vectors x 64 states, so that both the reads and the writes stay in cache
  // (column by column, every write was a stride of capacity doubles: RockSample[7,8] spent a
  // fifth of its time here and in the zeroing).
  constexpr size_t kTile = 64;
  const size_t S = static_cast<size_t>(num_states_);
  for (size_t j0 = 0; j0 < k; j0 += kTile)
    for (size_t s0 = 0; s0 < S; s0 += kTile) {
      const size_t j1 = std::min(k, j0 + kTile), s1 = std::min(S, s0 + kTile);
      for (size_t s = s0; s < s1; ++s) {
        float* row = rows_.get() + s * capacity_;
        for (size_t j = j0; j < j1; ++j) row[j] = ToFloat(alphas_[j].v[static_cast<Eigen::Index>(s)]);
      }
    }
}

void AlphaSet::RemoveUnkept(const std::vector<char>& keep) {
  const size_t before = alphas_.size();
  size_t w = 0;
  for (size_t i = 0; i < before; ++i)
    if (keep[i]) {
      if (w != i) alphas_[w] = std::move(alphas_[i]);
      ++w;
    } else {
      Archive(std::move(alphas_[i]));
    }
  alphas_.resize(w);
  if (!rows_) return;
  // A copy now over twice too large is rebuilt smaller. Otherwise the kept columns move left,
  // row by row: the same values in the same places, without reallocating and writing every
  // column with a stride (a rebuild per removal was half the solver's time on search_and_safety
  // at 10,240 states; SARSOP's pruning, each time the set grew by a tenth, did the same).
  if (2 * w + 32 < capacity_) {
    RebuildRows();
    return;
  }
  // The columns before the first removed one stay; the rest are read from a list made once.
  size_t first = 0;
  while (first < before && keep[first]) ++first;
  std::vector<uint32_t>& from = moves_;
  from.clear();
  for (size_t i = first; i < before; ++i)
    if (keep[i]) from.push_back(static_cast<uint32_t>(i));
  const size_t n = from.size();
  for (int s = 0; s < num_states_; ++s) {
    float* row = rows_.get() + static_cast<size_t>(s) * capacity_;
    for (size_t t = 0; t < n; ++t) row[first + t] = row[from[t]];
  }
}

int AlphaSet::TailBest(const SparseBelief& b, size_t from, double* best, int worker) const {
  const size_t n = alphas_.size() - from, K = b.idx.size();
  // The exact value of a vector is b.Dot(v): the products summed in the order of b's entries,
  // the same bits every time. With entries beyond float's range every vector is summed so.
  const bool screened = max_abs_ <= kMaxScreened;
  std::vector<double>& buf = out_[worker];
  double e = 0, floor = 0;
  if (screened) {
    // Screened on the float copy (half the bytes of doubles: the scan is bound by memory),
    // summed in doubles. Each approximate value is within e of the exact one: the floats'
    // rounding, at most 2^-24 of each entry, and the two sums' rounding, at most nnz(b) u of
    // the weighted entries' magnitudes (u = 2^-53), with a margin; the weights sum to w. Only
    // the vectors within 2e of the largest approximate value can be the best, and only those
    // are summed exactly, in position order, so the answer is the full exact scan's to the last
    // bit (ties: lowest position).
    buf.assign(n, 0.0);
    double* out = buf.data();
    double w = 0;
    auto row_of = [&](size_t k) { return rows_.get() + static_cast<size_t>(b.idx[k]) * capacity_ + from; };
    size_t k = 0;
    // Four rows at a time (their order does not matter here): a quarter of the passes over out,
    // four streams from memory at once.
    for (; k + 4 <= K; k += 4) {
      const double w0 = b.val[k], w1 = b.val[k + 1], w2 = b.val[k + 2], w3 = b.val[k + 3];
      w += w0 + w1 + w2 + w3;
      const float *r0 = row_of(k), *r1 = row_of(k + 1), *r2 = row_of(k + 2), *r3 = row_of(k + 3);
      for (size_t j = 0; j < n; ++j)
        out[j] += (w0 * static_cast<double>(r0[j]) + w1 * static_cast<double>(r1[j])) +
                  (w2 * static_cast<double>(r2[j]) + w3 * static_cast<double>(r3[j]));
    }
    for (; k < K; ++k) {
      const double wk = b.val[k];
      w += wk;
      const float* row = row_of(k);
      for (size_t j = 0; j < n; ++j) out[j] += wk * static_cast<double>(row[j]);
    }
    e = 1.01 * w * (max_abs_ * (6.0e-8 + 2.3e-16 * static_cast<double>(K)) + 1e-40);
    double top = -std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) top = std::max(top, out[j]);
    if (top + e <= *best) return -1;  // no vector of the tail beats *best
    floor = top - 2 * e;
  }
  int pos = -1;
  for (size_t j = 0; j < n; ++j)
    if (!screened || (buf[j] >= floor && buf[j] + e > *best))
      if (const double v = b.Dot(alphas_[from + j].v); v > *best) {
        *best = v;
        pos = static_cast<int>(from + j);
      }
  return pos;
}

double AlphaSet::Value(const SparseBelief& b, int* pos) const {
  double best = -std::numeric_limits<double>::infinity();
  const int bp = alphas_.empty() ? -1 : TailBest(b, 0, &best, 0);
  if (pos) *pos = bp;
  return best;
}

int AlphaSet::PositionOf(int64_t id) const {
  auto it = std::lower_bound(alphas_.begin(), alphas_.end(), id,
                             [](const Alpha& a, int64_t x) { return a.id < x; });
  if (it == alphas_.end() || it->id != id) return -1;
  return static_cast<int>(it - alphas_.begin());
}

double AlphaSet::Value(const SparseBelief& b, BestCache* cache, int worker) const {
  size_t start = 0;
  double best = -std::numeric_limits<double>::infinity();
  int64_t best_id = -1;
  if (cache->best_id >= 0 && PositionOf(cache->best_id) >= 0) {
    best = cache->best_value;
    best_id = cache->best_id;
    auto it = std::upper_bound(alphas_.begin(), alphas_.end(), cache->scanned_upto,
                               [](int64_t x, const Alpha& a) { return x < a.id; });
    start = static_cast<size_t>(it - alphas_.begin());
  }
  if (start < alphas_.size())
    if (const int p = TailBest(b, start, &best, worker); p >= 0) best_id = alphas_[static_cast<size_t>(p)].id;
  cache->best_id = best_id;
  cache->best_value = best;
  cache->scanned_upto = alphas_.empty() ? -1 : alphas_.back().id;
  return best;
}

BackupResult AlphaSet::Backup(const PointModel& pm, const SparseBelief& b,
                              const std::vector<std::vector<SuccessorRef>>& succ,
                              BestCache* self) const {
  const int A = pm.num_actions();
  const double g = pm.discount();
  BackupResult out;
  out.q.assign(A, 0.0);
  // For observations impossible at b any stored vector is valid; take the best at b.
  int fallback = 0;
  if (self) {
    Value(b, self);
    fallback = PositionOf(self->best_id);
  } else {
    Value(b, &fallback);
  }
  if (fallback < 0) fallback = 0;
  // Only the observations possible at b are named (positions of their best vectors).
  std::vector<std::pair<int, int>> choice, best_choice;
  int best_a = -1;
  double best_q = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    choice.clear();
    double q = pm.Reward(b, a);
    for (size_t k = 0; k < succ[a].size(); ++k) {
      const auto& s = succ[a][k];
      int pos;
      double v;
      if (s.cache) {
        v = Value(*s.b, s.cache);
        pos = PositionOf(s.cache->best_id);
      } else {
        v = Value(*s.b, &pos);
      }
      choice.emplace_back(s.z, pos);
      q += g * s.p * v;
    }
    out.q[a] = q;
    if (q > best_q) {
      best_q = q;
      best_a = a;
      best_choice.swap(choice);
    }
  }
  std::vector<ObservationChoice> chosen;
  chosen.reserve(best_choice.size());
  out.alpha.next.reserve(best_choice.size());
  for (const auto& [z, pos] : best_choice) {
    chosen.push_back({z, &alphas_[pos].v});
    out.alpha.next.emplace_back(z, alphas_[pos].id);
  }
  out.alpha.fallback = alphas_[fallback].id;
  out.alpha.v = pm.BackupVector(best_a, alphas_[fallback].v, chosen);
  out.alpha.action = best_a;
  out.alpha.witness = b;
  out.value = b.Dot(out.alpha.v);
  return out;
}

void AlphaSet::Retain(const std::vector<char>& keep) {
  RemoveUnkept(keep);
  CollectArchive();
}

void AlphaSet::Archive(Alpha a) {
  // Ids grow: a removed vector's id is above those archived before it only if it is newer, so
  // insert in order.
  auto it = std::lower_bound(archive_.begin(), archive_.end(), a.id,
                             [](const Alpha& x, int64_t id) { return x.id < id; });
  archive_.insert(it, std::move(a));
}

void AlphaSet::CollectArchive() {
  auto find = [&](int64_t id) -> const Alpha* {
    auto it = std::lower_bound(archive_.begin(), archive_.end(), id,
                               [](const Alpha& x, int64_t v) { return x.id < v; });
    return it != archive_.end() && it->id == id ? &*it : nullptr;
  };
  std::vector<char> reached(archive_.size(), 0);
  std::vector<const Alpha*> stack;
  auto visit = [&](const Alpha& a) {
    auto follow = [&](int64_t id) {
      if (id == kSelf) return;
      if (const Alpha* x = find(id)) {
        const size_t k = static_cast<size_t>(x - archive_.data());
        if (!reached[k]) {
          reached[k] = 1;
          stack.push_back(x);
        }
      }
    };
    for (const auto& [z, id] : a.next) follow(id);
    follow(a.fallback);
  };
  for (const auto& a : alphas_) visit(a);
  while (!stack.empty()) {
    const Alpha* x = stack.back();
    stack.pop_back();
    visit(*x);
  }
  size_t w = 0;
  for (size_t k = 0; k < archive_.size(); ++k)
    if (reached[k]) {
      if (w != k) archive_[w] = std::move(archive_[k]);
      ++w;
    }
  archive_.resize(w);
  archive_collected_ = archive_.size();
}

ValueFunction AlphaSet::Export(int num_states, int num_observations) const {
  // The stored vectors first (in order), then the archived ones their plans reach (by id).
  std::vector<const Alpha*> nodes;
  for (const auto& a : alphas_) nodes.push_back(&a);
  std::vector<const Alpha*> archived;
  {
    std::vector<char> reached(archive_.size(), 0);
    std::vector<const Alpha*> stack;
    auto follow = [&](int64_t id) {
      auto it = std::lower_bound(archive_.begin(), archive_.end(), id,
                                 [](const Alpha& x, int64_t v) { return x.id < v; });
      if (it == archive_.end() || it->id != id) return;
      const size_t k = static_cast<size_t>(it - archive_.begin());
      if (!reached[k]) {
        reached[k] = 1;
        stack.push_back(&*it);
      }
    };
    auto visit = [&](const Alpha& a) {
      for (const auto& [z, id] : a.next) follow(id);
      if (a.fallback != kSelf) follow(a.fallback);
    };
    for (const auto& a : alphas_) visit(a);
    while (!stack.empty()) {
      const Alpha* x = stack.back();
      stack.pop_back();
      visit(*x);
    }
    for (size_t k = 0; k < archive_.size(); ++k)
      if (reached[k]) archived.push_back(&archive_[k]);
  }
  nodes.insert(nodes.end(), archived.begin(), archived.end());
  std::vector<std::pair<int64_t, int>> index;  // id -> export position, sorted by id
  for (size_t i = 0; i < nodes.size(); ++i) index.emplace_back(nodes[i]->id, static_cast<int>(i));
  std::sort(index.begin(), index.end());
  auto position = [&](int64_t id, int self) {
    if (id == kSelf) return self;
    auto it = std::lower_bound(index.begin(), index.end(), std::make_pair(id, -1));
    return it != index.end() && it->first == id ? it->second : -1;
  };
  ValueFunction vf;
  vf.closed = true;
  vf.rooted = true;
  vf.vectors.reserve(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Alpha& a = *nodes[i];
    AlphaVector v;
    v.values = a.v;
    v.action = a.action;
    // Dense witnesses (read by no stage after the solvers) only for small models: for large ones
    // they would double the export's memory.
    if (num_states <= kDenseWitnessStates) v.witness = a.witness.Dense(num_states);
    v.successor.assign(num_observations, position(a.fallback, static_cast<int>(i)));
    for (const auto& [z, id] : a.next) v.successor[z] = position(id, static_cast<int>(i));
    for (int j : v.successor)
      if (j < 0) vf.closed = false;  // a plan names a vector no longer known: not a graph
    vf.vectors.push_back(std::move(v));
  }
  return vf;
}

}  // namespace ipomdpc::solve::point
