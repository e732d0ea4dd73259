#include "ir/dbn_fib.hpp"

#include <algorithm>
#include <cmath>

#include "ir/dbn_plan.hpp"

namespace ipomdpc::ir {

using dbn_plan::MakeStage;
using dbn_plan::Stage;

struct DbnFibBackup::Terms {
  // Group g = an entry of the partial product's input stage (z_P and y): its terms are
  // [term_begin[g], term_begin[g + 1]), its noisy observations the slots [slot_begin[g],
  // slot_begin[g + 1]).
  std::vector<int32_t> term_begin, slot_begin;
  std::vector<int32_t> state;  ///< per term: s'
  std::vector<int32_t> slot;   ///< per term: its slot, relative to the group's first
  std::vector<double> prob;    ///< per term: prod_U P(s'_u | y, a) prod_noisy P(z_o | s', a)
  int32_t max_slots = 0;
};

namespace {

// Whether observation component o copies state component c exactly (P(z_o | s') = [z_o = s'_c]).
bool IsCopy(const Cpt& cpt, int* c) {
  if (cpt.parents.size() != 1) return false;
  *c = cpt.parents[0];
  return dbn_plan::IsIdentity(cpt, *c);
}

// Calls fn() for every combination of positions pos[i] in [begin[i], end[i]) (odometer, the last
// fastest); nothing when some range is empty.
template <typename Fn>
void ForEachCombination(std::vector<int32_t>& pos, const std::vector<int32_t>& begin, const std::vector<int32_t>& end,
                        Fn fn) {
  const size_t n = pos.size();
  for (size_t i = 0; i < n; ++i) {
    if (begin[i] == end[i]) return;
    pos[i] = begin[i];
  }
  for (;;) {
    fn();
    size_t i = n;
    for (;;) {
      if (i == 0) return;
      --i;
      if (++pos[i] < end[i]) break;
      pos[i] = begin[i];
    }
  }
}

}  // namespace

DbnFibBackup::~DbnFibBackup() = default;

DbnFibBackup::DbnFibBackup(const Model& m) : m_(m) {
  if (!m.dbn || !DbnFits(*m.dbn, m)) return;
  const Dbn& d = *m.dbn;
  const int k = d.num_state_components(), ko = d.num_observation_components(), A = m.num_actions();
  const int64_t S = m.num_states();
  // The flat rows' cost, and a cap on the terms: never more than the flat T holds.
  int64_t nnz_t = 0;
  for (int a = 0; a < A; ++a) {
    nnz_t += m.T[a].nonZeros();
    const auto& T = m.T[a];
    const auto* oo = m.O[a].outerIndexPtr();
    for (int64_t j = 0; j < T.nonZeros(); ++j) {
      const int s2 = T.innerIndexPtr()[j];
      flat_ops_ += static_cast<int64_t>(oo[s2 + 1] - oo[s2]) * A;
    }
  }
  pinned_.assign(k, 0);
  std::vector<char> noisy(ko, 1);
  for (int o = 0; o < ko; ++o) {
    int c = -1;
    if (IsCopy(d.observation[o], &c) && !pinned_[c]) {
      pinned_[c] = 1;
      noisy[o] = 0;
    }
  }
  std::vector<char> given(k, 0);  // y: what the unpinned components read
  for (int u = 0; u < k; ++u)
    if (!pinned_[u])
      for (int32_t p : d.transition[u].parents) given[p] = 1;
  const Stage groups = MakeStage(d.state_sizes, pinned_, given);
  if (groups.size > dbn_plan::MaxStage(S)) return;
  const std::vector<int64_t> sstride = Strides(d.state_sizes);
  std::vector<int> noisy_list, free_list;
  for (int o = 0; o < ko; ++o)
    if (noisy[o]) noisy_list.push_back(o);
  for (int u = 0; u < k; ++u)
    if (!pinned_[u]) free_list.push_back(u);
  int64_t total_terms = 0;
  for (int a = 0; a < A; ++a) {
    auto t = std::make_unique<Terms>();
    std::vector<int> cur(k, 0), next(k, 0), gd(groups.vars.size(), 0);
    std::vector<int32_t> ub(free_list.size()), ue(free_list.size()), up(free_list.size());
    std::vector<int32_t> nb(noisy_list.size()), ne(noisy_list.size()), np(noisy_list.size());
    std::vector<int32_t> zn;  // the group's noisy observations (mixed radix over noisy_list)
    t->term_begin.push_back(0);
    t->slot_begin.push_back(0);
    for (int64_t g = 0; g < groups.size; ++g) {
      // Digits of the group: next values of the pinned components, current values of y.
      for (size_t i = 0; i < groups.vars.size(); ++i) (groups.vars[i].next ? next : cur)[groups.vars[i].comp] = gd[i];
      // The unpinned components' rows at y (their parents are all in y).
      for (size_t i = 0; i < free_list.size(); ++i) {
        const Cpt& c = d.transition[free_list[i]];
        const Cpt::Table& tb = c.table(a);
        const int r = ParentRow(c, d.state_sizes, cur.data());
        ub[i] = tb.offset[r];
        ue[i] = tb.offset[r + 1];
      }
      const size_t first = t->state.size();
      ForEachCombination(up, ub, ue, [&] {
        double q = 1.0;
        for (size_t i = 0; i < free_list.size(); ++i) {
          const Cpt::Table& tb = d.transition[free_list[i]].table(a);
          next[free_list[i]] = tb.value[up[i]];
          q *= tb.prob[up[i]];
        }
        int64_t s2 = 0;
        for (int c = 0; c < k; ++c) s2 += next[c] * sstride[c];
        for (size_t i = 0; i < noisy_list.size(); ++i) {
          const Cpt& c = d.observation[noisy_list[i]];
          const Cpt::Table& tb = c.table(a);
          const int r = ParentRow(c, d.state_sizes, next.data());
          nb[i] = tb.offset[r];
          ne[i] = tb.offset[r + 1];
        }
        ForEachCombination(np, nb, ne, [&] {
          double p = q;
          int32_t z = 0;
          for (size_t i = 0; i < noisy_list.size(); ++i) {
            const Cpt::Table& tb = d.observation[noisy_list[i]].table(a);
            z = z * d.observation_sizes[noisy_list[i]] + tb.value[np[i]];
            p *= tb.prob[np[i]];
          }
          if (!(p > 0)) return;
          t->state.push_back(static_cast<int32_t>(s2));
          t->slot.push_back(z);  // the noisy observation for now; a slot below
          t->prob.push_back(p);
        });
      });
      // Slots: the group's distinct noisy observations, in increasing order.
      zn.assign(t->slot.begin() + static_cast<std::ptrdiff_t>(first), t->slot.end());
      std::sort(zn.begin(), zn.end());
      zn.erase(std::unique(zn.begin(), zn.end()), zn.end());
      for (size_t j = first; j < t->slot.size(); ++j)
        t->slot[j] = static_cast<int32_t>(std::lower_bound(zn.begin(), zn.end(), t->slot[j]) - zn.begin());
      t->max_slots = std::max(t->max_slots, static_cast<int32_t>(zn.size()));
      t->term_begin.push_back(static_cast<int32_t>(t->state.size()));
      t->slot_begin.push_back(t->slot_begin.back() + static_cast<int32_t>(zn.size()));
      if (total_terms + static_cast<int64_t>(t->state.size()) > std::max<int64_t>(nnz_t, 1 << 16)) return;
      for (size_t i = gd.size(); i-- > 0;) {  // next group
        if (++gd[i] < d.state_sizes[groups.vars[i].comp]) break;
        gd[i] = 0;
      }
    }
    total_terms += static_cast<int64_t>(t->state.size());
    if (total_terms > std::max<int64_t>(nnz_t, 1 << 16)) return;
    terms_.push_back(std::move(t));
  }
  std::vector<char> eliminate = pinned_;
  product_ = std::make_unique<DbnTransitionProduct>(d, eliminate, given);
  if (!product_->ok() || product_->InputSize() != groups.size) return;
  alpha_t_.resize(static_cast<size_t>(S) * A);
  h_.resize(groups.size);
  out_.resize(S);
  ok_ = true;
}

void DbnFibBackup::Backup(const std::vector<Eigen::VectorXd>& alpha, std::vector<Eigen::VectorXd>* next,
                          std::vector<std::vector<int32_t>>* decisions, const RangeRunner& run) const {
  Run(nullptr, alpha, next, decisions, run);
}

void DbnFibBackup::Apply(const std::vector<std::vector<int32_t>>& decisions, const std::vector<Eigen::VectorXd>& alpha,
                         std::vector<Eigen::VectorXd>* next, const RangeRunner& run) const {
  Run(&decisions, alpha, next, nullptr, run);
}

void DbnFibBackup::Transition(const std::vector<std::vector<int32_t>>& decisions,
                              const std::vector<Eigen::VectorXd>& alpha, std::vector<Eigen::VectorXd>* next,
                              const RangeRunner& run) const {
  Run(&decisions, alpha, next, nullptr, run, false);
}

void DbnFibBackup::Run(const std::vector<std::vector<int32_t>>* fixed, const std::vector<Eigen::VectorXd>& alpha,
                       std::vector<Eigen::VectorXd>* next, std::vector<std::vector<int32_t>>* decisions,
                       const RangeRunner& run, bool affine) const {
  const int A = m_.num_actions();
  const int64_t S = m_.num_states();
  auto loop = [&](int64_t n, int64_t work, const std::function<void(int64_t, int64_t)>& fn) {
    if (run)
      run(n, work, fn);
    else
      fn(0, n);
  };
  for (int64_t s = 0; s < S; ++s)
    for (int b = 0; b < A; ++b) alpha_t_[static_cast<size_t>(s) * A + b] = alpha[b][s];
  next->resize(A);
  if (decisions) decisions->resize(A);
  const double gamma = m_.discount;
  for (int a = 0; a < A; ++a) {
    const Terms& t = *terms_[a];
    const int64_t groups = static_cast<int64_t>(t.term_begin.size()) - 1;
    if (decisions) (*decisions)[a].assign(t.slot_begin.back(), 0);
    const int32_t* fix = fixed ? (*fixed)[a].data() : nullptr;
    int32_t* dec = decisions ? (*decisions)[a].data() : nullptr;
    loop(groups, static_cast<int64_t>(t.state.size()) * A, [&](int64_t begin, int64_t end) {
      std::vector<double> acc(static_cast<size_t>(t.max_slots) * A);
      for (int64_t g = begin; g < end; ++g) {
        const int32_t sb = t.slot_begin[g], slots = t.slot_begin[g + 1] - sb;
        std::fill(acc.begin(), acc.begin() + static_cast<std::ptrdiff_t>(slots) * A, 0.0);
        for (int32_t j = t.term_begin[g]; j < t.term_begin[g + 1]; ++j) {
          const double p = t.prob[j];
          const double* al = alpha_t_.data() + static_cast<size_t>(t.state[j]) * A;
          double* ac = acc.data() + static_cast<size_t>(t.slot[j]) * A;
          for (int b = 0; b < A; ++b) ac[b] += p * al[b];
        }
        double h = 0;
        for (int32_t i = 0; i < slots; ++i) {
          const double* ac = acc.data() + static_cast<size_t>(i) * A;
          int bb = 0;
          if (fix) {
            bb = fix[sb + i];
          } else {
            for (int b = 1; b < A; ++b)
              if (ac[b] > ac[bb]) bb = b;
            if (dec) dec[sb + i] = bb;
          }
          h += ac[bb];
        }
        h_[g] = h;
      }
    });
    product_->Multiply(a, h_.data(), out_.data(), run);
    Eigen::VectorXd& v = (*next)[a];
    v.resize(S);
    if (affine)
      for (int64_t s = 0; s < S; ++s) v[s] = m_.R(s, a) + gamma * out_[s];
    else
      for (int64_t s = 0; s < S; ++s) v[s] = out_[s];
  }
}

int64_t DbnFibBackup::Ops() const {
  int64_t ops = 0;
  const int A = m_.num_actions();
  for (int a = 0; a < A; ++a) {
    ops += static_cast<int64_t>(terms_[a]->state.size() + terms_[a]->slot_begin.back()) * A;
    if (product_) ops += product_->Ops(a);
  }
  return ops;
}

int64_t DbnFibBackup::MemoryBytes() const {
  int64_t b = 0;
  for (const auto& t : terms_)
    b += static_cast<int64_t>(t->term_begin.size() + t->slot_begin.size() + t->state.size() + t->slot.size()) * 4 +
         static_cast<int64_t>(t->prob.size()) * 8;
  if (product_) b += product_->MemoryBytes();
  return b + static_cast<int64_t>(alpha_t_.size() + h_.size() + out_.size()) * 8;
}

}  // namespace ipomdpc::ir
