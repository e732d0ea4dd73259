// The expression compiler of Resolve: ast -> typed CExpr / CBody (expr_compiler.hpp).

#include "sema/expr_compiler.hpp"

#include <cmath>

#include "sema/eval.hpp"

namespace ipomdpc::sema {

void Fail(const ast::Location& loc, std::string message) { throw ResolveError{diag::Error(loc, std::move(message))}; }

void FailWithNote(const ast::Location& loc, std::string message, const ast::Location& note_loc, std::string note) {
  diag::Diagnostic d = diag::Error(loc, std::move(message));
  d.notes.push_back(diag::Note(note_loc, std::move(note)));
  throw ResolveError{std::move(d)};
}

void FailUnknown(const ast::Name& n, const char* what, const std::vector<std::string>& candidates) {
  std::string msg = std::string("unknown ") + what + " '" + n.text + "'";
  std::string hint = diag::DidYouMean(n.text, candidates);
  if (!hint.empty()) msg += "; " + hint;
  Fail(n.loc, msg);
}

bool IsIntegral(double v) { return std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15; }

int Scope::ComponentByName(const std::string& name) const {
  for (size_t i = 0; i < program.comps.size(); ++i)
    if (program.comps[i].kind != Component::kModel && program.comps[i].kind != Component::kHumanNode &&
        program.comps[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Scope::ComponentNames() const {
  std::vector<std::string> v;
  for (const auto& c : program.comps)
    if (c.kind != Component::kModel && c.kind != Component::kHumanNode) v.push_back(c.name);
  return v;
}

std::vector<std::string> Scope::AllNames() const {
  std::vector<std::string> names;
  for (const auto& [k, v] : globals) names.push_back(k);
  for (const auto& s : program.enum_sets)
    for (const auto& i : s.idents) names.push_back(i);
  return names;
}

std::string Scope::TypeName(const Type& t) const {
  switch (t.kind) {
    case Type::kBool: return "bool";
    case Type::kInt: return "int";
    case Type::kReal: return "real";
    case Type::kEnum: return program.enum_sets[t.enum_set].what;
  }
  return "";
}

namespace {

const char* CtxWhat(Ctx c) {
  switch (c) {
    case Ctx::kConst: return "a constant";
    case Ctx::kDynamics: return "a transition or policy";
    case Ctx::kObserve: return "an observation";
    case Ctx::kReward: return "a reward";
  }
  return "";
}

CExpr Const(double v, Type t) {
  CExpr c;
  c.op = CExpr::kConst;
  c.value = v;
  c.type = t;
  return c;
}

}  // namespace

// target: the component whose values the distributions range over; -1 for a reward (numbers).
CBody ExprCompiler::CompileBody(const ast::Body& b, Ctx ctx, int target, bool reward) {
  CBody out;
  out.loc = b.loc;
  out.is_block = b.is_block;
  if (b.is_block) {
    const ast::Rule* otherwise = nullptr;
    for (const auto& r : b.rules) {
      CRule cr;
      cr.loc = r.loc;
      if (r.condition) {
        if (otherwise) FailWithNote(r.loc, "a case after 'otherwise' can never apply", otherwise->loc, "'otherwise' is here");
        CExpr c = Compile(*r.condition, ctx, nullptr);
        if (c.type.kind != Type::kBool)
          Fail(r.condition->begin, "a condition must be a bool, not " + s_.TypeName(c.type));
        cr.condition_text = r.condition->text;
        out.uses_next = out.uses_next || c.uses_next;
        cr.condition = std::move(c);
      } else {
        if (otherwise) FailWithNote(r.loc, "a second 'otherwise'", otherwise->loc, "the first one is here");
        otherwise = &r;
      }
      cr.body.push_back(CompileBody(r.body, ctx, target, reward));
      out.uses_next = out.uses_next || cr.body[0].uses_next;
      out.rules.push_back(std::move(cr));
    }
    return out;
  }
  const ast::Dist& d = b.dist;
  out.dist.loc = d.loc;
  if (reward) {
    if (d.kind != ast::Dist::Kind::kValue)
      Fail(d.loc, "a reward or cost is a number, not a distribution");
    CExpr v = Compile(*d.value, ctx, nullptr);
    if (!v.type.numeric()) Fail(d.value->loc, "a reward or cost must be a number, not " + s_.TypeName(v.type));
    out.uses_next = v.uses_next;
    out.dist.kind = CDist::kValue;
    out.dist.value = std::move(v);
    out.dist.value_loc = d.value->begin;
    return out;
  }
  const Component& tc = s_.program.comps[target];
  switch (d.kind) {
    case ast::Dist::Kind::kUniform:
      out.dist.kind = CDist::kUniform;
      break;
    case ast::Dist::Kind::kValue:
      out.dist.kind = CDist::kValue;
      out.dist.value = CompileValue(*d.value, ctx, tc);
      out.dist.value_loc = d.value->begin;
      out.uses_next = out.dist.value.uses_next;
      break;
    case ast::Dist::Kind::kLiteral:
      out.dist.kind = CDist::kLiteral;
      for (const auto& e : d.entries) {
        CDist::Entry ce;
        ce.value = CompileValue(*e.value, ctx, tc);
        ce.probability = Compile(*e.probability, ctx, nullptr);
        if (!ce.probability.type.numeric())
          Fail(e.probability->loc, "a probability must be a number, not " + s_.TypeName(ce.probability.type));
        ce.value_loc = e.value->begin;
        ce.loc = e.probability->begin;
        out.uses_next = out.uses_next || ce.value.uses_next || ce.probability.uses_next;
        out.dist.entries.push_back(std::move(ce));
      }
      break;
  }
  return out;
}

// A value of component `tc` (a distribution's outcome).
CExpr ExprCompiler::CompileValue(const ast::Expr& e, Ctx ctx, const Component& tc) {
  const Component* saved = target_;
  target_ = &tc;
  CExpr v = Compile(e, ctx, &tc.type);
  target_ = saved;
  bool ok = v.type == tc.type || (tc.type.kind == Type::kInt && v.type.kind == Type::kInt);
  if (!ok) {
    std::string want = tc.type.kind == Type::kInt ? "an integer" : s_.TypeName(tc.type);
    Fail(e.begin, "'" + tc.name + "' takes " + want + ", not " + s_.TypeName(v.type) + " ('" + e.text + "')");
  }
  return v;
}

bool ExprCompiler::IsVariable(const ast::Expr& e) const {
  if (e.kind != ast::Expr::Kind::kName) return true;
  return s_.params.count(e.name) || s_.lets.count(e.name) || s_.ComponentByName(e.name) >= 0 || e.name == s_.program.robot_name;
}

void ExprCompiler::CheckCtxState(const ast::Expr& e, Ctx ctx) {
  if (ctx == Ctx::kConst)
    Fail(e.loc, "'" + e.name + "' changes with the state; " + CtxWhat(ctx) + " cannot depend on it");
}

CExpr ExprCompiler::Compile(const ast::Expr& e, Ctx ctx, const Type* hint) {
  using K = ast::Expr::Kind;
  switch (e.kind) {
    case K::kNumber:
      return Const(e.number, Type{IsIntegral(e.number) && e.text.find_first_of(".eE") == std::string::npos
                                      ? Type::kInt
                                      : Type::kReal});
    case K::kBool:
      return Const(e.boolean ? 1 : 0, Type{Type::kBool});
    case K::kName:
      return CompileName(e, ctx, hint);
    case K::kNextName: {
      int c = s_.ComponentByName(e.name);
      if (c < 0) FailUnknown({e.name, e.loc}, "state factor", s_.ComponentNames());
      if (ctx != Ctx::kReward)
        Fail(e.loc, "'" + e.name + "'' (the value after the transition) can only be used in a reward or cost");
      CExpr x;
      x.op = CExpr::kNext;
      x.slot = c;
      x.value = s_.program.comps[c].lo;
      x.type = s_.program.comps[c].type;
      x.uses_next = true;
      return x;
    }
    case K::kCall:
      return CompileCall(e, ctx, hint);
    case K::kUnary: {
      CExpr a = Compile(*e.args[0], ctx, nullptr);
      CExpr x;
      x.uses_next = a.uses_next;
      if (e.op == "-") {
        if (!a.type.numeric()) Fail(e.loc, "'-' needs a number, not " + s_.TypeName(a.type));
        x.op = CExpr::kNeg;
        x.type = a.type;
      } else {
        if (a.type.kind != Type::kBool) Fail(e.loc, "'not' needs a bool, not " + s_.TypeName(a.type));
        x.op = CExpr::kNot;
        x.type = Type{Type::kBool};
      }
      x.args.push_back(std::move(a));
      return Fold(std::move(x));
    }
    case K::kBinary:
      return CompileBinary(e, ctx);
  }
  Fail(e.loc, "internal: unknown expression");
}

CExpr ExprCompiler::Fold(CExpr x) {
  for (const auto& a : x.args)
    if (a.op != CExpr::kConst) return x;
  return Const(Eval(x, Env{}), x.type);
}

CExpr ExprCompiler::CompileName(const ast::Expr& e, Ctx ctx, const Type* hint) {
  if (auto it = s_.params.find(e.name); it != s_.params.end()) {
    it->second.used = true;
    return Const(it->second.value, it->second.type);
  }
  if (auto it = s_.lets.find(e.name); it != s_.lets.end()) {
    Scope::Let& l = it->second;
    if (l.compiling) Fail(e.loc, "'" + e.name + "' is defined in terms of itself");
    l.used = true;
    l.compiling = true;
    CExpr v = Compile(*l.decl->value, ctx, hint);
    l.compiling = false;
    return v;
  }
  for (const auto& prm : s_.file.params)
    if (prm.name.text == e.name) Fail(e.loc, "parameter '" + e.name + "' is used before its declaration");
  int c = s_.ComponentByName(e.name);
  if (c >= 0) {
    CheckCtxState(e, ctx);
    CExpr x;
    x.op = CExpr::kCur;
    x.slot = c;
    x.value = s_.program.comps[c].lo;
    x.type = s_.program.comps[c].type;
    return x;
  }
  if (!s_.program.robot_name.empty() && e.name == s_.program.robot_name) {
    if (s_.robot_action_forbidden) Fail(e.loc, s_.robot_action_forbidden);
    CheckCtxState(e, ctx);
    CExpr x;
    x.op = CExpr::kAction;
    x.type = Type{Type::kEnum, s_.robot_set};
    return x;
  }
  if (hint && hint->kind == Type::kEnum) {
    const auto& ids = s_.program.enum_sets[hint->enum_set].idents;
    for (size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == e.name) return Const(static_cast<double>(i), *hint);
  }
  std::vector<std::pair<int, int>> found;
  for (size_t s = 0; s < s_.program.enum_sets.size(); ++s)
    for (size_t i = 0; i < s_.program.enum_sets[s].idents.size(); ++i)
      if (s_.program.enum_sets[s].idents[i] == e.name) found.push_back({static_cast<int>(s), static_cast<int>(i)});
  if (found.size() == 1) return Const(found[0].second, Type{Type::kEnum, found[0].first});
  if (found.size() > 1)
    Fail(e.loc, "'" + e.name + "' is ambiguous: a " + s_.program.enum_sets[found[0].first].what + " and a " +
                    s_.program.enum_sets[found[1].first].what + "; compare it with a factor to say which");
  FailUnknown({e.name, e.loc}, "name", s_.AllNames());
}

CExpr ExprCompiler::CompileBinary(const ast::Expr& e, Ctx ctx) {
  const ast::Expr& l = *e.args[0];
  const ast::Expr& r = *e.args[1];
  static const std::map<std::string, CExpr::Op> kOps = {
      {"+", CExpr::kAdd}, {"-", CExpr::kSub}, {"*", CExpr::kMul}, {"/", CExpr::kDiv},
      {"==", CExpr::kEq}, {"!=", CExpr::kNe}, {"<", CExpr::kLt},  {"<=", CExpr::kLe},
      {">", CExpr::kGt},  {">=", CExpr::kGe}, {"and", CExpr::kAnd}, {"or", CExpr::kOr}};
  CExpr x;
  x.op = kOps.at(e.op);
  CExpr a, b;
  if (x.op == CExpr::kEq || x.op == CExpr::kNe) {
    // An enumeration value takes its type from the other side: `tiger == left`.
    if (!IsVariable(l) && IsVariable(r)) {
      b = Compile(r, ctx, nullptr);
      a = Compile(l, ctx, &b.type);
    } else {
      a = Compile(l, ctx, nullptr);
      b = Compile(r, ctx, &a.type);
    }
    bool ok = (a.type.numeric() && b.type.numeric()) || a.type == b.type;
    if (!ok)
      Fail(e.loc, "cannot compare '" + l.text + "' (" + s_.TypeName(a.type) + ") with '" + r.text + "' (" +
                      s_.TypeName(b.type) + ")");
    x.type = Type{Type::kBool};
  } else {
    a = Compile(l, ctx, nullptr);
    b = Compile(r, ctx, nullptr);
    if (x.op == CExpr::kAnd || x.op == CExpr::kOr) {
      for (const CExpr* s : {&a, &b})
        if (s->type.kind != Type::kBool)
          Fail(e.loc, "'" + e.op + "' needs bools, not " + s_.TypeName(s->type) + " ('" + (s == &a ? l.text : r.text) + "')");
      x.type = Type{Type::kBool};
    } else {
      for (const CExpr* s : {&a, &b})
        if (!s->type.numeric())
          Fail(e.loc, "'" + e.op + "' needs numbers, not " + s_.TypeName(s->type) + " ('" + (s == &a ? l.text : r.text) + "')");
      bool cmp = x.op == CExpr::kLt || x.op == CExpr::kLe || x.op == CExpr::kGt || x.op == CExpr::kGe;
      if (cmp) x.type = Type{Type::kBool};
      else if (x.op == CExpr::kDiv) x.type = Type{Type::kReal};
      else x.type = Type{a.type.kind == Type::kInt && b.type.kind == Type::kInt ? Type::kInt : Type::kReal};
    }
  }
  x.uses_next = a.uses_next || b.uses_next;
  x.args.push_back(std::move(a));
  x.args.push_back(std::move(b));
  return Fold(std::move(x));
}

CExpr ExprCompiler::CompileCall(const ast::Expr& e, Ctx ctx, const Type* hint) {
  static const std::vector<std::string> kFunctions = {"abs", "clamp", "if", "max", "min"};
  CExpr x;
  auto arity = [&](size_t lo, size_t hi) {
    if (e.args.size() < lo || e.args.size() > hi)
      Fail(e.loc, "'" + e.name + "' takes " +
                      (lo == hi ? std::to_string(lo) : std::to_string(lo) + (hi > 100 ? " or more" : " to " + std::to_string(hi))) +
                      " arguments, not " + std::to_string(e.args.size()));
  };
  auto numeric_args = [&]() {
    bool all_int = true;
    for (const auto& a : e.args) {
      CExpr c = Compile(*a, ctx, nullptr);
      if (!c.type.numeric()) Fail(a->loc, "'" + e.name + "' needs numbers, not " + s_.TypeName(c.type));
      all_int = all_int && c.type.kind == Type::kInt;
      x.uses_next = x.uses_next || c.uses_next;
      x.args.push_back(std::move(c));
    }
    return all_int;
  };
  if (e.name == "min" || e.name == "max") {
    arity(2, 1000);
    x.op = e.name == "min" ? CExpr::kMin : CExpr::kMax;
    x.type = Type{numeric_args() ? Type::kInt : Type::kReal};
  } else if (e.name == "abs") {
    arity(1, 1);
    x.op = CExpr::kAbs;
    x.type = Type{numeric_args() ? Type::kInt : Type::kReal};
  } else if (e.name == "clamp") {
    arity(1, 3);
    x.op = CExpr::kClamp;
    if (e.args.size() == 1) {
      if (!target_ || target_->type.kind != Type::kInt)
        Fail(e.loc, "clamp(x) saturates to the range of an integer factor, so it must be the outcome of a "
                    "distribution over one; elsewhere write clamp(x, lo, hi)");
      numeric_args();
      x.args.push_back(Const(target_->lo, Type{Type::kInt}));
      x.args.push_back(Const(target_->lo + target_->size() - 1, Type{Type::kInt}));
      x.type = Type{x.args[0].type.kind};
    } else {
      if (e.args.size() != 3) Fail(e.loc, "clamp takes 1 argument (the factor's range) or 3 (x, lo, hi)");
      x.type = Type{numeric_args() ? Type::kInt : Type::kReal};
    }
  } else if (e.name == "if") {
    arity(3, 3);
    x.op = CExpr::kIf;
    CExpr c = Compile(*e.args[0], ctx, nullptr);
    if (c.type.kind != Type::kBool) Fail(e.args[0]->loc, "the condition of 'if' must be a bool, not " + s_.TypeName(c.type));
    CExpr a = Compile(*e.args[1], ctx, hint);
    CExpr b = Compile(*e.args[2], ctx, hint ? hint : &a.type);
    if (a.type.numeric() && b.type.numeric())
      x.type = Type{a.type.kind == Type::kInt && b.type.kind == Type::kInt ? Type::kInt : Type::kReal};
    else if (a.type == b.type)
      x.type = a.type;
    else
      Fail(e.loc, "the two branches of 'if' have different types: " + s_.TypeName(a.type) + " and " + s_.TypeName(b.type));
    x.uses_next = c.uses_next || a.uses_next || b.uses_next;
    x.args.push_back(std::move(c));
    x.args.push_back(std::move(a));
    x.args.push_back(std::move(b));
  } else {
    std::string msg = "unknown function '" + e.name + "'";
    std::string hintmsg = diag::DidYouMean(e.name, kFunctions);
    msg += hintmsg.empty() ? " (there are abs, clamp, if, max and min)" : "; " + hintmsg;
    Fail(e.loc, msg);
  }
  return Fold(std::move(x));
}

}  // namespace ipomdpc::sema
