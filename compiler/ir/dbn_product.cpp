#include "ir/dbn_product.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ir/dbn_plan.hpp"

namespace ipomdpc::ir {

using dbn_plan::MakeStage;
using dbn_plan::Stage;

namespace {
double MeanSupportOverActions(const Cpt& c, int A) {
  double s = 0;
  for (int a = 0; a < A; ++a) s += c.MeanSupport(a);
  return A > 0 ? s / A : 0.0;
}
}  // namespace

DbnTransitionProduct::DbnTransitionProduct(const Dbn& dbn)
    : DbnTransitionProduct(dbn, std::vector<char>(dbn.state_sizes.size(), 1),
                           std::vector<char>(dbn.state_sizes.size(), 0)) {}

DbnTransitionProduct::DbnTransitionProduct(const Dbn& dbn, const std::vector<char>& eliminate,
                                           const std::vector<char>& given)
    : dbn_(dbn), S_(dbn.num_states()) {
  const int k = dbn.num_state_components();
  if (k > 63 || S_ > (int64_t{1} << 30)) return;
  std::vector<int> elems;  // the components summed out
  for (int c = 0; c < k; ++c)
    if (eliminate[c]) elems.push_back(c);
  const int n = static_cast<int>(elems.size());
  uint64_t elim_mask = 0, given_mask = 0;
  for (int c = 0; c < k; ++c) {
    if (eliminate[c]) elim_mask |= uint64_t{1} << c;
    if (given[c]) given_mask |= uint64_t{1} << c;
  }
  std::vector<uint64_t> pmask(k, 0);
  std::vector<char> identity(k, 0);
  std::vector<double> support(k);
  for (int j = 0; j < k; ++j) {
    for (int32_t p : dbn.transition[j].parents) pmask[j] |= uint64_t{1} << p;
    identity[j] = dbn_plan::IsIdentity(dbn.transition[j], j);
    support[j] = std::max(MeanSupportOverActions(dbn.transition[j], dbn.num_actions), 1e-9);
  }
  const double max_stage = static_cast<double>(dbn_plan::MaxStage(S_));
  // done: a bitmask over elems; returns the components summed out and the current values read.
  auto state = [&](uint64_t done, uint64_t* out_mask, uint64_t* cur_mask) {
    uint64_t o = 0, u = given_mask;
    for (int i = 0; i < n; ++i)
      if (done >> i & 1) {
        o |= uint64_t{1} << elems[i];
        u |= pmask[elems[i]];
      }
    *out_mask = o;
    *cur_mask = u;
  };
  std::vector<int> order = dbn_plan::BestOrder(n, [&](uint64_t done, int i) {
    uint64_t o, u, o2, u2;
    state(done, &o, &u);
    state(done | uint64_t{1} << i, &o2, &u2);
    const int j = elems[i];
    const double size = dbn_plan::StageSize(dbn.state_sizes, elim_mask & ~o2, u2);
    if (size > max_stage) return std::numeric_limits<double>::infinity();
    if (identity[j] && !(u >> j & 1)) return 0.0;
    return size * support[j];
  });
  if (static_cast<int>(order.size()) != n) return;
  for (int i : order) order_.push_back(elems[i]);
  std::vector<char> next = eliminate, cur = given;
  Stage in = MakeStage(dbn.state_sizes, next, cur);
  in_size_ = in.size;
  int64_t max_size = 0;
  for (int j : order_) {
    const bool copy = identity[j] && !cur[j];
    next[j] = 0;
    for (int32_t p : dbn.transition[j].parents) cur[p] = 1;
    Stage out = MakeStage(dbn.state_sizes, next, cur);
    Step st;
    st.comp = j;
    st.copy = copy;
    st.size = out.size;
    if (!copy) {
      st.base = dbn_plan::RecodeMap(out, in, dbn.state_sizes);
      st.row = dbn_plan::RowMap(out, dbn.transition[j], false, dbn.state_sizes);
      const int64_t stride = in.NextStride(j);
      for (const auto& t : dbn.transition[j].tables) {
        std::vector<int32_t> off(t.value.size());
        for (size_t e = 0; e < off.size(); ++e) off[e] = static_cast<int32_t>(t.value[e] * stride);
        st.offset.push_back(std::move(off));
      }
      max_size = std::max(max_size, out.size);
    }
    steps_.push_back(std::move(st));
    in = std::move(out);
  }
  if (std::count(cur.begin(), cur.end(), 1) != k || std::count(next.begin(), next.end(), 1) != 0) {
    // Some component is nobody's parent: the last table is broadcast over it.
    std::vector<char> none(k, 0), all(k, 1);
    broadcast_ = dbn_plan::RecodeMap(MakeStage(dbn.state_sizes, none, all), in, dbn.state_sizes);
  }
  buf_[0].resize(max_size);
  buf_[1].resize(max_size);
  ok_ = true;
}

void DbnTransitionProduct::Multiply(int a, const double* w, double* out, const RangeRunner& run) const {
  auto loop = [&](int64_t n, int64_t work, const std::function<void(int64_t, int64_t)>& fn) {
    if (run)
      run(n, work, fn);
    else
      fn(0, n);
  };
  int last = -1;
  for (size_t t = 0; t < steps_.size(); ++t)
    if (!steps_[t].copy) last = static_cast<int>(t);
  const double* src = w;
  int parity = 0;
  for (size_t t = 0; t < steps_.size(); ++t) {
    const Step& st = steps_[t];
    if (st.copy) continue;
    double* dst = (static_cast<int>(t) == last && broadcast_.empty()) ? out : buf_[parity].data();
    const Cpt::Table& tb = dbn_.transition[st.comp].table(a);
    const int32_t* off = st.offset[dbn_.transition[st.comp].reads_action ? a : 0].data();
    const int32_t* ro = tb.offset.data();
    const double* prob = tb.prob.data();
    const int32_t* base = st.base.data();
    const int32_t* row = st.row.data();
    const int64_t work = static_cast<int64_t>(st.size * (static_cast<double>(tb.value.size()) / tb.rows()));
    loop(st.size, work, [&](int64_t begin, int64_t end) {
      for (int64_t n = begin; n < end; ++n) {
        const int32_t r = row[n];
        const double* x = src + base[n];
        double acc = 0;
        for (int32_t e = ro[r]; e < ro[r + 1]; ++e) acc += prob[e] * x[off[e]];
        dst[n] = acc;
      }
    });
    src = dst;
    parity ^= 1;
  }
  if (!broadcast_.empty()) {
    const int32_t* bc = broadcast_.data();
    loop(S_, S_, [&](int64_t begin, int64_t end) {
      for (int64_t s = begin; s < end; ++s) out[s] = src[bc[s]];
    });
  } else if (last < 0) {
    std::copy(w, w + S_, out);  // every component keeps its value (the input is laid out over s)
  }
}

int64_t DbnTransitionProduct::Ops(int a) const {
  double ops = broadcast_.empty() ? 0.0 : static_cast<double>(S_);
  for (const Step& st : steps_)
    if (!st.copy) ops += st.size * dbn_.transition[st.comp].MeanSupport(a);
  return static_cast<int64_t>(std::llround(ops));
}

int64_t DbnTransitionProduct::MemoryBytes() const {
  int64_t b = static_cast<int64_t>(broadcast_.size()) * 4;
  for (const Step& st : steps_) {
    b += static_cast<int64_t>(st.base.size() + st.row.size()) * 4;
    for (const auto& o : st.offset) b += static_cast<int64_t>(o.size()) * 4;
  }
  return b + static_cast<int64_t>(buf_[0].size() + buf_[1].size()) * 8;
}

int64_t DbnTransitionProduct::MaxStageSize() const {
  int64_t m = 0;
  for (const Step& st : steps_) m = std::max(m, st.size);
  return m;
}

}  // namespace ipomdpc::ir
