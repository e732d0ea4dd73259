// The JSON emitter against the policy-graph JSON reader: each golden case's expected.json
// (`ipomdpc compile --format json`, kept current by the golden_<case> tests) is read back with
// policy::ReadPolicyJson against the model, and
//   - its graph (start, action per node, successor per node and observation) must equal the one
//     the C++ emitter encoded in the same case's expected.hpp (compiled in here), and
//   - its exact evaluation (core::Evaluate) must equal the "certified_value" the file states,
//     and the header's kCertifiedValue.
// The cases come from CMakeLists.txt (json_roundtrip_cases.inc: one IPOMDPC_CASE line each).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "core/evaluate.hpp"
#include "diag/diagnostic.hpp"
#include "json_roundtrip_headers.inc"
#include "policy/graph_json.hpp"
#include "support/models.hpp"

namespace {

using namespace ipomdpc;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The case's model path, from its args file (model=...; ${BENCHMARKS} and ${SOURCE} expanded).
std::string ModelPath(const std::string& case_dir) {
  std::smatch m;
  const std::string args = ReadText(case_dir + "/args");
  if (!std::regex_search(args, m, std::regex("(^|\n)model=([^\n]*)"))) return "";
  std::string p = m[2];
  p = std::regex_replace(p, std::regex("\\$\\{BENCHMARKS\\}"), IPOMDPC_BENCHMARKS_DIR);
  p = std::regex_replace(p, std::regex("\\$\\{SOURCE\\}"), IPOMDPC_SOURCE_DIR);
  if (!p.empty() && p[0] != '/') p = case_dir + "/" + p;
  return p;
}


template <typename P>
void CheckCase(const std::string& case_dir, double header_value) {
  const std::string model_path = ModelPath(case_dir);
  ASSERT_FALSE(model_path.empty()) << case_dir << "/args names no model";
  const ir::Model loaded = support::LoadModel(model_path);
  ASSERT_GT(loaded.num_states(), 0);
  const ir::Model* model = &loaded;
  auto file = diag::ReadSourceFile(case_dir + "/expected.json");
  ASSERT_TRUE(file.ok()) << file.error().message;
  auto read = policy::ReadPolicyJson(*file, *model);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_TRUE(read->is_graph);
  const core::PolicyGraph& g = read->graph;

  using R = ipomdp::graph_runtime<P>;
  ASSERT_EQ(static_cast<std::uint32_t>(g.num_nodes()), P::num_nodes);
  ASSERT_EQ(static_cast<std::uint32_t>(g.num_observations), P::num_observations);
  EXPECT_EQ(static_cast<std::uint32_t>(g.start), static_cast<std::uint32_t>(P::start_node));
  for (std::uint32_t n = 0; n < P::num_nodes; ++n) {
    EXPECT_EQ(static_cast<std::uint32_t>(g.action[n]), static_cast<std::uint32_t>(R::action_of(n)))
        << "node " << n;
    for (std::uint32_t z = 0; z < P::num_observations; ++z)
      ASSERT_EQ(static_cast<std::uint32_t>(g.Next(static_cast<int>(n), static_cast<int>(z))),
                static_cast<std::uint32_t>(R::successor(n, z)))
          << "node " << n << " observation " << z;
  }

  const auto json = nlohmann::json::parse((*file)->text());
  ASSERT_TRUE(json.contains("certified_value")) << "no certified value in " << case_dir << "/expected.json";
  const double stated = json["certified_value"].get<double>();
  core::EvaluateOptions eo;
  eo.horizon = model->horizon;
  // A case compiled with --horizon N states a value over N steps.
  if (json.contains("certified_value_horizon")) eo.horizon = json["certified_value_horizon"].get<int>();
  auto evaluation = core::Evaluate(*model, g, eo);
  ASSERT_TRUE(evaluation.ok()) << evaluation.error().message;
  const double tol = 1e-9 * std::max(1.0, std::fabs(stated));
  EXPECT_NEAR(evaluation->value_at_start, stated, tol);
  EXPECT_NEAR(header_value, stated, tol);
}

#define IPOMDPC_CASE(name, ns, dir) \
  TEST(JsonRoundTrip, name) { CheckCase<ns::Policy>(dir, ns::kCertifiedValue); }
#include "json_roundtrip_cases.inc"
#undef IPOMDPC_CASE

}  // namespace
