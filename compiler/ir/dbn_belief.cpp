#include "ir/dbn_belief.hpp"

#include <algorithm>
#include <climits>
#include <limits>

#include "ir/dbn_plan.hpp"

namespace ipomdpc::ir {

using dbn_plan::MakeStage;
using dbn_plan::Stage;

DbnBeliefUpdater::DbnBeliefUpdater(const Model& m) : m_(m), dbn_(*m.dbn), S_(m.num_states()), split_(m) {
  const int k = dbn_.num_state_components(), A = m.num_actions();
  for (int a = 0; a < A; ++a)
    flat_row_nnz_.push_back(S_ > 0 ? static_cast<double>(m.T[a].nonZeros()) / static_cast<double>(S_) : 0.0);
  if (k > 63 || S_ > (int64_t{1} << 30)) return;
  std::vector<uint64_t> pmask(k, 0);
  std::vector<double> support(k);
  for (int j = 0; j < k; ++j) {
    for (int32_t p : dbn_.transition[j].parents) pmask[j] |= uint64_t{1} << p;
    double s = 0;
    for (int a = 0; a < A; ++a) s += dbn_.transition[j].MeanSupport(a);
    support[j] = A > 0 ? s / A : 1.0;
  }
  auto still_read = [&](uint64_t done) {
    uint64_t u = 0;
    for (int j = 0; j < k; ++j)
      if (!(done >> j & 1)) u |= pmask[j];
    return u;
  };
  const double max_stage = static_cast<double>(dbn_plan::MaxStage(S_));
  // Entries touched by step (done -> done + j) for a belief spread over all states.
  order_ = dbn_plan::BestOrder(k, [&](uint64_t done, int j) {
    const uint64_t done2 = done | uint64_t{1} << j;
    if (dbn_plan::StageSize(dbn_.state_sizes, done2, still_read(done2)) > max_stage)
      return std::numeric_limits<double>::infinity();
    const double in = dbn_plan::StageSize(dbn_.state_sizes, done, still_read(done));
    return std::min(in, static_cast<double>(S_)) * support[j];
  });
  if (static_cast<int>(order_.size()) != k) return;

  const int ko = dbn_.num_observation_components();
  std::vector<uint64_t> omask(ko, 0);
  for (int o = 0; o < ko; ++o)
    for (int32_t p : dbn_.observation[o].parents) omask[o] |= uint64_t{1} << p;
  for (int o = 0; o < ko; ++o)
    if (omask[o] == 0) obs_first_.push_back({o, {}});

  std::vector<char> next(k, 0), cur(k, 0);
  auto set_cur = [&](uint64_t done) {
    const uint64_t u = still_read(done);
    for (int c = 0; c < k; ++c) cur[c] = (u >> c & 1) ? 1 : 0;
  };
  uint64_t done = 0;
  set_cur(done);
  Stage in = MakeStage(dbn_.state_sizes, next, cur);
  {
    std::vector<char> none(k, 0), all(k, 1);
    project_ = dbn_plan::RecodeMap(MakeStage(dbn_.state_sizes, none, all), in, dbn_.state_sizes);
  }
  max_stage_ = in.size;
  for (int j : order_) {
    const uint64_t done2 = done | uint64_t{1} << j;
    next[j] = 1;
    set_cur(done2);
    Stage out = MakeStage(dbn_.state_sizes, next, cur);
    Step st;
    st.comp = j;
    st.in_size = in.size;
    st.out_size = out.size;
    st.base = dbn_plan::RecodeMap(in, out, dbn_.state_sizes);
    st.row = dbn_plan::RowMap(in, dbn_.transition[j], false, dbn_.state_sizes);
    const int64_t stride = out.NextStride(j);
    for (const auto& t : dbn_.transition[j].tables) {
      std::vector<int32_t> off(t.value.size());
      for (size_t e = 0; e < off.size(); ++e) off[e] = static_cast<int32_t>(t.value[e] * stride);
      st.offset.push_back(std::move(off));
    }
    for (int o = 0; o < ko; ++o)
      if (omask[o] != 0 && (omask[o] & ~done2) == 0 && (omask[o] & ~done) != 0)
        st.obs.push_back({o, dbn_plan::RowMap(out, dbn_.observation[o], true, dbn_.state_sizes)});
    max_stage_ = std::max(max_stage_, out.size);
    steps_.push_back(std::move(st));
    in = std::move(out);
    done = done2;
  }
  obs_stride_ = Strides(dbn_.observation_sizes);
  for (int i = 0; i < 2; ++i) {
    acc_[i].assign(max_stage_, 0.0);
    mark_[i].assign(max_stage_, 0);
  }
  ok_ = true;
}

double DbnBeliefUpdater::ObservationFactor(int o, int a, int row, int value) const {
  const Cpt::Table& t = dbn_.observation[o].table(a);
  for (int32_t e = t.offset[row]; e < t.offset[row + 1]; ++e)
    if (t.value[e] == value) return t.prob[e];
  return 0.0;
}

void DbnBeliefUpdater::Forward(const SparseBelief& b, int a, int z) const {
  const int ko = dbn_.num_observation_components();
  std::vector<int> zd(ko, 0);
  if (z >= 0) {
    int rest = z;
    for (int o = 0; o < ko; ++o) {
      zd[o] = static_cast<int>(rest / obs_stride_[o]);
      rest = static_cast<int>(rest % obs_stride_[o]);
    }
  }
  double scale = 1.0;
  if (z >= 0)
    for (const ObsApply& f : obs_first_) scale *= ObservationFactor(f.obs, a, 0, zd[f.obs]);
  int c = 0;
  touched_[0].clear();
  touched_[1].clear();
  if (scale > 0)
    for (size_t i = 0; i < b.idx.size(); ++i) {
      const int32_t x = project_[b.idx[i]];
      if (!mark_[0][x]) {
        mark_[0][x] = 1;
        touched_[0].push_back(x);
        acc_[0][x] = b.val[i];
      } else {
        acc_[0][x] += b.val[i];
      }
    }
  // A stage is sparse (its entries listed in touched_, marked in mark_) until its entries fill a
  // quarter of it; from then on dense (every entry of acc_ valid, no marks, no list), which saves
  // the marks' branches and the final sort on beliefs spread over many states. Between calls
  // both buffers and marks are all zero.
  bool dense = false;
  int64_t size = steps_.empty() ? S_ : steps_[0].in_size;
  for (const Step& st : steps_) {
    const Cpt& cpt = dbn_.transition[st.comp];
    const Cpt::Table& tb = cpt.table(a);
    const int32_t* off = st.offset[cpt.reads_action ? a : 0].data();
    const int32_t* ro = tb.offset.data();
    const double* prob = tb.prob.data();
    const int32_t* row = st.row.data();
    const int32_t* base = st.base.data();
    double* src = acc_[c].data();
    char* smark = mark_[c].data();
    double* dst = acc_[c ^ 1].data();
    char* dmark = mark_[c ^ 1].data();
    std::vector<int32_t>& in = touched_[c];
    std::vector<int32_t>& out = touched_[c ^ 1];
    out.clear();
    if (!dense && static_cast<int64_t>(in.size()) * 4 >= size) {
      for (int32_t x : in) smark[x] = 0;
      in.clear();
      dense = true;
    }
    if (dense) {
      for (int64_t x = 0; x < size; ++x) {
        const double w = src[x];
        if (w == 0) continue;
        src[x] = 0;
        const int32_t r = row[x];
        const double* pr = prob + ro[r];
        const int32_t* of = off + ro[r];
        double* d = dst + base[x];
        for (int32_t e = 0, n = ro[r + 1] - ro[r]; e < n; ++e) d[of[e]] += w * pr[e];
      }
    } else {
      for (int32_t x : in) {
        const double w = src[x];
        src[x] = 0;
        smark[x] = 0;
        if (w == 0) continue;
        const int32_t r = row[x];
        const int32_t nb = base[x];
        for (int32_t e = ro[r]; e < ro[r + 1]; ++e) {
          const int32_t y = nb + off[e];
          const double v = w * prob[e];
          if (!dmark[y]) {
            dmark[y] = 1;
            out.push_back(y);
            dst[y] = v;
          } else {
            dst[y] += v;
          }
        }
      }
      in.clear();
    }
    size = st.out_size;
    if (z >= 0)
      for (const ObsApply& f : st.obs) {
        if (dense) {
          for (int64_t y = 0; y < size; ++y)
            if (dst[y] != 0) dst[y] *= ObservationFactor(f.obs, a, f.row[y], zd[f.obs]);
        } else {
          for (int32_t y : out) dst[y] *= ObservationFactor(f.obs, a, f.row[y], zd[f.obs]);
        }
      }
    c ^= 1;
  }
  if (dense) {  // list the entries (in increasing order) for the callers
    std::vector<int32_t>& out = touched_[c];
    const double* acc = acc_[c].data();
    for (int64_t y = 0; y < size; ++y)
      if (acc[y] != 0) out.push_back(static_cast<int32_t>(y));
  } else {
    std::sort(touched_[c].begin(), touched_[c].end());
  }
  if (scale != 1.0)
    for (int32_t y : touched_[c]) acc_[c][y] *= scale;
  final_ = c;
}

double DbnBeliefUpdater::TakeForward(SparseBelief* out) const {
  SparseBelief nb;
  double p = 0;
  for (int32_t s2 : touched_[final_]) {
    const double w = acc_[final_][s2];
    acc_[final_][s2] = 0;
    mark_[final_][s2] = 0;
    if (!(w > 0)) continue;
    nb.idx.push_back(s2);
    nb.val.push_back(w);
    p += w;
  }
  touched_[final_].clear();
  *out = std::move(nb);
  return p;
}

void DbnBeliefUpdater::Predict(const SparseBelief& b, int a, SparseBelief* out) const {
  Forward(b, a, -1);
  TakeForward(out);
}

void DbnBeliefUpdater::Successors(const SparseBelief& b, int a, std::vector<Successor>* out,
                                  double min_probability) const {
  Forward(b, a, -1);
  // The observation factors multiplied out are the flat O[a] rows (ExpandObservation gives the
  // same doubles; O is small next to T, and its rows are faster to walk than the product).
  split_.Run(touched_[final_], acc_[final_].data(), mark_[final_].data(), a, out, min_probability);
  touched_[final_].clear();
}

double DbnBeliefUpdater::Update(const SparseBelief& b, int a, int z, SparseBelief* out) const {
  Forward(b, a, z);
  SparseBelief nb;
  const double p = TakeForward(&nb);
  if (!(p > 0)) return 0;
  const double inv = 1.0 / p;
  for (double& x : nb.val) x *= inv;
  *out = std::move(nb);
  return p;
}

double DbnBeliefUpdater::FactoredOps(int a, int64_t n) const {
  double ops = static_cast<double>(n), entries = static_cast<double>(n);
  for (const Step& st : steps_) {
    const double sup = dbn_.transition[st.comp].MeanSupport(a);
    entries = std::min(entries, static_cast<double>(st.in_size));
    ops += entries * sup;
    entries *= sup;
  }
  return ops;
}

double DbnBeliefUpdater::FlatOps(int a, int64_t n) const { return static_cast<double>(n) * flat_row_nnz_[a]; }

bool DbnBeliefUpdater::PreferFactored(const SparseBelief& b, int a) const {
  if (!ok_) return false;
  const auto* outer = m_.T[a].outerIndexPtr();
  int64_t flat = 0, distinct = 0;
  char* mark = mark_[0].data();
  for (int32_t s : b.idx) {
    flat += outer[s + 1] - outer[s];
    const int32_t x = project_[s];
    if (!mark[x]) {
      mark[x] = 1;
      ++distinct;
    }
  }
  for (int32_t s : b.idx) mark[project_[s]] = 0;
  return kFactoredOpCost * FactoredOps(a, distinct) < static_cast<double>(flat);
}

bool DbnBeliefUpdater::PreferFactored(int a, int64_t n) const {
  return ok_ && kFactoredOpCost * FactoredOps(a, n) < FlatOps(a, n);
}

int64_t DbnBeliefUpdater::FactoredFrom(int a) const {
  if (!PreferFactored(a, S_)) return INT64_MAX;
  int64_t lo = 1, hi = S_;  // the ratio factored / flat does not grow with n
  while (lo < hi) {
    const int64_t mid = lo + (hi - lo) / 2;
    if (PreferFactored(a, mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

int64_t DbnBeliefUpdater::MemoryBytes() const {
  int64_t b = static_cast<int64_t>(project_.size()) * 4;
  for (const Step& st : steps_) {
    b += static_cast<int64_t>(st.base.size() + st.row.size()) * 4;
    for (const auto& o : st.offset) b += static_cast<int64_t>(o.size()) * 4;
    for (const auto& o : st.obs) b += static_cast<int64_t>(o.row.size()) * 4;
  }
  return b + 2 * max_stage_ * (8 + 1);
}

}  // namespace ipomdpc::ir
