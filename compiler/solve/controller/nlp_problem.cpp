#include "solve/controller/nlp_problem.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <utility>

#include "solve/controller/child_process.hpp"

namespace ipomdpc::solve::controller {

std::vector<double> VariableLayout::Pack(const core::StochasticController& c, const Eigen::MatrixXd& Vq) const {
  std::vector<double> x(size());
  for (int q = 0; q < N; ++q)
    for (int s = 0; s < S; ++s) x[V(q, s)] = Vq(q, s);
  for (int q = 0; q < N; ++q)
    for (int a = 0; a < A; ++a) {
      x[Psi(q, a)] = c.Psi(q, a);
      for (int z = 0; z < Z; ++z)
        for (int q2 = 0; q2 < N; ++q2) x[W(c.EtaIndex(q, a, z, q2))] = c.Psi(q, a) * c.Eta(q, a, z, q2);
    }
  return x;
}

core::StochasticController VariableLayout::Unpack(const std::vector<double>& x, core::StochasticController c) const {
  for (int q = 0; q < N; ++q) {
    double ps = 0;
    for (int a = 0; a < A; ++a) ps += (c.Psi(q, a) = std::max(0.0, x[Psi(q, a)]));
    for (int a = 0; a < A; ++a) {
      c.Psi(q, a) = ps > 0 ? c.Psi(q, a) / ps : 1.0 / A;
      for (int z = 0; z < Z; ++z) {
        double t = 0;
        for (int q2 = 0; q2 < N; ++q2) t += (c.Eta(q, a, z, q2) = std::max(0.0, x[W(c.EtaIndex(q, a, z, q2))]));
        for (int q2 = 0; q2 < N; ++q2) c.Eta(q, a, z, q2) = t > 0 ? c.Eta(q, a, z, q2) / t : (q2 == q ? 1.0 : 0.0);
      }
    }
  }
  c.start = 0;
  return c;
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Sparse M_az = T_a diag(O_a[:, z]) and the structure the derivatives need.
struct Structure {
  int S, A, Z, N;
  std::vector<std::vector<std::pair<int, double>>> M;         // (a Z + z) * S + s -> [(s', T O)]
  std::vector<std::vector<int>> succ;                         // s -> sorted s' (with s itself)
  std::vector<std::vector<int>> local;                        // parallel to M: index of s' in succ[s]
  std::vector<std::vector<int>> pairs;                        // s -> possible a Z + z
  std::vector<std::vector<std::pair<int, double>>> osupport;  // a Z + z -> [(s', O)] with a predecessor
  std::vector<Index> row_start;                               // Bellman row s: offset within a q block
  Index bellman_block = 0;                                    // Jacobian entries of one q's Bellman rows
};

Structure Analyze(const ir::Model& m, int N) {
  Structure st;
  st.S = m.num_states();
  st.A = m.num_actions();
  st.Z = m.num_observations();
  st.N = N;
  const int S = st.S, A = st.A, Z = st.Z;
  st.M.assign(static_cast<size_t>(A) * Z * S, {});
  st.succ.assign(S, {});
  st.pairs.assign(S, {});
  st.osupport.assign(static_cast<size_t>(A) * Z, {});
  std::vector<char> has_pred(static_cast<size_t>(A) * S, 0);
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s)
      for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t) {
        if (t.value() == 0) continue;
        has_pred[static_cast<size_t>(a) * S + t.col()] = 1;
        for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o)
          if (o.value() != 0)
            st.M[(static_cast<size_t>(a) * Z + o.col()) * S + s].emplace_back(static_cast<int>(t.col()),
                                                                              t.value() * o.value());
      }
  for (int a = 0; a < A; ++a)
    for (int s2 = 0; s2 < S; ++s2) {
      if (!has_pred[static_cast<size_t>(a) * S + s2]) continue;
      for (ir::SparseMatrix::InnerIterator o(m.O[a], s2); o; ++o)
        if (o.value() != 0) st.osupport[static_cast<size_t>(a) * Z + o.col()].emplace_back(s2, o.value());
    }
  st.local.assign(st.M.size(), {});
  for (int s = 0; s < S; ++s) {
    std::vector<int> u{s};
    for (int k = 0; k < A * Z; ++k) {
      const auto& row = st.M[static_cast<size_t>(k) * S + s];
      if (!row.empty()) st.pairs[s].push_back(k);
      for (const auto& e : row) u.push_back(e.first);
    }
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    st.succ[s] = u;
    for (int k = 0; k < A * Z; ++k) {
      auto& loc = st.local[static_cast<size_t>(k) * S + s];
      for (const auto& e : st.M[static_cast<size_t>(k) * S + s])
        loc.push_back(static_cast<int>(std::lower_bound(u.begin(), u.end(), e.first) - u.begin()));
    }
  }
  Index off = 0;
  for (int s = 0; s < S; ++s) {
    st.row_start.push_back(off);
    off += static_cast<Index>(N) * st.succ[s].size() + A + static_cast<Index>(st.pairs[s].size()) * N;
  }
  st.bellman_block = off;
  return st;
}

class ControllerNlp : public Ipopt::TNLP {
 public:
  ControllerNlp(const ir::Model& m, const Structure& st, std::vector<double> x0, const StopControl& stop)
      : m_(m), st_(st), stop_(stop), x0_(std::move(x0)) {
    NS_ = st.N * st.S;
    NA_ = st.N * st.A;
    vmin_ = m.R.minCoeff() / (1 - m.discount);
    vmax_ = m.R.maxCoeff() / (1 - m.discount);
  }
  Index V(int q, int s) const { return q * st_.S + s; }
  Index Psi(int q, int a) const { return NS_ + q * st_.A + a; }
  Index W(int q, int a, int z, int q2) const {
    return NS_ + NA_ + ((static_cast<Index>(q) * st_.A + a) * st_.Z + z) * st_.N + q2;
  }
  Index W(int q, int az, int q2) const {
    return NS_ + NA_ + (static_cast<Index>(q) * st_.A * st_.Z + az) * st_.N + q2;
  }
  const std::vector<double>& solution() const { return sol_; }
  double objective() const { return obj_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    const int N = st_.N, A = st_.A, Z = st_.Z;
    n = NS_ + NA_ + static_cast<Index>(N) * A * Z * N;
    m = NS_ + N + N * A * Z;
    nnz_jac = N * st_.bellman_block + NA_ + static_cast<Index>(N) * A * Z * (N + 1);
    Index h = 0;
    for (const auto& sup : st_.osupport) h += static_cast<Index>(sup.size());
    nnz_h = h * N * N;
    style = TNLP::C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = i < NS_ ? vmin_ - 1 : 0.0;
      xu[i] = i < NS_ ? vmax_ + 1 : 1.0;
    }
    for (Index j = 0; j < m; ++j) gl[j] = gu[j] = 0.0;
    for (int q = 0; q < st_.N; ++q) gl[NS_ + q] = gu[NS_ + q] = 1.0;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = 0;
    for (int s = 0; s < st_.S; ++s) f -= m_.start[s] * x[V(0, s)];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    for (int s = 0; s < st_.S; ++s) g[V(0, s)] = -m_.start[s];
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const int S = st_.S, A = st_.A, Z = st_.Z, N = st_.N;
    const double gamma = m_.discount;
    for (int q = 0; q < N; ++q) {
      for (int s = 0; s < S; ++s) {
        double v = x[V(q, s)];
        for (int a = 0; a < A; ++a) v -= x[Psi(q, a)] * m_.R(s, a);
        for (int az : st_.pairs[s]) {
          for (const auto& [s2, p] : st_.M[static_cast<size_t>(az) * S + s]) {
            double acc = 0;
            for (int q2 = 0; q2 < N; ++q2) acc += x[W(q, az, q2)] * x[V(q2, s2)];
            v -= gamma * p * acc;
          }
        }
        g[q * S + s] = v;
      }
      double sum = 0;
      for (int a = 0; a < A; ++a) sum += x[Psi(q, a)];
      g[NS_ + q] = sum;
      for (int a = 0; a < A; ++a)
        for (int z = 0; z < Z; ++z) {
          double c = -x[Psi(q, a)];
          for (int q2 = 0; q2 < N; ++q2) c += x[W(q, a, z, q2)];
          g[NS_ + N + (q * A + a) * Z + z] = c;
        }
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    const int S = st_.S, A = st_.A, Z = st_.Z, N = st_.N;
    const double gamma = m_.discount;
    if (!values) {
      Index k = 0;
      for (int q = 0; q < N; ++q)
        for (int s = 0; s < S; ++s) {
          const Index row = q * S + s;
          for (int q2 = 0; q2 < N; ++q2)
            for (int s2 : st_.succ[s]) iRow[k] = row, jCol[k++] = V(q2, s2);
          for (int a = 0; a < A; ++a) iRow[k] = row, jCol[k++] = Psi(q, a);
          for (int az : st_.pairs[s])
            for (int q2 = 0; q2 < N; ++q2) iRow[k] = row, jCol[k++] = W(q, az, q2);
        }
      for (int q = 0; q < N; ++q)
        for (int a = 0; a < A; ++a) iRow[k] = NS_ + q, jCol[k++] = Psi(q, a);
      for (int q = 0; q < N; ++q)
        for (int a = 0; a < A; ++a)
          for (int z = 0; z < Z; ++z) {
            const Index row = NS_ + N + (q * A + a) * Z + z;
            for (int q2 = 0; q2 < N; ++q2) iRow[k] = row, jCol[k++] = W(q, a, z, q2);
            iRow[k] = row, jCol[k++] = Psi(q, a);
          }
      return true;
    }
    Index k = 0;
    for (int q = 0; q < N; ++q)
      for (int s = 0; s < S; ++s) {
        const Index base = k;
        const int width = static_cast<int>(st_.succ[s].size());
        std::fill(values + base, values + base + static_cast<Index>(N) * width, 0.0);
        const int self = static_cast<int>(std::lower_bound(st_.succ[s].begin(), st_.succ[s].end(), s) -
                                          st_.succ[s].begin());
        values[base + static_cast<Index>(q) * width + self] += 1.0;
        for (int az : st_.pairs[s]) {
          const auto& row = st_.M[static_cast<size_t>(az) * S + s];
          const auto& loc = st_.local[static_cast<size_t>(az) * S + s];
          for (size_t e = 0; e < row.size(); ++e)
            for (int q2 = 0; q2 < N; ++q2)
              values[base + static_cast<Index>(q2) * width + loc[e]] -=
                  gamma * row[e].second * x[W(q, az, q2)];
        }
        k = base + static_cast<Index>(N) * width;
        for (int a = 0; a < A; ++a) values[k++] = -m_.R(s, a);
        for (int az : st_.pairs[s]) {
          const auto& row = st_.M[static_cast<size_t>(az) * S + s];
          for (int q2 = 0; q2 < N; ++q2) {
            double c = 0;
            for (const auto& [s2, p] : row) c += p * x[V(q2, s2)];
            values[k++] = -gamma * c;
          }
        }
      }
    for (int q = 0; q < N; ++q)
      for (int a = 0; a < A; ++a) values[k++] = 1.0;
    for (int q = 0; q < N; ++q)
      for (int a = 0; a < A; ++a)
        for (int z = 0; z < Z; ++z) {
          for (int q2 = 0; q2 < N; ++q2) values[k++] = 1.0;
          values[k++] = -1.0;
        }
    return true;
  }

  // Lagrangian Hessian: only the bilinear w * V terms of the Bellman rows,
  //   d2/dw(q,a,z,q') dV(q',s') = -gamma O(s',a,z) sum_s lambda(q,s) T(s,a,s').
  bool eval_h(Index, const Number*, bool, Number, Index, const Number* lambda, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    const int S = st_.S, A = st_.A, Z = st_.Z, N = st_.N;
    Index k = 0;
    if (!values) {
      for (int q = 0; q < N; ++q)
        for (int az = 0; az < A * Z; ++az)
          for (int q2 = 0; q2 < N; ++q2)
            for (const auto& [s2, o] : st_.osupport[az]) iRow[k] = W(q, az, q2), jCol[k++] = V(q2, s2);
      return true;
    }
    Eigen::VectorXd u(S), lam(S);
    for (int q = 0; q < N; ++q) {
      for (int s = 0; s < S; ++s) lam[s] = lambda[q * S + s];
      for (int a = 0; a < A; ++a) {
        u = m_.T[a].transpose() * lam;
        for (int z = 0; z < Z; ++z) {
          const int az = a * Z + z;
          for (int q2 = 0; q2 < N; ++q2)
            for (const auto& [s2, o] : st_.osupport[az]) values[k++] = -m_.discount * o * u[s2];
        }
      }
    }
    return true;
  }

  // Wall-clock time limit and Ctrl-C (Ipopt 3.11's own limit, max_cpu_time, counts CPU time,
  // which on a loaded machine lets an iteration run far past the deadline).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !stop_.ShouldStop();
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    sol_.assign(x, x + n);
    obj_ = -obj;
  }

 private:
  const ir::Model& m_;
  const Structure& st_;
  const StopControl& stop_;
  std::vector<double> x0_, sol_;
  Index NS_ = 0, NA_ = 0;
  double vmin_ = 0, vmax_ = 0, obj_ = 0;
};

}  // namespace

class NlpStructure : public Structure {
 public:
  explicit NlpStructure(Structure s) : Structure(std::move(s)) {}
};

std::shared_ptr<const NlpStructure> AnalyzeNlp(const ir::Model& m, int nodes) {
  return std::make_shared<const NlpStructure>(Analyze(m, nodes));
}

namespace {

// Ipopt's settings for the controller NLP.
void Configure(Ipopt::IpoptApplication& app, const NlpSettings& settings, const StopControl& stop) {
  app.Options()->SetIntegerValue("print_level", 0);
  app.Options()->SetStringValue("sb", "yes");
  app.Options()->SetIntegerValue("max_iter", settings.ipopt_max_iterations);
  app.Options()->SetNumericValue("tol", settings.ipopt_tolerance);
  // A small barrier parameter keeps the iterates near the start instead of the analytic centre
  // (from the centre every start drifts to the same local optimum, e.g. "always listen" on tiger).
  app.Options()->SetStringValue("mu_strategy", "monotone");
  app.Options()->SetNumericValue("mu_init", settings.ipopt_mu_init);
  // Start where we put it: the start point is feasible (V is the start controller's exact value).
  app.Options()->SetNumericValue("bound_push", settings.ipopt_bound_push);
  app.Options()->SetNumericValue("bound_frac", settings.ipopt_bound_push);
  if (settings.derivative_test) {  // debugging aid: Ipopt's finite-difference check
    app.Options()->SetStringValue("derivative_test", "second-order");
    app.Options()->SetIntegerValue("print_level", 5);
  }
  const double remaining = stop.Remaining();
  if (std::isfinite(remaining)) app.Options()->SetNumericValue("max_cpu_time", std::max(0.1, remaining));
}

}  // namespace

diag::Expected<NlpOutcome> SolveNlp(const ir::Model& m, const NlpStructure& structure, std::vector<double> x0,
                                    const NlpSettings& settings, const StopControl& stop) {
  Ipopt::SmartPtr<ControllerNlp> nlp = new ControllerNlp(m, structure, std::move(x0), stop);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Configure(*app, settings, stop);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return diag::Error("nlp: Ipopt failed to initialize");
  // Ipopt looks at the clock (max_cpu_time, the intermediate callback) only between iterations,
  // and one iteration can be long and cannot be interrupted: the MUMPS factorization of the KKT
  // system (reference BLAS) in the least-squares multiplier estimate before the first iteration
  // alone took 30 s on hallway with 8 nodes (7240 variables), which made `pareto --time-limit 10`
  // take 41-94 s. So Ipopt runs in a child process that is killed shortly after the deadline:
  // the caller keeps its best controller so far.
  auto result = RunInChildProcess(
      [&] {
        app->OptimizeTNLP(nlp);
        return ChildResult{nlp->solution(), nlp->objective()};
      },
      stop);
  NlpOutcome out;
  if (result) {
    out.x = std::move(result->x);
    out.objective = result->value;
  }
  return out;
}

}  // namespace ipomdpc::solve::controller
