#include "emit/alpha_writer.hpp"

#include <gtest/gtest.h>

namespace ipomdpc::emit {
namespace {

ir::Model TwoStateModel() {
  ir::Model m;
  m.name = "two";
  m.discount = 0.9;
  m.states = {"a", "b"};
  m.actions = {"stay", "go"};
  m.observations = {"x", "y"};
  m.start = Eigen::Vector2d(0.25, 0.75);
  m.R = Eigen::MatrixXd::Zero(2, 2);
  ir::SparseMatrix eye(2, 2);
  eye.setIdentity();
  m.T = {eye, eye};
  m.O = {eye, eye};
  return m;
}

core::SolveResult Graph() {
  core::SolveResult r;
  auto& vf = r.value_function;
  vf.closed = true;
  core::AlphaVector v0, v1, v2;
  v0.values = Eigen::Vector2d(1.5, -2);
  v0.action = 0;
  v0.successor = {1, -1};
  v1.values = Eigen::Vector2d(0, 1);
  v1.action = 1;
  v1.successor = {1, 1};
  v2.values = Eigen::Vector2d(-5, -5);  // never best, unreachable
  v2.action = 1;
  v2.successor = {2, 2};
  vf.vectors = {v0, v1, v2};
  r.stats.solver = "incprune";
  r.stats.iterations = 12;
  r.stats.converged = true;
  r.stats.bellman_residual = 1e-12;
  r.stats.lp_backend = "clp";
  r.stats.prune_tolerance = 1e-9;
  r.stats.seconds = 0.5;
  return r;
}

TEST(AlphaWriter, PomdpSolveAlphaFormat) {
  ir::Model m = TwoStateModel();
  EXPECT_EQ(WriteAlpha(Graph().value_function, m), "0\n1.5 -2\n\n1\n0 1\n\n1\n-5 -5\n\n");
  m.values = ir::Values::kCost;  // costs go back to the user as costs
  EXPECT_EQ(WriteAlpha(Graph().value_function, m).substr(0, 9), "0\n-1.5 2\n");
}

TEST(AlphaWriter, PomdpSolvePgFormat) {
  EXPECT_EQ(WritePolicyGraph(Graph().value_function), "0 0  1 -\n1 1  1 1\n2 1  2 2\n");
}

TEST(AlphaWriter, ReachableNodesFromTheStartBelief) {
  ir::Model m = TwoStateModel();
  // At (0.25, 0.75): v0 = -1.125, v1 = 0.75: the start node is 1, which only reaches itself.
  EXPECT_EQ(ReachableFromStart(Graph().value_function, m), 1);
  m.start = Eigen::Vector2d(1, 0);  // v0 best: reaches v1 too
  EXPECT_EQ(ReachableFromStart(Graph().value_function, m), 2);
}

TEST(AlphaWriter, SummaryJsonHasTheRequiredFields) {
  ir::Model m = TwoStateModel();
  auto j = SolveSummaryJson(Graph(), m, true);
  for (const char* k : {"solver", "value_at_start", "alpha_vectors", "policy_graph_nodes",
                        "iterations", "converged", "bellman_residual", "seconds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["solver"], "incprune");
  EXPECT_DOUBLE_EQ(j["value_at_start"].get<double>(), 0.75);
  EXPECT_EQ(j["alpha_vectors"], 3);
  EXPECT_EQ(j["policy_graph_nodes"], 3);
  EXPECT_EQ(j["policy_graph_reachable"], 1);
  EXPECT_FALSE(SolveSummaryJson(Graph(), m, false).contains("seconds"));
}

TEST(AlphaWriter, ValueFunctionJsonIsDeterministicAndComplete) {
  ir::Model m = TwoStateModel();
  std::string a = WriteValueFunctionJson(Graph(), m);
  auto r2 = Graph();
  r2.stats.seconds = 99;  // timing must not leak into the file
  EXPECT_EQ(a, WriteValueFunctionJson(r2, m));
  auto j = nlohmann::json::parse(a);
  ASSERT_EQ(j["vectors"].size(), 3u);
  EXPECT_EQ(j["vectors"][0]["action_name"], "stay");
  EXPECT_EQ(j["vectors"][0]["successors"][1], -1);
}

}  // namespace
}  // namespace ipomdpc::emit
