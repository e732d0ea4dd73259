#include "parse/pomdpx/reader.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <new>
#include <pugixml.hpp>
#include <string_view>
#include <unordered_map>

#include "parse/pomdpx/xml_text.hpp"

namespace ipomdpc::parse {
namespace {

using xml::kNoOffset;
using xml::Token;
// Limits that keep a hostile file from exhausting memory before the --max-memory check.
constexpr int64_t kMaxValues = 100'000'000;  // values of one variable
constexpr int64_t kMaxIndex = 2'000'000'000;  // states, observations: flat indices are int32

struct Failure {
  size_t offset;
  std::string message;
  size_t note_offset = kNoOffset;
  std::string note;
};

std::string Quote(std::string_view s) { return "'" + std::string(s) + "'"; }

/// The values of a variable (shared by a state variable's two names).
struct Domain {
  std::vector<std::string> values;
  std::unordered_map<std::string, int> index;
  int size() const { return static_cast<int>(values.size()); }
};

enum class Kind { kPrev, kCurr, kObs, kAction, kReward };

struct Variable {
  std::string name;
  Kind kind;
  int index = 0;                  // state variable, observation variable; 0 for the action
  const Domain* domain = nullptr;  // null for a reward variable
  size_t offset = kNoOffset;      // where it is declared
  int size() const { return domain ? domain->size() : 1; }
};

struct StateVar {
  std::string prev, curr, factor;
  bool fully_observed = false;
  Domain domain;
};

/// A CondProb or Func read into a dense table over (parents..., children...), row-major in that
/// order. `last_entry` keeps, per block of children (one conditional distribution), the offset
/// of the entry that wrote to it last, to locate a distribution that does not sum to 1.
struct Table {
  size_t offset = kNoOffset;
  std::vector<int> vars;  // variable ids
  int num_children = 0;   // 0 for a Func
  std::vector<int64_t> sizes, strides;
  std::vector<double> values;
  std::vector<size_t> last_entry;
  // The nonzeros of each block (CondProb tables, after the checks): what flattening iterates.
  std::vector<int64_t> nz_begin;
  std::vector<int32_t> nz_index;
  std::vector<double> nz_value;
  int64_t block() const {
    int64_t b = 1;
    for (size_t i = vars.size() - num_children; i < vars.size(); ++i) b *= sizes[i];
    return b;
  }
};

class Reader {
 public:
  Reader(std::shared_ptr<const diag::SourceFile> file, const PomdpxOptions& opts, diag::Sink& sink)
      : file_(std::move(file)), text_(file_->text()), opts_(opts), sink_(sink) {}

  diag::Expected<ir::Model> Run() {
    try {
      ParseXml();
      ReadRoot();
      return Flatten();
    } catch (const Failure& f) {
      diag::Diagnostic d = diag::Error(Loc(f.offset), f.message);
      if (f.note_offset != kNoOffset) d.notes.push_back(diag::Note(Loc(f.note_offset), f.note));
      return d;
    } catch (const std::bad_alloc&) {
      return diag::Error("out of memory while reading '" + file_->name() + "'");
    }
  }

 private:
  // ---- locations ---------------------------------------------------------------------------
  diag::Location Loc(size_t offset) const {
    if (offset == kNoOffset) return {};
    return diag::Location{file_, std::min(offset, text_.size())};
  }
  [[noreturn]] static void Fail(size_t offset, std::string message) {
    throw Failure{offset, std::move(message), kNoOffset, {}};
  }
  size_t At(const pugi::xml_node& n) const { return xml::At(text_, n); }
  size_t AttrAt(const pugi::xml_node& n, const char* name) const { return xml::AttrAt(text_, n, name); }

  // ---- XML ---------------------------------------------------------------------------------
  void ParseXml() {
    if (auto err = xml::Load(doc_, text_)) {
      if (err->second == "malformed XML: no root element")
        Fail(0, "malformed XML: no root element (a POMDPX file is one <pomdpx> element)");
      Fail(err->first, err->second);
    }
    if (auto err = xml::CheckOneRoot(text_, doc_)) Fail(err->first, err->second);
  }

  static std::string ElementList(std::initializer_list<const char*> names) {
    std::string s;
    size_t i = 0;
    for (const char* n : names) {
      s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string("<") + n + ">";
      ++i;
    }
    return s;
  }
  [[noreturn]] void UnknownElement(const pugi::xml_node& n, const char* parent,
                                   std::initializer_list<const char*> expected) const {
    std::vector<std::string> cands;
    for (const char* e : expected) cands.emplace_back(e);
    std::string m = "unexpected element <" + std::string(n.name()) + "> in <" + parent + ">: expected " +
                    ElementList(expected);
    const std::string hint = diag::DidYouMean(n.name(), cands);
    if (!hint.empty()) m += "; " + hint;
    Fail(At(n), m);
  }
  // Element children only (comments and stray text between elements are skipped; text is an error).
  template <typename Fn>
  void ForEachChild(const pugi::xml_node& parent, Fn&& fn) const {
    for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_element) fn(c);
      else if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata)
        Fail(xml::TextAt(text_, c), "unexpected text in <" + std::string(parent.name()) + ">");
    }
  }
  pugi::xml_node Only(const pugi::xml_node& parent, const char* name, bool required) const {
    pugi::xml_node found;
    for (pugi::xml_node c = parent.child(name); c; c = c.next_sibling(name)) {
      if (found)
        throw Failure{At(c), "duplicate <" + std::string(name) + "> in <" + parent.name() + ">", At(found),
                      "first given here"};
      found = c;
    }
    if (!found && required)
      Fail(At(parent), "<" + std::string(parent.name()) + "> needs a <" + name + "> element");
    return found;
  }

  std::vector<Token> Tokens(const pugi::xml_node& e) const {
    pugi::xml_node bad;
    std::vector<Token> t = xml::Tokens(text_, e, &bad);
    if (bad) Fail(At(bad), "unexpected element <" + std::string(bad.name()) + "> in <" + e.name() + ">");
    return t;
  }
  size_t TextAt(const pugi::xml_node& e) const { return xml::TextAt(text_, e); }

  static bool ParseDouble(std::string_view t, double& v) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v);
  }
  double Number(const Token& t, const char* what) const {
    double v = 0;
    if (!ParseDouble(t.text, v)) Fail(t.offset, "expected " + std::string(what) + ", found " + Quote(t.text));
    return v;
  }
  bool ParseCount(std::string_view t, int64_t& n) const {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), n);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
  }

  // ---- document ----------------------------------------------------------------------------
  void ReadRoot() {
    pugi::xml_node root = doc_.document_element();
    if (std::strcmp(root.name(), "pomdpx") != 0)
      Fail(At(root), "expected the root element <pomdpx>, found <" + std::string(root.name()) + ">");
    root_ = root;
    pugi::xml_node discount, variable;
    ForEachChild(root, [&](const pugi::xml_node& c) {
      const std::string_view n = c.name();
      auto once = [&](pugi::xml_node& slot) {
        if (slot) throw Failure{At(c), "duplicate <" + std::string(n) + ">", At(slot), "first given here"};
        slot = c;
      };
      if (n == "Description") description_ = c.text().get();
      else if (n == "Discount") once(discount);
      else if (n == "Variable") once(variable);
      else if (n == "InitialStateBelief") once(belief_);
      else if (n == "StateTransitionFunction") once(transition_);
      else if (n == "ObsFunction") once(observation_);
      else if (n == "RewardFunction") once(reward_);
      else
        UnknownElement(c, "pomdpx",
                       {"Description", "Discount", "Variable", "InitialStateBelief", "StateTransitionFunction",
                        "ObsFunction", "RewardFunction"});
    });
    if (!discount) Fail(At(root), "<pomdpx> needs a <Discount> element");
    if (!variable) Fail(At(root), "<pomdpx> needs a <Variable> element");
    ReadDiscount(discount);
    ReadVariables(variable);
    if (!transition_) Fail(At(root), "<pomdpx> needs a <StateTransitionFunction> element");
    if (!reward_) Fail(At(root), "<pomdpx> needs a <RewardFunction> element");
    if (!observation_ && !obs_vars_.empty())
      Fail(At(root), "<pomdpx> declares observation variables but has no <ObsFunction>");
    CheckBudget();
    ReadFunctions(transition_, kTransition);
    if (observation_) ReadFunctions(observation_, kObservation);
    if (belief_) ReadFunctions(belief_, kBelief);
    ReadFunctions(reward_, kReward);
    CheckCoverage();
  }

  void ReadDiscount(const pugi::xml_node& e) {
    const std::vector<Token> t = Tokens(e);
    if (t.size() != 1) Fail(t.empty() ? At(e) : t[1].offset, "<Discount> takes one number");
    discount_ = Number(t[0], "the discount (a number in (0, 1])");
    if (!(discount_ > 0.0 && discount_ <= 1.0))
      Fail(t[0].offset, "discount " + ir::FormatDouble(discount_) + " is outside (0, 1]");
    discount_offset_ = t[0].offset;
  }

  // ---- variables ---------------------------------------------------------------------------
  void Declare(std::string name, Kind kind, int index, const Domain* d, size_t at) {
    if (name.empty()) Fail(at, "a variable needs a name");
    auto [it, fresh] = var_index_.emplace(name, static_cast<int>(vars_.size()));
    if (!fresh)
      throw Failure{at, "duplicate variable name " + Quote(name), vars_[it->second].offset, "first declared here"};
    vars_.push_back({std::move(name), kind, index, d, at});
  }

  void ReadDomain(const pugi::xml_node& var, const char* prefix, Domain& d) {
    pugi::xml_node e = var.child("ValueEnum"), n = var.child("NumValues");
    ForEachChild(var, [&](const pugi::xml_node& c) {
      if (std::strcmp(c.name(), "ValueEnum") != 0 && std::strcmp(c.name(), "NumValues") != 0)
        UnknownElement(c, var.name(), {"ValueEnum", "NumValues"});
    });
    if (e && n)
      throw Failure{At(n), "<" + std::string(var.name()) + "> takes <ValueEnum> or <NumValues>, not both", At(e),
                    "<ValueEnum> given here"};
    if (!e && !n) Fail(At(var), "<" + std::string(var.name()) + "> needs <ValueEnum> or <NumValues>");
    Only(var, e ? "ValueEnum" : "NumValues", true);
    if (n) {
      const std::vector<Token> t = Tokens(n);
      if (t.size() != 1) Fail(t.empty() ? TextAt(n) : t[1].offset, "<NumValues> takes one number");
      int64_t count = 0;
      if (!ParseCount(t[0].text, count) || count < 1)
        Fail(t[0].offset, "expected a number of values of at least 1, found " + Quote(t[0].text));
      if (count > kMaxValues)
        Fail(t[0].offset, "too many values: at most " + std::to_string(kMaxValues) + " per variable");
      d.values.reserve(static_cast<size_t>(count));
      for (int64_t i = 0; i < count; ++i) d.values.push_back(prefix + std::to_string(i));
    } else {
      const std::vector<Token> t = Tokens(e);
      if (t.empty()) Fail(TextAt(e), "<ValueEnum> lists no value");
      if (static_cast<int64_t>(t.size()) > kMaxValues)
        Fail(t[0].offset, "too many values: at most " + std::to_string(kMaxValues) + " per variable");
      for (const Token& v : t) {
        if (v.text == "*" || v.text == "-")
          Fail(v.offset, Quote(v.text) + " cannot be a value name (it means 'any value' in an <Instance>)");
        auto [it, fresh] = d.index.emplace(std::string(v.text), d.size());
        if (!fresh) {
          size_t first = kNoOffset;
          for (const Token& w : t)
            if (w.text == v.text) {
              first = w.offset;
              break;
            }
          throw Failure{v.offset, "duplicate value " + Quote(v.text), first, "first given here"};
        }
        d.values.emplace_back(v.text);
      }
    }
    if (d.index.empty())
      for (int i = 0; i < d.size(); ++i) d.index.emplace(d.values[i], i);
  }

  std::string Attr(const pugi::xml_node& e, const char* name, bool required) const {
    pugi::xml_attribute a = e.attribute(name);
    if (!a) {
      if (required) Fail(At(e), "<" + std::string(e.name()) + "> needs the attribute " + name);
      return "";
    }
    std::string v = a.value();
    // xs:token: surrounding white space is not part of the name.
    const size_t b = v.find_first_not_of(" \t\r\n"), end = v.find_last_not_of(" \t\r\n");
    v = b == std::string::npos ? "" : v.substr(b, end - b + 1);
    if (v.empty()) Fail(AttrAt(e, name), "the attribute " + std::string(name) + " is empty");
    return v;
  }

  void ReadVariables(const pugi::xml_node& variable) {
    variable_offset_ = At(variable);
    // Two passes: declarations need stable Domain addresses (state_vars_ is not resized after).
    size_t ns = 0, no = 0;
    for (pugi::xml_node c = variable.first_child(); c; c = c.next_sibling()) {
      if (std::strcmp(c.name(), "StateVar") == 0) ++ns;
      if (std::strcmp(c.name(), "ObsVar") == 0) ++no;
    }
    state_vars_.reserve(ns);
    obs_vars_.reserve(no);
    pugi::xml_node action;
    ForEachChild(variable, [&](const pugi::xml_node& c) {
      const std::string_view n = c.name();
      if (n == "StateVar") {
        StateVar sv;
        sv.prev = Attr(c, "vnamePrev", true);
        sv.curr = Attr(c, "vnameCurr", true);
        const std::string fo = Attr(c, "fullyObs", false);
        if (fo == "true" || fo == "1") sv.fully_observed = true;
        else if (!fo.empty() && fo != "false" && fo != "0")
          Fail(AttrAt(c, "fullyObs"), "fullyObs is " + Quote(fo) + ": expected true or false");
        // The factor's name: "robot" for robot_0/robot_1, else the current name.
        const size_t u0 = sv.prev.rfind("_0"), u1 = sv.curr.rfind("_1");
        sv.factor = (u0 != std::string::npos && u1 != std::string::npos && u0 + 2 == sv.prev.size() &&
                     u1 + 2 == sv.curr.size() && sv.prev.substr(0, u0) == sv.curr.substr(0, u1) && u0 > 0)
                        ? sv.prev.substr(0, u0)
                        : sv.curr;
        ReadDomain(c, "s", sv.domain);
        state_vars_.push_back(std::move(sv));
        StateVar& s = state_vars_.back();
        const int k = static_cast<int>(state_vars_.size()) - 1;
        if (s.prev == s.curr) Fail(AttrAt(c, "vnameCurr"), "vnamePrev and vnameCurr are both " + Quote(s.prev));
        Declare(s.prev, Kind::kPrev, k, &s.domain, AttrAt(c, "vnamePrev"));
        Declare(s.curr, Kind::kCurr, k, &s.domain, AttrAt(c, "vnameCurr"));
      } else if (n == "ObsVar") {
        std::string name = Attr(c, "vname", true);
        obs_vars_.push_back({});
        ReadDomain(c, "o", obs_vars_.back());
        Declare(std::move(name), Kind::kObs, static_cast<int>(obs_vars_.size()) - 1, &obs_vars_.back(),
                AttrAt(c, "vname"));
      } else if (n == "ActionVar") {
        if (action)
          throw Failure{At(c), "ipomdpc reads one <ActionVar> (declare the joint actions as its values)", At(action),
                        "the first <ActionVar>"};
        action = c;
        std::string name = Attr(c, "vname", true);
        ReadDomain(c, "a", action_);
        Declare(std::move(name), Kind::kAction, 0, &action_, AttrAt(c, "vname"));
      } else if (n == "RewardVar") {
        ForEachChild(c, [&](const pugi::xml_node& x) { Fail(At(x), "<RewardVar> takes no children"); });
        Declare(Attr(c, "vname", true), Kind::kReward, 0, nullptr, AttrAt(c, "vname"));
        ++num_reward_vars_;
      } else {
        UnknownElement(c, "Variable", {"StateVar", "ObsVar", "ActionVar", "RewardVar"});
      }
    });
    if (state_vars_.empty()) Fail(At(variable), "<Variable> declares no <StateVar>");
    if (!action) Fail(At(variable), "<Variable> declares no <ActionVar>");
    if (num_reward_vars_ == 0) Fail(At(variable), "<Variable> declares no <RewardVar>");
    // Sizes and strides (mixed radix, the first variable most significant).
    const size_t n = state_vars_.size();
    state_stride_.assign(n, 1);
    double total = 1;
    for (size_t k = n; k-- > 0;) {
      state_stride_[k] = static_cast<int64_t>(total);
      total *= state_vars_[k].domain.size();
      if (total > static_cast<double>(kMaxIndex))
        Fail(At(variable), "the model is too large: the state variables make over " + std::to_string(kMaxIndex) +
                               " states");
    }
    num_states_ = static_cast<int64_t>(total);
    // Observation factors: fully observable state variables, then observation variables.
    for (size_t k = 0; k < n; ++k)
      if (state_vars_[k].fully_observed) obs_factors_.push_back({true, static_cast<int>(k)});
    for (size_t k = 0; k < obs_vars_.size(); ++k) obs_factors_.push_back({false, static_cast<int>(k)});
    obs_stride_.assign(obs_factors_.size(), 1);
    total = 1;
    for (size_t k = obs_factors_.size(); k-- > 0;) {
      obs_stride_[k] = static_cast<int64_t>(total);
      total *= ObsFactorSize(k);
      if (total > static_cast<double>(kMaxIndex))
        Fail(At(variable), "the model is too large: the observation variables make over " +
                               std::to_string(kMaxIndex) + " observations");
    }
    num_obs_ = static_cast<int64_t>(total);
    for (size_t k = 0; k < obs_vars_.size(); ++k) obs_var_stride_.push_back(obs_stride_[obs_factors_.size() - obs_vars_.size() + k]);
  }
  struct ObsFactor {
    bool state;
    int index;
  };
  int ObsFactorSize(size_t k) const {
    return obs_factors_[k].state ? state_vars_[obs_factors_[k].index].domain.size()
                                 : obs_vars_[obs_factors_[k].index].size();
  }

  // ---- memory ------------------------------------------------------------------------------
  uint64_t MaxMemory() {
    if (max_memory_ == 0) {
      if (opts_.max_memory) {
        max_memory_ = opts_.max_memory;
      } else {
        const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
        max_memory_ = pages <= 0 || page <= 0 ? uint64_t{8} << 30
                                              : static_cast<uint64_t>(static_cast<double>(pages) * page * 0.8);
      }
    }
    return max_memory_;
  }
  std::string MiB(double bytes) { return std::to_string(static_cast<uint64_t>(bytes / (1 << 20))) + " MiB"; }
  // Before anything is sized by the state count: the least the flat model needs (one T and one
  // O entry per (state, action), R, b0 and a name per state).
  void CheckBudget() {
    const double S = static_cast<double>(num_states_), A = action_.size();
    double name_len = 0;
    for (const StateVar& v : state_vars_) {
      double longest = 0;
      for (const std::string& s : v.domain.values) longest = std::max<double>(longest, s.size());
      name_len += longest + 1;
    }
    const double bytes = S * A * (12 + 12 + 8 + 8) + S * (8 + sizeof(std::string) + (name_len > 15 ? name_len : 0));
    if (bytes > static_cast<double>(MaxMemory())) {
      std::string sizes;
      for (const StateVar& v : state_vars_)
        sizes += (sizes.empty() ? "" : " x ") + v.factor + "(" + std::to_string(v.domain.size()) + ")";
      Fail(variable_offset_, "the model is too large: " + std::to_string(num_states_) + " states (" + sizes +
                                 ") x " + std::to_string(action_.size()) + " actions x " + std::to_string(num_obs_) +
                                 " observations need at least " + MiB(bytes) + ", more than --max-memory " +
                                 MiB(static_cast<double>(MaxMemory())));
    }
    reserved_ = bytes;
  }
  void Reserve(double bytes, size_t at, const std::string& what) {
    reserved_ += bytes;
    if (reserved_ > static_cast<double>(MaxMemory()))
      Fail(at, "the model is too large: " + what + " takes it past --max-memory " +
                   MiB(static_cast<double>(MaxMemory())) + " (" + MiB(reserved_) + " needed so far)");
  }

  // ---- functions ---------------------------------------------------------------------------
  enum Section { kBelief, kTransition, kObservation, kReward };
  static const char* SectionName(Section s) {
    switch (s) {
      case kBelief: return "InitialStateBelief";
      case kTransition: return "StateTransitionFunction";
      case kObservation: return "ObsFunction";
      case kReward: return "RewardFunction";
    }
    return "";
  }

  int Lookup(const Token& t, const char* role) const {
    auto it = var_index_.find(std::string(t.text));
    if (it != var_index_.end()) return it->second;
    std::vector<std::string> names;
    for (const Variable& v : vars_) names.push_back(v.name);
    std::string m = "unknown variable " + Quote(t.text) + " in <" + role + ">";
    const std::string hint = diag::DidYouMean(t.text, names);
    if (!hint.empty()) m += "; " + hint;
    Fail(t.offset, m);
  }

  static const char* KindName(Kind k) {
    switch (k) {
      case Kind::kPrev: return "a state variable's vnamePrev";
      case Kind::kCurr: return "a state variable's vnameCurr";
      case Kind::kObs: return "an observation variable";
      case Kind::kAction: return "the action variable";
      case Kind::kReward: return "a reward variable";
    }
    return "";
  }

  void ReadFunctions(const pugi::xml_node& section, Section s) {
    const char* child = s == kReward ? "Func" : "CondProb";
    bool any = false;
    ForEachChild(section, [&](const pugi::xml_node& c) {
      if (std::strcmp(c.name(), child) != 0) UnknownElement(c, SectionName(s), {child});
      ReadFunction(c, s);
      any = true;
    });
    if (!any) Fail(At(section), "<" + std::string(SectionName(s)) + "> has no <" + child + ">");
  }

  void ReadFunction(const pugi::xml_node& f, Section s) {
    ForEachChild(f, [&](const pugi::xml_node& c) {
      const std::string_view n = c.name();
      if (n != "Var" && n != "Parent" && n != "Parameter") UnknownElement(c, f.name(), {"Var", "Parent", "Parameter"});
    });
    const pugi::xml_node var = Only(f, "Var", true), parent = Only(f, "Parent", true),
                         param = Only(f, "Parameter", true);
    Table t;
    t.offset = At(f);
    std::vector<Token> vt = Tokens(var), pt = Tokens(parent);
    if (vt.empty()) Fail(TextAt(var), "<Var> names no variable");
    if (pt.size() == 1 && pt[0].text == "null") pt.clear();
    else if (pt.empty()) Fail(TextAt(parent), "<Parent> names no variable (write null for none)");
    for (const Token& p : pt) {
      if (p.text == "null") Fail(p.offset, "null must be alone in <Parent>");
      const int id = Lookup(p, "Parent");
      const Kind k = vars_[id].kind;
      const bool ok = s == kBelief        ? k == Kind::kPrev
                      : s == kTransition  ? (k == Kind::kPrev || k == Kind::kCurr || k == Kind::kAction)
                      : s == kObservation ? (k == Kind::kCurr || k == Kind::kAction)
                                          : k != Kind::kReward;
      if (!ok) {
        const char* allowed = s == kBelief        ? "vnamePrev names of state variables"
                              : s == kTransition  ? "the action variable and state variables"
                              : s == kObservation ? "the action variable and vnameCurr names of state variables"
                                                  : "state, action and observation variables";
        Fail(p.offset, Quote(p.text) + " is " + KindName(k) + ": a parent in <" + SectionName(s) + "> is one of " +
                           allowed);
      }
      t.vars.push_back(id);
    }
    if (s == kReward) {
      if (vt.size() != 1) Fail(vt[1].offset, "a <Func>'s <Var> names one reward variable");
      const int id = Lookup(vt[0], "Var");
      if (vars_[id].kind != Kind::kReward)
        Fail(vt[0].offset, Quote(vt[0].text) + " is " + KindName(vars_[id].kind) +
                               ": a <Func>'s <Var> is a reward variable");
    } else {
      for (const Token& v : vt) {
        const int id = Lookup(v, "Var");
        const Kind k = vars_[id].kind;
        // The initial belief names its variables by vnamePrev (vnameCurr is accepted too).
        const bool ok = s == kBelief ? (k == Kind::kPrev || k == Kind::kCurr)
                        : s == kTransition ? k == Kind::kCurr
                                           : k == Kind::kObs;
        if (!ok) {
          const char* want = s == kBelief ? "a state variable" : s == kTransition ? "a state variable's vnameCurr"
                                                                                   : "an observation variable";
          Fail(v.offset, Quote(v.text) + " is " + KindName(k) + ": a <Var> in <" + SectionName(s) + "> is " + want);
        }
        const int key = (k == Kind::kObs ? 1 << 20 : 0) + vars_[id].index;
        auto& defined = s == kBelief ? belief_defined_ : s == kTransition ? transition_defined_ : obs_defined_;
        auto [it, fresh] = defined.emplace(key, v.offset);
        if (!fresh)
          throw Failure{v.offset, "a second distribution for " + Quote(v.text) + " in <" + SectionName(s) + ">",
                        it->second, "the first one"};
        t.vars.push_back(s == kBelief && k == Kind::kCurr ? var_index_.at(state_vars_[vars_[id].index].prev) : id);
      }
      t.num_children = static_cast<int>(vt.size());
    }
    for (size_t i = 0; i < t.vars.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (t.vars[i] == t.vars[j] || (vars_[t.vars[i]].kind == Kind::kPrev && vars_[t.vars[j]].kind == Kind::kPrev &&
                                       vars_[t.vars[i]].index == vars_[t.vars[j]].index))
          Fail(i < pt.size() ? pt[i].offset : vt[i - pt.size()].offset,
               Quote(vars_[t.vars[i]].name) + " appears twice in this " + f.name());
    // The table.
    const size_t n = t.vars.size();
    t.sizes.resize(n);
    t.strides.assign(n, 1);
    double cells = 1;
    for (size_t i = n; i-- > 0;) {
      t.sizes[i] = vars_[t.vars[i]].size();
      t.strides[i] = static_cast<int64_t>(cells);
      cells *= static_cast<double>(t.sizes[i]);
    }
    const int64_t blocks = static_cast<int64_t>(cells) / std::max<int64_t>(1, t.block());
    Reserve(cells * 8 + static_cast<double>(blocks) * 8, t.offset,
            "the table of this <" + std::string(f.name()) + "> (" + std::to_string(static_cast<uint64_t>(cells)) +
                " entries)");
    t.values.assign(static_cast<size_t>(cells), 0.0);
    t.last_entry.assign(static_cast<size_t>(blocks), kNoOffset);
    const std::string type = param.attribute("type") ? Attr(param, "type", false) : "TBL";
    if (type == "TBL") ReadTable(param, t, s);
    else if (type == "DD") ReadDiagram(param, t, s);
    else if (type == "CONT") Fail(AttrAt(param, "type"), "continuous parameters (type=\"CONT\") are not supported");
    else Fail(AttrAt(param, "type"), "unknown parameter type " + Quote(type) + ": expected TBL or DD");
    if (s != kReward) {
      CheckDistributions(t, s);
      Compress(t);
      std::vector<size_t>().swap(t.last_entry);
      if (s != kBelief) std::vector<double>().swap(t.values);  // flattening reads the nonzeros only
    }
    switch (s) {
      case kBelief: belief_tables_.push_back(std::move(t)); break;
      case kTransition: transition_tables_.push_back(std::move(t)); break;
      case kObservation: obs_tables_.push_back(std::move(t)); break;
      case kReward: reward_tables_.push_back(std::move(t)); break;
    }
  }

  // A value of variable `id` in an <Instance> or an <Edge val>: a name, else a 0-based index.
  int Value(int id, const Token& t) const {
    const Domain& d = *vars_[id].domain;
    auto it = d.index.find(std::string(t.text));
    if (it != d.index.end()) return it->second;
    int64_t k = -1;
    if (ParseCount(t.text, k) && k >= 0 && k < d.size()) return static_cast<int>(k);
    std::string m = "unknown value " + Quote(t.text) + " of " + Quote(vars_[id].name);
    const std::string hint = diag::DidYouMean(t.text, d.values);
    if (!hint.empty()) m += "; " + hint;
    else if (d.size() <= 8) {
      m += " (its values:";
      for (const std::string& v : d.values) m += " " + v;
      m += ")";
    }
    Fail(t.offset, m);
  }

  void ReadTable(const pugi::xml_node& param, Table& t, Section s) {
    const size_t n = t.vars.size(), np = n - t.num_children;
    bool any = false;
    ForEachChild(param, [&](const pugi::xml_node& entry) {
      if (std::strcmp(entry.name(), "Entry") != 0) UnknownElement(entry, "Parameter", {"Entry"});
      any = true;
      pugi::xml_node inst, table;
      ForEachChild(entry, [&](const pugi::xml_node& c) {
        const std::string_view cn = c.name();
        if (cn == "Instance") {
          if (inst) throw Failure{At(c), "duplicate <Instance> in <Entry>", At(inst), "first given here"};
          inst = c;
        } else if (cn == "ProbTable" || cn == "ValueTable") {
          if (table) throw Failure{At(c), "an <Entry> takes one <ProbTable> or <ValueTable>", At(table), "given here"};
          table = c;
        } else {
          UnknownElement(c, "Entry", {"Instance", s == kReward ? "ValueTable" : "ProbTable"});
        }
      });
      if (!inst) Fail(At(entry), "<Entry> needs an <Instance>");
      if (!table) Fail(At(entry), std::string("<Entry> needs a <") + (s == kReward ? "ValueTable" : "ProbTable") + ">");
      // The specification's own example puts a <ProbTable> in a <Func>; a <ValueTable> in a
      // <CondProb> has no probabilities.
      if (s != kReward && std::strcmp(table.name(), "ValueTable") == 0)
        Fail(At(table), "a <CondProb> entry takes a <ProbTable>, not a <ValueTable>");
      const std::vector<Token> it = Tokens(inst);
      if (it.size() != n) {
        std::string names;
        for (int id : t.vars) names += (names.empty() ? "" : " ") + vars_[id].name;
        Fail(it.size() > n ? it[n].offset : TextAt(inst),
             "this <Instance> has " + std::to_string(it.size()) + " value" + (it.size() == 1 ? "" : "s") + ", expected " +
                 std::to_string(n) + " (" + (s == kReward ? "the parents: " : "the parents, then the <Var>: ") + names +
                 ")");
      }
      // Per position: -1 '*', -2 '-', else the value.
      std::vector<int> pick(n);
      int64_t dash_cells = 1, parent_dash = 1, child_dash = 1;
      for (size_t i = 0; i < n; ++i) {
        if (it[i].text == "*") pick[i] = -1;
        else if (it[i].text == "-") pick[i] = -2;
        else pick[i] = Value(t.vars[i], it[i]);
        if (pick[i] == -2) {
          dash_cells *= t.sizes[i];
          (i < np ? parent_dash : child_dash) *= t.sizes[i];
        }
      }
      const std::vector<Token> vt = Tokens(table);
      if (vt.empty()) Fail(TextAt(table), "<" + std::string(table.name()) + "> is empty");
      enum { kNumbers, kIdentity, kUniform } mode = kNumbers;
      std::vector<double> nums;
      if (vt.size() == 1 && (vt[0].text == "identity" || vt[0].text == "uniform")) {
        if (s == kReward) Fail(vt[0].offset, Quote(vt[0].text) + " is for probabilities, not rewards");
        mode = vt[0].text == "identity" ? kIdentity : kUniform;
        if (mode == kIdentity && (child_dash == 1 || parent_dash != child_dash))
          Fail(vt[0].offset, "identity needs '-' for the <Var> and for parents with as many values together (here " +
                                 std::to_string(parent_dash) + " x " + std::to_string(child_dash) + ")");
      } else {
        if (static_cast<int64_t>(vt.size()) != dash_cells) {
          const std::string expected =
              dash_cells == 1 ? "1 number (the <Instance> has no '-')"
                              : std::to_string(dash_cells) + " numbers (one per value" + " of the '-' positions)";
          Fail(static_cast<int64_t>(vt.size()) > dash_cells ? vt[static_cast<size_t>(dash_cells)].offset : TextAt(table),
               "this <" + std::string(table.name()) + "> has " + std::to_string(vt.size()) + " number" +
                   (vt.size() == 1 ? "" : "s") + ", expected " + expected);
        }
        nums.reserve(vt.size());
        for (const Token& v : vt) {
          const double x = Number(v, s == kReward ? "a number" : "a probability");
          if (s != kReward && x < 0) Fail(v.offset, "negative probability " + std::string(v.text));
          if (s != kReward && x > 1.0 + opts_.tolerance) Fail(v.offset, "probability " + std::string(v.text) + " is greater than 1");
          nums.push_back(x);
        }
      }
      double uniform = 1.0;
      for (size_t i = np; i < n; ++i) uniform *= static_cast<double>(t.sizes[i]);
      uniform = 1.0 / uniform;
      // Odometer over the positions: '*' and '-' run over every value, later positions fastest.
      std::vector<int> lo(n), hi(n), cur(n);
      int64_t cells = 1;
      for (size_t i = 0; i < n; ++i) {
        lo[i] = pick[i] < 0 ? 0 : pick[i];
        hi[i] = pick[i] < 0 ? static_cast<int>(t.sizes[i]) : pick[i] + 1;
        cur[i] = lo[i];
        cells *= hi[i] - lo[i];
      }
      const size_t at = At(entry);
      const int64_t block = t.block();
      for (int64_t c = 0; c < cells; ++c) {
        int64_t off = 0, dash = 0, prow = 0, pcol = 0;
        for (size_t i = 0; i < n; ++i) {
          off += cur[i] * t.strides[i];
          if (pick[i] == -2) {
            dash = dash * t.sizes[i] + cur[i];
            if (i < np) prow = prow * t.sizes[i] + cur[i];
            else pcol = pcol * t.sizes[i] + cur[i];
          }
        }
        const double v = mode == kNumbers ? nums[static_cast<size_t>(dash)] : mode == kUniform ? uniform : prow == pcol ? 1.0 : 0.0;
        t.values[static_cast<size_t>(off)] = v;
        t.last_entry[static_cast<size_t>(off / block)] = at;
        for (size_t i = n; i-- > 0;) {
          if (++cur[i] < hi[i]) break;
          cur[i] = lo[i];
        }
      }
    });
    if (!any) Fail(At(param), "<Parameter> has no <Entry>");
  }

  // ---- decision diagrams -------------------------------------------------------------------
  void ReadDiagram(const pugi::xml_node& param, Table& t, Section s) {
    pugi::xml_node dag;
    templates_.clear();
    ForEachChild(param, [&](const pugi::xml_node& c) {
      const std::string_view n = c.name();
      if (n == "DAG") {
        if (dag) throw Failure{At(c), "duplicate <DAG> in <Parameter>", At(dag), "first given here"};
        dag = c;
      } else if (n == "SubDAGTemplate") {
        const std::string id = Attr(c, "id", true);
        auto [it, fresh] = templates_.emplace(id, c);
        if (!fresh)
          throw Failure{At(c), "duplicate <SubDAGTemplate> id " + Quote(id), At(it->second), "first defined here"};
      } else {
        UnknownElement(c, "Parameter", {"DAG", "SubDAGTemplate"});
      }
    });
    if (!dag) Fail(At(param), "a <Parameter type=\"DD\"> needs a <DAG>");
    std::vector<int> fixed(t.vars.size(), -1);
    std::vector<std::string> stack;
    Paint(DiagramRoot(dag), t, s, fixed, stack);
  }
  pugi::xml_node DiagramRoot(const pugi::xml_node& holder) const {
    pugi::xml_node root;
    ForEachChild(holder, [&](const pugi::xml_node& c) {
      const std::string_view n = c.name();
      if (n != "Node" && n != "SubDAG" && n != "Terminal") UnknownElement(c, holder.name(), {"Node", "SubDAG", "Terminal"});
      if (root) throw Failure{At(c), "<" + std::string(holder.name()) + "> holds one diagram", At(root), "given here"};
      root = c;
    });
    if (!root) Fail(At(holder), "<" + std::string(holder.name()) + "> is empty: expected <Node>, <SubDAG> or <Terminal>");
    return root;
  }
  int Position(const Table& t, const pugi::xml_node& e, const char* attr) const {
    const std::string name = Attr(e, attr, true);
    auto it = var_index_.find(name);
    if (it != var_index_.end())
      for (size_t i = 0; i < t.vars.size(); ++i)
        if (t.vars[i] == it->second) return static_cast<int>(i);
    std::vector<std::string> names;
    for (int id : t.vars) names.push_back(vars_[id].name);
    std::string m = Quote(name) + " is not among this function's variables (its <Var> and <Parent>)";
    const std::string hint = diag::DidYouMean(name, names);
    if (!hint.empty()) m += "; " + hint;
    Fail(AttrAt(e, attr), m);
  }
  // Writes `v` to every cell that agrees with `fixed` (-1: any value).
  void FillCells(Table& t, const std::vector<int>& fixed, double v, size_t at) {
    const size_t n = t.vars.size();
    std::vector<int> cur(n);
    int64_t cells = 1;
    for (size_t i = 0; i < n; ++i) {
      cur[i] = fixed[i] < 0 ? 0 : fixed[i];
      cells *= fixed[i] < 0 ? t.sizes[i] : 1;
    }
    const int64_t block = t.block();
    for (int64_t c = 0; c < cells; ++c) {
      int64_t off = 0;
      for (size_t i = 0; i < n; ++i) off += cur[i] * t.strides[i];
      t.values[static_cast<size_t>(off)] = v;
      t.last_entry[static_cast<size_t>(off / block)] = at;
      for (size_t i = n; i-- > 0;) {
        if (fixed[i] >= 0) continue;
        if (++cur[i] < t.sizes[i]) break;
        cur[i] = 0;
      }
    }
  }
  void Paint(const pugi::xml_node& e, Table& t, Section s, std::vector<int>& fixed, std::vector<std::string>& stack) {
    const std::string_view n = e.name();
    const size_t at = At(e);
    if (n == "Terminal") {
      const std::vector<Token> v = Tokens(e);
      if (v.size() != 1) Fail(v.empty() ? TextAt(e) : v[1].offset, "<Terminal> takes one number");
      const double x = Number(v[0], "a number");
      if (s != kReward && (x < 0 || x > 1.0 + opts_.tolerance))
        Fail(v[0].offset, "probability " + std::string(v[0].text) + " is outside [0, 1]");
      FillCells(t, fixed, x, at);
      return;
    }
    if (n == "Node") {
      const int p = Position(t, e, "var");
      if (fixed[p] >= 0) Fail(AttrAt(e, "var"), "this path has already branched on " + Quote(vars_[t.vars[p]].name));
      std::vector<char> seen(static_cast<size_t>(t.sizes[p]), 0);
      bool any = false;
      ForEachChild(e, [&](const pugi::xml_node& edge) {
        if (std::strcmp(edge.name(), "Edge") != 0) UnknownElement(edge, "Node", {"Edge"});
        const std::string val = Attr(edge, "val", true);
        const int v = Value(t.vars[p], Token{val, AttrAt(edge, "val")});
        if (seen[v]) Fail(AttrAt(edge, "val"), "a second <Edge> for the value " + Quote(val));
        seen[v] = 1;
        any = true;
        fixed[p] = v;
        Paint(DiagramRoot(edge), t, s, fixed, stack);
        fixed[p] = -1;
      });
      if (!any) Fail(at, "<Node> has no <Edge>");
      return;
    }
    if (n != "SubDAG") UnknownElement(e, "Edge", {"Node", "SubDAG", "Terminal"});
    ForEachChild(e, [&](const pugi::xml_node& c) { Fail(At(c), "<SubDAG> takes no children"); });
    const std::string type = Attr(e, "type", true);
    if (type == "template") {
      const std::string id = Attr(e, "idref", true);
      auto it = templates_.find(id);
      if (it == templates_.end()) Fail(AttrAt(e, "idref"), "unknown <SubDAGTemplate> " + Quote(id));
      if (std::find(stack.begin(), stack.end(), id) != stack.end())
        Fail(AttrAt(e, "idref"), "<SubDAGTemplate> " + Quote(id) + " refers to itself");
      stack.push_back(id);
      Paint(DiagramRoot(it->second), t, s, fixed, stack);
      stack.pop_back();
      return;
    }
    const int p = Position(t, e, "var");
    if (type == "deterministic") {
      const std::string val = Attr(e, "val", true);
      const int v = Value(t.vars[p], Token{val, AttrAt(e, "val")});
      if (fixed[p] >= 0 && fixed[p] != v) return;  // the path's value of var is another: 0
      const int keep = fixed[p];
      fixed[p] = v;
      FillCells(t, fixed, 1.0, at);
      fixed[p] = keep;
      return;
    }
    if (type == "uniform") {
      FillCells(t, fixed, 1.0 / static_cast<double>(t.sizes[p]), at);
      return;
    }
    if (type == "persistent") {
      // The state variable keeps its value: its other name (vnamePrev for vnameCurr) must be here.
      const Variable& v = vars_[t.vars[p]];
      if (v.kind != Kind::kPrev && v.kind != Kind::kCurr)
        Fail(AttrAt(e, "var"), "a persistent <SubDAG> is for a state variable, not " + Quote(v.name));
      const StateVar& sv = state_vars_[v.index];
      const int other = var_index_.at(v.kind == Kind::kCurr ? sv.prev : sv.curr);
      int q = -1;
      for (size_t i = 0; i < t.vars.size(); ++i)
        if (t.vars[i] == other) q = static_cast<int>(i);
      if (q < 0)
        Fail(AttrAt(e, "var"), "a persistent <SubDAG> for " + Quote(v.name) + " needs " + Quote(vars_[other].name) +
                                   " among the function's variables");
      const int kp = fixed[p], kq = fixed[q];
      for (int u = 0; u < t.sizes[p]; ++u) {
        if ((kp >= 0 && kp != u) || (kq >= 0 && kq != u)) continue;
        fixed[p] = fixed[q] = u;
        FillCells(t, fixed, 1.0, at);
      }
      fixed[p] = kp;
      fixed[q] = kq;
      return;
    }
    Fail(AttrAt(e, "type"), "unknown <SubDAG> type " + Quote(type) + ": expected deterministic, persistent, uniform or template");
  }

  // ---- checks ------------------------------------------------------------------------------
  std::string Condition(const Table& t, int64_t block) const {
    const size_t np = t.vars.size() - t.num_children;
    std::string children, parents;
    for (size_t i = np; i < t.vars.size(); ++i) children += (children.empty() ? "" : ", ") + vars_[t.vars[i]].name;
    int64_t rest = block;
    std::vector<int> vals(np);
    for (size_t i = np; i-- > 0;) {
      vals[i] = static_cast<int>(rest % t.sizes[i]);
      rest /= t.sizes[i];
    }
    for (size_t i = 0; i < np; ++i)
      parents += (parents.empty() ? "" : ", ") + vars_[t.vars[i]].name + " = " + vars_[t.vars[i]].domain->values[vals[i]];
    return "P(" + children + (parents.empty() ? "" : " | " + parents) + ")";
  }
  void CheckDistributions(Table& t, Section) {
    const int64_t b = t.block(), blocks = static_cast<int64_t>(t.values.size()) / b;
    for (int64_t k = 0; k < blocks; ++k) {
      double* row = t.values.data() + k * b;
      double sum = 0;
      for (int64_t j = 0; j < b; ++j) sum += row[j];
      const double off = std::fabs(sum - 1.0);
      if (off <= opts_.tolerance) continue;
      const size_t at = t.last_entry[static_cast<size_t>(k)] == kNoOffset ? t.offset : t.last_entry[static_cast<size_t>(k)];
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6g", sum);
      if (sum > 0 && opts_.renormalize && off <= opts_.renormalize_bound) {
        for (int64_t j = 0; j < b; ++j) row[j] /= sum;
        sink_.Report(diag::Warning(Loc(at), "renormalized", Condition(t, k) + " sums to " + buf + "; renormalized"));
        continue;
      }
      if (t.last_entry[static_cast<size_t>(k)] == kNoOffset)
        Fail(at, Condition(t, k) + " is not given (no entry sets it, so it sums to 0)");
      Fail(at, Condition(t, k) + " sums to " + buf);
    }
  }

  static void Compress(Table& t) {
    const int64_t b = t.block(), blocks = static_cast<int64_t>(t.values.size()) / b;
    t.nz_begin.assign(1, 0);
    for (int64_t k = 0; k < blocks; ++k) {
      for (int64_t j = 0; j < b; ++j) {
        const double v = t.values[static_cast<size_t>(k * b + j)];
        if (v == 0.0) continue;
        t.nz_index.push_back(static_cast<int32_t>(j));
        t.nz_value.push_back(v);
      }
      t.nz_begin.push_back(static_cast<int64_t>(t.nz_index.size()));
    }
  }

  void CheckCoverage() {
    for (size_t k = 0; k < state_vars_.size(); ++k)
      if (!transition_defined_.count(static_cast<int>(k)))
        Fail(At(transition_), "<StateTransitionFunction> gives no <CondProb> for " + Quote(state_vars_[k].curr));
    for (size_t k = 0; k < obs_vars_.size(); ++k)
      if (!obs_defined_.count((1 << 20) + static_cast<int>(k)))
        Fail(At(observation_), "<ObsFunction> gives no <CondProb> for " +
                                   Quote(vars_[ObsVarId(static_cast<int>(k))].name));
    for (size_t k = 0; k < state_vars_.size(); ++k)
      if (!belief_defined_.count(static_cast<int>(k)))
        sink_.Report(diag::Warning(Loc(belief_ ? At(belief_) : At(root_)), "pomdpx-uniform-belief",
                                   "no initial belief for " + Quote(state_vars_[k].prev) + ": uniform"));
    // Transition factors in an order where a current-value parent is drawn before its child.
    std::vector<int> drawn_by(state_vars_.size(), -1);
    for (size_t f = 0; f < transition_tables_.size(); ++f) {
      const Table& t = transition_tables_[f];
      for (size_t i = t.vars.size() - t.num_children; i < t.vars.size(); ++i) drawn_by[vars_[t.vars[i]].index] = static_cast<int>(f);
    }
    std::vector<int> state(transition_tables_.size(), 0);  // 0 new, 1 on the stack, 2 placed
    std::function<void(int)> visit = [&](int f) {
      if (state[f] == 2) return;
      const Table& t = transition_tables_[f];
      if (state[f] == 1) Fail(t.offset, "the <CondProb>s of <StateTransitionFunction> depend on each other in a cycle");
      state[f] = 1;
      for (size_t i = 0; i < t.vars.size() - t.num_children; ++i)
        if (vars_[t.vars[i]].kind == Kind::kCurr) visit(drawn_by[vars_[t.vars[i]].index]);
      state[f] = 2;
      transition_order_.push_back(f);
    };
    for (size_t f = 0; f < transition_tables_.size(); ++f) visit(static_cast<int>(f));
    // Same for the initial belief (parents are other state variables' start values).
    std::vector<int> belief_by(state_vars_.size(), -1);
    for (size_t f = 0; f < belief_tables_.size(); ++f) {
      const Table& t = belief_tables_[f];
      for (size_t i = t.vars.size() - t.num_children; i < t.vars.size(); ++i) belief_by[vars_[t.vars[i]].index] = static_cast<int>(f);
    }
    for (const Table& t : belief_tables_)
      for (size_t i = 0; i < t.vars.size() - t.num_children; ++i)
        if (belief_by[vars_[t.vars[i]].index] < 0)
          Fail(t.offset, "this <CondProb> is conditioned on " + Quote(vars_[t.vars[i]].name) +
                             ", which has no initial distribution");
  }
  int ObsVarId(int k) const {
    for (size_t i = 0; i < vars_.size(); ++i)
      if (vars_[i].kind == Kind::kObs && vars_[i].index == k) return static_cast<int>(i);
    return 0;
  }

  // ---- flattening --------------------------------------------------------------------------
  // Per table position, where its value comes from when the table is looked up.
  struct Source {
    Kind kind;
    int index;
    int64_t stride;
  };
  std::vector<Source> Sources(const Table& t) const {
    std::vector<Source> out;
    for (size_t i = 0; i < t.vars.size(); ++i) out.push_back({vars_[t.vars[i]].kind, vars_[t.vars[i]].index, t.strides[i]});
    return out;
  }

  static ir::SparseMatrix ToSparse(int64_t rows, int64_t cols, const std::vector<int32_t>& outer,
                                   const std::vector<int32_t>& inner, const std::vector<double>& values) {
    ir::SparseMatrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    m.resizeNonZeros(static_cast<Eigen::Index>(values.size()));
    std::copy(outer.begin(), outer.end(), m.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), m.innerIndexPtr());
    std::copy(values.begin(), values.end(), m.valuePtr());
    return m;
  }

  diag::Expected<ir::Model> Flatten() {
    const int64_t S = num_states_, Z = num_obs_;
    const int A = action_.size(), n = static_cast<int>(state_vars_.size());
    ir::Model m;
    m.name = std::filesystem::path(file_->name()).stem().string();
    m.format = "pomdpx";
    m.discount = discount_;
    m.values = ir::Values::kReward;
    // Names.
    m.states.reserve(static_cast<size_t>(S));
    std::vector<int> x(n, 0), y(n, 0);
    for (int64_t s = 0; s < S; ++s) {
      std::string name;
      for (int k = 0; k < n; ++k) {
        if (k) name += '/';
        name += state_vars_[k].domain.values[x[k]];
      }
      m.states.push_back(std::move(name));
      for (int k = n; k-- > 0;) {
        if (++x[k] < state_vars_[k].domain.size()) break;
        x[k] = 0;
      }
    }
    m.actions = action_.values;
    const int nf = static_cast<int>(obs_factors_.size());
    if (nf == 0) {
      m.observations = {"none"};
    } else {
      m.observations.reserve(static_cast<size_t>(Z));
      for (int64_t z = 0; z < Z; ++z) {
        std::string name;
        int64_t rest = z;
        for (int k = 0; k < nf; ++k) {
          const int v = static_cast<int>(rest / obs_stride_[k]);
          rest %= obs_stride_[k];
          if (k) name += '/';
          name += obs_factors_[k].state ? state_vars_[obs_factors_[k].index].domain.values[v]
                                        : obs_vars_[obs_factors_[k].index].values[v];
        }
        m.observations.push_back(std::move(name));
      }
    }
    // Tables as lookups.
    std::vector<std::vector<Source>> tsrc, osrc, rsrc, bsrc;
    for (const Table& t : transition_tables_) tsrc.push_back(Sources(t));
    for (const Table& t : obs_tables_) osrc.push_back(Sources(t));
    for (const Table& t : reward_tables_) rsrc.push_back(Sources(t));
    for (const Table& t : belief_tables_) bsrc.push_back(Sources(t));
    std::vector<int> zv(obs_vars_.size(), 0);
    int a_cur = 0;
    // Offset of a table cell from the current action, start values x, end values y, observation zv.
    auto offset = [&](const std::vector<Source>& src, size_t upto) {
      int64_t off = 0;
      for (size_t i = 0; i < upto; ++i) {
        const Source& q = src[i];
        const int v = q.kind == Kind::kPrev ? x[q.index] : q.kind == Kind::kCurr ? y[q.index]
                      : q.kind == Kind::kObs ? zv[q.index] : a_cur;
        off += v * q.stride;
      }
      return off;
    };
    // b0: the product of the initial factors (uniform for a variable without one).
    m.start = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(S));
    {
      double uniform = 1.0;
      for (int k = 0; k < n; ++k)
        if (!belief_defined_.count(k)) uniform /= state_vars_[k].domain.size();
      std::fill(x.begin(), x.end(), 0);
      for (int64_t s = 0; s < S; ++s) {
        double p = uniform;
        for (size_t f = 0; f < belief_tables_.size() && p != 0.0; ++f)
          p *= belief_tables_[f].values[static_cast<size_t>(offset(bsrc[f], bsrc[f].size()))];
        m.start(static_cast<Eigen::Index>(s)) = p;
        for (int k = n; k-- > 0;) {
          if (++x[k] < state_vars_[k].domain.size()) break;
          x[k] = 0;
        }
      }
    }
    // T: per (a, s), the product of the transition factors, drawn in dependency order.
    std::vector<std::pair<int32_t, double>> row;
    std::vector<int32_t> outer, inner;
    std::vector<double> values;
    // One row: the product of the factors drawn in `order`, each over the nonzeros of the block
    // its parents select; `vals` receives the children's values, `leaf` the finished products.
    auto draw = [&](auto& self, const std::vector<Table>& tabs, const std::vector<int>& order,
                    const std::vector<std::vector<Source>>& srcs, std::vector<int>& vals, size_t level, double p,
                    const auto& leaf) -> void {
      if (level == order.size()) return leaf(p);
      const int f = order[level];
      const Table& t = tabs[static_cast<size_t>(f)];
      const size_t np = t.vars.size() - t.num_children;
      const int64_t blk = offset(srcs[static_cast<size_t>(f)], np) / t.block();
      for (int64_t q = t.nz_begin[static_cast<size_t>(blk)]; q < t.nz_begin[static_cast<size_t>(blk) + 1]; ++q) {
        int64_t rest = t.nz_index[static_cast<size_t>(q)];
        for (size_t i = t.vars.size(); i-- > np;) {
          vals[static_cast<size_t>(vars_[t.vars[i]].index)] = static_cast<int>(rest % t.sizes[i]);
          rest /= t.sizes[i];
        }
        self(self, tabs, order, srcs, vals, level + 1, p * t.nz_value[static_cast<size_t>(q)], leaf);
      }
    };
    auto t_leaf = [&](double p) {
      int64_t sp = 0;
      for (int k = 0; k < n; ++k) sp += y[k] * state_stride_[k];
      row.push_back({static_cast<int32_t>(sp), p});
    };
    int64_t z_state = 0;
    auto o_leaf = [&](double p) {
      int64_t z = z_state;
      for (size_t k = 0; k < obs_vars_.size(); ++k) z += zv[k] * obs_var_stride_[k];
      row.push_back({static_cast<int32_t>(z), p});
    };
    std::vector<int> obs_order(obs_tables_.size());
    for (size_t i = 0; i < obs_order.size(); ++i) obs_order[i] = static_cast<int>(i);
    auto flush_row = [&]() {
      bool sorted = true;
      for (size_t i = 1; i < row.size() && sorted; ++i) sorted = row[i - 1].first < row[i].first;
      if (!sorted) {
        std::stable_sort(row.begin(), row.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
        size_t w = 0;  // a joint factor may reach the same cell twice: add them
        for (size_t i = 0; i < row.size(); ++i) {
          if (w > 0 && row[w - 1].first == row[i].first) row[w - 1].second += row[i].second;
          else row[w++] = row[i];
        }
        row.resize(w);
      }
      for (const auto& [c, p] : row) {
        inner.push_back(c);
        values.push_back(p);
      }
      outer.push_back(static_cast<int32_t>(values.size()));
      row.clear();
    };
    const size_t section_at = At(transition_);
    m.T.reserve(A);
    m.O.reserve(A);
    for (int a = 0; a < A; ++a) {
      a_cur = a;
      outer.assign(1, 0);
      inner.clear();
      values.clear();
      std::fill(x.begin(), x.end(), 0);
      for (int64_t s = 0; s < S; ++s) {
        draw(draw, transition_tables_, transition_order_, tsrc, y, 0, 1.0, t_leaf);
        flush_row();
        if (values.size() > static_cast<size_t>(kMaxIndex)) Fail(section_at, "the model is too large: T has over 2^31 entries for one action");
        for (int k = n; k-- > 0;) {
          if (++x[k] < state_vars_[k].domain.size()) break;
          x[k] = 0;
        }
      }
      Reserve(static_cast<double>(values.size()) * 12 - static_cast<double>(S) * 12, section_at, "T of action " + Quote(action_.values[a]));
      m.T.push_back(ToSparse(S, S, outer, inner, values));
    }
    for (int a = 0; a < A; ++a) {
      a_cur = a;
      outer.assign(1, 0);
      inner.clear();
      values.clear();
      std::fill(y.begin(), y.end(), 0);
      for (int64_t sp = 0; sp < S; ++sp) {
        z_state = 0;
        for (int k = 0; k < nf && obs_factors_[k].state; ++k) z_state += y[obs_factors_[k].index] * obs_stride_[k];
        draw(draw, obs_tables_, obs_order, osrc, zv, 0, 1.0, o_leaf);
        flush_row();
        if (values.size() > static_cast<size_t>(kMaxIndex)) Fail(section_at, "the model is too large: O has over 2^31 entries for one action");
        for (int k = n; k-- > 0;) {
          if (++y[k] < state_vars_[k].domain.size()) break;
          y[k] = 0;
        }
      }
      Reserve(static_cast<double>(values.size()) * 12 - static_cast<double>(S) * 12, observation_ ? At(observation_) : section_at,
              "O of action " + Quote(action_.values[a]));
      m.O.push_back(ToSparse(S, Z, outer, inner, values));
    }
    // R(s, a): the sum of every Func, in expectation over s' (and z) when it depends on them.
    m.R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S), A);
    for (size_t f = 0; f < reward_tables_.size(); ++f) {
      const Table& t = reward_tables_[f];
      bool needs_next = false, needs_obs = false;
      for (const Source& q : rsrc[f]) {
        needs_next = needs_next || q.kind == Kind::kCurr || q.kind == Kind::kObs;
        needs_obs = needs_obs || q.kind == Kind::kObs;
      }
      for (int a = 0; a < A; ++a) {
        a_cur = a;
        std::fill(x.begin(), x.end(), 0);
        const ir::SparseMatrix& Ta = m.T[a];
        const ir::SparseMatrix& Oa = m.O[a];
        for (int64_t s = 0; s < S; ++s) {
          double r = 0;
          if (!needs_next) {
            r = t.values[static_cast<size_t>(offset(rsrc[f], rsrc[f].size()))];
          } else {
            for (ir::SparseMatrix::InnerIterator it(Ta, static_cast<Eigen::Index>(s)); it; ++it) {
              int64_t rest = it.col();
              for (int k = 0; k < n; ++k) {
                y[k] = static_cast<int>(rest / state_stride_[k]);
                rest %= state_stride_[k];
              }
              if (!needs_obs) {
                r += it.value() * t.values[static_cast<size_t>(offset(rsrc[f], rsrc[f].size()))];
                continue;
              }
              double e = 0;
              for (ir::SparseMatrix::InnerIterator jt(Oa, it.col()); jt; ++jt) {
                for (size_t k = 0; k < obs_vars_.size(); ++k)
                  zv[k] = static_cast<int>(jt.col() / obs_var_stride_[k] % obs_vars_[k].size());
                e += jt.value() * t.values[static_cast<size_t>(offset(rsrc[f], rsrc[f].size()))];
              }
              r += it.value() * e;
            }
          }
          m.R(static_cast<Eigen::Index>(s), a) += r;
          for (int k = n; k-- > 0;) {
            if (++x[k] < state_vars_[k].domain.size()) break;
            x[k] = 0;
          }
        }
      }
    }
    FillStructure(m);
    // Every factor was checked; the products still go through the one model check (with room
    // for the rounding of a product of several factors).
    ir::ValidateOptions vo;
    vo.tolerance = opts_.tolerance * static_cast<double>(1 + std::max(transition_tables_.size(), obs_tables_.size()));
    diag::Sink local;
    const bool ok = ir::Validate(m, vo, local, [&](const ir::RowRef& r) {
      switch (r.kind) {
        case ir::RowRef::kTransition: return Loc(At(transition_));
        case ir::RowRef::kObservation: return Loc(observation_ ? At(observation_) : At(transition_));
        case ir::RowRef::kStart: return Loc(r.action < 0 && belief_ ? At(belief_) : discount_offset_);
        case ir::RowRef::kReward: return Loc(At(reward_));
      }
      return Loc(kNoOffset);
    });
    for (const auto& d : local.diagnostics())
      if (d.severity == diag::Severity::kError) return d;
    for (const auto& d : local.diagnostics()) sink_.Report(d);
    if (!ok) return diag::Error("the model is not valid");
    return m;
  }

  void FillStructure(ir::Model& m) const {
    ir::Structure st;
    for (const StateVar& v : state_vars_) st.state_factors.push_back({v.factor, v.domain.values});
    std::string fo;
    for (const ObsFactor& f : obs_factors_) {
      if (f.state) {
        st.observation_factors.push_back({state_vars_[f.index].factor, state_vars_[f.index].domain.values});
        fo += (fo.empty() ? "" : ", ") + state_vars_[f.index].factor;
      } else {
        st.observation_factors.push_back({vars_[ObsVarId(f.index)].name, obs_vars_[f.index].values});
      }
    }
    std::string sp;
    for (const StateVar& v : state_vars_)
      sp += (sp.empty() ? "" : " x ") + v.factor + "(" + std::to_string(v.domain.size()) + ")";
    st.notes.push_back("POMDPX state = " + sp + " = " + std::to_string(num_states_) + " states");
    if (!fo.empty()) st.notes.push_back("fully observable (part of every observation): " + fo);
    std::string d = description_;
    const size_t b = d.find_first_not_of(" \t\r\n");
    d = b == std::string::npos ? "" : d.substr(b, d.find_first_of("\r\n", b) - b);
    if (!d.empty()) st.notes.push_back("description: " + d);
    m.structure = std::move(st);
  }

  std::shared_ptr<const diag::SourceFile> file_;
  const std::string& text_;
  const PomdpxOptions& opts_;
  diag::Sink& sink_;
  pugi::xml_document doc_;
  pugi::xml_node root_, belief_, transition_, observation_, reward_;
  std::string description_;
  double discount_ = 1.0;
  size_t discount_offset_ = kNoOffset, variable_offset_ = kNoOffset;
  std::vector<StateVar> state_vars_;
  std::vector<Domain> obs_vars_;
  Domain action_;
  int num_reward_vars_ = 0;
  std::vector<Variable> vars_;
  std::unordered_map<std::string, int> var_index_;
  std::vector<int64_t> state_stride_, obs_stride_, obs_var_stride_;
  std::vector<ObsFactor> obs_factors_;
  int64_t num_states_ = 0, num_obs_ = 1;
  std::unordered_map<int, size_t> belief_defined_, transition_defined_, obs_defined_;
  std::vector<Table> belief_tables_, transition_tables_, obs_tables_, reward_tables_;
  std::vector<int> transition_order_;
  std::unordered_map<std::string, pugi::xml_node> templates_;
  uint64_t max_memory_ = 0;
  double reserved_ = 0;
};

}  // namespace

diag::Expected<ir::Model> ParsePomdpx(std::shared_ptr<const diag::SourceFile> file, const PomdpxOptions& opts,
                                      diag::Sink& sink) {
  Reader r(std::move(file), opts, sink);
  return r.Run();
}

diag::Expected<ir::Model> ParsePomdpxFile(const std::string& path, const PomdpxOptions& opts, diag::Sink& sink) {
  auto f = diag::ReadSourceFile(path);
  if (!f.ok()) return f.take_error();
  return ParsePomdpx(std::move(*f), opts, sink);
}

}  // namespace ipomdpc::parse
