#include "emit/pomdpx_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

namespace ipomdpc::emit {

namespace {

std::string Xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// A value name the reader takes back as it is: one token, not '*' or '-', unique.
bool Spellable(const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (const std::string& s : names) {
    if (s.empty() || s == "*" || s == "-" || s == "null" || !seen.insert(s).second) return false;
    for (char c : s)
      if (std::isspace(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) < 0x20) return false;
  }
  return true;
}

std::vector<std::string> Spelled(const std::vector<std::string>& names, const char* prefix) {
  if (Spellable(names)) return names;
  std::vector<std::string> out;
  for (size_t i = 0; i < names.size(); ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

struct Var {
  std::string name;  // the factor (state variables: name_0 / name_1)
  std::vector<std::string> values;
  int64_t stride = 1;
  int size() const { return static_cast<int>(values.size()); }
};

// Mixed radix strides, the first factor most significant (ir::Structure's convention).
int64_t SetStrides(std::vector<Var>& vars) {
  int64_t total = 1;
  for (size_t k = vars.size(); k-- > 0;) {
    vars[k].stride = total;
    total *= vars[k].size();
  }
  return total;
}

bool NamesAreJoins(const std::vector<Var>& vars, const std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i) {
    std::string n;
    for (size_t k = 0; k < vars.size(); ++k) {
      if (k) n += '/';
      n += vars[k].values[(static_cast<int64_t>(i) / vars[k].stride) % vars[k].size()];
    }
    if (n != names[i]) return false;
  }
  return true;
}

// The shortest decimal of 12 significant digits when that is within 1e-12 of v (a model's
// numbers are mostly short decimals), else v.
double Snap(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  double d = 0;
  std::from_chars(buf, buf + std::strlen(buf), d);
  return std::fabs(d - v) <= 1e-12 * std::max(1.0, std::fabs(v)) ? d : v;
}

// The marginals of one sparse row over factors `vars` of its columns, concatenated.
void Marginals(const ir::SparseMatrix& m, int64_t row, const std::vector<Var>& vars, std::vector<double>& q,
               std::vector<size_t>& base) {
  base.assign(vars.size(), 0);
  size_t total = 0;
  for (size_t k = 0; k < vars.size(); ++k) {
    base[k] = total;
    total += static_cast<size_t>(vars[k].size());
  }
  q.assign(total, 0.0);
  for (ir::SparseMatrix::InnerIterator it(m, static_cast<Eigen::Index>(row)); it; ++it)
    for (size_t k = 0; k < vars.size(); ++k)
      q[base[k] + static_cast<size_t>((it.col() / vars[k].stride) % vars[k].size())] += it.value();
}

// Cells of the row whose product of factor values (in factor order, as the reader multiplies)
// is not the row's entry bit for bit; -1 when the support is not a product of the factors'.
int64_t Mismatches(const ir::SparseMatrix& m, int64_t row, const std::vector<Var>& vars, const std::vector<double>& q,
                   const std::vector<size_t>& base, int only_k = -1, int only_v = -1) {
  int64_t bad = 0;
  for (ir::SparseMatrix::InnerIterator it(m, static_cast<Eigen::Index>(row)); it; ++it) {
    if (only_k >= 0 && (it.col() / vars[static_cast<size_t>(only_k)].stride) % vars[static_cast<size_t>(only_k)].size() != only_v)
      continue;
    double p = 1.0;
    for (size_t k = 0; k < vars.size(); ++k)
      p *= q[base[k] + static_cast<size_t>((it.col() / vars[k].stride) % vars[k].size())];
    bad += p != it.value();
  }
  return bad;
}

// Finds factor values whose products give the row exactly, or returns false. The marginals are
// sums of rounded products, a few ulps off the factors the model multiplied: candidates near
// each marginal (its short decimal, +-3 ulps) are tried value by value until every cell matches.
bool RowFactors(const ir::SparseMatrix& m, int64_t row, const std::vector<Var>& vars, std::vector<double>& q,
                std::vector<size_t>& base) {
  Marginals(m, row, vars, q, base);
  double cells = 1;
  int64_t nnz = 0;
  for (size_t k = 0; k < vars.size(); ++k) {
    int support = 0;
    for (int v = 0; v < vars[k].size(); ++v) support += q[base[k] + static_cast<size_t>(v)] != 0.0;
    cells *= support;
  }
  for (ir::SparseMatrix::InnerIterator it(m, static_cast<Eigen::Index>(row)); it; ++it) nnz += it.value() != 0.0;
  if (static_cast<double>(nnz) != cells) return false;
  if (Mismatches(m, row, vars, q, base) == 0) return true;
  const std::vector<double> raw = q;
  for (double& x : q) x = Snap(x);
  for (int round = 0; round < 4; ++round) {
    for (size_t k = 0; k < vars.size(); ++k)
      for (int v = 0; v < vars[k].size(); ++v) {
        double& x = q[base[k] + static_cast<size_t>(v)];
        if (x == 0.0) continue;
        const double r = raw[base[k] + static_cast<size_t>(v)];
        std::vector<double> cand = {r, Snap(r)};
        for (double c0 : {r, Snap(r)}) {
          double up = c0, down = c0;
          for (int i = 0; i < 3; ++i) {
            up = std::nextafter(up, 2.0);
            down = std::nextafter(down, 0.0);
            cand.push_back(up);
            cand.push_back(down);
          }
        }
        double best = x;
        int64_t best_bad = Mismatches(m, row, vars, q, base, static_cast<int>(k), v);
        for (double c : cand) {
          if (best_bad == 0) break;
          x = c;
          const int64_t bad = Mismatches(m, row, vars, q, base, static_cast<int>(k), v);
          if (bad < best_bad) {
            best_bad = bad;
            best = c;
          }
        }
        x = best;
      }
    if (Mismatches(m, row, vars, q, base) == 0) return true;
  }
  return false;
}

// Whether every row of every matrix is a product of one distribution per factor; the values
// found are kept per (matrix, row) in `found`.
bool Factors(const std::vector<ir::SparseMatrix>& ms, const std::vector<Var>& vars,
             std::vector<std::vector<double>>& found) {
  std::vector<size_t> base;
  found.clear();
  for (const auto& m : ms)
    for (int64_t r = 0; r < m.rows(); ++r) {
      found.emplace_back();
      if (!RowFactors(m, r, vars, found.back(), base)) {
        found.clear();
        return false;
      }
    }
  return true;
}

bool StartFactors(const Eigen::VectorXd& b, const std::vector<Var>& vars, std::vector<std::vector<double>>& marg) {
  for (bool snap : {true, false}) {
    marg.assign(vars.size(), {});
    for (size_t k = 0; k < vars.size(); ++k) marg[k].assign(static_cast<size_t>(vars[k].size()), 0.0);
    for (Eigen::Index s = 0; s < b.size(); ++s)
      for (size_t k = 0; k < vars.size(); ++k) marg[k][static_cast<size_t>((s / vars[k].stride) % vars[k].size())] += b(s);
    if (snap)
      for (auto& m : marg)
        for (double& x : m) x = Snap(x);
    bool all = true;
    for (Eigen::Index s = 0; s < b.size() && all; ++s) {
      double p = 1.0;
      for (size_t k = 0; k < vars.size(); ++k) p *= marg[k][static_cast<size_t>((s / vars[k].stride) % vars[k].size())];
      all = p == b(s);
    }
    if (all) return true;
  }
  return false;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + Xml(x);
  return s;
}

class Writer {
 public:
  Writer(const ir::Model& m) : m_(m) {}  // NOLINT

  PomdpxWriteResult Run() {
    action_ = Spelled(m_.actions, "a");
    bool factored = false;
    if (m_.structure && !m_.structure->state_factors.empty()) {
      for (const auto& f : m_.structure->state_factors) state_.push_back({f.name, Spelled(f.values, "s"), 1});
      for (const auto& f : m_.structure->observation_factors) obs_.push_back({f.name, Spelled(f.values, "o"), 1});
      const int64_t S = SetStrides(state_), Z = obs_.empty() ? 1 : SetStrides(obs_);
      factored = S == m_.num_states() && Z == m_.num_observations() && NamesAreJoins(state_, m_.states) &&
                 (obs_.empty() ? m_.observations == std::vector<std::string>{"none"}
                               : NamesAreJoins(obs_, m_.observations)) &&
                 Factors(m_.T, state_, qt_) && (obs_.empty() || Factors(m_.O, obs_, qo_)) &&
                 StartFactors(m_.start, state_, start_marginals_);
    }
    if (!factored) {
      state_ = {{"state", Spelled(m_.states, "s"), 1}};
      obs_ = {{"obs", Spelled(m_.observations, "o"), 1}};
      SetStrides(state_);
      SetStrides(obs_);
      StartFactors(m_.start, state_, start_marginals_);
    } else if (obs_.empty()) {
      obs_ = {{"obs", {"none"}, 1}};  // no observation factor: the one observation "none"
      qo_.assign(static_cast<size_t>(m_.num_actions()) * static_cast<size_t>(m_.num_states()), {1.0});
    }
    NameVariables();
    out_ += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out_ += "<!-- Written by ipomdpc export --format pomdpx. -->\n";
    out_ += "<pomdpx version=\"1.0\" id=\"" + Xml(m_.name.empty() ? "model" : m_.name) + "\">\n";
    out_ += "<Description>" + Xml(m_.name) + ": " + std::to_string(m_.num_states()) + " states, " +
            std::to_string(m_.num_actions()) + " actions, " + std::to_string(m_.num_observations()) +
            " observations" +
            (m_.values == ir::Values::kCost ? "; the model's costs are written as negative rewards" : "") +
            "</Description>\n";
    out_ += "<Discount>" + ir::FormatDouble(m_.discount) + "</Discount>\n";
    WriteVariables();
    WriteStart();
    WriteTransitions();
    WriteObservations();
    WriteRewards();
    out_ += "</pomdpx>\n";
    return {std::move(out_), factored};
  }

 private:
  void NameVariables() {
    std::set<std::string> used;
    auto unique = [&](std::string n) {
      std::string base = n;
      for (int i = 2; used.count(n); ++i) n = base + "_" + std::to_string(i);
      used.insert(n);
      return n;
    };
    for (Var& v : state_) {
      std::string b = v.name;
      for (char& c : b)
        if (std::isspace(static_cast<unsigned char>(c))) c = '_';
      while (used.count(b + "_0") || used.count(b + "_1")) b += "_";
      used.insert(b + "_0");
      used.insert(b + "_1");
      state_names_.push_back(b);
    }
    for (Var& v : obs_) {
      std::string b = v.name;
      for (char& c : b)
        if (std::isspace(static_cast<unsigned char>(c))) c = '_';
      obs_names_.push_back(unique(b));
    }
    action_name_ = unique("action");
    reward_name_ = unique("reward");
  }

  void WriteVariables() {
    out_ += "<Variable>\n";
    for (size_t k = 0; k < state_.size(); ++k)
      out_ += "  <StateVar vnamePrev=\"" + Xml(state_names_[k]) + "_0\" vnameCurr=\"" + Xml(state_names_[k]) +
              "_1\" fullyObs=\"false\"><ValueEnum>" + Join(state_[k].values) + "</ValueEnum></StateVar>\n";
    for (size_t k = 0; k < obs_.size(); ++k)
      out_ += "  <ObsVar vname=\"" + Xml(obs_names_[k]) + "\"><ValueEnum>" + Join(obs_[k].values) +
              "</ValueEnum></ObsVar>\n";
    out_ += "  <ActionVar vname=\"" + Xml(action_name_) + "\"><ValueEnum>" + Join(action_) + "</ValueEnum></ActionVar>\n";
    out_ += "  <RewardVar vname=\"" + Xml(reward_name_) + "\"/>\n";
    out_ += "</Variable>\n";
  }

  void Numbers(const double* v, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (i) out_ += ' ';
      out_ += ir::FormatDouble(v[i]);
    }
  }

  void WriteStart() {
    out_ += "<InitialStateBelief>\n";
    for (size_t k = 0; k < state_.size(); ++k) {
      out_ += "  <CondProb><Var>" + Xml(state_names_[k]) + "_0</Var><Parent>null</Parent><Parameter type=\"TBL\">\n";
      out_ += "    <Entry><Instance>-</Instance><ProbTable>";
      Numbers(start_marginals_[k].data(), start_marginals_[k].size());
      out_ += "</ProbTable></Entry>\n  </Parameter></CondProb>\n";
    }
    out_ += "</InitialStateBelief>\n";
  }

  // Which parents (the action, the state factors) the factor-k distributions depend on: each
  // row's is compared with that of the row with the parent at its first value.
  void Dependencies(const std::vector<std::vector<double>>& found, const std::vector<Var>& cols, size_t k,
                    bool& on_action, std::vector<char>& on) const {
    const int64_t S = m_.num_states();
    const size_t n = state_.size();
    on_action = false;
    on.assign(n, 0);
    size_t b = 0;
    for (size_t i = 0; i < k; ++i) b += static_cast<size_t>(cols[i].size());
    const size_t d = static_cast<size_t>(cols[k].size());
    auto same = [&](size_t x, size_t y) {
      return std::equal(found[x].begin() + static_cast<std::ptrdiff_t>(b),
                        found[x].begin() + static_cast<std::ptrdiff_t>(b + d),
                        found[y].begin() + static_cast<std::ptrdiff_t>(b));
    };
    const size_t A = found.size() / static_cast<size_t>(S);
    for (size_t a = 0; a < A; ++a)
      for (int64_t s = 0; s < S; ++s) {
        const size_t row = a * static_cast<size_t>(S) + static_cast<size_t>(s);
        if (!on_action && a > 0 && !same(row, static_cast<size_t>(s))) on_action = true;
        for (size_t j = 0; j < n; ++j) {
          if (on[j]) continue;
          const int64_t v = (s / state_[j].stride) % state_[j].size();
          if (v != 0 && !same(row, row - static_cast<size_t>(v * state_[j].stride))) on[j] = 1;
        }
      }
  }

  // One distribution: '-' and every number when it is dense, else one entry per nonzero.
  void Distribution(const std::string& inst, const std::vector<std::pair<int, double>>& nz, const Var& child) {
    if (nz.size() * 4 > static_cast<size_t>(child.size())) {
      std::vector<double> dense(static_cast<size_t>(child.size()), 0.0);
      for (const auto& [v, p] : nz) dense[static_cast<size_t>(v)] = p;
      out_ += "    <Entry><Instance>" + inst + " -</Instance><ProbTable>";
      Numbers(dense.data(), dense.size());
      out_ += "</ProbTable></Entry>\n";
      return;
    }
    for (const auto& [v, p] : nz)
      out_ += "    <Entry><Instance>" + inst + " " + Xml(child.values[static_cast<size_t>(v)]) + "</Instance><ProbTable>" +
              ir::FormatDouble(p) + "</ProbTable></Entry>\n";
  }

  // One <CondProb> for factor k of `cols` given the parents it depends on. A flat model (one
  // state variable, one column factor) is written row by row from the sparse matrices.
  void WriteFactor(const std::vector<ir::SparseMatrix>& ms, const std::vector<Var>& cols, size_t k,
                   const std::string& var, const char* suffix, const std::vector<std::vector<double>>& found) {
    const bool flat = state_.size() == 1 && cols.size() == 1;
    bool on_action = true;
    std::vector<char> on(state_.size(), 1);
    if (!flat) Dependencies(found, cols, k, on_action, on);
    std::string parents = action_name_;
    std::vector<size_t> ps;
    for (size_t j = 0; j < state_.size(); ++j)
      if (on[j]) {
        parents += " " + Xml(state_names_[j]) + suffix;
        ps.push_back(j);
      }
    out_ += "  <CondProb><Var>" + Xml(var) + "</Var><Parent>" + parents + "</Parent><Parameter type=\"TBL\">\n";
    std::vector<std::pair<int, double>> nz;
    int64_t combos = 1;
    for (size_t j : ps) combos *= state_[j].size();
    const int na = on_action ? m_.num_actions() : 1;
    for (int a = 0; a < na; ++a)
      for (int64_t c = 0; c < combos; ++c) {
        int64_t s = 0, rest = c;
        std::string inst = on_action ? Xml(action_[static_cast<size_t>(a)]) : "*";
        std::vector<int> vals(ps.size());
        for (size_t i = ps.size(); i-- > 0;) {
          vals[i] = static_cast<int>(rest % state_[ps[i]].size());
          rest /= state_[ps[i]].size();
        }
        for (size_t i = 0; i < ps.size(); ++i) {
          s += vals[i] * state_[ps[i]].stride;
          inst += " " + Xml(state_[ps[i]].values[static_cast<size_t>(vals[i])]);
        }
        nz.clear();
        const ir::SparseMatrix& mat = ms[static_cast<size_t>(a)];
        if (flat) {
          for (ir::SparseMatrix::InnerIterator it(mat, static_cast<Eigen::Index>(s)); it; ++it)
            if (it.value() != 0.0) nz.push_back({static_cast<int>(it.col()), it.value()});
        } else {
          const std::vector<double>& q = found[static_cast<size_t>(a) * static_cast<size_t>(m_.num_states()) +
                                               static_cast<size_t>(s)];
          size_t b = 0;
          for (size_t i = 0; i < k; ++i) b += static_cast<size_t>(cols[i].size());
          for (int v = 0; v < cols[k].size(); ++v)
            if (q[b + static_cast<size_t>(v)] != 0.0) nz.push_back({v, q[b + static_cast<size_t>(v)]});
        }
        Distribution(inst, nz, cols[k]);
      }
    out_ += "  </Parameter></CondProb>\n";
  }

  void WriteTransitions() {
    out_ += "<StateTransitionFunction>\n";
    for (size_t k = 0; k < state_.size(); ++k) WriteFactor(m_.T, state_, k, state_names_[k] + "_1", "_0", qt_);
    out_ += "</StateTransitionFunction>\n";
  }

  void WriteObservations() {
    out_ += "<ObsFunction>\n";
    for (size_t k = 0; k < obs_.size(); ++k) WriteFactor(m_.O, obs_, k, obs_names_[k], "_1", qo_);
    out_ += "</ObsFunction>\n";
  }

  void WriteRewards() {
    const int64_t S = m_.num_states();
    const int A = m_.num_actions();
    std::vector<char> on(state_.size(), 0);
    for (int a = 0; a < A; ++a)
      for (int64_t s = 0; s < S; ++s)
        for (size_t j = 0; j < state_.size(); ++j) {
          const int64_t v = (s / state_[j].stride) % state_[j].size();
          if (!on[j] && v != 0 && m_.R(s, a) != m_.R(s - v * state_[j].stride, a)) on[j] = 1;
        }
    std::string parents = action_name_;
    std::vector<size_t> ps;
    for (size_t j = 0; j < state_.size(); ++j)
      if (on[j]) {
        parents += " " + Xml(state_names_[j]) + "_0";
        ps.push_back(j);
      }
    int64_t combos = 1;
    for (size_t j : ps) combos *= state_[j].size();
    out_ += "<RewardFunction>\n  <Func><Var>" + Xml(reward_name_) + "</Var><Parent>" + parents +
            "</Parent><Parameter type=\"TBL\">\n";
    std::vector<double> row(static_cast<size_t>(combos));
    bool any = false;
    for (int a = 0; a < A; ++a) {
      int64_t nonzero = 0;
      for (int64_t c = 0; c < combos; ++c) {
        int64_t s = 0, rest = c;
        for (size_t i = ps.size(); i-- > 0;) {
          s += (rest % state_[ps[i]].size()) * state_[ps[i]].stride;
          rest /= state_[ps[i]].size();
        }
        row[static_cast<size_t>(c)] = m_.R(s, a) == 0.0 ? 0.0 : m_.R(s, a);
        nonzero += row[static_cast<size_t>(c)] != 0.0;
      }
      if (nonzero == 0) continue;
      any = true;
      if (nonzero * 4 > combos) {  // dense: one entry, '-' for every parent
        out_ += "    <Entry><Instance>" + Xml(action_[static_cast<size_t>(a)]);
        for (size_t i = 0; i < ps.size(); ++i) out_ += " -";
        out_ += "</Instance><ValueTable>";
        Numbers(row.data(), row.size());
        out_ += "</ValueTable></Entry>\n";
        continue;
      }
      for (int64_t c = 0; c < combos; ++c) {
        if (row[static_cast<size_t>(c)] == 0.0) continue;
        std::string inst = Xml(action_[static_cast<size_t>(a)]);
        int64_t rest = c;
        std::vector<int> vals(ps.size());
        for (size_t i = ps.size(); i-- > 0;) {
          vals[i] = static_cast<int>(rest % state_[ps[i]].size());
          rest /= state_[ps[i]].size();
        }
        for (size_t i = 0; i < ps.size(); ++i) inst += " " + Xml(state_[ps[i]].values[static_cast<size_t>(vals[i])]);
        out_ += "    <Entry><Instance>" + inst + "</Instance><ValueTable>" + ir::FormatDouble(row[static_cast<size_t>(c)]) +
                "</ValueTable></Entry>\n";
      }
    }
    if (!any) {  // the format needs an entry; a zero reward everywhere
      out_ += "    <Entry><Instance>*";
      for (size_t i = 0; i < ps.size(); ++i) out_ += " *";
      out_ += "</Instance><ValueTable>0</ValueTable></Entry>\n";
    }
    out_ += "  </Parameter></Func>\n</RewardFunction>\n";
  }

  const ir::Model& m_;
  std::vector<Var> state_, obs_;
  std::vector<std::string> action_, state_names_, obs_names_;
  std::string action_name_, reward_name_;
  std::vector<std::vector<double>> start_marginals_;
  // Per (action, row): the factor values of T's and O's rows (Factors), concatenated.
  std::vector<std::vector<double>> qt_, qo_;
  std::string out_;
};

}  // namespace

PomdpxWriteResult WritePomdpx(const ir::Model& m) { return Writer(m).Run(); }

}  // namespace ipomdpc::emit
