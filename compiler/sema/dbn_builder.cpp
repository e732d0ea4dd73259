#include "sema/dbn_builder.hpp"

#include <algorithm>

namespace ipomdpc::sema {

namespace {

// Adds what `e` reads to `r`; a read after the transition (only rewards may) makes `unsure`.
void Collect(const CExpr& e, ReadSet& r, bool& unsure) {
  switch (e.op) {
    case CExpr::kCur:
      r.comps.push_back(e.slot);
      break;
    case CExpr::kNext:
      unsure = true;
      break;
    case CExpr::kAction:
      r.action = true;
      break;
    default:
      break;
  }
  for (const auto& a : e.args) Collect(a, r, unsure);
}

void CollectBody(const CBody& b, ReadSet& r, bool& unsure) {
  if (b.is_block) {
    for (const CRule& rule : b.rules) {
      if (rule.condition) Collect(*rule.condition, r, unsure);
      for (const CBody& body : rule.body) CollectBody(body, r, unsure);
    }
    return;
  }
  switch (b.dist.kind) {
    case CDist::kUniform:
      break;
    case CDist::kValue:
      Collect(b.dist.value, r, unsure);
      break;
    case CDist::kLiteral:
      for (const auto& e : b.dist.entries) {
        Collect(e.value, r, unsure);
        Collect(e.probability, r, unsure);
      }
      break;
  }
}

ReadSet AllReads(int k) {
  ReadSet r;
  for (int c = 0; c < k; ++c) r.comps.push_back(c);
  r.action = true;
  return r;
}

void Finalize(ReadSet& r, bool unsure, int k) {
  if (unsure) {
    r = AllReads(k);
    return;
  }
  std::sort(r.comps.begin(), r.comps.end());
  r.comps.erase(std::unique(r.comps.begin(), r.comps.end()), r.comps.end());
}

bool SameRow(const ir::Cpt::Table& t, int r1, const ir::Cpt::Table& u, int r2) {
  const int n = t.offset[r1 + 1] - t.offset[r1];
  if (n != u.offset[r2 + 1] - u.offset[r2]) return false;
  for (int i = 0; i < n; ++i)
    if (t.value[t.offset[r1] + i] != u.value[u.offset[r2] + i] || t.prob[t.offset[r1] + i] != u.prob[u.offset[r2] + i])
      return false;
  return true;
}

// Stride of parent position i in the configuration index, and the number of configurations.
int64_t ParentStride(const ir::Cpt& c, const std::vector<int32_t>& sizes, size_t i) {
  int64_t st = 1;
  for (size_t j = i + 1; j < c.parents.size(); ++j) st *= sizes[c.parents[j]];
  return st;
}

// Whether some table's rows change with parent position i (the others fixed).
bool VariesWith(const ir::Cpt& c, const std::vector<int32_t>& sizes, size_t i) {
  const int64_t st = ParentStride(c, sizes, i), n = sizes[c.parents[i]];
  for (const auto& t : c.tables) {
    const int64_t rows = t.rows();
    for (int64_t r = 0; r < rows; ++r) {
      if ((r / st) % n != 0) continue;
      for (int64_t u = 1; u < n; ++u)
        if (!SameRow(t, static_cast<int>(r), t, static_cast<int>(r + u * st))) return true;
    }
  }
  return false;
}

// Removes parent position i, keeping the rows where it is 0 (all equal by VariesWith).
void DropParent(ir::Cpt& c, const std::vector<int32_t>& sizes, size_t i) {
  const int64_t st = ParentStride(c, sizes, i), n = sizes[c.parents[i]];
  for (auto& t : c.tables) {
    ir::Cpt::Table u;
    u.offset.push_back(0);
    for (int64_t r = 0; r < t.rows(); ++r) {
      if ((r / st) % n != 0) continue;
      for (int j = t.offset[r]; j < t.offset[r + 1]; ++j) {
        u.value.push_back(t.value[j]);
        u.prob.push_back(t.prob[j]);
      }
      u.offset.push_back(static_cast<int32_t>(u.value.size()));
    }
    t = std::move(u);
  }
  c.parents.erase(c.parents.begin() + static_cast<std::ptrdiff_t>(i));
}

}  // namespace

DbnReads AnalyzeReads(const Program& p) {
  const int k = static_cast<int>(p.comps.size());
  DbnReads out;
  for (int c = 0; c < k; ++c) {
    const Component& comp = p.comps[c];
    ReadSet r;
    bool unsure = false;
    // A planner's policy (sema/planner.hpp) reads the whole task state (every factor) when it
    // sees it; otherwise its controller node, its own action and the factors it sees, as does
    // the node's move.
    const auto planner_reads = [&](ReadSet& r) {
      for (const auto& planner : p.planners) {
        if (!planner || (comp.kind == Component::kHumanNode && !planner->partial)) continue;
        if (!planner->partial) {
          for (int f = 0; f < k; ++f)
            if (p.comps[f].kind == Component::kFactor) r.comps.push_back(f);
          continue;
        }
        r.comps.push_back(p.human_comp);
        r.comps.push_back(p.node_comp);
        for (int f : planner->observes) r.comps.push_back(f);
      }
    };
    if (comp.kind == Component::kHumanAction) {
      if (p.model_comp >= 0) r.comps.push_back(p.model_comp);
      for (const CBody& policy : p.policies) CollectBody(policy, r, unsure);
      planner_reads(r);
    } else if (comp.kind == Component::kHumanNode) {
      if (p.model_comp >= 0) r.comps.push_back(p.model_comp);
      planner_reads(r);
    } else if (comp.kind == Component::kFactor && p.transitions[c]) {
      CollectBody(*p.transitions[c], r, unsure);
    } else {
      r.comps.push_back(c);  // keeps its value
    }
    Finalize(r, unsure, k);
    out.transition.push_back(std::move(r));
  }
  for (const ObsComponent& oc : p.observations) {
    ReadSet r;
    bool unsure = false;
    if (oc.noise)
      CollectBody(*oc.noise, r, unsure);
    else
      r.comps.push_back(oc.of);
    Finalize(r, unsure, k);
    out.observation.push_back(std::move(r));
  }
  return out;
}

DbnRecorder::DbnRecorder(const Program& p, DbnReads reads, int num_actions) : p_(p), A_(num_actions) {
  for (const auto& c : p.comps) sizes_.push_back(c.size());
  trans_.resize(p.comps.size());
  obs_.resize(p.observations.size());
  for (size_t c = 0; c < trans_.size(); ++c) {
    trans_[c].name = p.comps[c].name + "'";
    Reset(trans_[c], std::move(reads.transition[c]));
  }
  for (size_t o = 0; o < obs_.size(); ++o) {
    obs_[o].name = p.observations[o].name;
    Reset(obs_[o], std::move(reads.observation[o]));
  }
}

void DbnRecorder::Reset(Slot& s, ReadSet reads) {
  s.reads = std::move(reads);
  const size_t n = s.reads.comps.size();
  s.stride.assign(n, 1);
  int64_t configs = 1;
  for (size_t i = n; i-- > 0;) {
    s.stride[i] = configs;
    configs *= sizes_[s.reads.comps[i]];
  }
  const int tables = s.reads.action ? A_ : 1;
  s.first.assign(tables, std::vector<int32_t>(configs, -1));
  s.count.assign(tables, std::vector<int32_t>(configs, 0));
  s.value.assign(tables, {});
  s.prob.assign(tables, {});
}

void DbnRecorder::Record(Slot& s, int a, const int* idx, const Dist& d) {
  const int t = s.reads.action ? a : 0;
  int64_t cfg = 0;
  for (size_t i = 0; i < s.reads.comps.size(); ++i) cfg += idx[s.reads.comps[i]] * s.stride[i];
  int32_t& first = s.first[t][cfg];
  if (first < 0) {
    first = static_cast<int32_t>(s.value[t].size());
    s.count[t][cfg] = static_cast<int32_t>(d.size());
    for (const auto& [v, p] : d) {
      s.value[t].push_back(v);
      s.prob[t].push_back(p);
    }
    return;
  }
  bool same = s.count[t][cfg] == static_cast<int32_t>(d.size());
  for (size_t i = 0; same && i < d.size(); ++i)
    same = s.value[t][first + i] == d[i].first && s.prob[t][first + i] == d[i].second;
  if (same) return;
  // The distribution varies with something the rules were not seen to read: all parents.
  s.refuted = true;
  Reset(s, AllReads(static_cast<int>(sizes_.size())));
  Record(s, a, idx, d);
}

std::vector<int> DbnRecorder::RefutedTransitions() const {
  std::vector<int> r;
  for (size_t c = 0; c < trans_.size(); ++c)
    if (trans_[c].refuted) r.push_back(static_cast<int>(c));
  return r;
}

std::vector<int> DbnRecorder::RefutedObservations() const {
  std::vector<int> r;
  for (size_t o = 0; o < obs_.size(); ++o)
    if (obs_[o].refuted) r.push_back(static_cast<int>(o));
  return r;
}

ir::Cpt DbnRecorder::Pack(Slot& s, std::vector<std::string>* notes) const {
  ir::Cpt c;
  c.parents = s.reads.comps;
  c.reads_action = s.reads.action;
  for (size_t t = 0; t < s.first.size(); ++t) {
    ir::Cpt::Table tb;
    tb.offset.reserve(s.first[t].size() + 1);
    tb.offset.push_back(0);
    for (size_t r = 0; r < s.first[t].size(); ++r) {
      const int32_t f = s.first[t][r];
      for (int32_t i = 0; i < s.count[t][r]; ++i) {
        tb.value.push_back(s.value[t][f + i]);
        tb.prob.push_back(s.prob[t][f + i]);
      }
      tb.offset.push_back(static_cast<int32_t>(tb.value.size()));
    }
    c.tables.push_back(std::move(tb));
  }
  std::vector<std::vector<int32_t>>().swap(s.first);
  std::vector<std::vector<int32_t>>().swap(s.count);
  std::vector<std::vector<int32_t>>().swap(s.value);
  std::vector<std::vector<double>>().swap(s.prob);
  if (s.refuted)
    notes->push_back(s.name + ": its distribution varies with more than its rules were seen to read; parents "
                     "found from the table");
  // Parents the table does not vary with (read by a rule, but without effect).
  std::vector<std::string> dropped;
  for (size_t i = c.parents.size(); i-- > 0;)
    if (!VariesWith(c, sizes_, i)) {
      if (!s.refuted) dropped.insert(dropped.begin(), p_.comps[c.parents[i]].name);
      DropParent(c, sizes_, i);
    }
  bool action_matters = false;
  for (size_t t = 1; t < c.tables.size() && !action_matters; ++t) action_matters = !(c.tables[t] == c.tables[0]);
  if (c.reads_action && !action_matters) {
    c.tables.resize(1);
    c.reads_action = false;
    if (!s.refuted) dropped.push_back(p_.robot_name.empty() ? "the action" : p_.robot_name);
  }
  if (!dropped.empty()) {
    std::string line = s.name + ": its rules read ";
    for (size_t i = 0; i < dropped.size(); ++i) line += (i ? ", " : "") + dropped[i];
    notes->push_back(line + " without effect on it");
  }
  return c;
}

std::shared_ptr<const ir::Dbn> DbnRecorder::Finish() {
  for (const auto* slots : {&trans_, &obs_})
    for (const Slot& s : *slots)
      for (const auto& f : s.first)
        if (std::find(f.begin(), f.end(), -1) != f.end()) return nullptr;
  auto dbn = std::make_shared<ir::Dbn>();
  dbn->state_sizes = sizes_;
  for (const auto& c : p_.comps) dbn->state_names.push_back(c.name);
  for (const auto& o : p_.observations) {
    dbn->observation_sizes.push_back(sizes_[o.of]);
    dbn->observation_names.push_back(o.name);
  }
  dbn->num_actions = A_;
  for (Slot& s : trans_) dbn->transition.push_back(Pack(s, &dbn->notes));
  for (Slot& s : obs_) dbn->observation.push_back(Pack(s, &dbn->notes));
  return dbn;
}

}  // namespace ipomdpc::sema
