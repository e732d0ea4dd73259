#include "policy/policy_file.hpp"

#include <algorithm>
#include <cctype>

#include "policy/extract.hpp"
#include "policy/pomdp_solve_files.hpp"
#include "policy/sarsop_policy.hpp"

namespace ipomdpc::policy {

namespace {
std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

diag::Expected<PolicyJson> ReadPolicyFile(const std::string& path, const ir::Model& m) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : Lower(path.substr(dot));
  auto file = diag::ReadSourceFile(path);
  if (!file) return file.take_error();
  if (ext == ".json") return ReadPolicyJson(*file, m);
  if (ext == ".alpha" || ext == ".policy") {  // pomdp-solve's, or APPL SARSOP's pomdpsol's vectors
    auto vf = ext == ".alpha" ? ReadAlphaFile(*file, m) : ReadSarsopPolicy(*file, m);
    if (!vf) return vf.take_error();
    PolicyJson p;
    p.is_graph = false;
    p.vectors = std::move(*vf);
    p.solver = ext == ".alpha" ? "pomdp-solve" : "pomdpsol";
    return p;
  }
  if (ext == ".pg") {
    const std::string alpha_path = path.substr(0, dot) + ".alpha";
    auto alpha = diag::ReadSourceFile(alpha_path);
    if (!alpha)
      return diag::Error(diag::Location{*file, 0},
                         "a .pg needs its alpha vectors beside it: cannot read " + alpha_path);
    auto vf = ReadAlphaFile(*alpha, m);
    if (!vf) return vf.take_error();
    if (auto err = ReadPgFile(*file, m, &*vf)) return *err;
    auto g = Extract(m, *vf);
    if (!g) return g.take_error();
    PolicyJson p;
    p.is_graph = true;
    p.graph = std::move(*g);
    p.solver = "pomdp-solve";
    return p;
  }
  return diag::Error("unknown policy file type '" + ext + "' (expected .json, .alpha, .pg or .policy): " + path);
}

}  // namespace ipomdpc::policy
