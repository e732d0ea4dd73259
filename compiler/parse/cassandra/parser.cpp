#include "parse/cassandra/parser.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <new>
#include <string_view>
#include <unordered_map>

#include "parse/cassandra/lexer.hpp"
#include "parse/cassandra/reward_patterns.hpp"
#include "parse/cassandra/sparse_builder.hpp"

namespace ipomdpc::parse {
namespace {

using cassandra::Lexer;
using cassandra::RewardPatterns;
using cassandra::SparseBuilder;
using cassandra::Tok;
using cassandra::Token;

constexpr uint64_t kNoOffset = ~uint64_t{0};
constexpr int32_t kAny = RewardPatterns::kAny;
// Limits that keep a hostile file from exhausting memory (reported as errors, never a crash).
constexpr uint64_t kMaxEntries = 400'000'000;   // matrix entries held while parsing (~6.4 GB)
constexpr uint64_t kMaxCount = 100'000'000;     // states, actions or observations
constexpr uint64_t kMaxStateActions = 50'000'000;

// An error found while parsing: unwinds to ParseCassandra*, which turns it into a Diagnostic.
struct Failure {
  uint64_t offset;
  std::string message;
  uint64_t note_offset = kNoOffset;
  std::string note;
};

bool IsReserved(std::string_view w) {
  static const std::string_view kWords[] = {"discount", "values",  "states",  "actions", "observations",
                                            "T",        "O",       "R",       "uniform", "identity",
                                            "reward",   "cost",    "start",   "include", "exclude",
                                            "reset"};
  for (auto k : kWords)
    if (k == w) return true;
  return false;
}

// 0 discount, 1 values, 2 states, 3 actions, 4 observations, -1 otherwise.
int PreambleIndex(std::string_view w) {
  static const std::string_view kKeys[] = {"discount", "values", "states", "actions", "observations"};
  for (int i = 0; i < 5; ++i)
    if (kKeys[i] == w) return i;
  return -1;
}
const char* const kPreambleNames[] = {"discount", "values", "states", "actions", "observations"};

struct NameSet {
  const char* what;    // "state"
  const char* plural;  // "states"
  int32_t count = 0;
  bool named = false;
  std::vector<std::string> names;
  std::vector<uint64_t> offsets;
  std::unordered_map<std::string_view, int32_t> index;
};

std::string Quote(std::string_view s) { return "'" + std::string(s) + "'"; }

class Parser {
 public:
  using SourceFn = std::function<std::shared_ptr<const diag::SourceFile>()>;
  Parser(Lexer& lex, const CassandraOptions& opts, diag::Sink& sink, SourceFn source, std::string name)
      : lex_(lex), opts_(opts), sink_(sink), source_fn_(std::move(source)), name_(std::move(name)) {
    states_.what = "state";
    states_.plural = "states";
    actions_.what = "action";
    actions_.plural = "actions";
    obs_.what = "observation";
    obs_.plural = "observations";
  }

  diag::Expected<ir::Model> Run() {
    try {
      lex_.Next();
      ParsePreamble();
      Setup();
      ParseStart();
      ParseEntries();
      if (lex_.read_error()) return diag::Error("cannot read '" + name_ + "'");
      return Finish();
    } catch (const Failure& f) {
      if (lex_.read_error()) return diag::Error("cannot read '" + name_ + "'");
      diag::Diagnostic d = diag::Error(Loc(f.offset), f.message);
      if (f.note_offset != kNoOffset) d.notes.push_back(diag::Note(Loc(f.note_offset), f.note));
      return d;
    } catch (const std::bad_alloc&) {
      return diag::Error("out of memory while reading '" + name_ + "'");
    }
  }

 private:
  // ---- diagnostics -------------------------------------------------------------------------
  const std::shared_ptr<const diag::SourceFile>& Source() {
    if (!source_) source_ = source_fn_();
    return source_;
  }
  diag::Location Loc(uint64_t offset) {
    if (offset == kNoOffset) return {};
    return diag::Location{Source(), static_cast<size_t>(offset)};
  }
  [[noreturn]] void Fail(uint64_t offset, std::string message) {
    throw Failure{offset, std::move(message), kNoOffset, {}};
  }

  static std::string Describe(const Token& t) {
    switch (t.kind) {
      case Tok::kEnd: return "end of file";
      case Tok::kColon: return "':'";
      case Tok::kStar: return "'*'";
      case Tok::kPlus: return "'+'";
      case Tok::kMinus: return "'-'";
      case Tok::kInt:
      case Tok::kReal: return "number " + Quote(t.text);
      case Tok::kIdent: return (IsReserved(t.text) ? "keyword " : "") + Quote(t.text);
      case Tok::kBad: break;
    }
    return "a bad character";
  }
  static std::string BadChar(const Token& t) {
    unsigned char c = static_cast<unsigned char>(t.text.empty() ? 0 : t.text[0]);
    if (c >= 0x21 && c < 0x7f) {
      std::string m = "unexpected character '" + std::string(1, static_cast<char>(c)) + "'";
      if (c == '.') m += " (a number must start with a digit, e.g. 0.5)";
      return m;
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "unexpected byte 0x%02x: this does not look like a .POMDP text file", c);
    return buf;
  }
  [[noreturn]] void Unexpected(const std::string& expected) {
    const Token& t = lex_.current();
    if (t.kind == Tok::kBad) Fail(t.offset, BadChar(t));
    if (t.kind == Tok::kEnd) Fail(t.offset, "unexpected end of file: expected " + expected);
    Fail(t.offset, "expected " + expected + ", found " + Describe(t));
  }

  // ---- tokens ------------------------------------------------------------------------------
  const Token& tok() const { return lex_.current(); }
  void Advance() { lex_.Next(); }
  bool IsIdent(std::string_view w) const { return tok().kind == Tok::kIdent && tok().text == w; }
  void ExpectColon(const char* after) {
    if (tok().kind != Tok::kColon) Unexpected(std::string("':' after ") + after);
    Advance();
  }
  double NumberValue(const Token& t) {
    double v = 0.0;
    auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      Fail(t.offset, "number " + Quote(t.text) + " is out of range");
    return v;
  }
  bool AtNumber() const {
    Tok k = tok().kind;
    return k == Tok::kInt || k == Tok::kReal || k == Tok::kMinus || k == Tok::kPlus;
  }
  // A real with an optional sign (rewards, discount).
  double Number(const char* what) {
    bool negative = false;
    if (tok().kind == Tok::kMinus || tok().kind == Tok::kPlus) {
      negative = tok().kind == Tok::kMinus;
      Advance();
      if (tok().kind != Tok::kInt && tok().kind != Tok::kReal) Unexpected("a number after the sign");
    } else if (tok().kind != Tok::kInt && tok().kind != Tok::kReal) {
      Unexpected(what);
    }
    double v = NumberValue(tok());
    Advance();
    return negative ? -v : v;
  }
  // An unsigned real in [0, 1] (within the tolerance).
  double Prob() {
    const Token& t = tok();
    if (t.kind == Tok::kMinus) {
      uint64_t at = t.offset;
      Advance();
      if (tok().kind == Tok::kInt || tok().kind == Tok::kReal)
        Fail(at, "negative probability -" + std::string(tok().text));
      Unexpected("a number after '-'");
    }
    if (t.kind != Tok::kInt && t.kind != Tok::kReal) Unexpected("a probability");
    double v = NumberValue(t);
    if (v > 1.0 + opts_.tolerance) Fail(t.offset, "probability " + std::string(t.text) + " is greater than 1");
    Advance();
    return v;
  }
  // A state/action/observation: a name, a 0-based index or '*' (kAny).
  int32_t Ref(const NameSet& set) {
    const Token& t = tok();
    if (t.kind == Tok::kStar) {
      Advance();
      return kAny;
    }
    if (t.kind == Tok::kInt) {
      uint64_t v = 0;
      bool overflow = t.text.size() > 18;  // all digits (the lexer says so): no overflow below 19
      for (char ch : t.text) v = v * 10 + static_cast<uint64_t>(ch - '0');
      if (overflow || v >= static_cast<uint64_t>(set.count))
        Fail(t.offset, std::string(set.what) + " index " + std::string(t.text) + " is out of range: the model has " +
                           std::to_string(set.count) + " " + set.plural + " (0.." + std::to_string(set.count - 1) +
                           ")");
      Advance();
      return static_cast<int32_t>(v);
    }
    if (t.kind == Tok::kIdent) {
      auto it = set.index.find(t.text);  // declared names are never reserved words
      if (it == set.index.end() && IsReserved(t.text))
        Unexpected("a" + std::string(set.what[0] == 'a' || set.what[0] == 'o' ? "n " : " ") + set.what +
                   " (a name, an index or '*')");
      if (it == set.index.end()) {
        std::string m = "unknown " + std::string(set.what) + " " + Quote(t.text);
        if (!set.named) {
          m += "; the " + std::string(set.plural) + " are numbered 0.." + std::to_string(set.count - 1);
        } else {
          std::string hint = diag::DidYouMean(t.text, set.names);
          if (!hint.empty()) m += "; " + hint;
        }
        Fail(t.offset, m);
      }
      int32_t v = it->second;
      Advance();
      return v;
    }
    Unexpected("a" + std::string(set.what[0] == 'a' || set.what[0] == 'o' ? "n " : " ") + set.what +
               " (a name, an index or '*')");
  }

  // ---- preamble ----------------------------------------------------------------------------
  void ParsePreamble() {
    for (;;) {
      const Token& t = tok();
      if (t.kind != Tok::kIdent) break;
      int which = PreambleIndex(t.text);
      if (which < 0) break;
      uint64_t off = t.offset;
      if (seen_[which] != kNoOffset)
        throw Failure{off, std::string("duplicate '") + kPreambleNames[which] + ":' line", seen_[which],
                      std::string("'") + kPreambleNames[which] + ":' first given here"};
      seen_[which] = off;
      Advance();
      ExpectColon((std::string("'") + kPreambleNames[which] + "'").c_str());
      switch (which) {
        case 0: {
          uint64_t at = tok().offset;
          discount_ = Number("the discount factor (a number in (0, 1])");
          if (!(discount_ > 0.0 && discount_ <= 1.0))
            Fail(at, "discount " + ir::FormatDouble(discount_) + " is outside (0, 1]");
          break;
        }
        case 1:
          if (IsIdent("reward")) values_ = ir::Values::kReward;
          else if (IsIdent("cost")) values_ = ir::Values::kCost;
          else Unexpected("'reward' or 'cost'");
          Advance();
          break;
        case 2: ParseNames(states_); break;
        case 3: ParseNames(actions_); break;
        case 4: ParseNames(obs_); break;
      }
    }
    const Token& t = tok();
    bool any = false;
    for (uint64_t s : seen_) any = any || s != kNoOffset;
    if (t.kind == Tok::kBad) Fail(t.offset, BadChar(t));
    if (!any && t.kind == Tok::kEnd)
      Fail(t.offset, "the file is empty: a .POMDP model starts with 'discount:', 'values:', 'states:', "
                     "'actions:' and 'observations:'");
    if (!any && !(t.kind == Tok::kIdent && (t.text == "start" || t.text == "T" || t.text == "O" || t.text == "R")))
      Unexpected("a preamble line ('discount:', 'values:', 'states:', 'actions:' or 'observations:')");
    for (int i : {0, 1, 2, 3})
      if (seen_[i] == kNoOffset)
        Fail(t.offset, std::string("missing '") + kPreambleNames[i] + ":' line in the preamble (before " +
                           (t.kind == Tok::kEnd ? std::string("the end of the file") : Describe(t)) + ")");
  }

  void ParseNames(NameSet& set) {
    const Token& t = tok();
    if (t.kind == Tok::kInt) {
      uint64_t n = 0;
      auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), n);
      if (r.ec != std::errc() || n > kMaxCount)
        Fail(t.offset, "too many " + std::string(set.plural) + ": at most " + std::to_string(kMaxCount));
      if (n < 1) Fail(t.offset, "the number of " + std::string(set.plural) + " must be at least 1");
      // --max-memory: one name (a std::string) per element, made before anything else is sized.
      const double name_bytes = static_cast<double>(n) * sizeof(std::string);
      if (name_bytes > static_cast<double>(MaxMemory()))
        Fail(t.offset, std::to_string(n) + " " + std::string(set.plural) + " need at least " +
                           std::to_string(static_cast<uint64_t>(name_bytes / (1 << 20))) +
                           " MiB for their names, more than --max-memory " + std::to_string(MaxMemory() >> 20) +
                           " MiB");
      set.count = static_cast<int32_t>(n);
      set.names.reserve(n);
      for (uint64_t i = 0; i < n; ++i) set.names.push_back(std::to_string(i));
      Advance();
      return;
    }
    if (!(t.kind == Tok::kIdent && !IsReserved(t.text)))
      Unexpected("a number of " + std::string(set.plural) + " or a list of names");
    set.named = true;
    while (tok().kind == Tok::kIdent && !IsReserved(tok().text)) {
      if (set.names.size() >= kMaxCount) Fail(tok().offset, "too many " + std::string(set.plural));
      set.names.emplace_back(tok().text);
      set.offsets.push_back(tok().offset);
      Advance();
    }
    set.count = static_cast<int32_t>(set.names.size());
    set.index.reserve(set.names.size());
    for (int32_t i = 0; i < set.count; ++i) {
      auto [it, fresh] = set.index.emplace(set.names[i], i);
      if (!fresh)
        throw Failure{set.offsets[i], "duplicate " + std::string(set.what) + " name " + Quote(set.names[i]),
                      set.offsets[it->second], "first declared here"};
    }
  }

  void Setup() {
    S_ = states_.count;
    A_ = actions_.count;
    mdp_ = seen_[4] == kNoOffset;
    if (mdp_) {
      obs_.count = 1;
      obs_.named = true;
      obs_.names = {"none"};
      obs_.index.emplace(obs_.names[0], 0);
    }
    Z_ = obs_.count;
    if (static_cast<uint64_t>(S_) * static_cast<uint64_t>(A_) > kMaxStateActions)
      Fail(seen_[2], "the model is too large: " + std::to_string(S_) + " states x " + std::to_string(A_) +
                         " actions (at most " + std::to_string(kMaxStateActions) + " pairs)");
    {  // --max-memory: R (8 bytes), two last-entry offsets and two row pointers per (action, state),
       // one name per state, and at least one T and one O entry (16 bytes each) per row.
       // Found by fuzz_cassandra: 1.8 million declared actions took 8 GB in the builders' blocks.
      // Plus, per action, the first 256-entry block of its T and O builders (sparse_builder.cpp).
      const double bytes = static_cast<double>(S_) * (48.0 + static_cast<double>(A_) * (8 + 16 + 8 + 32)) +
                           static_cast<double>(A_) * 2 * 256 * 16;
      if (bytes > static_cast<double>(MaxMemory()))
        Fail(seen_[2], "the model is too large: " + std::to_string(S_) + " states x " + std::to_string(A_) +
                           " actions x " + std::to_string(Z_) + " observations need at least " +
                           std::to_string(static_cast<uint64_t>(bytes / (1 << 20))) + " MiB, more than --max-memory " +
                           std::to_string(MaxMemory() >> 20) + " MiB");
    }
    for (int32_t a = 0; a < A_; ++a) {
      T_.emplace_back(std::make_unique<SparseBuilder>(S_, S_));
      O_.emplace_back(std::make_unique<SparseBuilder>(S_, Z_));
    }
    last_T_.assign(static_cast<size_t>(S_) * A_, kNoOffset);
    last_O_.assign(static_cast<size_t>(S_) * A_, kNoOffset);
    start_ = Eigen::VectorXd::Constant(S_, 1.0 / S_);
    if (mdp_)
      for (int32_t a = 0; a < A_; ++a)
        for (int32_t s = 0; s < S_; ++s) {
          O_[a]->Set(s, 0, 1.0);
          last_O_[Index(a, s)] = seen_[2];
        }
  }

  // ---- start -------------------------------------------------------------------------------
  void ParseStart() {
    if (!IsIdent("start")) return;
    start_off_ = tok().offset;
    Advance();
    if (IsIdent("include") || IsIdent("exclude")) {
      bool include = tok().text == "include";
      std::string kw = include ? "'start include'" : "'start exclude'";
      Advance();
      ExpectColon(kw.c_str());
      std::vector<char> mark(static_cast<size_t>(S_), 0);
      int listed = 0;
      while (tok().kind == Tok::kInt || tok().kind == Tok::kStar ||
             (tok().kind == Tok::kIdent && !IsReserved(tok().text))) {
        int32_t s = Ref(states_);
        ++listed;
        if (s == kAny) std::fill(mark.begin(), mark.end(), 1);
        else mark[static_cast<size_t>(s)] = 1;
      }
      if (listed == 0) Unexpected("a list of states after " + kw + ":");
      int64_t n = 0;
      for (int32_t s = 0; s < S_; ++s) n += (mark[s] != 0) == include;
      if (n == 0) Fail(start_off_, "the start distribution is empty: " + kw + " leaves no state");
      for (int32_t s = 0; s < S_; ++s) start_[s] = ((mark[s] != 0) == include) ? 1.0 / n : 0.0;
      return;
    }
    ExpectColon("'start'");
    if (IsIdent("uniform")) {
      Advance();
      return;
    }
    if (IsIdent("reset") || IsIdent("identity")) Fail(tok().offset, Quote(tok().text) + " is not allowed in 'start:'");
    if (tok().kind == Tok::kIdent && !IsReserved(tok().text)) {
      int32_t s = Ref(states_);
      start_.setZero();
      start_[s] = 1.0;
      return;
    }
    if (tok().kind != Tok::kInt && tok().kind != Tok::kReal && tok().kind != Tok::kMinus)
      Unexpected("a start distribution (probabilities, 'uniform' or a state)");
    // pomdp-solve reads `start: 3` as a one-entry vector (an error); we read it as state 3.
    const Token& first = tok();
    if (first.kind == Tok::kInt && S_ > 1) {
      uint64_t at = first.offset;
      std::string text(first.text);
      double v = NumberValue(first);
      Advance();
      if (!AtNumber()) {
        uint64_t s = 0;
        std::from_chars(text.data(), text.data() + text.size(), s);
        if (s >= static_cast<uint64_t>(S_))
          Fail(at, "state index " + text + " is out of range: the model has " + std::to_string(S_) + " states (0.." +
                       std::to_string(S_ - 1) + ")");
        sink_.Report(diag::Warning(Loc(at), "start-state-index",
                                   "'start: " + text + "' read as the state " + text +
                                       " (pomdp-solve accepts a bare state index only in MDP files)"));
        start_.setZero();
        start_[static_cast<Eigen::Index>(s)] = 1.0;
        return;
      }
      if (v > 1.0 + opts_.tolerance) Fail(at, "probability " + text + " is greater than 1");
      start_[0] = v;
      ReadProbs(start_off_, 1, static_cast<uint64_t>(S_),[&] { return std::string("'start:' takes " + std::to_string(S_) + " probabilities (one per state)"); },
                [&](uint64_t k, double p) { start_[static_cast<Eigen::Index>(k)] = p; });
      return;
    }
    ReadProbs(start_off_, 0, static_cast<uint64_t>(S_),[&] { return std::string("'start:' takes " + std::to_string(S_) + " probabilities (one per state)"); },
              [&](uint64_t k, double p) { start_[static_cast<Eigen::Index>(k)] = p; });
  }

  // Reads probabilities number `from`..n-1 of a row or matrix, then insists nothing follows.
  // `stmt` is the offset of the entry, where a "too few entries" error points.
  // `what` (a callable returning the text) describes the expected count, for errors only.
  template <typename What, typename Fn>
  void ReadProbs(uint64_t stmt, uint64_t from, uint64_t n, What&& what, Fn&& fn) {
    for (uint64_t k = from; k < n; ++k) {
      Tok kind = tok().kind;
      if (kind != Tok::kInt && kind != Tok::kReal && kind != Tok::kMinus) TooFew(stmt, what(), k);
      fn(k, Prob());
    }
    NoMore(what);
  }
  template <typename What, typename Fn>
  void ReadNumbers(uint64_t stmt, uint64_t n, What&& what, Fn&& fn) {
    for (uint64_t k = 0; k < n; ++k) {
      if (!AtNumber()) TooFew(stmt, what(), k);
      fn(k, Number("a number"));
    }
    NoMore(what);
  }
  [[noreturn]] void TooFew(uint64_t stmt, const std::string& what, uint64_t found) {
    const Token& t = tok();
    if (t.kind == Tok::kBad) Fail(t.offset, BadChar(t));
    std::string counted = what + ", found " + std::to_string(found);
    if (t.kind == Tok::kEnd) Fail(t.offset, "unexpected end of file: " + counted);
    if (t.kind == Tok::kIdent && !IsReserved(t.text) && t.text != "E")
      Fail(t.offset, "expected a number, found " + Describe(t) + " (" + counted + ")");
    if (t.kind == Tok::kColon || t.kind == Tok::kStar) Fail(t.offset, "expected a number, found " + Describe(t));
    Fail(stmt, "too few entries: " + counted);
  }
  template <typename What>
  void NoMore(What&& what) {
    Tok k = tok().kind;
    if (k == Tok::kInt || k == Tok::kReal || k == Tok::kMinus || k == Tok::kPlus)
      Fail(tok().offset, "too many entries: " + std::string(what()));
  }

  // ---- T, O, R -----------------------------------------------------------------------------
  size_t Index(int32_t a, int32_t s) const { return static_cast<size_t>(a) * S_ + s; }
  static std::pair<int32_t, int32_t> Range(int32_t v, int32_t n) {
    return v == kAny ? std::make_pair(0, n) : std::make_pair(v, v + 1);
  }
  // Accounts for `n` more matrix entries; fails when the model would hold too many.
  // Computed once: sysconf(_SC_PHYS_PAGES) is a system call, far too slow to make per entry.
  uint64_t MaxMemory() {
    if (max_memory_ == 0) max_memory_ = ComputeMaxMemory();
    return max_memory_;
  }
  uint64_t ComputeMaxMemory() const {
    if (opts_.max_memory) return opts_.max_memory;
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return uint64_t{8} << 30;
    return static_cast<uint64_t>(static_cast<double>(pages) * static_cast<double>(page) * 0.8);
  }
  void Budget(uint64_t n, uint64_t at) {
    approx_entries_ += n;
    if (approx_entries_ <= budget_checked_) return;
    const uint64_t max_entries = std::min<uint64_t>(kMaxEntries, MaxMemory() / 16);  // 16 bytes per entry
    if (approx_entries_ <= max_entries) {
      budget_checked_ = max_entries;  // below this nothing needs checking
      return;
    }
    uint64_t exact = n;
    for (const auto& b : T_) exact += b->log_size();
    for (const auto& b : O_) exact += b->log_size();
    approx_entries_ = exact;
    if (exact > max_entries)
      Fail(at, "the model is too large: this entry takes it past " + std::to_string(max_entries) +
                   " matrix entries" + (max_entries < kMaxEntries ? " (--max-memory)" : ""));
  }

  void ParseEntries() {
    for (;;) {
      const Token& t = tok();
      if (t.kind == Tok::kEnd) {
        // pomdp-solve crashes on such a file; it is most often one cut short.
        const uint64_t values_line = seen_[PreambleIndex("values")];
        if (last_R_ == kNoOffset)
          sink_.Report(diag::Warning(Loc(values_line), "missing-rewards",
                                     "no 'R:' entries: every reward of the model is 0 (was the file cut short "
                                     "before its rewards?)"));
        return;
      }
      if (t.kind == Tok::kIdent) {
        if (t.text == "T") {
          ParseMatrixEntry(true);
          continue;
        }
        if (t.text == "O") {
          if (mdp_) Fail(t.offset, "an 'O:' entry in a model without 'observations:' (an MDP)");
          ParseMatrixEntry(false);
          continue;
        }
        if (t.text == "R") {
          ParseReward();
          continue;
        }
        if (t.text == "E") {
          ParseTerminal();
          continue;
        }
        int which = PreambleIndex(t.text);
        if (which >= 0 && seen_[which] != kNoOffset)
          throw Failure{t.offset, std::string("duplicate '") + kPreambleNames[which] + ":' line", seen_[which],
                        std::string("'") + kPreambleNames[which] + ":' first given here"};
        if (which >= 0)
          Fail(t.offset, std::string("'") + kPreambleNames[which] +
                             ":' must come before 'start:' and the T:, O: and R: entries");
        if (t.text == "start") {
          if (start_off_ != kNoOffset)
            throw Failure{t.offset, "duplicate 'start:'", start_off_, "'start:' first given here"};
          Fail(t.offset, "'start:' must come before the T:, O: and R: entries");
        }
      }
      Unexpected("'T:', 'O:' or 'R:'");
    }
  }

  // What one T: or O: entry writes: a matrix (T: or O:) for a range of actions. For O the "rows"
  // are end states s' and the columns observations.
  struct MatrixEntry {
    bool is_t;
    const char* kw;  // "T" or "O"
    std::vector<std::unique_ptr<SparseBuilder>>* builders;
    int32_t C;       // columns: end states (T) or observations (O)
    int32_t a0, a1;  // actions
    uint64_t off;    // the entry's offset, for errors and Budget
    uint64_t actions() const { return static_cast<uint64_t>(a1 - a0); }
    void Set(int32_t r, int32_t c, double p) const {
      for (int32_t a = a0; a < a1; ++a) (*builders)[a]->Set(r, c, p);
    }
    void ClearRows(int32_t r0, int32_t r1) const {
      for (int32_t a = a0; a < a1; ++a)
        for (int32_t r = r0; r < r1; ++r) (*builders)[a]->ClearRow(r);
    }
  };

  // T: and O: in all their forms: `T: a` + a whole matrix, `T: a : s : s' p` (one entry),
  // `T: a : s` + a row. Each action/row it writes remembers the entry (last_T_, last_O_: a row
  // that fails validation points at it).
  void ParseMatrixEntry(bool is_t) {
    MatrixEntry e{is_t, is_t ? "T" : "O", is_t ? &T_ : &O_, is_t ? states_.count : obs_.count, 0, 0, tok().offset};
    auto& last = is_t ? last_T_ : last_O_;
    Advance();
    ExpectColon(is_t ? "'T'" : "'O'");
    // Not a structured binding: clang 14 cannot capture one in a lambda (C++20).
    const std::pair<int32_t, int32_t> a_range = Range(Ref(actions_), A_);
    e.a0 = a_range.first;
    e.a1 = a_range.second;
    auto mark = [&](int32_t r0, int32_t r1) {
      for (int32_t a = e.a0; a < e.a1; ++a)
        for (int32_t r = r0; r < r1; ++r) last[Index(a, r)] = e.off;
    };
    if (tok().kind != Tok::kColon) {
      mark(0, S_);
      ParseWholeMatrix(e);
      return;
    }
    Advance();
    const std::pair<int32_t, int32_t> r_range = Range(Ref(states_), S_);
    mark(r_range.first, r_range.second);
    if (tok().kind == Tok::kColon) {
      Advance();
      ParseSingleEntry(e, r_range.first, r_range.second);
      return;
    }
    ParseRows(e, r_range.first, r_range.second);
  }

  // `T: a` + uniform, identity (T only) or S x C probabilities.
  void ParseWholeMatrix(const MatrixEntry& e) {
    for (int32_t a = e.a0; a < e.a1; ++a) (*e.builders)[a]->ClearAll();
    const int32_t C = e.C;
    if (IsIdent("uniform")) {
      Budget(e.actions() * S_ * C, e.off);
      for (int32_t r = 0; r < S_; ++r)
        for (int32_t c = 0; c < C; ++c) e.Set(r, c, 1.0 / C);
      Advance();
    } else if (IsIdent("identity")) {
      if (!e.is_t) Fail(tok().offset, "'identity' is only allowed for T: matrices");
      Budget(e.actions() * S_, e.off);
      for (int32_t r = 0; r < S_; ++r) e.Set(r, r, 1.0);
      Advance();
    } else {
      if (IsIdent("reset")) Fail(tok().offset, "'reset' is only allowed for a T: row ('T: a : s reset')");
      const uint64_t n = static_cast<uint64_t>(S_) * C;
      Budget(e.actions() * n, e.off);
      ReadProbs(e.off, 0, n,[&] { return std::string("this " + std::string(e.kw) + ": matrix takes " + std::to_string(S_) + "x" + std::to_string(C) + " = " +
                    std::to_string(n) + " probabilities"); },
                [&](uint64_t k, double p) { e.Set(static_cast<int32_t>(k / C), static_cast<int32_t>(k % C), p); });
      return;
    }
    NoMore([&] { return std::string("this " + std::string(e.kw) + ": matrix is complete"); });
  }

  // `T: a : s : s' p`: one probability, for a column or (`*`) a whole row.
  void ParseSingleEntry(const MatrixEntry& e, int32_t r0, int32_t r1) {
    const uint64_t nr = static_cast<uint64_t>(r1 - r0);
    const int32_t c = Ref(e.is_t ? states_ : obs_);
    const double p = Prob();
    if (c == kAny) {  // a whole row set to p
      e.ClearRows(r0, r1);
      if (p != 0.0) {
        Budget(e.actions() * nr * e.C, e.off);
        for (int32_t r = r0; r < r1; ++r)
          for (int32_t cc = 0; cc < e.C; ++cc) e.Set(r, cc, p);
      }
    } else {
      Budget(e.actions() * nr, e.off);
      for (int32_t r = r0; r < r1; ++r) e.Set(r, c, p);
    }
    NoMore([&] { return std::string(std::string("a single '") + e.kw + ": a : " + (e.is_t ? "s : s'" : "s' : o") +
           "' entry takes one probability"); });
  }

  // `T: a : s` + uniform, reset (T only) or C probabilities.
  void ParseRows(const MatrixEntry& e, int32_t r0, int32_t r1) {
    const uint64_t nr = static_cast<uint64_t>(r1 - r0);
    e.ClearRows(r0, r1);
    if (IsIdent("uniform")) {
      Budget(e.actions() * nr * e.C, e.off);
      for (int32_t r = r0; r < r1; ++r)
        for (int32_t c = 0; c < e.C; ++c) e.Set(r, c, 1.0 / e.C);
      Advance();
      NoMore([&] { return std::string("this " + std::string(e.kw) + ": row is complete"); });
      return;
    }
    if (IsIdent("reset")) {
      if (!e.is_t) Fail(tok().offset, "'reset' is only allowed for T: rows");
      Budget(e.actions() * nr * S_, e.off);
      for (int32_t r = r0; r < r1; ++r)
        for (int32_t c = 0; c < S_; ++c) e.Set(r, c, start_[c]);
      Advance();
      NoMore([&] { return std::string("this T: row is complete"); });
      return;
    }
    if (IsIdent("identity")) Fail(tok().offset, "'identity' is only allowed for a whole T: matrix ('T: a identity')");
    Budget(e.actions() * nr * e.C, e.off);
    ReadProbs(e.off, 0, static_cast<uint64_t>(e.C),[&] { return std::string("this " + std::string(e.kw) + ": row takes " + std::to_string(e.C) + " probabilities (one per " +
                  (e.is_t ? "end state" : "observation") + ")"); },
              [&](uint64_t k, double p) {
                for (int32_t r = r0; r < r1; ++r) e.Set(r, static_cast<int32_t>(k), p);
              });
  }

  void AddReward(int32_t a, int32_t s, int32_t sp, int32_t o, double r) {
    if (r == 0.0 && rewards_.size() == 0) return;  // nothing to override: unmatched is 0 anyway
    rewards_.Add(a, s, sp, o, r);
  }

  void ParseReward() {
    const uint64_t off = tok().offset;
    last_R_ = off;
    Advance();
    ExpectColon("'R'");
    const int32_t a = Ref(actions_);
    if (tok().kind != Tok::kColon) {
      if (!mdp_)
        Unexpected("':' and a start state ('R: a' with a whole matrix is only for files without 'observations:')");
      const uint64_t n = static_cast<uint64_t>(S_) * S_;
      ReadNumbers(off, n,[&] { return std::string("this R: matrix takes " + std::to_string(S_) + "x" + std::to_string(S_) + " numbers"); },
                  [&](uint64_t k, double r) {
                    AddReward(a, static_cast<int32_t>(k / S_), static_cast<int32_t>(k % S_), kAny, r);
                  });
      return;
    }
    Advance();
    const int32_t s = Ref(states_);
    if (tok().kind != Tok::kColon) {
      if (mdp_) {
        ReadNumbers(off, static_cast<uint64_t>(S_),[&] { return std::string("this R: row takes " + std::to_string(S_) + " numbers (one per end state)"); },
                    [&](uint64_t k, double r) { AddReward(a, s, static_cast<int32_t>(k), kAny, r); });
        return;
      }
      const uint64_t n = static_cast<uint64_t>(S_) * Z_;
      ReadNumbers(off, n,[&] { return std::string("this R: matrix takes " + std::to_string(S_) + "x" + std::to_string(Z_) + " = " + std::to_string(n) +
                      " numbers (end states x observations)"); },
                  [&](uint64_t k, double r) {
                    AddReward(a, s, static_cast<int32_t>(k / Z_), static_cast<int32_t>(k % Z_), r);
                  });
      return;
    }
    Advance();
    const int32_t sp = Ref(states_);
    if (tok().kind != Tok::kColon || mdp_) {
      if (mdp_) {
        if (tok().kind == Tok::kColon) Fail(tok().offset, "no observation position in an R: entry of an MDP");
        AddReward(a, s, sp, kAny, Number("a reward"));
        NoMore([&] { return std::string("a single 'R: a : s : s'' entry of an MDP takes one number"); });
        return;
      }
      ReadNumbers(off, static_cast<uint64_t>(Z_),[&] { return std::string("this R: row takes " + std::to_string(Z_) + " numbers (one per observation)"); },
                  [&](uint64_t k, double r) { AddReward(a, s, sp, static_cast<int32_t>(k), r); });
      return;
    }
    Advance();
    const int32_t o = Ref(obs_);
    AddReward(a, s, sp, o, Number("a reward"));
    NoMore([&] { return std::string("a single 'R: a : s : s' : o' entry takes one number"); });
  }

  // zmdp's `E: <states>` (terminal states): accepted and ignored with a warning.
  void ParseTerminal() {
    const uint64_t off = tok().offset;
    Advance();
    ExpectColon("'E'");
    int listed = 0;
    while (tok().kind == Tok::kInt || tok().kind == Tok::kStar ||
           (tok().kind == Tok::kIdent && !IsReserved(tok().text) && tok().text != "E")) {
      Ref(states_);
      ++listed;
    }
    if (listed == 0) Unexpected("a list of states after 'E:'");
    sink_.Report(diag::Warning(Loc(off), "zmdp-extension",
                               "ignored zmdp's 'E:' line (terminal states): pomdp-solve does not accept it"));
  }

  // ---- the model ---------------------------------------------------------------------------
  diag::Expected<ir::Model> Finish() {
    ir::Model m;
    m.name = std::filesystem::path(name_).stem().string();
    m.format = "pomdp";
    m.discount = discount_;
    m.values = values_;
    m.states = std::move(states_.names);
    m.actions = std::move(actions_.names);
    m.observations = std::move(obs_.names);
    states_.index.clear();
    actions_.index.clear();
    obs_.index.clear();
    m.T.reserve(static_cast<size_t>(A_));
    m.O.reserve(static_cast<size_t>(A_));
    for (auto& b : T_) {
      m.T.push_back(b->Build());
      b.reset();
    }
    for (auto& b : O_) {
      m.O.push_back(b->Build());
      b.reset();
    }
    m.R = Eigen::MatrixXd::Zero(S_, A_);
    m.start = start_;
    ir::ValidateOptions vo;
    vo.tolerance = opts_.tolerance;
    vo.renormalize_tolerance = opts_.renormalize ? std::max(opts_.renormalize_bound, opts_.tolerance) : 0.0;
    if (auto error = ir::FirstValidationError(m, vo, sink_, [&](const ir::RowRef& r) { return Locate(r); }))
      return std::move(*error);
    m.R = rewards_.Reduce(m.T, m.O);
    if (values_ == ir::Values::kCost) m.R = -m.R;
    for (int32_t a = 0; a < A_; ++a)
      for (int32_t s = 0; s < S_; ++s)
        if (!std::isfinite(m.R(s, a)))
          return diag::Error(Loc(last_R_), "R: the expected reward of action " + Quote(m.actions[a]) + " in state " +
                                               Quote(m.states[s]) + " is not finite");
    return m;
  }

  diag::Location Locate(const ir::RowRef& r) {
    uint64_t off = kNoOffset;
    switch (r.kind) {
      case ir::RowRef::kTransition: off = last_T_[Index(r.action, r.state)]; break;
      case ir::RowRef::kObservation: off = last_O_[Index(r.action, r.state)]; break;
      case ir::RowRef::kStart: off = start_off_ != kNoOffset ? start_off_ : seen_[0]; break;
      case ir::RowRef::kReward: off = last_R_; break;
    }
    if (off == kNoOffset) off = seen_[2];  // a row no entry wrote: point at 'states:'
    return Loc(off);
  }

  Lexer& lex_;
  const CassandraOptions& opts_;
  diag::Sink& sink_;
  SourceFn source_fn_;
  std::shared_ptr<const diag::SourceFile> source_;
  std::string name_;

  uint64_t seen_[5] = {kNoOffset, kNoOffset, kNoOffset, kNoOffset, kNoOffset};
  double discount_ = 1.0;
  ir::Values values_ = ir::Values::kReward;
  NameSet states_, actions_, obs_;
  int32_t S_ = 0, A_ = 0, Z_ = 0;
  bool mdp_ = false;
  uint64_t start_off_ = kNoOffset, last_R_ = kNoOffset;
  Eigen::VectorXd start_;
  std::vector<std::unique_ptr<SparseBuilder>> T_, O_;
  std::vector<uint64_t> last_T_, last_O_;
  uint64_t approx_entries_ = 0;
  uint64_t budget_checked_ = 0;  // approx_entries_ up to this needs no check
  uint64_t max_memory_ = 0;
  RewardPatterns rewards_;
};

}  // namespace

diag::Expected<ir::Model> ParseCassandra(std::shared_ptr<const diag::SourceFile> file, const CassandraOptions& opts,
                                         diag::Sink& sink) {
  Lexer lex(file->text());
  Parser p(lex, opts, sink, [file] { return file; }, file->name());
  return p.Run();
}

diag::Expected<ir::Model> ParseCassandraFile(const std::string& path, const CassandraOptions& opts, diag::Sink& sink) {
  // Opening errors (missing, a directory) come from the same reader the diagnostics use.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    auto r = diag::ReadSourceFile(path);
    if (!r.ok()) return r.take_error();
    return diag::Error("cannot open '" + path + "'");
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  if (std::filesystem::is_directory(path)) return diag::Error("cannot read '" + path + "': it is a directory");
  Lexer lex(f);
  auto source = [path]() -> std::shared_ptr<const diag::SourceFile> {
    auto r = diag::ReadSourceFile(path);
    if (r.ok()) return *r;
    return std::make_shared<const diag::SourceFile>(path, std::string());
  };
  Parser p(lex, opts, sink, source, path);
  return p.Run();
}

}  // namespace ipomdpc::parse
