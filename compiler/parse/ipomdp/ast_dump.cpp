#include "parse/ipomdp/ast_dump.hpp"

namespace ipomdpc::parse::ipomdp {

namespace {

std::string Expr(const ast::Expr& e) {
  using K = ast::Expr::Kind;
  switch (e.kind) {
    case K::kNumber: return e.text;
    case K::kBool: return e.boolean ? "true" : "false";
    case K::kName: return e.name;
    case K::kNextName: return e.name + "'";
    case K::kCall: {
      std::string s = e.name + "(";
      for (size_t i = 0; i < e.args.size(); ++i) s += (i ? ", " : "") + Expr(*e.args[i]);
      return s + ")";
    }
    case K::kUnary: return "(" + e.op + (e.op == "-" ? "" : " ") + Expr(*e.args[0]) + ")";
    case K::kBinary: return "(" + Expr(*e.args[0]) + " " + e.op + " " + Expr(*e.args[1]) + ")";
  }
  return "?";
}

std::string Opt(const ast::ExprPtr& e) { return e ? Expr(*e) : std::string("?"); }

std::string Dist(const ast::Dist& d) {
  switch (d.kind) {
    case ast::Dist::Kind::kUniform: return "uniform";
    case ast::Dist::Kind::kValue: return Opt(d.value);
    case ast::Dist::Kind::kLiteral: {
      std::string s = "{";
      for (size_t i = 0; i < d.entries.size(); ++i)
        s += (i ? ", " : "") + Opt(d.entries[i].value) + ": " + Opt(d.entries[i].probability);
      return s + "}";
    }
  }
  return "?";
}

std::string Value(const ast::ValueDecl& v) { return v.name.text + (v.display ? " as \"" + *v.display + "\"" : ""); }

// `head = dist` (a case: `when c -> dist`), or `head` and one indented line per case.
void Body(std::string& out, const std::string& head, const ast::Body& b, const std::string& indent) {
  if (!b.is_block) {
    const bool is_case = head.size() >= 2 && head.compare(head.size() - 2, 2, "->") == 0;
    out += indent + head + (is_case ? " " : " = ") + Dist(b.dist) + "\n";
    return;
  }
  out += indent + head + "\n";
  for (const auto& r : b.rules)
    Body(out, r.condition ? "when " + Expr(*r.condition) + " ->" : std::string("otherwise ->"), r.body, indent + "  ");
}

}  // namespace

std::string DumpAst(const ast::File& f) {
  std::string out = "ipomdpc-ast 1\n";
  if (f.model_name) out += "model " + f.model_name->text + "\n";
  if (f.discount) out += "discount " + Expr(*f.discount) + "\n";
  if (f.horizon) out += "horizon " + Expr(*f.horizon) + "\n";
  for (const auto& p : f.params)
    out += "param " + p.name.text + " = " + Opt(p.value) + (p.lo ? " in [" + Opt(p.lo) + ", " + Opt(p.hi) + "]" : "") +
           "\n";
  for (const auto& l : f.lets) out += "let " + l.name.text + " = " + Opt(l.value) + "\n";
  for (const auto& s : f.factors) {
    out += "state " + s.name.text + ": ";
    switch (s.type) {
      case ast::StateFactor::Type::kBool: out += "bool"; break;
      case ast::StateFactor::Type::kRange: out += Opt(s.lo) + ".." + Opt(s.hi); break;
      case ast::StateFactor::Type::kEnum: {
        out += "{";
        for (size_t i = 0; i < s.values.size(); ++i) out += (i ? ", " : "") + Value(s.values[i]);
        out += "}";
        break;
      }
    }
    if (s.label) out += " label \"" + *s.label + "\"";
    out += "\n";
  }
  for (const auto& a : f.agents) {
    out += "agent " + a.name.text + " actions {";
    for (size_t i = 0; i < a.actions.size(); ++i) out += (i ? ", " : "") + Value(a.actions[i]);
    out += "}\n";
    for (const auto& m : a.models) {
      const std::string head = "model " + m.name.text + (m.prior ? " prior " + Expr(*m.prior) : "");
      if (!m.planner) {
        Body(out, head, m.policy, "  ");
        continue;
      }
      const ast::Planner& p = *m.planner;
      out += "  " + head + " plans\n";
      if (p.reward) Body(out, "reward", *p.reward, "    ");
      if (p.rationality) out += "    rationality " + Expr(*p.rationality) + "\n";
      if (p.assume) out += "    assume " + p.assume_agent->text + " = " + Dist(*p.assume) + "\n";
      if (p.discount) out += "    discount " + Expr(*p.discount) + "\n";
      if (!p.observes.empty()) {
        out += "    observe";
        for (size_t i = 0; i < p.observes.size(); ++i) out += (i ? ", " : " ") + p.observes[i].text;
        out += "\n";
      }
    }
  }
  for (const auto& t : f.transitions) Body(out, "transition " + t.factor.text, t.body, "");
  for (const auto& o : f.observes) {
    if (o.of)
      Body(out, "observe " + o.name.text + " of " + o.of->text, o.body, "");
    else
      out += "observe " + o.name.text + "\n";
  }
  for (const auto& r : f.rewards) Body(out, std::string(r.is_cost ? "cost " : "reward ") + r.name.text, r.body, "");
  for (const auto& s : f.starts) out += "start " + s.target.text + " = " + Dist(s.dist) + "\n";
  return out;
}

}  // namespace ipomdpc::parse::ipomdp
