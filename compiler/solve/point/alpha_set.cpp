#include "solve/point/alpha_set.hpp"

#include <algorithm>
#include <limits>

namespace ipomdpc::solve::point {

namespace {
// True when a >= b pointwise.
bool Dominates(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double* pa = a.data();
  const double* pb = b.data();
  for (Eigen::Index i = 0, n = a.size(); i < n; ++i)
    if (pa[i] < pb[i]) return false;
  return true;
}
}  // namespace

std::vector<std::vector<SuccessorRef>> MakeRefs(const std::vector<std::vector<Successor>>& succ) {
  std::vector<std::vector<SuccessorRef>> refs(succ.size());
  for (size_t a = 0; a < succ.size(); ++a)
    for (const auto& s : succ[a]) refs[a].push_back({s.z, s.p, &s.b, nullptr});
  return refs;
}

bool AlphaSet::Add(Alpha a) {
  for (const auto& old : alphas_)
    if (Dominates(old.v, a.v)) return false;
  const size_t before = alphas_.size();
  alphas_.erase(std::remove_if(alphas_.begin(), alphas_.end(),
                               [&](const Alpha& old) { return Dominates(a.v, old.v); }),
                alphas_.end());
  bool removed = alphas_.size() != before;
  a.id = next_id_++;
  if (num_states_ == 0) num_states_ = static_cast<int>(a.v.size());
  alphas_.push_back(std::move(a));
  if (removed || alphas_.size() > capacity_) {
    RebuildRows();
  } else {
    const size_t j = alphas_.size() - 1;
    const double* v = alphas_.back().v.data();
    for (int s = 0; s < num_states_; ++s) rows_[static_cast<size_t>(s) * capacity_ + j] = v[s];
  }
  return true;
}

void AlphaSet::RebuildRows() {
  if (alphas_.size() > capacity_) capacity_ = std::max<size_t>(16, 2 * alphas_.size());
  rows_.assign(static_cast<size_t>(num_states_) * capacity_, 0.0);
  for (size_t j = 0; j < alphas_.size(); ++j) {
    const double* v = alphas_[j].v.data();
    for (int s = 0; s < num_states_; ++s) rows_[static_cast<size_t>(s) * capacity_ + j] = v[s];
  }
}

void AlphaSet::TailValues(const SparseBelief& b, size_t from) const {
  const size_t n = alphas_.size() - from;
  out_.assign(n, 0.0);
  double* out = out_.data();
  for (size_t k = 0; k < b.idx.size(); ++k) {
    const double w = b.val[k];
    const double* row = rows_.data() + static_cast<size_t>(b.idx[k]) * capacity_ + from;
    for (size_t j = 0; j < n; ++j) out[j] += w * row[j];
  }
}

double AlphaSet::Value(const SparseBelief& b, int* pos) const {
  double best = -std::numeric_limits<double>::infinity();
  int bp = -1;
  TailValues(b, 0);
  for (size_t i = 0; i < alphas_.size(); ++i) {
    double v = out_[i];
    if (v > best) {
      best = v;
      bp = static_cast<int>(i);
    }
  }
  if (pos) *pos = bp;
  return best;
}

int AlphaSet::PositionOf(int64_t id) const {
  auto it = std::lower_bound(alphas_.begin(), alphas_.end(), id,
                             [](const Alpha& a, int64_t x) { return a.id < x; });
  if (it == alphas_.end() || it->id != id) return -1;
  return static_cast<int>(it - alphas_.begin());
}

double AlphaSet::Value(const SparseBelief& b, BestCache* cache) const {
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
  if (start < alphas_.size()) {
    TailValues(b, start);
    for (size_t i = start; i < alphas_.size(); ++i) {
      double v = out_[i - start];
      if (v > best) {
        best = v;
        best_id = alphas_[i].id;
      }
    }
  }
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
  for (const auto& [z, pos] : best_choice) chosen.push_back({z, &alphas_[pos].v});
  out.alpha.v = pm.BackupVector(best_a, alphas_[fallback].v, chosen);
  out.alpha.action = best_a;
  out.alpha.witness = b;
  out.value = b.Dot(out.alpha.v);
  return out;
}

void AlphaSet::Retain(const std::vector<char>& keep) {
  size_t w = 0;
  for (size_t i = 0; i < alphas_.size(); ++i)
    if (keep[i]) {
      if (w != i) alphas_[w] = std::move(alphas_[i]);
      ++w;
    }
  alphas_.resize(w);
  RebuildRows();
}

std::vector<AlphaVector> AlphaSet::Export(int num_states) const {
  std::vector<AlphaVector> out;
  out.reserve(alphas_.size());
  for (const auto& a : alphas_) {
    AlphaVector v;
    v.values = a.v;
    v.action = a.action;
    v.witness = a.witness.Dense(num_states);
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace ipomdpc::solve::point
