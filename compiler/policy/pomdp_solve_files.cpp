#include "policy/pomdp_solve_files.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <vector>

#include "ir/model.hpp"

namespace ipomdpc::policy {

namespace {

struct Token {
  std::string_view text;
  size_t offset;
  int line;  // 0-based line index
};

std::vector<Token> Tokenize(const std::string& s) {
  std::vector<Token> out;
  int line = 0;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
    } else if (s[i] == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else {
      size_t j = i;
      while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      out.push_back({std::string_view(s).substr(i, j - i), i, line});
      i = j;
    }
  }
  return out;
}

bool ParseDouble(std::string_view t, double* v) {
  std::string tmp(t);
  char* end = nullptr;
  *v = std::strtod(tmp.c_str(), &end);
  return end == tmp.c_str() + tmp.size() && !tmp.empty();
}

bool ParseInt(std::string_view t, int* v) {
  auto r = std::from_chars(t.data(), t.data() + t.size(), *v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

}  // namespace

diag::Expected<core::ValueFunction> ReadAlphaFile(const std::shared_ptr<const diag::SourceFile>& file,
                                                   const ir::Model& m) {
  auto toks = Tokenize(file->text());
  const int S = m.num_states();
  core::ValueFunction vf;
  size_t i = 0;
  while (i < toks.size()) {
    core::AlphaVector v;
    if (!ParseInt(toks[i].text, &v.action) || v.action < 0 || v.action >= m.num_actions())
      return diag::Error(diag::Location{file, toks[i].offset},
                         "expected an action index in 0.." + std::to_string(m.num_actions() - 1));
    ++i;
    v.values.resize(S);
    for (int s = 0; s < S; ++s, ++i) {
      if (i >= toks.size())
        return diag::Error(
            diag::Location{file, file->text().size()},
            "alpha vector ends after " + std::to_string(s) + " of " + std::to_string(S) + " values");
      if (!ParseDouble(toks[i].text, &v.values[s]))
        return diag::Error(diag::Location{file, toks[i].offset}, "expected a number");
    }
    vf.vectors.push_back(std::move(v));
  }
  if (vf.vectors.empty()) return diag::Error(diag::Location{file, 0}, "no alpha vectors in the file");
  return vf;
}

std::optional<diag::Diagnostic> ReadPgFile(const std::shared_ptr<const diag::SourceFile>& file,
                                           const ir::Model& m, core::ValueFunction* vf) {
  auto toks = Tokenize(file->text());
  const int Z = m.num_observations();
  const int K = static_cast<int>(vf->vectors.size());
  std::vector<char> seen(K, 0);
  size_t i = 0;
  while (i < toks.size()) {
    const int line = toks[i].line;
    int id = 0, action = 0;
    if (!ParseInt(toks[i].text, &id) || id < 0 || id >= K)
      return diag::Error(diag::Location{file, toks[i].offset},
                         "expected a node id in 0.." + std::to_string(K - 1) + " (one per alpha vector)");
    if (i + 1 >= toks.size() || toks[i + 1].line != line || !ParseInt(toks[i + 1].text, &action))
      return diag::Error(diag::Location{file, toks[i].offset}, "expected the node's action after its id");
    if (action != vf->vectors[id].action)
      return diag::Error(diag::Location{file, toks[i + 1].offset},
                         "node " + std::to_string(id) + "'s action differs from its alpha vector's");
    auto& succ = vf->vectors[id].successor;
    succ.assign(Z, -1);
    i += 2;
    for (int z = 0; z < Z; ++z, ++i) {
      if (i >= toks.size() || toks[i].line != line)
        return diag::Error(diag::Location{file, toks[i - 1].offset},
                           "expected " + std::to_string(Z) + " successors on this line");
      if (toks[i].text == "-") continue;
      int nx = 0;
      if (!ParseInt(toks[i].text, &nx) || nx < 0 || nx >= K)
        return diag::Error(diag::Location{file, toks[i].offset}, "successor is not a node id");
      succ[z] = nx;
    }
    if (i < toks.size() && toks[i].line == line)
      return diag::Error(diag::Location{file, toks[i].offset}, "extra entries on this line");
    seen[id] = 1;
  }
  for (int k = 0; k < K; ++k)
    if (!seen[k]) return diag::Error(diag::Location{file, 0}, "no line for node " + std::to_string(k));
  vf->closed = true;
  return std::nullopt;
}

std::string WriteAlphaFile(const core::ValueFunction& vf) {
  std::string out;
  for (const auto& v : vf.vectors) {
    out += std::to_string(v.action) + "\n";
    for (Eigen::Index s = 0; s < v.values.size(); ++s) out += (s ? " " : "") + ir::FormatDouble(v.values[s]);
    out += "\n\n";
  }
  return out;
}

}  // namespace ipomdpc::policy
