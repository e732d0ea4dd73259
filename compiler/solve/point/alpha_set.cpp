#include "solve/point/alpha_set.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "solve/point/cpu.hpp"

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

// The screening kernel: out[j] += sum_k w[k] rows_k[j] for j < m, where rows_k = base +
// idx[k] stride. Four rows at a time in float (the four products and their two levels of sums;
// a quarter of the passes over out, four streams at once), each group's sum added to out in
// double. TailBest's error bound covers these roundings, with or without fused multiply-adds.
using ScreenFn = void (*)(const float* base, const int32_t* idx, const float* w, size_t K, size_t stride, size_t m,
                          double* out);

inline __attribute__((always_inline)) void ScreenBody(const float* base, const int32_t* idx, const float* w, size_t K,
                                                      size_t stride, size_t m, double* out) {
  size_t k = 0;
  for (; k + 4 <= K; k += 4) {
    const float w0 = w[k], w1 = w[k + 1], w2 = w[k + 2], w3 = w[k + 3];
    const float* r0 = base + static_cast<size_t>(idx[k]) * stride;
    const float* r1 = base + static_cast<size_t>(idx[k + 1]) * stride;
    const float* r2 = base + static_cast<size_t>(idx[k + 2]) * stride;
    const float* r3 = base + static_cast<size_t>(idx[k + 3]) * stride;
    for (size_t j = 0; j < m; ++j)
      out[j] += static_cast<double>((w0 * r0[j] + w1 * r1[j]) + (w2 * r2[j] + w3 * r3[j]));
  }
  for (; k < K; ++k) {
    const float wk = w[k];
    const float* r = base + static_cast<size_t>(idx[k]) * stride;
    for (size_t j = 0; j < m; ++j) out[j] += static_cast<double>(wk * r[j]);
  }
}

void ScreenPortable(const float* base, const int32_t* idx, const float* w, size_t K, size_t stride, size_t m,
                    double* out) {
  ScreenBody(base, idx, w, K, stride, m, out);
}

#ifdef IPOMDPC_AVX2_KERNELS
// The same loop for AVX2 (eight floats per instruction instead of four).
__attribute__((target("avx2,fma"))) void ScreenAvx2(const float* base, const int32_t* idx, const float* w, size_t K,
                                                     size_t stride, size_t m, double* out) {
  ScreenBody(base, idx, w, K, stride, m, out);
}
#endif

ScreenFn BestScreen() {
#ifdef IPOMDPC_AVX2_KERNELS
  if (CpuRunsAvx2()) return ScreenAvx2;
#endif
  return ScreenPortable;
}

ScreenFn& Screen() {
  static ScreenFn fn = BestScreen();
  return fn;
}
}  // namespace

void AlphaSet::UsePortableScreening(bool on) { Screen() = on ? ScreenPortable : BestScreen(); }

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
  WriteColumn(alphas_.size() - 1);
  return true;
}

double AlphaSet::Bytes() const {
  double b = static_cast<double>(blocks_.size() * kBlock) * num_states_ * sizeof(float);
  auto one = [](const Alpha& a) {
    return static_cast<double>(a.v.size()) * sizeof(double) + 12.0 * a.witness.idx.size() +
           16.0 * a.next.size() + sizeof(Alpha);
  };
  for (const auto& a : alphas_) b += one(a);
  for (const auto& a : archive_) b += one(a);
  return b;
}

double AlphaSet::BytesOfAdd() const {
  double b = static_cast<double>(num_states_) * sizeof(double) + sizeof(Alpha) + 1024;
  if (alphas_.size() + 1 > blocks_.size() * kBlock) b += static_cast<double>(kBlock) * num_states_ * sizeof(float);
  return b;
}

void AlphaSet::WriteColumn(size_t j) {
  const size_t S = static_cast<size_t>(num_states_);
  // Not zeroed: only the columns of stored vectors are ever read, and each is written here.
  while (blocks_.size() * kBlock <= j) blocks_.emplace_back(new float[S * kBlock]);
  float* col = blocks_[j / kBlock].get() + j % kBlock;
  const double* v = alphas_[j].v.data();
  for (size_t s = 0; s < S; ++s) col[s * kBlock] = ToFloat(v[s]);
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
  // The kept columns after the first removed one move left, state by state within each block
  // they move to: the same values in the same places. (A rebuild of the whole copy per removal
  // was half the solver's time on search_and_safety at 10,240 states.)
  size_t first = 0;
  while (first < before && keep[first]) ++first;
  std::vector<uint32_t>& from = moves_;
  from.clear();
  for (size_t i = first; i < before; ++i)
    if (keep[i]) from.push_back(static_cast<uint32_t>(i));
  // In runs of columns that move together (consecutive, within one block before and after).
  // In order of destination, a column is written only after every column read into it or before
  // it (from[t] >= first + t, increasing).
  const size_t S = static_cast<size_t>(num_states_), n = from.size();
  struct Run {
    size_t t0, t1;  ///< the columns from[t0..t1) move to first + t0 ..
  };
  std::vector<Run> runs;
  for (size_t t0 = 0; t0 < n;) {
    size_t t1 = t0 + 1;
    while (t1 < n && from[t1] == from[t0] + (t1 - t0) && (first + t1) % kBlock != 0 && from[t1] % kBlock != 0) ++t1;
    runs.push_back({t0, t1});
    t0 = t1;
  }
  auto column = [&](size_t j) { return blocks_[j / kBlock].get() + j % kBlock; };
  if (8 * runs.size() <= n) {
    // Long runs (a removal from Add: about two a block): a memmove per run and state.
    for (const Run& r : runs) {
      float* d = column(first + r.t0);
      const float* src = column(from[r.t0]);
      const size_t len = (r.t1 - r.t0) * sizeof(float);
      for (size_t s = 0; s < S; ++s) std::memmove(d + s * kBlock, src + s * kBlock, len);
    }
  } else {
    // Short runs (a prune that kept scattered columns): column by column within each block
    // written, state by state (a memmove call per run and state was seconds per prune on
    // RockSample[11,11], 249,856 states).
    std::vector<const float*>& src = move_src_;
    src.resize(n);
    for (size_t t = 0; t < n; ++t) src[t] = column(from[t]);
    for (size_t t0 = 0; t0 < n;) {
      const size_t to = first + t0, t1 = std::min(n, t0 + (kBlock - to % kBlock));
      float* d = column(to) - t0;
      for (size_t s = 0; s < S; ++s) {
        const size_t row = s * kBlock;
        for (size_t t = t0; t < t1; ++t) d[row + t] = src[t][row];
      }
      t0 = t1;
    }
  }
  // Blocks no column uses any more are freed, but one: a set whose size moves back and forth
  // across a block's end would otherwise allocate and fault in a fresh block each time (on
  // RockSample[11,11] a block is 64 MB; the kernel's page clearing was a third of the time).
  blocks_.resize(std::min(blocks_.size(), (w + kBlock - 1) / kBlock + 1));
}

int AlphaSet::TailBest(const SparseBelief& b, size_t from, double* best, int worker) const {
  const size_t size = alphas_.size(), n = size - from, K = b.idx.size();
  // The exact value of a vector is b.Dot(v): the products summed in the order of b's entries,
  // the same bits every time. With entries beyond float's range every vector is summed so.
  const bool screened = max_abs_ <= kMaxScreened;
  const double* approx = nullptr;
  double e = 0, floor = 0;
  if (screened) {
    // Screened on the float copy in float arithmetic (the scan is bound by memory and by the
    // conversions), each group of four rows' sum added in double. Each approximate value is
    // within e of the exact one: relative to the weighted entries' magnitudes (at most w M,
    // the weights summing to w, M the largest |entry|), five float roundings (weight, entry,
    // product, two sums: 5 2^-24 < 3.0e-7) and the double sums' (at most nnz(b) 2^-53), with a
    // margin; and in absolute terms, float's underflow (2^-149 per operation, at most three per
    // term). Only the vectors within 2e of the largest approximate value can be the best, and
    // only those are summed exactly, in position order, so the answer is the full exact scan's
    // to the last bit (ties: lowest position), whichever kernel screened.
    Scratch& sc = scratch_[worker];
    sc.out.assign(n, 0.0);
    sc.w.resize(K);
    double w = 0;
    for (size_t k = 0; k < K; ++k) {
      sc.w[k] = static_cast<float>(b.val[k]);
      w += b.val[k];
    }
    const ScreenFn screen = Screen();
    for (size_t j = from; j < size;) {
      const size_t c = j % kBlock, m = std::min(kBlock - c, size - j);
      screen(blocks_[j / kBlock].get() + c, b.idx.data(), sc.w.data(), K, kBlock, m, sc.out.data() + (j - from));
      j += m;
    }
    e = 1.01 * (w * max_abs_ * (3.0e-7 + 2.3e-16 * static_cast<double>(K)) +
                static_cast<double>(K) * (max_abs_ + 1) * 1e-44);
    approx = sc.out.data();
    double top = -std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) top = std::max(top, approx[j]);
    if (top + e <= *best) return -1;  // no vector of the tail beats *best
    floor = top - 2 * e;
  }
  // The candidates (screened: often a few dozen exact ties, vectors equal on the belief's
  // support; unscreened: all) are summed four at a time, each in b's order as b.Dot sums it:
  // four independent chains of additions instead of one (a single sum is bound by the
  // additions' latency), the same bits.
  std::vector<uint32_t>& cand = scratch_[worker].cand;
  cand.clear();
  for (size_t j = 0; j < n; ++j)
    if (!approx || (approx[j] >= floor && approx[j] + e > *best)) cand.push_back(static_cast<uint32_t>(from + j));
  int pos = -1;
  auto take = [&](uint32_t j, double v) {
    if (v > *best) {
      *best = v;
      pos = static_cast<int>(j);
    }
  };
  size_t c = 0;
  for (; c + 4 <= cand.size(); c += 4) {
    const double* v0 = alphas_[cand[c]].v.data();
    const double* v1 = alphas_[cand[c + 1]].v.data();
    const double* v2 = alphas_[cand[c + 2]].v.data();
    const double* v3 = alphas_[cand[c + 3]].v.data();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (size_t k = 0; k < K; ++k) {
      const double wk = b.val[k];
      const int32_t i = b.idx[k];
      s0 += wk * v0[i];
      s1 += wk * v1[i];
      s2 += wk * v2[i];
      s3 += wk * v3[i];
    }
    take(cand[c], s0);
    take(cand[c + 1], s1);
    take(cand[c + 2], s2);
    take(cand[c + 3], s3);
  }
  for (; c < cand.size(); ++c) take(cand[c], b.Dot(alphas_[cand[c]].v));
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

ValueFunction AlphaSet::Export(int num_states, int num_observations) && {
  // The stored vectors first (in order), then the archived ones their plans reach (by id).
  std::vector<Alpha*> nodes;
  for (auto& a : alphas_) nodes.push_back(&a);
  std::vector<Alpha*> archived;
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
    Alpha& a = *nodes[i];
    AlphaVector v;
    v.values = std::move(a.v);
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
  *this = AlphaSet();
  return vf;
}

}  // namespace ipomdpc::solve::point
