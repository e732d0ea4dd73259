#include "ir/dbn_choice.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>

namespace ipomdpc::ir {

namespace {

std::string Bytes(int64_t b) {
  char buf[32];
  if (b < 1024)
    std::snprintf(buf, sizeof buf, "%lld B", static_cast<long long>(b));
  else if (b < 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024.0);
  else if (b < int64_t{1024} * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MiB", b / 1048576.0);
  else
    std::snprintf(buf, sizeof buf, "%.2f GiB", b / 1073741824.0);
  return buf;
}

int64_t SparseBytes(const std::vector<SparseMatrix>& ms) {
  int64_t b = 0;
  for (const auto& m : ms) b += m.nonZeros() * (8 + 4) + (m.outerSize() + 1) * 4;
  return b;
}

// The DBN's own names: ir::Structure leaves constant factors out, so its indices can differ.
std::string Name(const Dbn& d, bool observation, int i) {
  const auto& names = observation ? d.observation_names : d.state_names;
  if (i < static_cast<int>(names.size())) return names[i];
  return (observation ? "z" : "s") + std::to_string(i);
}

std::string Thousands(int64_t n) {
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

}  // namespace

std::optional<KernelMode> ParseKernelMode(const std::string& name) {
  if (name == "auto") return KernelMode::kAuto;
  if (name == "flat") return KernelMode::kFlat;
  if (name == "factored") return KernelMode::kFactored;
  return std::nullopt;
}

const char* KernelModeName(KernelMode mode) {
  switch (mode) {
    case KernelMode::kFlat: return "flat";
    case KernelMode::kFactored: return "factored";
    default: return "auto";
  }
}

bool ConsiderFactored(const Model& m, KernelMode mode) {
  if (mode == KernelMode::kFlat || !m.dbn || !DbnFits(*m.dbn, m)) return false;
  return mode == KernelMode::kFactored || m.TransitionNonzeros() >= kMinFactoredNonzeros;
}

namespace {
// The cost model's verdict, or "factored" whenever there is a plan under kFactored.
bool Pick(const Model& m, KernelMode mode, bool ok, double factored_cost, double flat_cost) {
  if (!ConsiderFactored(m, mode) || !ok) return false;
  return mode == KernelMode::kFactored || factored_cost < flat_cost;
}
}  // namespace

KernelChoice ChooseTransitionProduct(const Model& m, const DbnTransitionProduct& product, KernelMode mode) {
  KernelChoice c;
  for (int a = 0; a < m.num_actions(); ++a) {
    c.flat_ops += m.T[a].nonZeros();
    if (product.ok()) c.factored_ops += product.Ops(a);
  }
  c.factored = Pick(m, mode, product.ok(), kProductOpCost * static_cast<double>(c.factored_ops), static_cast<double>(c.flat_ops));
  return c;
}

KernelChoice ChooseFib(const Model& m, const DbnFibBackup& fib, KernelMode mode) {
  KernelChoice c;
  c.flat_ops = fib.FlatOps();
  if (fib.ok()) c.factored_ops = fib.Ops();
  c.factored = Pick(m, mode, fib.ok(), kFibOpCost * static_cast<double>(c.factored_ops), static_cast<double>(c.flat_ops));
  return c;
}

std::unique_ptr<DbnTransitionProduct> MakeTransitionProduct(const Model& m, KernelMode mode) {
  if (!ConsiderFactored(m, mode)) return nullptr;
  auto p = std::make_unique<DbnTransitionProduct>(*m.dbn);
  if (!ChooseTransitionProduct(m, *p, mode).factored) return nullptr;
  return p;
}

std::unique_ptr<DbnFibBackup> MakeFibBackup(const Model& m, KernelMode mode) {
  if (!ConsiderFactored(m, mode)) return nullptr;
  auto f = std::make_unique<DbnFibBackup>(m);
  if (!ChooseFib(m, *f, mode).factored) return nullptr;
  return f;
}

ChosenBeliefUpdater::ChosenBeliefUpdater(const Model& m, KernelMode mode) : flat_(m) {
  if (!ConsiderFactored(m, mode)) return;
  factored_ = std::make_unique<DbnBeliefUpdater>(m);
  if (!factored_->ok()) factored_.reset();
  always_factored_ = mode == KernelMode::kFactored;
}

void ChosenBeliefUpdater::Successors(const SparseBelief& b, int a, std::vector<Successor>* out,
                                     double min_probability) const {
  if (factored_ && (always_factored_ || factored_->PreferFactored(b, a))) {
    ++factored_calls_;
    factored_->Successors(b, a, out, min_probability);
  } else {
    ++flat_calls_;
    flat_.Successors(b, a, out, min_probability);
  }
}

double ChosenBeliefUpdater::Update(const SparseBelief& b, int a, int z, SparseBelief* out) const {
  if (factored_ && factored_->PreferFactoredUpdate()) return factored_->Update(b, a, z, out);
  return flat_.Update(b, a, z, out);
}

std::optional<FactoredSummary> SummarizeFactored(const Model& m, KernelMode mode) {
  if (!m.dbn || !DbnFits(*m.dbn, m)) return std::nullopt;
  const Dbn& d = *m.dbn;
  FactoredSummary f;
  auto components = [&](const std::vector<Cpt>& cpts, bool observation) {
    std::vector<FactoredSummary::Component> out;
    for (size_t i = 0; i < cpts.size(); ++i) {
      FactoredSummary::Component c;
      c.name = Name(d, observation, static_cast<int>(i)) + (observation ? "" : "'");
      for (int32_t p : cpts[i].parents) c.parents.push_back(Name(d, false, p) + (observation ? "'" : ""));
      c.reads_action = cpts[i].reads_action;
      out.push_back(std::move(c));
    }
    return out;
  };
  f.transition = components(d.transition, false);
  f.observation = components(d.observation, true);
  for (const auto& c : d.transition) f.transition_cpt_bytes += c.MemoryBytes();
  for (const auto& c : d.observation) f.observation_cpt_bytes += c.MemoryBytes();
  f.flat_t_bytes = SparseBytes(m.T);
  f.flat_o_bytes = SparseBytes(m.O);
  DbnTransitionProduct product(d);
  f.product_ok = product.ok();
  f.product = ChooseTransitionProduct(m, product, mode);
  if (product.ok())
    for (int c : product.order()) f.product_order.push_back(Name(d, false, c) + "'");
  DbnFibBackup fib(m);
  f.fib_ok = fib.ok();
  f.fib = ChooseFib(m, fib, mode);
  f.flat_t_nonzeros = m.TransitionNonzeros();
  f.mode = mode;
  f.large = ConsiderFactored(m, mode);
  DbnBeliefUpdater upd(m);
  f.belief_ok = upd.ok();
  f.successors_factored_from = INT64_MAX;
  if (upd.ok() && f.large)
    for (int a = 0; a < m.num_actions(); ++a)
      f.successors_factored_from = std::min(f.successors_factored_from, upd.FactoredFrom(a));
  f.notes = d.notes;
  return f;
}

std::vector<std::string> FactoredSummary::Lines() const {
  std::vector<std::string> out;
  auto parents = [](const std::vector<Component>& cs) {
    std::string s;
    for (const auto& c : cs) {
      std::string ps;
      for (const auto& p : c.parents) ps += (ps.empty() ? "" : ", ") + p;
      if (c.reads_action) ps += (ps.empty() ? "" : ", ") + std::string("action");
      s += (s.empty() ? "" : "; ") + c.name + " <- " + (ps.empty() ? std::string("nothing") : ps);
    }
    return s;
  };
  out.push_back("factored transition: " + std::to_string(transition.size()) + " components, CPTs " +
                Bytes(transition_cpt_bytes) + " (flat T " + Bytes(flat_t_bytes) + "); " + parents(transition));
  out.push_back("factored observation: " + std::to_string(observation.size()) + " components, CPTs " +
                Bytes(observation_cpt_bytes) + " (flat O " + Bytes(flat_o_bytes) + "); " + parents(observation));
  if (mode == KernelMode::kFlat)
    out.push_back("kernels: all flat (--kernels flat)");
  else if (mode == KernelMode::kFactored)
    out.push_back("kernels: factored wherever there is a plan (--kernels factored)");
  else if (!large)
    out.push_back("kernels: all flat (T has " + Thousands(flat_t_nonzeros) + " nonzeros, under the " +
                  Thousands(kMinFactoredNonzeros) + " from which factored ones are considered)");
  if (product_ok) {
    std::string order;
    for (const auto& c : product_order) order += (order.empty() ? "" : ", ") + c;
    out.push_back("T w by elimination (summing out " + order + "): " + Thousands(product.factored_ops) +
                  " ops vs " + Thousands(product.flat_ops) + " flat over the actions -> " +
                  (product.factored ? "factored" : "flat"));
  } else {
    out.push_back("T w by elimination: no order keeps its tables within 16 |S| entries -> flat");
  }
  if (fib_ok)
    out.push_back("FIB backup (exactly observed components out of the max): " + Thousands(fib.factored_ops) +
                  " ops vs " + Thousands(fib.flat_ops) + " flat -> " + (fib.factored ? "factored" : "flat"));
  else
    out.push_back("FIB backup: its groups would outgrow 16 |S| entries or the flat T -> flat");
  if (!belief_ok)
    out.push_back("belief update: no order keeps its tables within 16 |S| entries -> flat");
  else if (!large)
    out.push_back("belief update: flat");
  else if (mode == KernelMode::kFactored)
    out.push_back("belief update: factored at every support");
  else
    out.push_back(std::string("belief update: all successors ") +
                  (successors_factored_from == INT64_MAX
                       ? "flat at every support"
                       : "factored from beliefs on about " + Thousands(successors_factored_from) +
                             " states, flat below (chosen per belief)") +
                  "; the update for one observation factored");
  for (const auto& n : notes) out.push_back("factored: " + n);
  return out;
}

}  // namespace ipomdpc::ir
