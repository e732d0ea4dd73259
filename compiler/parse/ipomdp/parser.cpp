#include "parse/ipomdp/parser.hpp"

#include <cstddef>
#include <cstdlib>
#include <map>
#include <string>
#include <tao/pegtl/contrib/parse_tree.hpp>
#include <vector>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IPOMDPC_ASAN 1
#endif
#elif defined(__SANITIZE_ADDRESS__)
#define IPOMDPC_ASAN 1
#endif
#ifdef IPOMDPC_ASAN
#include <sanitizer/asan_interface.h>
#endif

#include "ipomdp_grammar.hpp"

namespace ipomdpc::parse::ipomdp {

namespace {

namespace pegtl = tao::pegtl;
namespace g = ipomdpc::grammar;

// The parse tree makes a node for every rule it tries that may hold a selected rule, about one
// per input byte, and drops most of them at once (the alternative failed). They come from a
// free list instead of from the heap: parsing models/tiger.ipomdp made 1,896 of its 3,294 heap
// allocations for nodes, and allocation was most of the parser's time (more so under
// AddressSanitizer). The free list is the thread's and keeps its blocks from one Parse() to the
// next (up to kKeptBlocks, about 10 MB), so that parsing many small files, as a fuzzer or a test
// suite does, does not map fresh pages for every file. A free node is poisoned under
// AddressSanitizer, so a use after free is still reported.
class NodePool {
 public:
  /// Nodes come from the pool while at least one NodePool of this thread is alive.
  NodePool() { ++arena().users; }
  ~NodePool();
  NodePool(const NodePool&) = delete;
  NodePool& operator=(const NodePool&) = delete;

  static bool active() { return arena().users > 0; }
  static void* Get();
  static void Put(void* p);

 private:
  struct FreeNode {
    FreeNode* next;
  };
  struct Arena {
    FreeNode* free = nullptr;
    std::vector<void*> blocks;
    int users = 0;
    ~Arena() { Release(); }
    void Release();
  };
  static Arena& arena() {
    static thread_local Arena a;
    return a;
  }
};

struct Node : pegtl::parse_tree::basic_node<Node> {
  // Every node is made and destroyed inside Parse(), while a pool is alive.
  static void* operator new(size_t size) {
    return size == sizeof(Node) && NodePool::active() ? NodePool::Get() : ::operator new(size);
  }
  static void operator delete(void* p, size_t size) noexcept {
    if (size == sizeof(Node) && NodePool::active()) NodePool::Put(p);
    else ::operator delete(p);
  }
};

constexpr size_t kNodesPerBlock = 256;
constexpr size_t kBlockBytes = kNodesPerBlock * sizeof(Node);
constexpr size_t kKeptBlocks = 256;

NodePool::~NodePool() {
  Arena& a = arena();
  // Every node is back on the free list once the last parse of this thread ends.
  if (--a.users == 0 && a.blocks.size() > kKeptBlocks) a.Release();
}

void NodePool::Arena::Release() {
  for (void* b : blocks) {
#ifdef IPOMDPC_ASAN
    ASAN_UNPOISON_MEMORY_REGION(b, kBlockBytes);
#endif
    ::operator delete(b);
  }
  blocks.clear();
  free = nullptr;
}

void* NodePool::Get() {
  Arena& a = arena();
  if (!a.free) {
    char* block = static_cast<char*>(::operator new(kBlockBytes));
    a.blocks.push_back(block);
    for (size_t i = kNodesPerBlock; i-- > 0;) Put(block + i * sizeof(Node));
  }
  FreeNode* f = a.free;
#ifdef IPOMDPC_ASAN
  ASAN_UNPOISON_MEMORY_REGION(f, sizeof(Node));
#endif
  a.free = f->next;
  return f;
}

void NodePool::Put(void* p) {
  Arena& a = arena();
  auto* f = static_cast<FreeNode*>(p);
  f->next = a.free;
  a.free = f;
#ifdef IPOMDPC_ASAN
  ASAN_POISON_MEMORY_REGION(f, sizeof(Node));
#endif
}

// The rules that become nodes of the parse tree; everything else (tokens, keywords, spacing,
// the req_* wrappers) is dropped.
template <typename Rule>
using Selector = pegtl::parse_tree::selector<
    Rule,
    pegtl::parse_tree::store_content::on<
        g::name, g::number, g::string_body, g::true_lit, g::false_lit, g::call, g::next_ref, g::name_ref,
        g::neg, g::mul_op, g::mul_expr, g::add_op, g::add_expr, g::cmp_op, g::cmp_expr, g::negation,
        g::and_expr, g::or_expr, g::expr, g::dist_entry, g::dist_literal, g::uniform, g::dist, g::rule_block,
        g::when_rule, g::otherwise_rule, g::condition, g::definition, g::model_decl, g::discount_decl,
        g::horizon_decl, g::param_range, g::param_decl, g::let_decl, g::value_decl, g::enum_type,
        g::bool_type, g::range_type, g::factor_label, g::state_decl, g::actions_decl, g::model_prior,
        g::human_model, g::planner, g::planner_reward, g::planner_rationality, g::planner_assume,
        g::planner_discount, g::planner_observe, g::agent_decl, g::transition_decl, g::noisy_observe, g::exact_observe,
        g::observe_decl, g::reward_kind, g::reward_decl, g::start_decl>,
    // The must points that wrap selected rules have to be nodes too, or the parse tree's
    // control would swallow their failure (and so their error); each folds into its child.
    pegtl::parse_tree::fold_one::on<
        g::req_expr, g::req_unary, g::req_mul_expr, g::req_add_expr, g::req_not_expr, g::req_and_expr,
        g::req_dist, g::req_body, g::req_condition, g::req_definition, g::req_name, g::req_string,
        g::req_value_decl, g::req_factor_type, g::req_observed, g::req_declaration_or_end>>;

// The parse tree is well-formed by construction (the grammar guarantees each node's children),
// so the conversion below only dispatches on node types.
class Converter {
 public:
  Converter(std::shared_ptr<const diag::SourceFile> source, size_t base)
      : source_(std::move(source)), base_(base) {}

  // Byte offsets straight from the node's iterators: n.begin()/end() build a pegtl::position,
  // which copies the file name into a std::string (a heap allocation for most paths).
  static size_t Begin(const Node& n) { return n.m_begin.byte; }
  static size_t End(const Node& n) { return n.m_end.byte; }
  ast::Location Loc(const Node& n) const { return ast::Location{source_, base_ + Begin(n)}; }

  // The source text of [begin, end) without the spacing and comments the last token ate.
  // Expressions hold no '#' and no strings, so a '#' on the last line starts a comment.
  std::string Text(size_t begin, size_t end) const {
    std::string s = source_->text().substr(begin, end - begin);
    for (;;) {
      // Every character grammar::ws eats (pegtl::space): a form feed left in an operator's text
      // made it unknown to sema (found by fuzz_ipomdp_sema).
      while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r' ||
                            s.back() == '\v' || s.back() == '\f'))
        s.pop_back();
      size_t line = s.rfind('\n');
      size_t hash = s.find('#', line == std::string::npos ? 0 : line);
      if (hash == std::string::npos) return s;
      s.resize(hash);
    }
  }
  std::string Trimmed(const Node& n) const { return Text(base_ + Begin(n), base_ + End(n)); }

  ast::Name NameOf(const Node& n) const { return ast::Name{std::string(n.string_view()), Loc(n)}; }

  ast::ExprPtr Expr(const Node& n) const {
    // Levels that only wrap one child (every expression passes through each precedence level)
    // are the child's expression: return it before making a node and copying text for them.
    if (n.is_type<g::expr>() || n.is_type<g::condition>()) return Expr(*n.children.at(0));
    if (n.children.size() == 1 && (n.is_type<g::mul_expr>() || n.is_type<g::add_expr>() || n.is_type<g::cmp_expr>() ||
                                   n.is_type<g::and_expr>() || n.is_type<g::or_expr>()))
      return Expr(*n.children[0]);
    auto e = std::make_shared<ast::Expr>();
    e->loc = Loc(n);
    e->begin = Loc(n);
    e->text = Trimmed(n);
    if (n.is_type<g::number>()) {
      e->kind = ast::Expr::Kind::kNumber;
      e->number = std::strtod(std::string(n.string_view()).c_str(), nullptr);
    } else if (n.is_type<g::true_lit>() || n.is_type<g::false_lit>()) {
      e->kind = ast::Expr::Kind::kBool;
      e->boolean = n.is_type<g::true_lit>();
      e->text = e->boolean ? "true" : "false";
    } else if (n.is_type<g::name_ref>() || n.is_type<g::next_ref>()) {
      e->kind = n.is_type<g::name_ref>() ? ast::Expr::Kind::kName : ast::Expr::Kind::kNextName;
      e->name = std::string(n.children.at(0)->string_view());
    } else if (n.is_type<g::call>()) {
      e->kind = ast::Expr::Kind::kCall;
      e->name = std::string(n.children.at(0)->string_view());
      for (size_t i = 1; i < n.children.size(); ++i) e->args.push_back(Expr(*n.children[i]));
    } else if (n.is_type<g::neg>() || n.is_type<g::negation>()) {
      e->kind = ast::Expr::Kind::kUnary;
      e->op = n.is_type<g::neg>() ? "-" : "not";
      e->args.push_back(Expr(*n.children.at(0)));
    } else if (n.is_type<g::mul_expr>() || n.is_type<g::add_expr>() || n.is_type<g::cmp_expr>()) {
      // operand (op operand)*, folded to the left.
      ast::ExprPtr acc = Expr(*n.children.at(0));
      for (size_t i = 1; i + 1 < n.children.size(); i += 2) {
        auto b = std::make_shared<ast::Expr>();
        b->kind = ast::Expr::Kind::kBinary;
        b->loc = Loc(*n.children[i]);  // the operator
        b->begin = Loc(n);
        b->op = Trimmed(*n.children[i]);
        b->args = {acc, Expr(*n.children[i + 1])};
        b->text = Text(base_ + Begin(n), base_ + End(*n.children[i + 1]));
        acc = b;
      }
      return acc;
    } else if (n.is_type<g::and_expr>() || n.is_type<g::or_expr>()) {
      const char* op = n.is_type<g::and_expr>() ? "and" : "or";
      ast::ExprPtr acc = Expr(*n.children.at(0));
      for (size_t i = 1; i < n.children.size(); ++i) {
        auto b = std::make_shared<ast::Expr>();
        b->kind = ast::Expr::Kind::kBinary;
        b->loc = Loc(*n.children[i]);
        b->begin = Loc(n);
        b->op = op;
        b->args = {acc, Expr(*n.children[i])};
        b->text = Text(base_ + Begin(n), base_ + End(*n.children[i]));
        acc = b;
      }
      return acc;
    }
    return e;
  }

  ast::Dist Dist(const Node& n) const {
    // n is a `dist` node with one child: uniform, dist_literal or expr.
    ast::Dist d;
    d.loc = Loc(n);
    const Node& c = *n.children.at(0);
    if (c.is_type<g::uniform>()) {
      d.kind = ast::Dist::Kind::kUniform;
    } else if (c.is_type<g::dist_literal>()) {
      d.kind = ast::Dist::Kind::kLiteral;
      for (const auto& entry : c.children)
        d.entries.push_back({Expr(*entry->children.at(0)), Expr(*entry->children.at(1)), Loc(*entry)});
    } else {
      d.kind = ast::Dist::Kind::kValue;
      d.value = Expr(c);
    }
    return d;
  }

  // A rule_block or a dist node.
  ast::Body Body(const Node& n) const {
    ast::Body b;
    b.loc = Loc(n);
    if (n.is_type<g::rule_block>()) {
      b.is_block = true;
      for (const auto& r : n.children) {
        ast::Rule rule;
        rule.loc = Loc(*r);
        size_t next = 0;
        if (r->is_type<g::when_rule>()) rule.condition = Expr(*r->children.at(next++));
        rule.body = Body(*r->children.at(next));
        b.rules.push_back(std::move(rule));
      }
    } else {
      b.dist = Dist(n);
    }
    return b;
  }

  // A `definition` node: a rule block or '=' dist.
  ast::Body Definition(const Node& n) const { return Body(*n.children.at(0)); }

  // `plans { ... }`: each item at most once.
  diag::Expected<ast::Planner> Planner(const Node& n) const {
    ast::Planner p;
    p.loc = Loc(n);
    std::map<std::string, ast::Location> seen;
    for (const auto& c : n.children) {
      const Node& item = *c;
      const std::string word(item.string_view().substr(0, item.string_view().find_first_of(" \t\r\n{=")));
      if (seen.count(word)) {
        diag::Diagnostic d = diag::Error(Loc(item), "duplicate '" + word + "' in a planner model");
        d.notes.push_back(diag::Note(seen[word], "first given here"));
        return d;
      }
      seen[word] = Loc(item);
      if (item.is_type<g::planner_reward>()) {
        p.reward = Definition(*item.children.at(0));
        p.reward_loc = Loc(item);
      } else if (item.is_type<g::planner_rationality>()) {
        p.rationality = Expr(*item.children.at(0));
      } else if (item.is_type<g::planner_assume>()) {
        p.assume_agent = NameOf(*item.children.at(0));
        p.assume = Dist(*item.children.at(1));
      } else if (item.is_type<g::planner_discount>()) {
        p.discount = Expr(*item.children.at(0));
      } else if (item.is_type<g::planner_observe>()) {
        p.observe_loc = Loc(item);
        for (const auto& o : item.children) p.observes.push_back(NameOf(*o));
      }
    }
    return p;
  }

  ast::ValueDecl Value(const Node& n) const {
    ast::ValueDecl v{NameOf(*n.children.at(0)), std::nullopt};
    if (n.children.size() > 1) v.display = std::string(n.children[1]->string_view());
    return v;
  }

  // Returns an error for the few things the grammar accepts but the file may not repeat.
  std::optional<diag::Diagnostic> Declaration(const Node& n, ast::File& f) const {
    auto duplicate = [&](const char* what, const ast::Location& first) {
      diag::Diagnostic d = diag::Error(Loc(n), std::string("duplicate '") + what + "' declaration");
      d.notes.push_back(diag::Note(first, "first declared here"));
      return d;
    };
    if (n.is_type<g::model_decl>()) {
      if (f.model_name) return duplicate("model", f.model_name->loc);
      f.model_name = NameOf(*n.children.at(0));
    } else if (n.is_type<g::discount_decl>()) {
      if (f.discount) return duplicate("discount", f.discount_loc);
      f.discount = Expr(*n.children.at(0));
      f.discount_loc = Loc(n);
    } else if (n.is_type<g::horizon_decl>()) {
      if (f.horizon) return duplicate("horizon", f.horizon_loc);
      f.horizon = Expr(*n.children.at(0));
      f.horizon_loc = Loc(n);
    } else if (n.is_type<g::param_decl>()) {
      ast::Param p{Loc(n), NameOf(*n.children.at(0)), Expr(*n.children.at(1)), nullptr, nullptr};
      if (n.children.size() > 2) {
        p.lo = Expr(*n.children[2]->children.at(0));
        p.hi = Expr(*n.children[2]->children.at(1));
      }
      f.params.push_back(std::move(p));
    } else if (n.is_type<g::let_decl>()) {
      f.lets.push_back({Loc(n), NameOf(*n.children.at(0)), Expr(*n.children.at(1))});
    } else if (n.is_type<g::state_decl>()) {
      ast::StateFactor s;
      s.loc = Loc(n);
      s.name = NameOf(*n.children.at(0));
      const Node& t = *n.children.at(1);
      if (t.is_type<g::bool_type>()) {
        s.type = ast::StateFactor::Type::kBool;
      } else if (t.is_type<g::enum_type>()) {
        s.type = ast::StateFactor::Type::kEnum;
        for (const auto& v : t.children) s.values.push_back(Value(*v));
      } else {
        s.type = ast::StateFactor::Type::kRange;
        s.lo = Expr(*t.children.at(0));
        s.hi = Expr(*t.children.at(1));
      }
      if (n.children.size() > 2) s.label = std::string(n.children[2]->children.at(0)->string_view());
      f.factors.push_back(std::move(s));
    } else if (n.is_type<g::agent_decl>()) {
      ast::Agent a;
      a.loc = Loc(n);
      a.name = NameOf(*n.children.at(0));
      for (size_t i = 1; i < n.children.size(); ++i) {
        const Node& item = *n.children[i];
        if (item.is_type<g::actions_decl>()) {
          if (!a.actions.empty()) {
            diag::Diagnostic d = diag::Error(Loc(item), "duplicate 'actions' in agent '" + a.name.text + "'");
            d.notes.push_back(diag::Note(a.actions_loc, "first declared here"));
            return d;
          }
          a.actions_loc = Loc(item);
          for (const auto& v : item.children) a.actions.push_back(Value(*v));
        } else {
          ast::AgentModel m;
          m.loc = Loc(item);
          m.name = NameOf(*item.children.at(0));
          size_t next = 1;
          if (item.children.at(next)->is_type<g::model_prior>())
            m.prior = Expr(*item.children[next++]->children.at(0));
          const Node& def = *item.children.at(next);
          if (def.is_type<g::planner>()) {
            auto planner = Planner(def);
            if (!planner) return planner.error();
            m.planner = std::move(*planner);
          } else {
            m.policy = Definition(def);
          }
          a.models.push_back(std::move(m));
        }
      }
      f.agents.push_back(std::move(a));
    } else if (n.is_type<g::transition_decl>()) {
      f.transitions.push_back({Loc(n), NameOf(*n.children.at(0)), Definition(*n.children.at(1))});
    } else if (n.is_type<g::observe_decl>()) {
      const Node& o = *n.children.at(0);
      if (o.is_type<g::noisy_observe>()) {
        f.observes.push_back(
            {Loc(n), NameOf(*o.children.at(0)), NameOf(*o.children.at(1)), Definition(*o.children.at(2))});
      } else {
        for (const auto& c : o.children) f.observes.push_back({Loc(*c), NameOf(*c), std::nullopt, {}});
      }
    } else if (n.is_type<g::reward_decl>()) {
      bool cost = n.children.at(0)->string_view().substr(0, 4) == "cost";
      f.rewards.push_back({Loc(n), cost, NameOf(*n.children.at(1)), Definition(*n.children.at(2))});
    } else if (n.is_type<g::start_decl>()) {
      f.starts.push_back({Loc(n), NameOf(*n.children.at(0)), Dist(*n.children.at(1))});
    }
    return std::nullopt;
  }

 private:
  std::shared_ptr<const diag::SourceFile> source_;
  size_t base_;  ///< offset of the parsed text in the file (a UTF-8 byte-order mark is skipped)
};

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdent(char c) { return IsDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

// The '{' left open at `offset` (the innermost), or npos. Comments and strings hold no braces.
size_t OpenBrace(const std::string& text, size_t offset) {
  std::vector<size_t> open;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    char c = text[i];
    if (c == '#') {
      while (i < offset && text[i] != '\n') ++i;
    } else if (c == '"') {
      for (++i; i < offset && text[i] != '"' && text[i] != '\n';) ++i;
    } else if (c == '{') {
      open.push_back(i);
    } else if (c == '}' && !open.empty()) {
      open.pop_back();
    }
  }
  return open.empty() ? std::string::npos : open.back();
}

// What a '{' opens, as written before it on its line (or on the line above when it starts its
// own): "agent robot", "transition fatigue", "when robot == assist ->".
std::string BlockName(const std::string& text, size_t brace) {
  size_t end = brace;
  while (true) {
    size_t begin = text.rfind('\n', end == 0 ? 0 : end - 1);
    begin = begin == std::string::npos || begin >= end ? 0 : begin + 1;
    std::string line = text.substr(begin, end - begin);
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
    if (a != std::string::npos) {
      line = line.substr(a, b - a + 1);
      return line.size() > 48 ? "..." + line.substr(line.size() - 45) : line;
    }
    if (begin == 0) return "";
    end = begin - 1;
  }
}

// A syntax error, made specific where the grammar's message alone misleads: a number written
// without its leading digit (".9"), and a declaration reached while a block is still open
// (a missing '}' is found only at the next declaration: the message names the open block).
diag::Diagnostic SyntaxError(const std::shared_ptr<const diag::SourceFile>& source, size_t offset,
                             std::string message) {
  const std::string& text = source->text();
  if (offset + 1 < text.size() && text[offset] == '.' && IsDigit(text[offset + 1]) &&
      (offset == 0 || !IsIdent(text[offset - 1]))) {
    size_t end = offset + 1;
    while (end < text.size() && IsDigit(text[end])) ++end;
    size_t exp = end + (end < text.size() && (text[end] == 'e' || text[end] == 'E') ? 1 : 0);
    if (exp > end && exp < text.size() && (text[exp] == '+' || text[exp] == '-')) ++exp;
    if (exp > end && exp < text.size() && IsDigit(text[exp])) {
      end = exp;
      while (end < text.size() && IsDigit(text[end])) ++end;
    }
    return diag::Error(diag::Location{source, offset},
                       "a number needs a digit before its decimal point: write 0" +
                           text.substr(offset, end - offset));
  }
  static const char* const kDeclarationKeywords[] = {"model", "discount", "horizon", "param",
                                                     "let",   "state",    "agent",   "transition",
                                                     "observe", "reward", "cost",    "start"};
  size_t word_end = offset;
  while (word_end < text.size() && IsIdent(text[word_end])) ++word_end;
  const std::string word = text.substr(offset, word_end - offset);
  bool at_declaration = false;
  for (const char* k : kDeclarationKeywords) at_declaration = at_declaration || word == k;
  const size_t brace = at_declaration ? OpenBrace(text, offset) : std::string::npos;
  diag::Diagnostic d = diag::Error(diag::Location{source, offset}, std::move(message));
  if (brace != std::string::npos) {
    const std::string name = BlockName(text, brace);
    d.message += name.empty() ? "; the '{' above is not closed"
                              : "; the '{' of '" + name + "' is not closed";
    d.notes.push_back(diag::Note(diag::Location{source, brace}, "the block opened here"));
  }
  return d;
}

}  // namespace

diag::Expected<ast::File> Parse(std::shared_ptr<const diag::SourceFile> source) {
  const std::string& text = source->text();
  if (text.find('\0') != std::string::npos) {
    size_t at = text.find('\0');
    return diag::Error(diag::Location{source, at}, "this is not a text file (it has a NUL byte)");
  }
  // The grammar recurses on nesting: bound it so that no input can exhaust the stack.
  {
    constexpr int kMaxDepth = 200;
    int depth = 0, unary_run = 0;
    for (size_t i = 0; i < text.size(); ++i) {
      char c = text[i];
      if (c == '#') {
        while (i < text.size() && text[i] != '\n') ++i;
        continue;
      }
      if (c == '(' || c == '{' || c == '[') ++depth;
      if (c == ')' || c == '}' || c == ']') --depth;
      // Chains of prefix operators (- - - x, not not x) recurse too.
      if (c == '-')
        ++unary_run;
      else if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
        unary_run = 0;
      if (depth > kMaxDepth || unary_run > kMaxDepth)
        return diag::Error(diag::Location{source, i},
                           "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    }
  }
  const size_t base = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  pegtl::memory_input<> in(text.data() + base, text.size() - base, source->name());
  NodePool pool;  // declared before `root`: every node is gone before the pool
  std::unique_ptr<Node> root;
  try {
    root = pegtl::parse_tree::parse<g::file, Node, Selector, pegtl::nothing, g::Control>(in);
  } catch (const pegtl::parse_error& e) {
    size_t offset = base + (e.positions().empty() ? 0 : e.positions().front().byte);
    return SyntaxError(source, offset, std::string(e.message()));
  }
  if (!root) return diag::Error(diag::Location{source, 0}, "expected a declaration");
  Converter conv(source, base);
  ast::File file;
  file.source = source;
  for (const auto& decl : root->children)
    if (auto err = conv.Declaration(*decl, file)) return *err;
  return file;
}

}  // namespace ipomdpc::parse::ipomdp
