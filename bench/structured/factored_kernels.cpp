// Flat against factored kernels on a .ipomdp model (docs/point-solvers.md, "Factored models"):
// time per call of out = T_a w (PointModel::MultiplyT's loop against DbnTransitionProduct) and
// of the belief update (ir::BeliefUpdater against DbnBeliefUpdater: Successors over every
// observation, Update for one) at beliefs on 1 to |S| states, with the operation counts the
// choosers use, so their constants can be calibrated; and the bytes of the flat T and O, the
// CPTs and the kernels' plans.
//
//   build/bench/structured/factored_kernels MODEL.ipomdp [-D name=value ...] [--seconds S]
//
// One line per measurement on stdout (JSON), a table on stderr. Single-threaded.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ir/belief.hpp"
#include "ir/dbn.hpp"
#include "ir/dbn_belief.hpp"
#include "ir/dbn_fib.hpp"
#include "ir/dbn_product.hpp"
#include "sema/lower.hpp"

using namespace ipomdpc;

namespace {

using Clock = std::chrono::steady_clock;

double g_seconds = 0.5;  // per measurement

// Seconds per call of fn: the least of 5 rounds of g_seconds / 5 each (the machine is shared; the
// least is the figure least disturbed by other processes).
template <typename Fn>
double TimePerCall(Fn fn) {
  fn();  // warm the caches and the scratch buffers
  double best = 1e300;
  for (int round = 0; round < 5; ++round) {
    int64_t calls = 0;
    const auto t0 = Clock::now();
    double elapsed = 0;
    for (int64_t batch = 1;; batch *= 2) {
      for (int64_t i = 0; i < batch; ++i) fn();
      calls += batch;
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      if (elapsed >= g_seconds / 5) break;
    }
    best = std::min(best, elapsed / static_cast<double>(calls));
  }
  return best;
}

// The loop of PointModel::MultiplyT on one thread.
void FlatMultiply(const ir::SparseMatrix& T, const double* x, double* y) {
  const auto* outer = T.outerIndexPtr();
  const auto* inner = T.innerIndexPtr();
  const auto* vals = T.valuePtr();
  for (Eigen::Index s = 0; s < T.rows(); ++s) {
    double acc = 0;
    for (int j = outer[s]; j < outer[s + 1]; ++j) acc += vals[j] * x[inner[j]];
    y[s] = acc;
  }
}

// The FIB backup from the flat rows: the value part of FibRows (solve/point/bounds.cpp), one
// thread, alpha interleaved |S| x |A|.
struct FlatFib {
  explicit FlatFib(const ir::Model& m)
      : m(m), acc(static_cast<size_t>(m.num_observations()) * m.num_actions()), mark(m.num_observations(), 0) {}
  void operator()(const std::vector<double>& alpha, std::vector<Eigen::VectorXd>* next) {
    const int S = m.num_states(), A = m.num_actions();
    for (int a = 0; a < A; ++a) {
      const auto& T = m.T[a];
      const auto& O = m.O[a];
      const auto *to = T.outerIndexPtr(), *ti = T.innerIndexPtr(), *oo = O.outerIndexPtr(), *oi = O.innerIndexPtr();
      const double *tv = T.valuePtr(), *ov = O.valuePtr();
      Eigen::VectorXd& out = (*next)[a];
      out.resize(S);
      for (int s = 0; s < S; ++s) {
        touched.clear();
        for (int j = to[s]; j < to[s + 1]; ++j) {
          const int s2 = ti[j];
          const double* al = alpha.data() + static_cast<size_t>(s2) * A;
          for (int k = oo[s2]; k < oo[s2 + 1]; ++k) {
            const int z = oi[k];
            const double q = tv[j] * ov[k];
            double* ac = acc.data() + static_cast<size_t>(z) * A;
            if (!mark[z]) {
              mark[z] = 1;
              touched.push_back(z);
              for (int b = 0; b < A; ++b) ac[b] = q * al[b];
            } else {
              for (int b = 0; b < A; ++b) ac[b] += q * al[b];
            }
          }
        }
        double sum = 0;
        for (int z : touched) {
          const double* ac = acc.data() + static_cast<size_t>(z) * A;
          sum += *std::max_element(ac, ac + A);
          mark[z] = 0;
        }
        out[s] = m.R(s, a) + m.discount * sum;
      }
    }
  }
  const ir::Model& m;
  std::vector<double> acc;
  std::vector<char> mark;
  std::vector<int> touched;
};

// A belief on (about) n states: random weights on random states.
ir::SparseBelief RandomBelief(int S, int n, std::mt19937_64& rng) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(S);
  if (n >= S) {
    for (int s = 0; s < S; ++s) d[s] = 1.0 + static_cast<double>(rng() % 1000);
  } else {
    for (int i = 0; i < n; ++i) d[static_cast<int>(rng() % S)] += 1.0 + static_cast<double>(rng() % 1000);
  }
  return ir::SparseBelief::FromDense(d / d.sum());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MODEL.ipomdp [-D name=value ...] [--seconds S]\n", argv[0]);
    return 2;
  }
  sema::LowerOptions opts;
  std::string path = argv[1], defines;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-D") && i + 1 < argc) {
      auto d = sema::ParseDefine(argv[++i]);
      if (!d) {
        std::fputs(diag::Render(d.error()).c_str(), stderr);
        return 2;
      }
      opts.defines.push_back(*d);
      defines += std::string(" -D ") + argv[i];
    } else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) {
      g_seconds = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const auto t0 = Clock::now();
  diag::Sink sink;
  auto loaded = sema::LoadIpomdpFile(path, opts, sink);
  if (!loaded) {
    std::fputs(diag::Render(loaded.error()).c_str(), stderr);
    return 1;
  }
  const ir::Model& m = *loaded;
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const int S = m.num_states(), A = m.num_actions();
  const auto t1 = Clock::now();
  ir::DbnTransitionProduct prod(*m.dbn);
  ir::DbnBeliefUpdater upd(m);
  const double plan_s = std::chrono::duration<double>(Clock::now() - t1).count();
  int64_t t_bytes = 0, o_bytes = 0;
  for (int a = 0; a < A; ++a) {
    t_bytes += m.T[a].nonZeros() * 12 + (S + 1) * 4;
    o_bytes += m.O[a].nonZeros() * 12 + (S + 1) * 4;
  }
  int64_t t_cpt = 0, o_cpt = 0;
  for (const auto& c : m.dbn->transition) t_cpt += c.MemoryBytes();
  for (const auto& c : m.dbn->observation) o_cpt += c.MemoryBytes();
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  std::printf(
      "{\"model\": \"%s%s\", \"states\": %d, \"actions\": %d, \"observations\": %d, \"T_nonzeros\": %lld, "
      "\"T_bytes\": %lld, \"O_bytes\": %lld, \"T_cpt_bytes\": %lld, \"O_cpt_bytes\": %lld, \"product_plan_bytes\": "
      "%lld, \"belief_plan_bytes\": %lld, \"load_s\": %.3f, \"plan_s\": %.4f, \"peak_rss_mib\": %.1f}\n",
      path.c_str(), defines.c_str(), S, A, m.num_observations(), static_cast<long long>(m.TransitionNonzeros()),
      static_cast<long long>(t_bytes), static_cast<long long>(o_bytes), static_cast<long long>(t_cpt),
      static_cast<long long>(o_cpt), static_cast<long long>(prod.MemoryBytes()),
      static_cast<long long>(upd.MemoryBytes()), load_s, plan_s, ru.ru_maxrss / 1024.0);
  std::fprintf(stderr, "%s%s: %d states, %d actions; T %.1f MiB, CPTs %.1f KiB (O %.1f MiB, CPTs %.1f KiB)\n",
               path.c_str(), defines.c_str(), S, A, t_bytes / 1048576.0, t_cpt / 1024.0, o_bytes / 1048576.0,
               o_cpt / 1024.0);

  // T_a w.
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(S, -1.0, 2.0), y(S);
  for (int a = 0; a < A; ++a) {
    const double flat = TimePerCall([&] { FlatMultiply(m.T[a], w.data(), y.data()); });
    const double fact = prod.ok() ? TimePerCall([&] { prod.Multiply(a, w.data(), y.data()); }) : 0.0;
    const long long flat_ops = m.T[a].nonZeros(), fact_ops = prod.ok() ? prod.Ops(a) : 0;
    std::printf(
        "{\"kernel\": \"T w\", \"action\": \"%s\", \"flat_us\": %.3f, \"factored_us\": %.3f, \"flat_ops\": %lld, "
        "\"factored_ops\": %lld, \"flat_ns_per_op\": %.3f, \"factored_ns_per_op\": %.3f}\n",
        m.actions[a].c_str(), flat * 1e6, fact * 1e6, flat_ops, fact_ops, flat * 1e9 / flat_ops,
        fact_ops ? fact * 1e9 / fact_ops : 0.0);
    std::fprintf(stderr, "  T w [%s]: flat %.1f us (%lld ops), factored %.1f us (%lld ops): %.1fx\n",
                 m.actions[a].c_str(), flat * 1e6, flat_ops, fact * 1e6, fact_ops, fact > 0 ? flat / fact : 0.0);
  }

  // One FIB backup of every action.
  {
    ir::DbnFibBackup fib(m);
    std::vector<Eigen::VectorXd> alpha(A), next(A);
    std::vector<double> alpha_t(static_cast<size_t>(S) * A);
    for (int b = 0; b < A; ++b) alpha[b] = Eigen::VectorXd::LinSpaced(S, 10.0 * b, -5.0);
    for (int s = 0; s < S; ++s)
      for (int b = 0; b < A; ++b) alpha_t[static_cast<size_t>(s) * A + b] = alpha[b][s];
    FlatFib flat_fib(m);
    const double flat = TimePerCall([&] { flat_fib(alpha_t, &next); });
    const double fact = fib.ok() ? TimePerCall([&] { fib.Backup(alpha, &next); }) : 0.0;
    std::printf(
        "{\"kernel\": \"FIB backup\", \"flat_ms\": %.3f, \"factored_ms\": %.3f, \"flat_ops\": %lld, "
        "\"factored_ops\": %lld, \"factored_bytes\": %lld}\n",
        flat * 1e3, fact * 1e3, static_cast<long long>(fib.FlatOps()), static_cast<long long>(fib.ok() ? fib.Ops() : 0),
        static_cast<long long>(fib.MemoryBytes()));
    std::fprintf(stderr, "  FIB backup (all actions): flat %.2f ms (%lld ops), factored %.3f ms (%lld ops): %.1fx\n",
                 flat * 1e3, static_cast<long long>(fib.FlatOps()), fact * 1e3,
                 static_cast<long long>(fib.ok() ? fib.Ops() : 0), fact > 0 ? flat / fact : 0.0);
  }

  // Belief updates at beliefs on n states: the start belief, then random ones.
  std::mt19937_64 rng(1);
  std::vector<std::pair<std::string, ir::SparseBelief>> beliefs{{"b0", ir::SparseBelief::FromDense(m.start)}};
  for (int n = 1; n < S; n *= 4) beliefs.push_back({"random", RandomBelief(S, n, rng)});
  beliefs.push_back({"full", RandomBelief(S, S, rng)});
  ir::BeliefUpdater flat_upd(m);
  std::vector<ir::Successor> out;
  for (const auto& kind_belief : beliefs) {
    // Not a structured binding: C++17 lambdas (below) cannot capture one (clang rejects it).
    const std::string& kind = kind_belief.first;
    const ir::SparseBelief& b = kind_belief.second;
    for (int a = 0; a < A; ++a) {
      const int64_t n = static_cast<int64_t>(b.nnz());
      ir::SparseBelief pb;
      const double flat_p = TimePerCall([&] { flat_upd.Predict(b, a, &pb); });
      const double fact_p = TimePerCall([&] { upd.Predict(b, a, &pb); });
      const double flat = TimePerCall([&] { flat_upd.Successors(b, a, &out); });
      const double fact = TimePerCall([&] { upd.Successors(b, a, &out); });
      flat_upd.Successors(b, a, &out);
      const int z = out.empty() ? 0 : out[out.size() / 2].z;
      ir::SparseBelief nb;
      const double flat_u = TimePerCall([&] { flat_upd.Update(b, a, z, &nb); });
      const double fact_u = TimePerCall([&] { upd.Update(b, a, z, &nb); });
      std::printf(
          "{\"kernel\": \"belief update\", \"belief\": \"%s\", \"support\": %lld, \"action\": \"%s\", "
          "\"successors\": %zu, \"flat_predict_us\": %.3f, \"factored_predict_us\": %.3f, \"flat_successors_us\": %.3f, \"factored_successors_us\": %.3f, "
          "\"flat_update_us\": %.3f, \"factored_update_us\": %.3f, \"flat_ops\": %.0f, \"factored_ops\": %.0f, "
          "\"prefer_factored\": %s}\n",
          kind.c_str(), static_cast<long long>(n), m.actions[a].c_str(), out.size(), flat_p * 1e6, fact_p * 1e6, flat * 1e6, fact * 1e6,
          flat_u * 1e6, fact_u * 1e6, upd.FlatOps(a, n), upd.FactoredOps(a, n),
          upd.PreferFactored(a, n) ? "true" : "false");
      if (a == 0)
        std::fprintf(stderr,
                     "  update [%s] at %s on %lld states: predict flat %.1f us, factored %.1f us (%.2fx); "
                     "Successors flat %.1f us, factored %.1f us (%.2fx); "
                     "Update(z) flat %.1f us, factored %.1f us (%.2fx); chooser: %s\n",
                     m.actions[a].c_str(), kind.c_str(), static_cast<long long>(n), flat_p * 1e6, fact_p * 1e6,
                     flat_p / fact_p, flat * 1e6, fact * 1e6,
                     flat / fact, flat_u * 1e6, fact_u * 1e6, flat_u / fact_u,
                     upd.PreferFactored(a, n) ? "factored" : "flat");
    }
  }
  return 0;
}
