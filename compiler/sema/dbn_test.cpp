// The DBN that lowering records (sema/dbn_builder.hpp) and the factored kernels over it
// (ir/dbn_product.hpp, ir/dbn_belief.hpp), each against the flat IR of the same model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <dirent.h>
#include <random>

#include "ir/belief.hpp"
#include "ir/dbn.hpp"
#include "ir/dbn_belief.hpp"
#include "ir/dbn_fib.hpp"
#include "ir/dbn_product.hpp"
#include "parse/ipomdp/parser.hpp"
#include "sema/lower.hpp"

namespace ipomdpc::sema {
namespace {

const std::string kModels = std::string(IPOMDPC_SOURCE_DIR) + "/models/";

struct Case {
  std::string file;
  std::vector<Define> defines;
  std::string Name() const {
    std::string n = file;
    for (const auto& d : defines) n += " -D " + d.name + "=" + d.value;
    return n;
  }
};

// Every shipped model, and grown or varied members of the larger ones.
std::vector<Case> Cases() {
  std::vector<Case> cases;
  DIR* dir = opendir(kModels.c_str());
  std::vector<std::string> files;
  if (dir) {
    while (dirent* e = readdir(dir)) {
      std::string n = e->d_name;
      if (n.size() > 7 && n.substr(n.size() - 7) == ".ipomdp") files.push_back(n);
    }
    closedir(dir);
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) cases.push_back({f, {}});
  cases.push_back({"search_and_safety.ipomdp", {{"levels", "4"}}});
  cases.push_back({"search_and_safety.ipomdp", {{"levels", "20"}}});
  cases.push_back({"victim_search_operators.ipomdp", {{"levels", "6"}}});
  return cases;
}

ir::Model Load(const Case& c) {
  diag::Sink sink;
  LowerOptions opts;
  opts.defines = c.defines;
  auto m = LoadIpomdpFile(kModels + c.file, opts, sink);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : diag::Render(m.error()));
  if (!m.ok()) return {};
  return std::move(m).value();
}

Program ResolveFile(const std::string& file) {
  auto source = diag::ReadSourceFile(kModels + file);
  EXPECT_TRUE(source.ok());
  auto ast = parse::ipomdp::Parse(*source);
  EXPECT_TRUE(ast.ok());
  diag::Sink sink;
  auto p = Resolve(*ast, {}, sink);
  EXPECT_TRUE(p.ok());
  NameRangeValues(*p);
  return std::move(p).value();
}

ir::Model LowerString(const std::string& text) {
  auto ast = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  EXPECT_TRUE(ast.ok()) << (ast.ok() ? "" : diag::Render(ast.error()));
  diag::Sink sink;
  auto m = Lower(*ast, LowerOptions{}, sink);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : diag::Render(m.error()));
  return std::move(m).value();
}

// Exactly the same matrix: sizes, pattern and every double.
void ExpectSameMatrix(const ir::SparseMatrix& x, const ir::SparseMatrix& y, const std::string& what) {
  ASSERT_EQ(x.rows(), y.rows()) << what;
  ASSERT_EQ(x.cols(), y.cols()) << what;
  ASSERT_EQ(x.nonZeros(), y.nonZeros()) << what;
  for (Eigen::Index i = 0; i <= x.outerSize(); ++i) ASSERT_EQ(x.outerIndexPtr()[i], y.outerIndexPtr()[i]) << what;
  for (Eigen::Index j = 0; j < x.nonZeros(); ++j) {
    ASSERT_EQ(x.innerIndexPtr()[j], y.innerIndexPtr()[j]) << what;
    ASSERT_EQ(x.valuePtr()[j], y.valuePtr()[j]) << what << " entry " << j;
  }
}

std::string Parents(const ir::Model& m, const ir::Cpt& c) {
  std::string s;
  for (int32_t p : c.parents) s += (s.empty() ? "" : ",") + m.dbn->state_names[p];
  if (c.reads_action) s += (s.empty() ? "" : ",") + std::string("a");
  return s;
}

TEST(Dbn, ExpandsToExactlyTheFlatIrOnEveryModel) {
  for (const Case& c : Cases()) {
    ir::Model m = Load(c);
    ASSERT_TRUE(m.dbn) << c.Name();
    ASSERT_TRUE(ir::DbnFits(*m.dbn, m)) << c.Name();
    for (int a = 0; a < m.num_actions(); ++a) {
      ExpectSameMatrix(ir::ExpandTransition(*m.dbn, a), m.T[a], c.Name() + " T[" + m.actions[a] + "]");
      ExpectSameMatrix(ir::ExpandObservation(*m.dbn, a), m.O[a], c.Name() + " O[" + m.actions[a] + "]");
    }
    // No static parents were refuted (notes on reads without effect are fine: the operators'
    // model, where no operator's next mode depends on its current one at the defaults).
    for (const auto& n : m.dbn->notes) EXPECT_EQ(n.find("varies"), std::string::npos) << c.Name() << ": " << n;
  }
}

TEST(Dbn, SearchAndSafetyParentsAndMemory) {
  ir::Model m = Load({"search_and_safety.ipomdp", {}});
  ASSERT_TRUE(m.dbn);
  std::vector<std::string> t, o;
  for (const auto& c : m.dbn->transition) t.push_back(Parents(m, c));
  for (const auto& c : m.dbn->observation) o.push_back(Parents(m, c));
  // IS = human x explored x victim x command x obstacle x distance, then skill: at the default
  // types = 1 a constant factor, which the names and ir::Structure leave out and the DBN keeps
  // (one value, no parents).
  EXPECT_EQ(t, (std::vector<std::string>{"human", "human,explored,a", "human,explored,a", "command", "obstacle",
                                         "command,obstacle,distance,a", ""}));
  EXPECT_EQ(m.dbn->state_names.back(), "skill");
  EXPECT_EQ(m.dbn->state_sizes.back(), 1);
  EXPECT_EQ(m.structure->state_factors.size() + 1, m.dbn->state_names.size());
  EXPECT_EQ(o, (std::vector<std::string>{"human", "explored", "victim", "command", "obstacle", "distance"}));
  const int64_t flat = m.MemoryBytes();
  EXPECT_LT(m.dbn->MemoryBytes() * 1000, flat) << m.dbn->MemoryBytes() << " vs " << flat;
}

TEST(Dbn, RefutedParentsFallBackToEveryComponent) {
  // Parents that are too few (none at all) are contradicted while lowering; the components fall
  // back, and the table then finds the same parents as the static reads do.
  Program p = ResolveFile("search_and_safety.ipomdp");
  DbnReads none = AnalyzeReads(p);
  for (auto& r : none.transition) r = ReadSet{};
  for (auto& r : none.observation) r = ReadSet{};
  diag::Sink sink;
  auto refuted = LowerProgram(p, none, sink);
  ASSERT_TRUE(refuted.ok());
  auto normal = LowerProgram(p, sink);
  ASSERT_TRUE(normal.ok());
  const ir::Dbn& x = *refuted->dbn;
  const ir::Dbn& y = *normal->dbn;
  ASSERT_EQ(x.transition.size(), y.transition.size());
  for (size_t c = 0; c < x.transition.size(); ++c) {
    EXPECT_EQ(x.transition[c].parents, y.transition[c].parents) << c;
    EXPECT_EQ(x.transition[c].reads_action, y.transition[c].reads_action) << c;
    EXPECT_TRUE(x.transition[c].tables == y.transition[c].tables) << c;
  }
  for (size_t o = 0; o < x.observation.size(); ++o) EXPECT_EQ(x.observation[o].parents, y.observation[o].parents) << o;
  // Every component with parents was refuted (the table of a constant needs none).
  EXPECT_EQ(x.notes.size(), 12u);
  EXPECT_NE(x.notes[0].find("human': its distribution varies"), std::string::npos) << x.notes[0];
  for (int a = 0; a < refuted->num_actions(); ++a) ExpectSameMatrix(ir::ExpandTransition(x, a), normal->T[a], "T");
}

TEST(Dbn, ReadsWithoutEffectAreNoParents) {
  ir::Model m = LowerString(R"(
model m
discount 0.9
state x : 0..2
state y : bool
agent robot { actions go, stay }
transition y {
  when x == 0 and robot == go -> {true: 0.5, false: 0.5}
  otherwise -> {false: 0.5, true: 0.5}
}
transition x = {clamp(x + 1): 0.5, x: 0.5}
observe y
reward r { when y -> 1 }
start x = 0
start y = false
)");
  ASSERT_TRUE(m.dbn);
  EXPECT_EQ(Parents(m, m.dbn->transition[0]), "x");
  EXPECT_EQ(Parents(m, m.dbn->transition[1]), "");
  ASSERT_EQ(m.dbn->notes.size(), 1u);
  EXPECT_EQ(m.dbn->notes[0], "y': its rules read x, robot without effect on it");
  for (int a = 0; a < m.num_actions(); ++a) ExpectSameMatrix(ir::ExpandTransition(*m.dbn, a), m.T[a], "T");
}

// Beliefs to test the updates at: the start, its successors breadth first, and mixtures that
// spread over many states (a uniform belief, random weights on random supports).
std::vector<ir::SparseBelief> TestBeliefs(const ir::Model& m, size_t count) {
  std::vector<ir::SparseBelief> out{ir::SparseBelief::FromDense(m.start)};
  ir::BeliefUpdater flat(m);
  std::vector<ir::Successor> succ;
  for (size_t i = 0; i < out.size() && out.size() < count; ++i)
    for (int a = 0; a < m.num_actions() && out.size() < count; ++a) {
      flat.Successors(out[i], a, &succ);
      for (auto& s : succ)
        if (out.size() < count && (s.z + a + i) % 3 == 0) out.push_back(std::move(s.b));
    }
  const int S = m.num_states();
  out.push_back(ir::SparseBelief::FromDense(Eigen::VectorXd::Constant(S, 1.0 / S)));
  std::mt19937_64 rng(7);
  for (int k = 0; k < 6; ++k) {
    const int n = std::min(S, 1 << (2 * k));
    Eigen::VectorXd d = Eigen::VectorXd::Zero(S);
    for (int i = 0; i < n; ++i) d[static_cast<int>(rng() % S)] += 1.0 + static_cast<double>(rng() % 1000);
    out.push_back(ir::SparseBelief::FromDense(d / d.sum()));
  }
  return out;
}

void ExpectClose(const ir::SparseBelief& x, const ir::SparseBelief& y, double tol, const std::string& what) {
  ASSERT_EQ(x.idx, y.idx) << what;
  for (size_t i = 0; i < x.val.size(); ++i) ASSERT_NEAR(x.val[i], y.val[i], tol) << what;
}

TEST(DbnKernels, FactoredAndFlatBeliefUpdatesAgreeTo1e12OnThePapersModels) {
  for (const Case& c : Cases()) {
    ir::Model m = Load(c);
    ir::BeliefUpdater flat(m);
    ir::DbnBeliefUpdater fact(m);
    ASSERT_TRUE(fact.ok()) << c.Name();
    std::vector<ir::Successor> fs, gs;
    int checked = 0;
    for (const ir::SparseBelief& b : TestBeliefs(m, 60)) {
      for (int a = 0; a < m.num_actions(); ++a) {
        const std::string what = c.Name() + " action " + m.actions[a] + " at a belief on " +
                                 std::to_string(b.nnz()) + " states";
        // The prediction against b^T T_a.
        Eigen::VectorXd pred = (b.Dense(m.num_states()).transpose() * m.T[a]).transpose();
        ir::SparseBelief p;
        fact.Predict(b, a, &p);
        ExpectClose(p, ir::SparseBelief::FromDense(pred), 1e-12, what + " (prediction)");
        for (double min_p : {0.0, 1e-3}) {
          flat.Successors(b, a, &fs, min_p);
          fact.Successors(b, a, &gs, min_p);
          ASSERT_EQ(fs.size(), gs.size()) << what;
          for (size_t i = 0; i < fs.size(); ++i) {
            ASSERT_EQ(fs[i].z, gs[i].z) << what;
            ASSERT_NEAR(fs[i].p, gs[i].p, 1e-12) << what;
            ExpectClose(fs[i].b, gs[i].b, 1e-12, what + " z " + m.observations[fs[i].z]);
          }
        }
        flat.Successors(b, a, &fs);
        for (size_t i = 0; i < fs.size(); i += 1 + fs.size() / 16) {  // Update costs a whole prediction
          const ir::Successor& s = fs[i];
          ir::SparseBelief x, y;
          const double px = flat.Update(b, a, s.z, &x), py = fact.Update(b, a, s.z, &y);
          ASSERT_NEAR(px, py, 1e-12) << what;
          ExpectClose(x, y, 1e-12, what + " Update z " + m.observations[s.z]);
          ++checked;
        }
        // An observation that cannot follow: both report 0 and leave `out` alone.
        for (int z = 0; z < m.num_observations(); ++z)
          if (std::none_of(fs.begin(), fs.end(), [z](const ir::Successor& s) { return s.z == z; })) {
            ir::SparseBelief x;
            EXPECT_EQ(fact.Update(b, a, z, &x), 0.0) << what;
            EXPECT_EQ(x.nnz(), 0u) << what;
            break;
          }
      }
    }
    EXPECT_GT(checked, 0) << c.Name();
  }
}

TEST(DbnKernels, EliminationProductAgreesWithTheFlatProductTo1e12) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Case& c : Cases()) {
    ir::Model m = Load(c);
    ir::DbnTransitionProduct prod(*m.dbn);
    ASSERT_TRUE(prod.ok()) << c.Name();
    const int S = m.num_states();
    for (int rep = 0; rep < 3; ++rep) {
      Eigen::VectorXd w(S);
      for (int s = 0; s < S; ++s) w[s] = rep == 0 ? 1.0 : 100.0 * u(rng);
      for (int a = 0; a < m.num_actions(); ++a) {
        Eigen::VectorXd flat = m.T[a] * w, fact(S);
        prod.Multiply(a, w.data(), fact.data());
        const double scale = std::max(1.0, w.cwiseAbs().maxCoeff());
        EXPECT_LE((flat - fact).cwiseAbs().maxCoeff(), 1e-12 * scale) << c.Name() << " action " << m.actions[a];
      }
    }
  }
}

TEST(DbnKernels, EliminationProductAndFibAreTheSameBytesForAnySplit) {
  ir::Model m = Load({"search_and_safety.ipomdp", {}});
  ir::DbnTransitionProduct prod(*m.dbn);
  const int S = m.num_states();
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(S, -3.0, 7.0), x(S), y(S);
  // A runner that cuts every loop into uneven pieces, processed last to first.
  ir::RangeRunner uneven = [](int64_t n, int64_t, const std::function<void(int64_t, int64_t)>& fn) {
    std::vector<std::pair<int64_t, int64_t>> parts;
    for (int64_t b = 0, len = 1; b < n; b += len, len = len * 3 + 1) parts.push_back({b, std::min(n, b + len)});
    for (size_t i = parts.size(); i-- > 0;) fn(parts[i].first, parts[i].second);
  };
  for (int a = 0; a < m.num_actions(); ++a) {
    prod.Multiply(a, w.data(), x.data());
    prod.Multiply(a, w.data(), y.data(), uneven);
    EXPECT_EQ(0, std::memcmp(x.data(), y.data(), sizeof(double) * S)) << a;
  }
  // The FIB backup, its decisions and the transition under them, likewise.
  ir::DbnFibBackup fib(m);
  ASSERT_TRUE(fib.ok());
  std::vector<Eigen::VectorXd> alpha(m.num_actions()), p, q;
  for (int b = 0; b < m.num_actions(); ++b) alpha[b] = Eigen::VectorXd::LinSpaced(S, 10.0 * b, -5.0 + b);
  std::vector<std::vector<int32_t>> dp, dq;
  fib.Backup(alpha, &p, &dp);
  fib.Backup(alpha, &q, &dq, uneven);
  EXPECT_EQ(dp, dq);
  for (int a = 0; a < m.num_actions(); ++a) EXPECT_EQ(0, std::memcmp(p[a].data(), q[a].data(), sizeof(double) * S));
  fib.Transition(dp, alpha, &p);
  fib.Transition(dp, alpha, &q, uneven);
  for (int a = 0; a < m.num_actions(); ++a) {
    EXPECT_EQ(0, std::memcmp(p[a].data(), q[a].data(), sizeof(double) * S));
    // Backup = R + gamma Transition at its own decisions.
    std::vector<Eigen::VectorXd> applied;
    fib.Apply(dp, alpha, &applied);
    const Eigen::VectorXd direct = m.R.col(a) + m.discount * p[a];
    EXPECT_LE((direct - applied[a]).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, direct.cwiseAbs().maxCoeff()));
  }
}

// The FIB backup from the flat rows, as FibRows computes it: per (a, s), the sum over z of the
// best a' of sum_s' T_a(s, s') O_a(s', z) alpha_a'(s').
std::vector<Eigen::VectorXd> FlatFib(const ir::Model& m, const std::vector<Eigen::VectorXd>& alpha) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  std::vector<Eigen::VectorXd> next(A, Eigen::VectorXd(S));
  std::vector<double> acc(static_cast<size_t>(Z) * A);
  std::vector<char> mark(Z, 0);
  std::vector<int> touched;
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      touched.clear();
      for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t)
        for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o) {
          const int z = static_cast<int>(o.col());
          if (!mark[z]) {
            mark[z] = 1;
            touched.push_back(z);
            for (int b = 0; b < A; ++b) acc[z * A + b] = 0;
          }
          for (int b = 0; b < A; ++b) acc[z * A + b] += t.value() * o.value() * alpha[b][t.col()];
        }
      double sum = 0;
      for (int z : touched) {
        mark[z] = 0;
        sum += *std::max_element(acc.begin() + z * A, acc.begin() + (z + 1) * A);
      }
      next[a][s] = m.R(s, a) + m.discount * sum;
    }
  return next;
}

TEST(DbnKernels, FactoredFibBackupAgreesWithTheFlatRowsTo1e12) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (const Case& c : Cases()) {
    ir::Model m = Load(c);
    ir::DbnFibBackup fib(m);
    ASSERT_TRUE(fib.ok()) << c.Name();
    const int S = m.num_states(), A = m.num_actions();
    std::vector<Eigen::VectorXd> alpha(A, Eigen::VectorXd(S)), next, again;
    for (int rep = 0; rep < 2; ++rep) {
      for (int b = 0; b < A; ++b)
        for (int s = 0; s < S; ++s) alpha[b][s] = rep == 0 ? 10.0 * b - 0.001 * s : u(rng);
      std::vector<std::vector<int32_t>> decisions;
      fib.Backup(alpha, &next, &decisions);
      const std::vector<Eigen::VectorXd> flat = FlatFib(m, alpha);
      for (int a = 0; a < A; ++a)
        EXPECT_LE((flat[a] - next[a]).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, flat[a].cwiseAbs().maxCoeff()))
            << c.Name() << " action " << a;
      // The decisions taken reproduce the backup; fixed decisions "always a' = 0" give
      // R_a + gamma T_a alpha_0 (the observations sum out).
      fib.Apply(decisions, alpha, &again);
      for (int a = 0; a < A; ++a) EXPECT_EQ(0, std::memcmp(again[a].data(), next[a].data(), sizeof(double) * S));
      for (auto& d : decisions) std::fill(d.begin(), d.end(), 0);
      fib.Apply(decisions, alpha, &again);
      for (int a = 0; a < A; ++a) {
        Eigen::VectorXd direct = m.R.col(a) + m.discount * (m.T[a] * alpha[0]);
        EXPECT_LE((direct - again[a]).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, direct.cwiseAbs().maxCoeff()))
            << c.Name() << " action " << a;
      }
    }
  }
}

TEST(DbnKernels, FactoredKernelsPayOnSearchAndSafety) {
  ir::Model m = Load({"search_and_safety.ipomdp", {}});
  ir::DbnTransitionProduct prod(*m.dbn);
  ir::DbnBeliefUpdater upd(m);
  for (int a = 0; a < m.num_actions(); ++a) {
    EXPECT_LT(prod.Ops(a) * 5, m.T[a].nonZeros()) << a;
    EXPECT_FALSE(upd.PreferFactored(a, 1)) << a;  // a belief on one state: the flat row
    EXPECT_TRUE(upd.PreferFactored(a, m.num_states())) << a;
  }
  ir::DbnFibBackup fib(m);
  EXPECT_LT(fib.Ops() * 20, fib.FlatOps()) << fib.Ops() << " vs " << fib.FlatOps();
}

}  // namespace
}  // namespace ipomdpc::sema
