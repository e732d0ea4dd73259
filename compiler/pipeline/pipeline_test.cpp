// The pipeline's stages on models in memory and on files: the dump hook, the input-hash text
// and its stability, and compile/solve sharing one run.
#include "pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pipeline/load.hpp"
#include "pipeline/pareto.hpp"
#include "policy/simulate.hpp"
#include "support/models.hpp"

namespace ipomdpc::pipeline {
namespace {

TEST(Dumps, EndAfterTheLastStageAsked) {
  Dumps d;
  EXPECT_FALSE(d.EndsAfter(Stage::kPolicy));
  d.stages = {Stage::kIr};
  EXPECT_FALSE(d.EndsAfter(Stage::kAst));
  EXPECT_TRUE(d.EndsAfter(Stage::kIr));
  d.stages = {Stage::kPolicy, Stage::kAst};
  EXPECT_FALSE(d.EndsAfter(Stage::kIr));
  EXPECT_TRUE(d.EndsAfter(Stage::kPolicy));
  std::vector<std::string> written;
  d.write = [&](Stage s, const std::string& text) { written.push_back(std::string(StageName(s)) + ":" + text); };
  EXPECT_FALSE(d.After(Stage::kAst, [] { return std::string("tree"); }));
  EXPECT_FALSE(d.After(Stage::kIr, [] { return std::string("never rendered"); }));
  EXPECT_EQ(written, (std::vector<std::string>{"ast:tree"}));
}

TEST(LoadModel, DumpsTheSyntaxTreeAndTheIr) {
  std::vector<std::pair<Stage, std::string>> dumps;
  Dumps d;
  d.stages = {Stage::kAst, Stage::kIr};
  d.write = [&](Stage s, const std::string& text) { dumps.emplace_back(s, text); };
  diag::Sink sink;
  auto m = LoadModel(support::ModelPath("tiger.ipomdp"), {}, sink, d);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  ASSERT_EQ(dumps.size(), 2u);
  EXPECT_EQ(dumps[0].second.rfind("ipomdpc-ast 1\nmodel tiger\ndiscount 0.95\n", 0), 0u) << dumps[0].second;
  EXPECT_EQ(dumps[1].second.rfind("ipomdpc-ir 1\nmodel tiger\nformat ipomdp\n", 0), 0u) << dumps[1].second;
  // A Cassandra model has no syntax tree.
  auto c = LoadModel(support::ModelPath("tiger.95.POMDP"), {}, sink, d);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("no syntax tree"), std::string::npos);
}

// The novice of victim_search_planners sees part of the state: its POMDP is solved exactly when
// incprune converges (with the example's calibration: exploring is optimal from every belief)
// and by SARSOP otherwise (the model's defaults); either way its softmax controller is worth no
// more than the optimum's upper bound.
TEST(LoadModel, APartiallyObservedPlannersPomdpIsSolvedExactlyWhereThatConverges) {
  const std::vector<std::pair<std::string, std::string>> calibration = {
      {"exploit_gain", "0.04298"},  {"explore_loss", "0.06713"},  {"frontier_loss", "0.02638"},
      {"find_exploit", "0.009607"}, {"find_explore", "0.02619"},  {"find_frontier", "0.006761"},
      {"exploit_loss", "0.03222"},  {"explore_gain", "0.06767"},  {"frontier_gain", "0.03255"},
      {"jump", "0.003278"}};
  for (bool calibrated : {true, false}) {
    LoadOptions o;
    if (calibrated) o.defines = calibration;
    diag::Sink sink;
    auto m = LoadModel(support::ModelPath("victim_search_planners.ipomdp"), o, sink);
    ASSERT_TRUE(m.ok()) << diag::Render(m.error());
    std::string note;
    for (const auto& n : m->structure->notes)
      if (n.rfind("model 'novice' plans", 0) == 0) note = n;
    ASSERT_FALSE(note.empty());
    EXPECT_EQ(note.find("incprune (exact; converged") != std::string::npos, calibrated) << note;
    EXPECT_EQ(note.find("sarsop to a gap") != std::string::npos, !calibrated) << note;
    const size_t b = note.find("bounds ["), w = note.find("worth ");
    ASSERT_NE(b, std::string::npos);
    ASSERT_NE(w, std::string::npos);
    const double lower = std::stod(note.substr(b + 8));
    const double upper = std::stod(note.substr(note.find(", ", b) + 2));
    const double worth = std::stod(note.substr(w + 6));
    EXPECT_LE(lower, upper + 1e-12);
    EXPECT_LE(worth, upper + 1e-9) << note;
  }
}

TEST(Run, CertifiesAndEmitsOnce) {
  const ir::Model m = support::Tiger95();
  Options o;
  o.solver.solver = "incprune";
  auto solved = pipeline::Run(m, o);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  ASSERT_TRUE(solved->certified && solved->certified->certified_value);
  EXPECT_NEAR(*solved->certified->certified_value, 19.371368, 1e-6);
  EXPECT_EQ(solved->certified->graph.num_nodes(), 5);
  EXPECT_TRUE(solved->text.empty());
  o.emit = EmitSettings{};
  o.emit->format = emit::Format::kJson;
  auto emitted = pipeline::Run(m, o);
  ASSERT_TRUE(emitted.ok()) << emitted.error().message;
  EXPECT_NE(emitted->text.find("\"certified_value\": 19.3713683748909"), std::string::npos) << emitted->text;
  o.dumps.stages = {Stage::kPolicy};
  std::string policy;
  o.dumps.write = [&](Stage, const std::string& text) { policy = text; };
  auto dumped = pipeline::Run(m, o);
  ASSERT_TRUE(dumped.ok());
  EXPECT_TRUE(dumped->ended_after_dump);
  EXPECT_TRUE(dumped->text.empty());
  EXPECT_EQ(policy.rfind("ipomdpc-policy 1\nnodes 5 (extracted 5, minimized 5)\nstart 0\n", 0), 0u) << policy;
}

// compile --runtime belief carries the certified graph's node values by default: a handful of
// vectors instead of a point-based solver's set. The belief runtime re-chooses the best of them at
// every tick, so its value is at least the graph's (a re-choice never does worse than following
// the graph's own successor node). Checked here by simulating exactly that policy
// (policy::Simulate of the vectors: belief tracking, the best vector's action).
TEST(Run, GraphVectorsForTheBeliefRuntimeHoldTheCertifiedValue) {
  for (const char* name : {"4x3.95.POMDP", "cheese.95.POMDP", "tests/firstrun/fatigue.ipomdp"}) {
    SCOPED_TRACE(name);
    const std::string path = std::string(name).find('/') != std::string::npos
                                 ? std::string(IPOMDPC_SOURCE_DIR) + "/" + name
                                 : std::string(name);
    const ir::Model m = support::LoadModel(path);
    Options o;
    o.solver.solver = "sarsop";
    // A gap of 5e-3 keeps 4x3.95's graph small (30 nodes; at 1e-3 it has 2,208, and 4,000
    // simulated runs of its belief runtime take 10 minutes under the sanitizers).
    o.solver.point.precision = 5e-3;
    o.merge_within_gap = true;
    auto r = pipeline::Run(m, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_TRUE(r->certified && r->certified->certified_value);
    const core::PolicyGraph& g = r->certified->graph;
    ASSERT_EQ(static_cast<int>(g.values.size()), g.num_nodes());
    EXPECT_LE(g.num_nodes(), static_cast<int>(r->solved.value_function.vectors.size()));
    core::ValueFunction nodes;
    for (int n = 0; n < g.num_nodes(); ++n)
      nodes.vectors.push_back({g.values[static_cast<size_t>(n)], g.action[static_cast<size_t>(n)], {}, std::nullopt});
    policy::SimulateOptions so;
    so.runs = 4000;
    so.steps = 400;  // 0.95^400 leaves under 1e-8 of any return
    so.threads = 1;
    auto sim = policy::Simulate(m, nodes, so);
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    EXPECT_GE(sim->ci_high, *r->certified->certified_value)
        << "simulated " << sim->mean << " [" << sim->ci_low << ", " << sim->ci_high << "]";
  }
}

TEST(Run, UnknownSafeActionFailsBeforeSolving) {
  Options o;
  o.emit = EmitSettings{};
  o.emit->safe_action = "jump";
  auto r = pipeline::Run(support::Tiger95(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no action 'jump'"), std::string::npos);
}

// The text the input hash covers: for default settings exactly what it always was (so goldens
// keep their hashes); a solver setting added later appears only when changed.
TEST(CanonicalOptions, DefaultsKeepTheirTextAndChangesAddALine) {
  Options o;
  o.emit = EmitSettings{};
  const std::string standard =
      "format=cpp\nsolver=incprune\nnamespace=\nsafe-action=\nruntime=graph\nlayout=auto\n"
      "epsilon=1e-09\nprecision=0.001\nseed=1\nlp=auto\nprune-tolerance=1e-09\n";
  EXPECT_EQ(CanonicalOptions(o, "incprune"), standard);
  o.solver.controller.max_nodes = 4;
  o.merge_tolerance = 0.5;
  EXPECT_EQ(CanonicalOptions(o, "incprune"), standard + "max-nodes=4\nmerge-tolerance=0.5\n");
  Options n;
  n.emit = EmitSettings{};
  n.solver.controller.nlp.restarts = 7;
  n.solver.controller.bpi.stall_iterations = 5;
  n.solver.controller.bpi.time_share = 0.25;
  n.solver.point.trial_ratios = {0.5};
  n.solver.point.kernels = "flat";
  EXPECT_EQ(CanonicalOptions(n, "incprune"), standard +
                                                 "trial-ratios=0.5\nkernels=flat\nbpi-time-share=0.25\nbpi-stall-"
                                                 "iterations=5\nnlp-restarts=7\n");
  // Settings that do not change a converged result stay out.
  Options t;
  t.emit = EmitSettings{};
  t.solver.threads = 2;
  t.solver.time_limit = 3;
  t.solver.progress = true;
  t.solver.controller.nlp.derivative_test = true;
  t.solver.point.finish_seconds = [](int64_t) { return 1.0; };
  EXPECT_EQ(CanonicalOptions(t, "incprune"), standard);
}

// Pareto certifies each budget's graph through the same stages: the points are the certified
// values of minimized graphs, never decreasing with the budget.
TEST(ParetoFront, PointsAreCertifiedAndMonotone) {
  const ir::Model m = support::Tiger95();
  solve::SolverOptions base;
  ParetoOptions po;
  po.use_nlp = false;
  auto pts = ParetoFront(m, {2, 1, 4}, base, po);
  ASSERT_TRUE(pts.ok()) << pts.error().message;
  ASSERT_EQ(pts->size(), 3u);
  EXPECT_EQ((*pts)[0].max_nodes, 1);
  EXPECT_NEAR((*pts)[0].value, -20.0, 1e-9);  // always listen
  for (size_t i = 0; i < pts->size(); ++i) {
    const auto& p = (*pts)[i];
    EXPECT_LE(p.nodes, p.max_nodes);
    EXPECT_TRUE(p.solver == "bpi" || p.solver == "bnb") << p.solver;
    EXPECT_TRUE(p.optimal);  // the branch and bound finishes on tiger.95 up to 4 nodes
    EXPECT_EQ(p.bound_source, "bnb");
    EXPECT_NEAR(p.bound, p.value, 1e-9);
    auto ev = core::Evaluate(m, p.graph);
    ASSERT_TRUE(ev.ok());
    EXPECT_NEAR(ev->value_at_start, p.value, 1e-9);
    if (i > 0) {
      EXPECT_GE(p.value, (*pts)[i - 1].value);
    }
  }
}

// With the branch and bound, every budget up to 5 nodes (the size of tiger.95's minimized exact
// policy graph) is proven optimal among deterministic controllers, the curve is monotone, and it
// reaches the exact optimal value (19.371368, pomdp-solve) at 5 nodes. The 4-node point is above
// what BPI and the NLP found alone (-16.749 before the search).
TEST(ParetoFront, BranchAndBoundProvesEachBudgetAndReachesTheExactOptimum) {
  const ir::Model m = support::Tiger95();
  solve::SolverOptions base;
  ParetoOptions po;
  po.use_nlp = false;
  po.bnb_time_limit = 120;
  auto pts = ParetoFront(m, {1, 2, 3, 4, 5}, base, po);
  ASSERT_TRUE(pts.ok()) << pts.error().message;
  ASSERT_EQ(pts->size(), 5u);
  for (size_t i = 0; i < pts->size(); ++i) {
    const auto& p = (*pts)[i];
    SCOPED_TRACE(p.max_nodes);
    EXPECT_TRUE(p.optimal);
    EXPECT_TRUE(p.complete);
    EXPECT_GE(p.bound, p.value);
    if (i > 0) {
      EXPECT_GE(p.value, (*pts)[i - 1].value);
    }
  }
  EXPECT_GT((*pts)[3].value, -16.749 + 1.0);
  EXPECT_NEAR((*pts)[4].value, 19.371368, 1e-6);
}

// Without the search the bound is the fast informed bound at b0 and nothing is claimed optimal.
TEST(ParetoFront, WithoutTheSearchTheBoundIsTheFastInformedBound) {
  const ir::Model m = support::Tiger95();
  solve::SolverOptions base;
  ParetoOptions po;
  po.use_nlp = false;
  po.use_bnb = false;
  auto pts = ParetoFront(m, {1, 2}, base, po);
  ASSERT_TRUE(pts.ok()) << pts.error().message;
  for (const auto& p : *pts) {
    EXPECT_FALSE(p.optimal);
    EXPECT_EQ(p.bound_source, "fib");
    EXPECT_GE(p.bound, 19.371368);  // an upper bound on V*(b0)
    EXPECT_EQ(p.solver, "bpi");
  }
}

}  // namespace
}  // namespace ipomdpc::pipeline
