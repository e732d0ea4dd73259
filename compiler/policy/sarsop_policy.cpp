#include "policy/sarsop_policy.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

#include "parse/pomdpx/xml_text.hpp"

namespace ipomdpc::policy {

namespace {

namespace xml = parse::xml;

struct Failure {
  size_t offset;
  std::string message;
};

class Reader {
 public:
  Reader(const std::shared_ptr<const diag::SourceFile>& file, const ir::Model& m)
      : file_(file), text_(file->text()), m_(m) {}

  diag::Expected<core::ValueFunction> Run() {
    try {
      return Read();
    } catch (const Failure& f) {
      return diag::Error(f.offset == xml::kNoOffset ? diag::Location{} : diag::Location{file_, f.offset}, f.message);
    }
  }

 private:
  [[noreturn]] static void Fail(size_t at, std::string m) { throw Failure{at, std::move(m)}; }

  int64_t IntAttr(const pugi::xml_node& e, const char* name, int64_t lo, int64_t hi, const char* what) const {
    pugi::xml_attribute a = e.attribute(name);
    if (!a) Fail(xml::At(text_, e), "<" + std::string(e.name()) + "> needs the attribute " + name);
    const std::string_view v = a.value();
    int64_t x = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size())
      Fail(xml::AttrAt(text_, e, name), std::string(name) + " is '" + std::string(v) + "': expected a whole number");
    if (x < lo || x > hi)
      Fail(xml::AttrAt(text_, e, name), std::string(name) + " " + std::to_string(x) + " " + what);
    return x;
  }
  std::vector<xml::Token> Tokens(const pugi::xml_node& e) const {
    pugi::xml_node bad;
    auto t = xml::Tokens(text_, e, &bad);
    if (bad) Fail(xml::At(text_, bad), "unexpected element <" + std::string(bad.name()) + "> in <" + e.name() + ">");
    return t;
  }
  double Number(const xml::Token& t) const {
    std::string_view s = t.text;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
      Fail(t.offset, "expected a number, found '" + std::string(t.text) + "'");
    return v;
  }

  core::ValueFunction Read() {
    if (auto err = xml::Load(doc_, text_)) Fail(err->first, err->second + " (a SARSOP .policy is XML)");
    if (auto err = xml::CheckOneRoot(text_, doc_)) Fail(err->first, err->second);
    const pugi::xml_node root = doc_.document_element();
    if (std::strcmp(root.name(), "Policy") != 0)
      Fail(xml::At(text_, root), "expected the root element <Policy> of a SARSOP .policy, found <" +
                                     std::string(root.name()) + ">");
    if (pugi::xml_attribute t = root.attribute("type"); t && std::strcmp(t.value(), "value") != 0)
      Fail(xml::AttrAt(text_, root, "type"), "policy type '" + std::string(t.value()) + "': ipomdpc reads type=\"value\"");
    pugi::xml_node av;
    for (pugi::xml_node c = root.first_child(); c; c = c.next_sibling()) {
      if (c.type() != pugi::node_element) continue;
      if (std::strcmp(c.name(), "AlphaVector") != 0 || av)
        Fail(xml::At(text_, c), "unexpected element <" + std::string(c.name()) + "> in <Policy>: expected one <AlphaVector>");
      av = c;
    }
    if (!av) Fail(xml::At(text_, root), "<Policy> has no <AlphaVector>");
    const int64_t S = m_.num_states(), A = m_.num_actions();
    const int64_t nobs = IntAttr(av, "numObsValue", 1, 1 << 30, "must be at least 1");
    if (nobs != 1)
      Fail(xml::AttrAt(text_, av, "numObsValue"),
           "numObsValue " + std::to_string(nobs) +
               ": this is a MOMDP policy (of a POMDPX model with fully observable variables), which ipomdpc does not "
               "read; solve a model without fullyObs variables");
    const int64_t len = IntAttr(av, "vectorLength", 0, 1 << 30, "");
    if (len != S)
      Fail(xml::AttrAt(text_, av, "vectorLength"), "vectorLength " + std::to_string(len) + " does not match the model's " +
                                                       std::to_string(S) + " states");
    const int64_t declared = IntAttr(av, "numVectors", 0, int64_t{1} << 40, "");
    core::ValueFunction vf;
    vf.closed = false;
    for (pugi::xml_node v = av.first_child(); v; v = v.next_sibling()) {
      if (v.type() == pugi::node_pcdata) Fail(xml::TextAt(text_, v), "unexpected text in <AlphaVector>");
      if (v.type() != pugi::node_element) continue;
      const std::string_view tag = v.name();
      if (tag != "Vector" && tag != "SparseVector")
        Fail(xml::At(text_, v), "unexpected element <" + std::string(tag) + "> in <AlphaVector>: expected <Vector> or <SparseVector>");
      core::AlphaVector a;
      a.action = static_cast<int>(IntAttr(v, "action", 0, A - 1,
                                          ("is out of range: the model has " + std::to_string(A) + " actions").c_str()));
      IntAttr(v, "obsValue", 0, 0, "is out of range: numObsValue is 1");
      a.values = Eigen::VectorXd::Zero(S);
      if (tag == "Vector") {
        const auto t = Tokens(v);
        if (static_cast<int64_t>(t.size()) != S)
          Fail(static_cast<int64_t>(t.size()) > S ? t[static_cast<size_t>(S)].offset : xml::TextAt(text_, v),
               "this <Vector> has " + std::to_string(t.size()) + " number(s), expected vectorLength " + std::to_string(S));
        for (int64_t s = 0; s < S; ++s) a.values(s) = Number(t[static_cast<size_t>(s)]);
      } else {
        for (pugi::xml_node e = v.first_child(); e; e = e.next_sibling()) {
          if (e.type() != pugi::node_element) continue;
          if (std::strcmp(e.name(), "Entry") != 0)
            Fail(xml::At(text_, e), "unexpected element <" + std::string(e.name()) + "> in <SparseVector>: expected <Entry>");
          const auto t = Tokens(e);
          if (t.size() != 2) Fail(t.size() > 2 ? t[2].offset : xml::At(text_, e), "an <Entry> holds a state index and a value");
          int64_t s = -1;
          const auto r = std::from_chars(t[0].text.data(), t[0].text.data() + t[0].text.size(), s);
          if (r.ec != std::errc() || r.ptr != t[0].text.data() + t[0].text.size() || s < 0 || s >= S)
            Fail(t[0].offset, "state index '" + std::string(t[0].text) + "' is out of range: the model has " +
                                  std::to_string(S) + " states");
          a.values(s) = Number(t[1]);
        }
      }
      vf.vectors.push_back(std::move(a));
    }
    if (static_cast<int64_t>(vf.vectors.size()) != declared)
      Fail(xml::AttrAt(text_, av, "numVectors"), "numVectors is " + std::to_string(declared) + " but the file holds " +
                                                     std::to_string(vf.vectors.size()) + " vectors");
    if (vf.vectors.empty()) Fail(xml::At(text_, av), "the policy has no vectors");
    return vf;
  }

  std::shared_ptr<const diag::SourceFile> file_;
  const std::string& text_;
  const ir::Model& m_;
  pugi::xml_document doc_;
};

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

}  // namespace

diag::Expected<core::ValueFunction> ReadSarsopPolicy(const std::shared_ptr<const diag::SourceFile>& file,
                                                      const ir::Model& m) {
  return Reader(file, m).Run();
}

std::string WriteSarsopPolicy(const core::ValueFunction& vf, const ir::Model& m) {
  std::string out = "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<Policy version=\"0.1\" type=\"value\" model=\"" +
                    Escape(m.name) + "\">\n";
  out += "<AlphaVector vectorLength=\"" + std::to_string(m.num_states()) + "\" numObsValue=\"1\" numVectors=\"" +
         std::to_string(vf.vectors.size()) + "\">\n";
  for (const core::AlphaVector& a : vf.vectors) {
    out += "<Vector action=\"" + std::to_string(a.action) + "\" obsValue=\"0\">";
    for (Eigen::Index s = 0; s < a.values.size(); ++s) {
      if (s) out += ' ';
      out += ir::FormatDouble(a.values(s));
    }
    out += " </Vector>\n";
  }
  out += "</AlphaVector> </Policy>\n";
  return out;
}

}  // namespace ipomdpc::policy
