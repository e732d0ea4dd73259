// The point-based kernels that never touch all of Z (belief successors, point backups, the FIB
// row kernel) against plain dense computations written out here from the definitions, on every
// shared benchmark model and every model in models/; and the same bytes for 1 and 2 threads.
//
// Dense references: tau(b, a, z) = O_a(., z) .* (T_a^T b) / P(z | b, a) for every z; the backup
// at b takes, per observation, the stored vector best at tau(b, a, z) (the one best at b where
// P(z | b, a) = 0) and returns R_a + gamma T_a sum_z O_a(., z) .* alpha_z for the best action;
// the FIB is iterated as in Hauskrecht (2000) from R_max / (1 - gamma) until it settles.
// On the large models with a DBN (the factored kernels of ir/dbn_choice.hpp) the bounds and
// products also equal the flat kernels' on the same model without its DBN.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "ir/dbn.hpp"
#include "sema/lower.hpp"
#include "solve/point/alpha_set.hpp"
#include "solve/point/belief.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/point_common.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve::point {
namespace {

namespace fs = std::filesystem;

struct Named {
  std::string name;
  ir::Model model;
};

// Every shared benchmark (.POMDP) and every models/*.ipomdp, sorted by name.
std::vector<Named> AllModels() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp"))
    files.push_back(e.path().string());
  for (const auto& e : fs::directory_iterator(std::string(IPOMDPC_SOURCE_DIR) + "/models"))
    if (e.path().extension() == ".ipomdp") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<Named> out;
  for (const auto& f : files) {
    ir::Model m = support::LoadModel(f);  // as ipomdpc loads it; a failure fails the test
    if (m.num_states() > 0 && m.discount < 1) out.push_back({fs::path(f).filename().string(), std::move(m)});
  }
  return out;
}

const std::vector<Named>& Models() {
  static const std::vector<Named> models = AllModels();
  return models;
}

// The dense observation matrices, once per model.
const std::vector<Eigen::MatrixXd>& DenseO(const ir::Model& m) {
  static const ir::Model* cached = nullptr;
  static std::vector<Eigen::MatrixXd> o;
  if (cached != &m) {
    o.clear();
    for (const auto& x : m.O) o.emplace_back(Eigen::MatrixXd(x));
    cached = &m;
  }
  return o;
}

// The dense belief update for one observation from the predicted distribution T_a^T b:
// P(z | b, a) and the next belief (zero vector when P = 0).
double DenseUpdate(const ir::Model& m, const Eigen::VectorXd& pred, int a, int z, Eigen::VectorXd* next) {
  const Eigen::VectorXd nb = pred.cwiseProduct(DenseO(m)[a].col(z));
  const double p = nb.sum();
  *next = p > 0 ? Eigen::VectorXd(nb / p) : nb;
  return p;
}

double MaxAt(const std::vector<Eigen::VectorXd>& set, const Eigen::VectorXd& b, int* arg) {
  double best = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < set.size(); ++i)
    if (double v = set[i].dot(b); v > best) {
      best = v;
      *arg = static_cast<int>(i);
    }
  return best;
}

// Beliefs reached from b0 by a short random walk (a deterministic one: the Rng's fixed seed).
std::vector<SparseBelief> SomeBeliefs(const PointModel& pm, const ir::Model& m, int count) {
  Rng rng(7);
  std::vector<SparseBelief> out{SparseBelief::FromDense(m.start)};
  std::vector<Successor> succ;
  SparseBelief b = out[0];
  // Walks of up to five steps, each from b0.
  for (int step = 1; static_cast<int>(out.size()) < count && step < 100 * count; ++step) {
    pm.Successors(b, rng.Below(m.num_actions()), &succ);
    if (succ.empty() || step % 6 == 0) {
      b = out[0];
      continue;
    }
    b = succ[rng.Below(static_cast<int>(succ.size()))].b;
    out.push_back(b);
  }
  return out;
}

double Scale(const ir::Model& m) { return std::max(1.0, m.R.cwiseAbs().maxCoeff() / (1 - m.discount)); }

TEST(SparseObservations, SuccessorsEqualTheDenseUpdate) {
  for (const auto& [name, m] : Models()) {
    SCOPED_TRACE(name);
    PointModel pm(m);
    std::vector<Successor> succ;
    for (const SparseBelief& b : SomeBeliefs(pm, m, 12)) {
      const Eigen::VectorXd db = b.Dense(m.num_states());
      for (int a = 0; a < m.num_actions(); ++a) {
        const Eigen::VectorXd pred = m.T[a].transpose() * db;
        pm.Successors(b, a, &succ);
        size_t k = 0;
        double total = 0;
        for (int z = 0; z < m.num_observations(); ++z) {
          Eigen::VectorXd nb;
          const double p = DenseUpdate(m, pred, a, z, &nb);
          if (!(p > kMinObservationProbability)) continue;
          total += p;
          ASSERT_LT(k, succ.size()) << "observation " << z << " (P = " << p << ") is missing";
          ASSERT_EQ(succ[k].z, z);
          EXPECT_NEAR((succ[k].b.Dense(m.num_states()) - nb).cwiseAbs().maxCoeff(), 0.0, 1e-12);
          ++k;
        }
        EXPECT_EQ(k, succ.size()) << "successors for impossible observations";
        for (size_t j = 0; j < succ.size(); ++j) {
          Eigen::VectorXd nb;
          EXPECT_NEAR(succ[j].p, DenseUpdate(m, pred, a, succ[j].z, &nb) / total, 1e-12);
        }
      }
    }
  }
}

TEST(SparseObservations, BackupEqualsTheDenseBackup) {
  for (const auto& [name, m] : Models()) {
    SCOPED_TRACE(name);
    PointModel pm(m);
    const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
    // A stored set: the blind vectors and a few random ones around them.
    ActionVectors blind = BlindPolicyVectors(pm);
    AlphaSet set;
    std::vector<Eigen::VectorXd> dense_set;
    Rng rng(11);
    for (int a = 0; a < A; ++a)
      for (int k = 0; k < 3; ++k) {
        Alpha al;
        al.v = blind.vectors[a];
        if (k > 0)
          for (int s = 0; s < S; ++s) al.v[s] += (rng.Uniform() - 0.5) * 0.2 * Scale(m);
        al.action = a;
        if (set.Add(al)) dense_set.push_back(al.v);
      }
    dense_set.clear();
    for (const auto& al : set.alphas()) dense_set.push_back(al.v);
    std::vector<std::vector<Successor>> succ(A);
    for (const SparseBelief& b : SomeBeliefs(pm, m, 8)) {
      for (int a = 0; a < A; ++a) pm.Successors(b, a, &succ[a]);
      BackupResult sparse = set.Backup(pm, b, MakeRefs(succ));
      // Dense: every observation, every stored vector, every state.
      const Eigen::VectorXd db = b.Dense(S);
      int fallback = 0;
      MaxAt(dense_set, db, &fallback);
      double best_q = -std::numeric_limits<double>::infinity();
      Eigen::VectorXd best_v;
      int best_a = -1;
      for (int a = 0; a < A; ++a) {
        double q = m.R.col(a).dot(db);
        const Eigen::VectorXd pred = m.T[a].transpose() * db;
        const Eigen::MatrixXd& O = DenseO(m)[a];
        // P(z | b, a) normalised over the possible observations, as the successors give it (a
        // model whose rows sum to 1 - 1e-6, like 1d.POMDP's, gives them a total below 1).
        double total = 0;
        for (int z = 0; z < Z; ++z) {
          Eigen::VectorXd nb;
          if (const double p = DenseUpdate(m, pred, a, z, &nb); p > kMinObservationProbability) total += p;
        }
        Eigen::VectorXd w = Eigen::VectorXd::Zero(S);
        for (int z = 0; z < Z; ++z) {
          Eigen::VectorXd nb;
          const double p = DenseUpdate(m, pred, a, z, &nb);
          int arg = fallback;
          if (p > kMinObservationProbability) q += m.discount * p / total * MaxAt(dense_set, nb, &arg);
          w += O.col(z).cwiseProduct(dense_set[arg]);
        }
        EXPECT_NEAR(sparse.q[a], q, 1e-9 * Scale(m)) << "action " << a;
        if (q > best_q + 1e-9 * Scale(m)) {
          best_q = q;
          best_a = a;
          best_v = m.R.col(a) + m.discount * (m.T[a] * w);
        }
      }
      ASSERT_EQ(sparse.alpha.action, best_a);
      EXPECT_LE((sparse.alpha.v - best_v).cwiseAbs().maxCoeff(), 1e-10 * Scale(m));
    }
  }
}

// The FIB by plain value iteration over every observation, from the constant upper bound.
std::vector<Eigen::VectorXd> DenseFib(const ir::Model& m) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  std::vector<Eigen::VectorXd> v(A, Eigen::VectorXd::Constant(S, m.R.maxCoeff() / (1 - m.discount)));
  for (int it = 0; it < 20000; ++it) {
    std::vector<Eigen::VectorXd> next(A);
    double change = 0;
    for (int a = 0; a < A; ++a) {
      Eigen::VectorXd acc = Eigen::VectorXd::Zero(S);
      for (int z = 0; z < Z; ++z) {
        Eigen::MatrixXd w(S, A);
        for (int b = 0; b < A; ++b) w.col(b) = DenseO(m)[a].col(z).cwiseProduct(v[b]);
        const Eigen::MatrixXd tw = m.T[a] * w;
        acc += tw.rowwise().maxCoeff();
      }
      next[a] = m.R.col(a) + m.discount * acc;
      change = std::max(change, (next[a] - v[a]).cwiseAbs().maxCoeff());
    }
    v = next;
    if (change < 1e-11 * Scale(m)) break;
  }
  return v;
}

TEST(SparseObservations, FibEqualsTheDenseFib) {
  for (const auto& [name, m] : Models()) {
    // The dense reference costs |Z| products of T_a with an |S| x |A| matrix per sweep.
    if (static_cast<int64_t>(m.num_states()) * m.num_observations() > 200000) continue;
    SCOPED_TRACE(name);
    PointModel pm(m);
    ActionVectors fib = FibVectors(pm);
    const Eigen::VectorXd mdp = MdpValues(pm);
    ActionVectors qmdp = QmdpVectors(pm, mdp);
    const std::vector<Eigen::VectorXd> ref = DenseFib(m);
    for (int a = 0; a < m.num_actions(); ++a) {
      EXPECT_LE((fib.vectors[a] - ref[a]).cwiseAbs().maxCoeff(), 1e-8 * Scale(m)) << "action " << a;
      // Upper bounds in order, pointwise: FIB <= QMDP <= MDP (up to rounding).
      EXPECT_LE((fib.vectors[a] - qmdp.vectors[a]).maxCoeff(), 1e-12 * Scale(m));
      EXPECT_LE((qmdp.vectors[a] - mdp).maxCoeff(), 1e-12 * Scale(m));
      // The FIB bounds the exact fixed point from above (within the reference's convergence).
      EXPECT_GE((fib.vectors[a] - ref[a]).minCoeff(), -1e-9 * Scale(m));
    }
  }
}

// Threads only split the work: the same bytes for 1 and 2 workers.
TEST(Threads, OneAndTwoWorkersGiveTheSameBytes) {
  for (const Named& model : Models()) {
    // Not a structured binding: C++17 lambdas (run, below) cannot capture one (clang rejects it).
    const std::string& name = model.name;
    const ir::Model& m = model.model;
    if (name != "hallway.POMDP" && name != "search_and_safety.ipomdp" && name != "RockSample_4_4.pomdp") continue;
    SCOPED_TRACE(name);
    PointModel one(m, 1), two(m, 2);
    ActionVectors f1 = FibVectors(one), f2 = FibVectors(two);
    ActionVectors b1 = BlindPolicyVectors(one), b2 = BlindPolicyVectors(two);
    for (int a = 0; a < m.num_actions(); ++a) {
      EXPECT_EQ(0, std::memcmp(f1.vectors[a].data(), f2.vectors[a].data(), sizeof(double) * m.num_states()));
      EXPECT_EQ(0, std::memcmp(b1.vectors[a].data(), b2.vectors[a].data(), sizeof(double) * m.num_states()));
    }
    // A precision-stopped search (no clock involved).
    auto run = [&](int threads) {
      SolverOptions opts;
      opts.solver = "sarsop";
      opts.threads = threads;
      opts.point.precision = name == "hallway.POMDP" ? 0.35 : name == "search_and_safety.ipomdp" ? 2.0 : 1e-3;
      auto s = MakeSolver(opts);
      StopControl stop;
      auto r = (**s)(m, stop);
      EXPECT_TRUE(r.ok());
      return r.ok() ? *r : SolveResult{};
    };
    SolveResult r1 = run(1), r2 = run(2);
    ASSERT_EQ(r1.value_function.vectors.size(), r2.value_function.vectors.size());
    EXPECT_EQ(r1.stats.iterations, r2.stats.iterations);
    EXPECT_EQ(*r1.stats.lower, *r2.stats.lower);
    EXPECT_EQ(*r1.stats.upper, *r2.stats.upper);
    for (size_t i = 0; i < r1.value_function.vectors.size(); ++i) {
      const auto& v1 = r1.value_function.vectors[i];
      const auto& v2 = r2.value_function.vectors[i];
      EXPECT_EQ(v1.action, v2.action);
      EXPECT_EQ(v1.successor, v2.successor);
      EXPECT_EQ(0, std::memcmp(v1.values.data(), v2.values.data(), sizeof(double) * m.num_states()));
    }
  }
}

// Grown members of search_and_safety: 3,840 states (levels 10, 6 distance bins), and 10,240
// (levels 20, 8 bins), large enough for the factored kernels' loops to be split over two workers.
ir::Model LoadGrown(const char* levels, const char* bins) {
  diag::Sink sink;
  sema::LowerOptions opts;
  opts.defines = {{"levels", levels}, {"distance_bins", bins}};
  auto r = sema::LoadIpomdpFile(std::string(IPOMDPC_SOURCE_DIR) + "/bench/structured/search_and_safety_grown.ipomdp",
                                opts, sink);
  EXPECT_TRUE(r.ok());
  return r.ok() ? std::move(*r) : ir::Model{};
}

// The same model without its DBN: every kernel flat.
ir::Model Flat(const ir::Model& m) {
  ir::Model f = m;
  f.dbn = nullptr;
  return f;
}

void ExpectClose(const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y, double tol) {
  ASSERT_EQ(x.size(), y.size());
  for (size_t a = 0; a < x.size(); ++a) EXPECT_LE((x[a] - y[a]).cwiseAbs().maxCoeff(), tol) << "action " << a;
}

// The factored products, bound iterations and belief updates against the flat ones.
TEST(Factored, BoundsAndKernelsEqualTheFlatOnes) {
  std::vector<std::pair<std::string, const ir::Model*>> cases;
  for (const auto& [name, m] : Models())
    if (name == "search_and_safety.ipomdp") cases.push_back({name, &m});
  const ir::Model grown = LoadGrown("10", "6");
  cases.push_back({"search_and_safety_grown -D levels=10 -D distance_bins=6", &grown});
  ASSERT_EQ(cases.size(), 2u);
  for (const auto& [name, mp] : cases) {
    SCOPED_TRACE(name);
    const ir::Model& m = *mp;
    const ir::Model flat_model = Flat(m);
    PointModel fact(m), flat(flat_model);
    ASSERT_TRUE(fact.factored_product());
    ASSERT_FALSE(flat.factored_product());
    ASSERT_TRUE(fact.updater().has_factored());
    ASSERT_TRUE(fact.fib());
    // --kernels flat on the model with its DBN: flat as without it.
    const PointModel forced(m, 1, ir::KernelMode::kFlat);
    EXPECT_FALSE(forced.factored_product());
    EXPECT_FALSE(forced.updater().has_factored());
    EXPECT_FALSE(forced.fib());
    const double tol = 1e-9 * Scale(m);
    Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(m.num_states(), -3.0, 7.0), x, y;
    for (int a = 0; a < m.num_actions(); ++a) {
      fact.MultiplyT(a, w, &x);
      flat.MultiplyT(a, w, &y);
      EXPECT_LE((x - y).cwiseAbs().maxCoeff(), 1e-12 * 7.0) << "T w, action " << a;
    }
    std::vector<int> pi(m.num_states());
    for (int s = 0; s < m.num_states(); ++s) pi[s] = (s * 7) % m.num_actions();
    fact.MultiplyPolicy(pi, w, &x);
    flat.MultiplyPolicy(pi, w, &y);
    EXPECT_LE((x - y).cwiseAbs().maxCoeff(), 1e-12 * 7.0) << "T_pi w";
    const Eigen::VectorXd mdp_f = MdpValues(fact), mdp = MdpValues(flat);
    EXPECT_LE((mdp_f - mdp).cwiseAbs().maxCoeff(), tol) << "MDP";
    ExpectClose(FibVectors(fact).vectors, FibVectors(flat).vectors, tol);
    ExpectClose(BlindPolicyVectors(fact).vectors, BlindPolicyVectors(flat).vectors, tol);
    // Belief updates, chosen per belief (flat on the small supports reached from b0, factored
    // on a spread belief), as the flat ones.
    std::vector<SparseBelief> beliefs = SomeBeliefs(flat, m, 8);
    beliefs.push_back(SparseBelief::FromDense(Eigen::VectorXd::Constant(m.num_states(), 1.0 / m.num_states())));
    std::vector<Successor> fs, gs;
    for (const SparseBelief& b : beliefs)
      for (int a = 0; a < m.num_actions(); ++a) {
        fact.Successors(b, a, &fs);
        flat.Successors(b, a, &gs);
        ASSERT_EQ(fs.size(), gs.size());
        for (size_t i = 0; i < fs.size(); ++i) {
          ASSERT_EQ(fs[i].z, gs[i].z);
          ASSERT_NEAR(fs[i].p, gs[i].p, 1e-12);
          ASSERT_EQ(fs[i].b.idx, gs[i].b.idx);
          for (size_t k = 0; k < fs[i].b.val.size(); ++k) ASSERT_NEAR(fs[i].b.val[k], gs[i].b.val[k], 1e-12);
        }
      }
    EXPECT_GT(fact.updater().factored_calls(), 0);
    EXPECT_GT(fact.updater().flat_calls(), 0);
  }
}

// The factored kernels split over two workers: the same bytes as one.
TEST(Factored, OneAndTwoWorkersGiveTheSameBytes) {
  const ir::Model m = LoadGrown("20", "8");
  PointModel one(m, 1), two(m, 2);
  ASSERT_TRUE(two.factored_product());
  const Eigen::VectorXd v1 = MdpValues(one), v2 = MdpValues(two);
  EXPECT_EQ(0, std::memcmp(v1.data(), v2.data(), sizeof(double) * m.num_states()));
  ActionVectors f1 = FibVectors(one), f2 = FibVectors(two);
  ActionVectors b1 = BlindPolicyVectors(one), b2 = BlindPolicyVectors(two);
  for (int a = 0; a < m.num_actions(); ++a) {
    EXPECT_EQ(0, std::memcmp(f1.vectors[a].data(), f2.vectors[a].data(), sizeof(double) * m.num_states()));
    EXPECT_EQ(0, std::memcmp(b1.vectors[a].data(), b2.vectors[a].data(), sizeof(double) * m.num_states()));
  }
}

}  // namespace
}  // namespace ipomdpc::solve::point
