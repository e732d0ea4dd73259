#include "solve/controller/nlp_controller.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <string>

#include "policy/belief_update.hpp"
#include "solve/controller/controller_common.hpp"
#include "solve/progress.hpp"

namespace ipomdpc::solve::controller {

namespace {

using Ipopt::Index;
using Ipopt::Number;

uint64_t Mix(uint64_t& s) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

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

// What one Ipopt run handed back: the final iterate and the NLP's objective (maximized).
struct IpoptOutcome {
  std::vector<double> x;  ///< empty: no solution (Ipopt failed, or the run was cut off)
  double objective = 0;
};

// Runs Ipopt on `nlp` under `stop`. Ipopt looks at the clock (max_cpu_time, our intermediate
// callback) only between iterations, and one iteration can be long and cannot be interrupted:
// the MUMPS factorization of the KKT system (reference BLAS) in the least-squares multiplier
// estimate before the first iteration alone took 30 s on hallway with 8 nodes (7240 variables),
// which made `pareto --time-limit 10` take 41-94 s. So Ipopt runs in a forked child process that
// sends its final iterate back through a pipe; the parent polls the pipe and `stop` every 20 ms
// and, once the deadline or Ctrl-C has come, leaves the child a short grace (to hand over the
// iterate at which its callback stopped it) and then kills it, returning no solution: the caller
// keeps its best controller so far. Without fork (or a pipe), Ipopt runs in this process.
// The controller code is single-threaded, so forking here is safe.
IpoptOutcome OptimizeBounded(Ipopt::IpoptApplication& app, const Ipopt::SmartPtr<ControllerNlp>& nlp,
                             const StopControl& stop) {
  auto in_process = [&] {
    app.OptimizeTNLP(nlp);
    return IpoptOutcome{nlp->solution(), nlp->objective()};
  };
  int fds[2];
  if (::pipe(fds) != 0) return in_process();
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return in_process();
  }
  if (pid == 0) {
    ::close(fds[0]);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the compiler
    if (::getppid() != parent) ::_exit(1);
    ::signal(SIGINT, SIG_IGN);  // the parent decides; it kills this process
    app.OptimizeTNLP(nlp);
    const std::vector<double>& x = nlp->solution();
    const uint64_t count = x.size();
    const double obj = nlp->objective();
    std::string buf(sizeof count + sizeof obj + count * sizeof(double), '\0');
    std::memcpy(buf.data(), &count, sizeof count);
    std::memcpy(buf.data() + sizeof count, &obj, sizeof obj);
    if (count) std::memcpy(buf.data() + sizeof count + sizeof obj, x.data(), count * sizeof(double));
    for (size_t done = 0; done < buf.size();) {
      const ssize_t w = ::write(fds[1], buf.data() + done, buf.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) ::_exit(1);
      done += static_cast<size_t>(w);
    }
    ::_exit(0);  // no atexit handlers, no stdio flush: the parent owns those
  }
  ::close(fds[1]);
  std::string buf;
  bool eof = false, killed = false;
  std::optional<StopControl::Clock::time_point> stop_seen;
  constexpr auto kGrace = std::chrono::milliseconds(200);
  while (!eof) {
    if (stop.ShouldStop()) {
      const auto now = StopControl::Clock::now();
      if (!stop_seen) stop_seen = now;
      if (now - *stop_seen >= kGrace) {
        ::kill(pid, SIGKILL);
        killed = true;
        break;
      }
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 20);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    char chunk[65536];
    const ssize_t r = ::read(fds[0], chunk, sizeof chunk);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      eof = true;
      break;
    }
    buf.append(chunk, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  IpoptOutcome out;
  uint64_t count = 0;
  if (killed || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || buf.size() < sizeof count + sizeof(double))
    return out;
  std::memcpy(&count, buf.data(), sizeof count);
  if (buf.size() != sizeof count + sizeof(double) + count * sizeof(double)) return out;
  std::memcpy(&out.objective, buf.data() + sizeof count, sizeof(double));
  out.x.resize(count);
  if (count) std::memcpy(out.x.data(), buf.data() + sizeof count + sizeof(double), count * sizeof(double));
  return out;
}

// A random starting controller near a deterministic one (node 0 the start): each node puts
// `peak` of its mass on a random action and, per observation, on a random successor; the rest is
// spread uniformly. When `base` is given (the warm start, a belief-grounded start), its choices
// replace the random ones.
policy::StochasticController RandomController(const ir::Model& m, int N, uint64_t seed,
                                              const policy::PolicyGraph* base, double peak = 0.95) {
  policy::StochasticController c;
  c.num_nodes = N;
  c.num_actions = m.num_actions();
  c.num_observations = m.num_observations();
  const int A = c.num_actions, Z = c.num_observations;
  c.psi.resize(static_cast<size_t>(N) * A);
  c.eta.resize(static_cast<size_t>(N) * A * Z * N);
  uint64_t s = seed;
  auto pick = [&](int k) { return static_cast<int>(Mix(s) % static_cast<uint64_t>(k)); };
  for (int q = 0; q < N; ++q) {
    const bool from_base = base && q < base->num_nodes();
    const int act = from_base ? base->action[q] : pick(A);
    for (int a = 0; a < A; ++a) c.Psi(q, a) = (1 - peak) / A + (a == act ? peak : 0.0);
    for (int a = 0; a < A; ++a)
      for (int z = 0; z < Z; ++z) {
        const int nx = from_base ? base->Next(q, z) : pick(N);
        for (int q2 = 0; q2 < N; ++q2) c.Eta(q, a, z, q2) = (1 - peak) / N + (q2 == nx ? peak : 0.0);
      }
  }
  return c;
}

// QMDP's Q(s, a): the fully observable MDP's action values (value iteration to 1e-9).
Eigen::MatrixXd QmdpValues(const ir::Model& m) {
  const int S = m.num_states(), A = m.num_actions();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(S);
  Eigen::MatrixXd q(S, A);
  for (int it = 0; it < 100000; ++it) {
    for (int a = 0; a < A; ++a) q.col(a) = m.R.col(a) + m.discount * (m.T[a] * v);
    Eigen::VectorXd nv = q.rowwise().maxCoeff();
    const double d = (nv - v).lpNorm<Eigen::Infinity>();
    v.swap(nv);
    if (d * m.discount <= 1e-9 * (1 - m.discount)) break;
  }
  return q;
}

// A random belief-grounded deterministic controller (node 0 the start): N distinct beliefs
// sampled by random walks from b0 (random action, observation drawn by its probability), one
// node per belief with QMDP's best action there, and per observation the node whose belief is
// nearest (L1) the updated belief.
policy::PolicyGraph BeliefGroundedController(const ir::Model& m, const Eigen::MatrixXd& q, int N,
                                             uint64_t seed) {
  const int A = m.num_actions(), Z = m.num_observations();
  uint64_t s = seed;
  auto uniform = [&] { return static_cast<double>(Mix(s) >> 11) * 0x1.0p-53; };
  std::vector<Eigen::VectorXd> beliefs{m.start};
  for (int attempt = 0; attempt < 200 * N && static_cast<int>(beliefs.size()) < N; ++attempt) {
    const Eigen::VectorXd& b = beliefs[Mix(s) % beliefs.size()];
    const int a = static_cast<int>(Mix(s) % static_cast<uint64_t>(A));
    Eigen::VectorXd pred = policy::Predict(m, b, a);
    Eigen::VectorXd pz = policy::ObservationProbabilities(m, pred, a);
    double u = uniform() * pz.sum();
    int z = 0;
    while (z + 1 < Z && u >= pz[z]) u -= pz[z++];
    Eigen::VectorXd nb;
    if (policy::Update(m, pred, a, z, &nb) <= 0) continue;
    bool fresh = true;
    for (const auto& x : beliefs) fresh = fresh && (x - nb).lpNorm<1>() > 1e-6;
    if (fresh) beliefs.push_back(nb);
  }
  policy::PolicyGraph g;
  g.num_observations = Z;
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd& b = beliefs[static_cast<size_t>(i) % beliefs.size()];
    int a = 0;
    (q.transpose() * b).maxCoeff(&a);
    g.action.push_back(a);
    Eigen::VectorXd pred = policy::Predict(m, b, a);
    for (int z = 0; z < Z; ++z) {
      Eigen::VectorXd nb;
      int best = 0;
      if (policy::Update(m, pred, a, z, &nb) > 0) {
        double d = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < beliefs.size(); ++j)
          if (double dj = (beliefs[j] - nb).lpNorm<1>(); dj < d) d = dj, best = static_cast<int>(j);
      }
      g.next.push_back(best);
    }
  }
  return g;
}

}  // namespace

diag::Expected<NlpResult> RunNlp(const ir::Model& m, const SolverOptions& opts, const StopControl& stop,
                                 int restarts, const policy::PolicyGraph* warm_start) {
  if (m.discount >= 1.0) return diag::Error("nlp needs a discount below 1");
  const int N = std::max(1, opts.max_nodes.value_or(4));
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  // The NLP's sparsity structure, built on the first restart (for 1920 states and observations
  // it takes seconds and 0.5 GB: not worth building when the limit has already passed).
  std::optional<Structure> st;
  Progress progress(opts.progress);
  const policy::EvaluateOptions eval = EvaluateUnder(stop);  // bounded past the limit
  NlpResult best;
  best.deterministic_value = -std::numeric_limits<double>::infinity();
  best.stochastic_value = -std::numeric_limits<double>::infinity();
  uint64_t root = opts.seed;
  Eigen::MatrixXd qmdp;  // QMDP values, for belief-grounded starts (computed on first use)
  auto consider_deterministic = [&](const policy::PolicyGraph& g) {
    auto dev = policy::Evaluate(m, g, eval);
    if (dev && dev->value_at_start > best.deterministic_value) {
      best.deterministic_value = dev->value_at_start;
      best.deterministic = g;
    }
  };
  for (int r = 0; r < restarts && (!stop.ShouldStop() || (r == 0 && !warm_start)); ++r) {
    const uint64_t seed = Mix(root);
    policy::PolicyGraph base;
    const policy::PolicyGraph* basep = nullptr;
    if (r == 0 && warm_start && warm_start->num_nodes() > 0) {
      // Put the warm start's start node first, so node 0 (the NLP's start) is the right one.
      base = *warm_start;
      std::vector<int> perm(base.num_nodes());
      for (int i = 0; i < base.num_nodes(); ++i) perm[i] = i;
      std::swap(perm[0], perm[base.start]);  // perm: new index -> old
      std::vector<int> inv(perm.size());
      for (size_t i = 0; i < perm.size(); ++i) inv[perm[i]] = static_cast<int>(i);
      policy::PolicyGraph p;
      p.num_observations = base.num_observations;
      for (int i = 0; i < base.num_nodes(); ++i) {
        p.action.push_back(base.action[perm[i]]);
        for (int z = 0; z < base.num_observations; ++z)
          p.next.push_back(std::min(N - 1, inv[base.Next(perm[i], z)]));
      }
      base = p;
      basep = &base;
    }
    // Without a warm start (and after it) restarts alternate: belief-grounded starts (even k),
    // which give the NLP a controller that already acts on beliefs it can reach, and purely
    // random ones (odd k), for diversity. A belief-grounded start competes itself (polished), so
    // a restart never returns less than where it started.
    const int k = r - (warm_start && warm_start->num_nodes() > 0 ? 1 : 0);
    double peak = 0.95;
    NlpRestart rec;
    rec.kind = k < 0 ? "warm" : k % 2 == 0 ? "belief" : "random";
    if (k >= 0 && k % 2 == 0) {
      if (qmdp.size() == 0) qmdp = QmdpValues(m);
      base = BeliefGroundedController(m, qmdp, N, seed);
      basep = &base;
      peak = 0.99;
      policy::PolicyGraph polished = Polish(m, base, stop);
      if (auto pev = policy::Evaluate(m, polished, eval)) rec.start_value = pev->value_at_start;
      consider_deterministic(polished);
    }
    policy::StochasticController c0 = RandomController(m, N, seed, basep, peak);
    auto ev0 = policy::Evaluate(m, c0, eval);
    if (!ev0) return ev0.take_error();
    std::vector<double> x0(static_cast<size_t>(N) * S + static_cast<size_t>(N) * A +
                           static_cast<size_t>(N) * A * Z * N);
    for (int q = 0; q < N; ++q)
      for (int s = 0; s < S; ++s) x0[static_cast<size_t>(q) * S + s] = ev0->V(q, s);
    for (int q = 0; q < N; ++q)
      for (int a = 0; a < A; ++a) {
        x0[static_cast<size_t>(N) * S + q * A + a] = c0.Psi(q, a);
        for (int z = 0; z < Z; ++z)
          for (int q2 = 0; q2 < N; ++q2)
            x0[static_cast<size_t>(N) * S + static_cast<size_t>(N) * A + c0.EtaIndex(q, a, z, q2)] =
                c0.Psi(q, a) * c0.Eta(q, a, z, q2);
      }
    if (!st) st = Analyze(m, N);
    Ipopt::SmartPtr<ControllerNlp> nlp = new ControllerNlp(m, *st, x0, stop);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("max_iter", 3000);
    app->Options()->SetNumericValue("tol", 1e-9);
    // A small barrier parameter keeps the iterates near the start instead of the analytic centre
    // (from the centre every start drifts to the same local optimum, e.g. "always listen" on tiger).
    app->Options()->SetStringValue("mu_strategy", "monotone");
    app->Options()->SetNumericValue("mu_init", 1e-4);
    // Start where we put it: the start point is feasible (V is the start controller's exact value).
    app->Options()->SetNumericValue("bound_push", 1e-8);
    app->Options()->SetNumericValue("bound_frac", 1e-8);
    if (std::getenv("IPOMDPC_NLP_DERIVATIVE_TEST")) {  // debugging aid: Ipopt's finite-difference check
      app->Options()->SetStringValue("derivative_test", "second-order");
      app->Options()->SetIntegerValue("print_level", 5);
    }
    const double remaining = stop.Remaining();
    if (std::isfinite(remaining)) app->Options()->SetNumericValue("max_cpu_time", std::max(0.1, remaining));
    if (app->Initialize() != Ipopt::Solve_Succeeded) return diag::Error("nlp: Ipopt failed to initialize");
    const IpoptOutcome outcome = OptimizeBounded(*app, nlp, stop);
    const std::vector<double>& x = outcome.x;
    if (x.empty()) continue;
    // Back to a controller: psi and eta = w / psi (clipped, renormalized).
    policy::StochasticController c = c0;
    for (int q = 0; q < N; ++q) {
      double ps = 0;
      for (int a = 0; a < A; ++a)
        ps += (c.Psi(q, a) = std::max(0.0, x[static_cast<size_t>(N) * S + q * A + a]));
      for (int a = 0; a < A; ++a) {
        c.Psi(q, a) = ps > 0 ? c.Psi(q, a) / ps : 1.0 / A;
        for (int z = 0; z < Z; ++z) {
          double t = 0;
          for (int q2 = 0; q2 < N; ++q2)
            t += (c.Eta(q, a, z, q2) = std::max(
                      0.0,
                      x[static_cast<size_t>(N) * S + static_cast<size_t>(N) * A + c.EtaIndex(q, a, z, q2)]));
          for (int q2 = 0; q2 < N; ++q2)
            c.Eta(q, a, z, q2) = t > 0 ? c.Eta(q, a, z, q2) / t : (q2 == q ? 1.0 : 0.0);
        }
      }
    }
    c.start = 0;
    auto ev = policy::Evaluate(m, c, eval);
    if (!ev) return ev.take_error();
    const double sv = ev->value_at_start;
    policy::PolicyGraph g = Polish(m, Determinize(c), stop);
    auto dev = policy::Evaluate(m, g, eval);
    if (!dev) return dev.take_error();
    progress.Report("nlp: restart " + std::to_string(r) + ", " + std::to_string(N) + " nodes, NLP " +
                        std::to_string(outcome.objective) + ", stochastic " + std::to_string(sv) +
                        ", deterministic " + std::to_string(dev->value_at_start),
                    true);
    best.restarts = r + 1;
    rec.stochastic_value = sv;
    rec.deterministic_value = dev->value_at_start;
    best.log.push_back(rec);
    if (sv > best.stochastic_value) {
      best.stochastic_value = sv;
      best.stochastic = c;
    }
    if (dev->value_at_start > best.deterministic_value) {
      best.deterministic_value = dev->value_at_start;
      best.deterministic = g;
    }
  }
  if (warm_start && warm_start->num_nodes() > 0 && warm_start->num_nodes() <= N) {
    // The warm start itself competes, so the result is never worse than it.
    // Past the limit: the warm start as it is (Polish would evaluate it once more first), with
    // the node values it carries when it has them (BPI's: one LU evaluation fewer past the
    // deadline, about 1 CPU s on search_and_safety's 1,920 states).
    const bool late = stop.ShouldStop();
    policy::PolicyGraph g = late ? *warm_start : Polish(m, *warm_start, stop);
    const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes()) &&
                            g.start >= 0 && g.start < g.num_nodes() &&
                            g.values[g.start].size() == m.start.size();
    if (late && has_values) {
      const double v = g.values[g.start].dot(m.start);
      if (v > best.deterministic_value) {
        best.deterministic_value = v;
        best.deterministic = g;
        best.from_warm_start = true;
      }
    } else if (auto dev = policy::Evaluate(m, g, eval); dev && dev->value_at_start > best.deterministic_value) {
      best.deterministic_value = dev->value_at_start;
      g.values.clear();
      for (int n = 0; n < g.num_nodes(); ++n) g.values.push_back(dev->V.row(n).transpose());
      best.deterministic = g;
      best.from_warm_start = true;
    }
  }
  if (best.deterministic.num_nodes() == 0) return diag::Error("nlp: Ipopt returned no solution");
  return best;
}

}  // namespace ipomdpc::solve::controller
