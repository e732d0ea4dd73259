#include "ir/dbn_plan.hpp"

#include <algorithm>
#include <limits>

namespace ipomdpc::ir::dbn_plan {

int64_t Stage::NextStride(int c) const {
  for (size_t i = 0; i < vars.size(); ++i)
    if (vars[i].comp == c && vars[i].next) return stride[i];
  return -1;
}

int64_t Stage::CurStride(int c) const {
  for (size_t i = 0; i < vars.size(); ++i)
    if (vars[i].comp == c && !vars[i].next) return stride[i];
  return -1;
}

Stage MakeStage(const std::vector<int32_t>& sizes, const std::vector<char>& next, const std::vector<char>& cur) {
  Stage st;
  for (size_t c = 0; c < sizes.size(); ++c) {
    if (next[c]) st.vars.push_back({static_cast<int32_t>(c), true});
    if (cur[c]) st.vars.push_back({static_cast<int32_t>(c), false});
  }
  st.stride.assign(st.vars.size(), 1);
  for (size_t i = st.vars.size(); i-- > 0;) {
    st.stride[i] = st.size;
    st.size *= sizes[st.vars[i].comp];
  }
  return st;
}

namespace {
// Calls fn(index, digits) for every index of `st` in increasing order.
template <typename Fn>
void ForEachIndex(const Stage& st, const std::vector<int32_t>& sizes, Fn fn) {
  const size_t n = st.vars.size();
  std::vector<int> digit(n, 0);
  for (int64_t x = 0; x < st.size; ++x) {
    fn(x, digit);
    for (size_t i = n; i-- > 0;) {
      if (++digit[i] < sizes[st.vars[i].comp]) break;
      digit[i] = 0;
    }
  }
}
}  // namespace

std::vector<int32_t> RecodeMap(const Stage& from, const Stage& to, const std::vector<int32_t>& sizes) {
  std::vector<int64_t> st(from.vars.size(), 0);  // stride in `to` of each var of `from`, 0 when absent
  for (size_t i = 0; i < from.vars.size(); ++i)
    for (size_t j = 0; j < to.vars.size(); ++j)
      if (to.vars[j].comp == from.vars[i].comp && to.vars[j].next == from.vars[i].next) st[i] = to.stride[j];
  std::vector<int32_t> map(from.size);
  ForEachIndex(from, sizes, [&](int64_t x, const std::vector<int>& d) {
    int64_t y = 0;
    for (size_t i = 0; i < d.size(); ++i) y += d[i] * st[i];
    map[x] = static_cast<int32_t>(y);
  });
  return map;
}

std::vector<int32_t> RowMap(const Stage& st, const Cpt& cpt, bool next, const std::vector<int32_t>& sizes) {
  // Position in st.vars of each parent.
  std::vector<size_t> pos;
  for (int32_t p : cpt.parents)
    for (size_t i = 0; i < st.vars.size(); ++i)
      if (st.vars[i].comp == p && st.vars[i].next == next) pos.push_back(i);
  std::vector<int32_t> map(st.size);
  ForEachIndex(st, sizes, [&](int64_t x, const std::vector<int>& d) {
    int32_t r = 0;
    for (size_t k = 0; k < pos.size(); ++k) r = r * sizes[cpt.parents[k]] + d[pos[k]];
    map[x] = r;
  });
  return map;
}

std::vector<int> BestOrder(int k, const std::function<double(uint64_t done, int next)>& cost) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<int> order;
  if (k > 16) {  // greedy
    uint64_t done = 0;
    for (int t = 0; t < k; ++t) {
      int best = -1;
      double bc = kInf;
      for (int j = 0; j < k; ++j)
        if (!(done >> j & 1)) {
          const double c = cost(done, j);
          if (best < 0 || c < bc) {
            best = j;
            bc = c;
          }
        }
      order.push_back(best);
      done |= uint64_t{1} << best;
    }
    return order;
  }
  const uint64_t full = (uint64_t{1} << k) - 1;
  // best[m]: least cost to place the set m first; choice[m]: the element placed last.
  std::vector<double> best(full + 1, kInf);
  std::vector<int> choice(full + 1, -1);
  best[0] = 0;
  for (uint64_t m = 0; m < full; ++m) {
    if (best[m] == kInf) continue;
    for (int j = 0; j < k; ++j) {
      if (m >> j & 1) continue;
      const uint64_t m2 = m | uint64_t{1} << j;
      const double c = best[m] + cost(m, j);
      if (c < best[m2]) {
        best[m2] = c;
        choice[m2] = j;
      }
    }
  }
  if (best[full] == kInf) return {};
  for (uint64_t m = full; m;) {
    order.push_back(choice[m]);
    m &= ~(uint64_t{1} << choice[m]);
  }
  std::reverse(order.begin(), order.end());
  return order;
}

double StageSize(const std::vector<int32_t>& sizes, uint64_t next_mask, uint64_t cur_mask) {
  double n = 1;
  for (size_t c = 0; c < sizes.size(); ++c) {
    if (next_mask >> c & 1) n *= sizes[c];
    if (cur_mask >> c & 1) n *= sizes[c];
  }
  return n;
}

bool IsIdentity(const Cpt& cpt, int c) {
  if (cpt.parents.size() != 1 || cpt.parents[0] != c) return false;
  for (const auto& t : cpt.tables)
    for (int r = 0; r < t.rows(); ++r)
      if (t.offset[r + 1] - t.offset[r] != 1 || t.value[t.offset[r]] != r || t.prob[t.offset[r]] != 1.0) return false;
  return true;
}

int64_t MaxStage(int64_t num_states) {
  return std::min<int64_t>(std::max<int64_t>(16 * num_states, int64_t{1} << 16), int64_t{1} << 30);
}

}  // namespace ipomdpc::ir::dbn_plan
