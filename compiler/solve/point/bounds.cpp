#include "solve/point/bounds.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include "ir/dbn_choice.hpp"
#include "solve/discounted_solve.hpp"

namespace ipomdpc::solve::point {

namespace {
double UpperConstant(const PointModel& pm) {
  double g = pm.discount();
  return g < 1 ? pm.MaxReward() / (1 - g) : 0;
}
double LowerConstant(const PointModel& pm) {
  double g = pm.discount();
  return g < 1 ? pm.MinReward() / (1 - g) : 0;
}
}  // namespace

double ActionVectors::ValueAt(const SparseBelief& b) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : vectors) best = std::max(best, b.Dot(v));
  return best;
}
double ActionVectors::ValueAt(const Eigen::VectorXd& b) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : vectors) best = std::max(best, v.dot(b));
  return best;
}

namespace {

// Largest row mass of T_a O_a over actions and states (1 for stochastic rows; the model's rows
// sum to 1 up to its validation tolerance). A bound shifted by c moves under one backup by at
// most gamma m c, so the certifying shifts below divide by 1 - gamma m.
double MaxMass(const PointModel& pm) {
  double mt = 1, mo = 1;
  for (int a = 0; a < pm.num_actions(); ++a) {
    for (const ir::SparseMatrix* M : {&pm.T(a), &pm.O(a)}) {
      for (int i = 0; i < M->outerSize(); ++i) {
        double r = 0;
        for (ir::SparseMatrix::InnerIterator it(*M, i); it; ++it) r += it.value();
        (M == &pm.T(a) ? mt : mo) = std::max(M == &pm.T(a) ? mt : mo, r);
      }
    }
  }
  return mt * mo;
}

double Contraction(const PointModel& pm) { return 1.0 - pm.discount() * MaxMass(pm); }

// The rows of T_pi = T_{pi(s)}(s, .) as one sparse matrix.
RowSparse PolicyTransitions(const PointModel& pm, const std::vector<int>& pi) {
  const int S = pm.num_states();
  RowSparse P(S, S);
  int64_t nnz = 0;
  for (int s = 0; s < S; ++s) {
    const auto& T = pm.T(pi[s]);
    nnz += T.outerIndexPtr()[s + 1] - T.outerIndexPtr()[s];
  }
  P.resizeNonZeros(nnz);
  int64_t k = 0;
  P.outerIndexPtr()[0] = 0;
  for (int s = 0; s < S; ++s) {
    const auto& T = pm.T(pi[s]);
    for (int j = T.outerIndexPtr()[s]; j < T.outerIndexPtr()[s + 1]; ++j, ++k) {
      P.innerIndexPtr()[k] = T.innerIndexPtr()[j];
      P.valuePtr()[k] = T.valuePtr()[j];
    }
    P.outerIndexPtr()[s + 1] = static_cast<int>(k);
  }
  return P;
}

}  // namespace

Eigen::VectorXd MdpValues(const PointModel& pm, const BoundOptions& opts, const StopControl* stop) {
  // Policy iteration: evaluate the greedy policy (iteratively, solve/discounted_solve.hpp), then
  // improve. Whatever v is (an evaluation from below, or cut), v + max(Hv - v)+ / (1 - gamma m)
  // is an upper bound on V_MDP (H is monotone and moves a uniform shift c by gamma m c at most),
  // so the vector returned is always one, the least of those found.
  const int S = pm.num_states(), A = pm.num_actions();
  const double g = pm.discount();
  const double contraction = Contraction(pm);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(S, UpperConstant(pm));
  Eigen::VectorXd cert = v, next(S), q(S);
  std::vector<int> pi(S, -1), greedy(S, 0);
  DiscountedSolveOptions so;
  so.tolerance = 0.5 * opts.tolerance;
  so.stop = stop;
  for (int it = 0; it < opts.max_iterations; ++it) {
    next.setConstant(-std::numeric_limits<double>::infinity());
    for (int a = 0; a < A; ++a) {
      pm.MultiplyT(a, v, &q);
      q = pm.RewardVector(a) + g * q;
      for (int s = 0; s < S; ++s)
        if (q[s] > next[s]) {
          next[s] = q[s];
          greedy[s] = a;
        }
    }
    // v is the constant bound at first, then an evaluation (from below up to its rounding).
    const bool evaluated = it > 0;
    const double excess = std::max(0.0, (next - v).maxCoeff());
    if (evaluated) {
      cert = cert.cwiseMin((next.array() + (1.0 - contraction) * excess / contraction).matrix());
    } else {
      cert = cert.cwiseMin(next);
    }
    const bool converged = evaluated ? excess / contraction <= opts.tolerance
                                     : (next - v).cwiseAbs().maxCoeff() <= opts.tolerance;
    if (converged || greedy == pi || (stop && stop->ShouldStop())) break;
    pi = greedy;
    Eigen::VectorXd r(S);
    for (int s = 0; s < S; ++s) r[s] = pm.RewardVector(pi[s])[s];
    if (pm.factored_product()) {  // T_pi applied by elimination, never formed
      double mass = 1;
      for (int a = 0; a < A; ++a) mass = std::max(mass, pm.TransitionMass(a));
      v = SolveDiscounted([&](const Eigen::VectorXd& x, Eigen::VectorXd* out) { pm.MultiplyPolicy(pi, x, out); },
                          mass, r, g, next, so).x;
    } else {
      v = SolveDiscounted(PolicyTransitions(pm, pi), r, g, next, so).x;
    }
  }
  return cert;
}

ActionVectors QmdpVectors(const PointModel& pm, const Eigen::VectorXd& v_mdp) {
  ActionVectors out;
  Eigen::VectorXd tv;
  for (int a = 0; a < pm.num_actions(); ++a) {
    pm.MultiplyT(a, v_mdp, &tv);
    out.vectors.push_back(pm.RewardVector(a) + pm.discount() * tv);
  }
  out.iterations = 1;
  return out;
}

namespace {

// The FIB backup H for action a at rows [begin, end):
//   (H alpha)_a(s) = R(s, a) + gamma sum_z max_a' sum_s' T_a(s, s') O_a(s', z) alpha_a'(s'),
// row by row over the observations the row reaches only (T_a's row, then O_a's rows of the
// states it reaches), with per-worker accumulators: O(nnz(T_a row) x nnz(O_a row) x |A|) per row,
// never O(|Z|). `alpha` is |S| x |A| row-major (a state's values for every action together).
// With `rows` it also writes the rows of M_pi for the greedy decisions pi(s, a, z) = the argmax
// a' (lowest on ties): row (a, s) of M_pi holds, per column a' |S| + s', the mass
// sum_z [pi(s, a, z) = a'] T_a(s, s') O_a(s', z), so that H alpha = R + gamma M_pi alpha at alpha.
struct FibScratch {
  std::vector<double> acc;      ///< |Z| x |A|
  std::vector<char> mark;       ///< |Z|
  std::vector<int32_t> best;    ///< |Z|: greedy a' of the row being built
  std::vector<int32_t> touched;
  std::vector<double> col;      ///< |A| |S|: row of M_pi being built
  std::vector<char> cmark;
  std::vector<int32_t> ctouched;
};

struct MRows {  ///< consecutive rows of M_pi
  std::vector<int64_t> count;   ///< entries per row
  std::vector<int32_t> inner;
  std::vector<double> value;
};

void FibRows(const PointModel& pm, int a, const std::vector<double>& alpha, int begin, int end,
             FibScratch& sc, double* next, MRows* rows) {
  const int A = pm.num_actions(), S = pm.num_states();
  const double g = pm.discount();
  const auto& T = pm.T(a);
  const auto& O = pm.O(a);
  const auto* to = T.outerIndexPtr();
  const auto* ti = T.innerIndexPtr();
  const auto* tv = T.valuePtr();
  const auto* oo = O.outerIndexPtr();
  const auto* oi = O.innerIndexPtr();
  const auto* ov = O.valuePtr();
  const Eigen::VectorXd& r = pm.RewardVector(a);
  for (int s = begin; s < end; ++s) {
    sc.touched.clear();
    for (int j = to[s]; j < to[s + 1]; ++j) {
      const int s2 = ti[j];
      const double p = tv[j];
      const double* al = alpha.data() + static_cast<size_t>(s2) * A;
      for (int k = oo[s2]; k < oo[s2 + 1]; ++k) {
        const int z = oi[k];
        const double q = p * ov[k];
        double* acc = sc.acc.data() + static_cast<size_t>(z) * A;
        if (!sc.mark[z]) {
          sc.mark[z] = 1;
          sc.touched.push_back(z);
          for (int b = 0; b < A; ++b) acc[b] = q * al[b];
        } else {
          for (int b = 0; b < A; ++b) acc[b] += q * al[b];
        }
      }
    }
    double sum = 0;
    for (int32_t z : sc.touched) {
      const double* acc = sc.acc.data() + static_cast<size_t>(z) * A;
      int bb = 0;
      for (int b = 1; b < A; ++b)
        if (acc[b] > acc[bb]) bb = b;
      sum += acc[bb];
      sc.best[z] = bb;
      sc.mark[z] = 0;
    }
    next[s] = r[s] + g * sum;
    if (!rows) continue;
    sc.ctouched.clear();
    for (int j = to[s]; j < to[s + 1]; ++j) {
      const int s2 = ti[j];
      const double p = tv[j];
      for (int k = oo[s2]; k < oo[s2 + 1]; ++k) {
        const int32_t c = sc.best[oi[k]] * S + s2;
        if (!sc.cmark[c]) {
          sc.cmark[c] = 1;
          sc.ctouched.push_back(c);
          sc.col[c] = 0;
        }
        sc.col[c] += p * ov[k];
      }
    }
    std::sort(sc.ctouched.begin(), sc.ctouched.end());
    rows->count.push_back(static_cast<int64_t>(sc.ctouched.size()));
    for (int32_t c : sc.ctouched) {
      rows->inner.push_back(c);
      rows->value.push_back(sc.col[c]);
      sc.cmark[c] = 0;
    }
  }
}

// One FIB backup of every action: next[a] = (H alpha)_a, and with `M` the matrix M_pi of its
// greedy decisions (rows a |S| + s). Polls `stop` every kPollRows rows; returns false when cut
// (next is then incomplete).
bool FibBackup(const PointModel& pm, const std::vector<Eigen::VectorXd>& vectors, std::vector<FibScratch>& scratch,
               std::vector<Eigen::VectorXd>* next, RowSparse* M, const StopControl* stop) {
  const int S = pm.num_states(), A = pm.num_actions();
  constexpr int kPollRows = 256;
  std::vector<double> alpha(static_cast<size_t>(S) * A);
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) alpha[static_cast<size_t>(s) * A + a] = vectors[a][s];
  const int chunks_per_action = (S + kPollRows - 1) / kPollRows;
  const int tasks = A * chunks_per_action;
  int64_t work = 0;
  for (int a = 0; a < A; ++a) {
    const double per_row = S > 0 ? static_cast<double>(pm.O(a).nonZeros()) / S : 0;
    work += static_cast<int64_t>(pm.T(a).nonZeros() * per_row * A);
  }
  std::vector<MRows> parts(M ? tasks : 0);
  std::atomic<bool> cut{false};
  next->resize(A);
  for (auto& v : *next) v.resize(S);
  pm.RunTasks(tasks, work, [&](int task, int worker) {
    if (cut) return;
    const int a = task / chunks_per_action, c = task % chunks_per_action;
    const int begin = c * kPollRows, end = std::min(S, begin + kPollRows);
    FibRows(pm, a, alpha, begin, end, scratch[worker], (*next)[a].data(), M ? &parts[task] : nullptr);
    if (stop && stop->ShouldStop()) cut = true;
  });
  if (cut) return false;
  if (M) {
    int64_t nnz = 0;
    for (const auto& p : parts) nnz += static_cast<int64_t>(p.inner.size());
    M->resize(static_cast<Eigen::Index>(A) * S, static_cast<Eigen::Index>(A) * S);
    M->resizeNonZeros(nnz);
    int64_t k = 0, row = 0;
    M->outerIndexPtr()[0] = 0;
    for (const auto& p : parts) {  // tasks are in row order: (a, chunk)
      size_t e = 0;
      for (int64_t cnt : p.count) {
        for (int64_t i = 0; i < cnt; ++i, ++e, ++k) {
          M->innerIndexPtr()[k] = p.inner[e];
          M->valuePtr()[k] = p.value[e];
        }
        M->outerIndexPtr()[++row] = static_cast<int>(k);
      }
    }
  }
  return true;
}

std::vector<FibScratch> MakeFibScratch(const PointModel& pm, bool rows) {
  const int S = pm.num_states(), A = pm.num_actions(), Z = pm.num_observations();
  std::vector<FibScratch> scratch(pm.workers());
  for (auto& sc : scratch) {
    sc.acc.assign(static_cast<size_t>(Z) * A, 0.0);
    sc.mark.assign(Z, 0);
    sc.best.assign(Z, 0);
    if (rows) {
      sc.col.assign(static_cast<size_t>(S) * A, 0.0);
      sc.cmark.assign(static_cast<size_t>(S) * A, 0);
    }
  }
  return scratch;
}

// Entries of M_pi at most (its rows merge the observations of a state that share a decision).
int64_t FibMatrixEntries(const PointModel& pm) {
  int64_t n = 0;
  for (int a = 0; a < pm.num_actions(); ++a) {
    const double per_row = pm.num_states() > 0 ? static_cast<double>(pm.O(a).nonZeros()) / pm.num_states() : 0;
    n += static_cast<int64_t>(pm.T(a).nonZeros() * std::min<double>(per_row, pm.num_actions()));
  }
  return n;
}

}  // namespace

ActionVectors FibVectors(const PointModel& pm, const BoundOptions& opts, const StopControl* stop,
                         const ActionVectors* start) {
  const int S = pm.num_states(), A = pm.num_actions();
  const double g = pm.discount();
  ActionVectors out;
  // From QMDP (itself an upper bound above the FIB: the FIB operator maps it below itself) or,
  // given, any upper-bounding vectors.
  if (start) {
    out.vectors = start->vectors;
  } else {
    Eigen::VectorXd v = MdpValues(pm, opts, stop);
    out.vectors = QmdpVectors(pm, v).vectors;
  }
  const double contraction = Contraction(pm);
  // Policy iteration on the FIB's own MDP (states (s, a), decisions a' after each observation):
  // the improvement step is one FIB backup H, the evaluation solves alpha = R + gamma M_pi alpha
  // iteratively. Whatever alpha is, alpha + max(H alpha - alpha)+ / (1 - gamma m) bounds the FIB
  // from above (so does H alpha when alpha does): the vectors kept are the pointwise least of
  // those certified, never above the start. A few iterations replace the hundreds of value-
  // iteration sweeps that gamma = 0.95 needs. When M_pi would not fit (over kMaxMatrixEntries),
  // the sweeps are plain value iteration instead.
  //
  // On a large model with a DBN the backup and the evaluation's products run over the CPTs
  // (ir/dbn_fib.hpp, chosen by ir::MakeFibBackup): the decisions are one a' per (a, z, y) group
  // and M_pi is applied, never formed.
  constexpr int64_t kMaxMatrixEntries = int64_t{1} << 26;  // 0.8 GB
  const ir::DbnFibBackup* factored = pm.fib();
  const bool policy_iteration = factored || FibMatrixEntries(pm) <= kMaxMatrixEntries;
  std::vector<FibScratch> scratch = factored ? std::vector<FibScratch>() : MakeFibScratch(pm, policy_iteration);
  std::vector<Eigen::VectorXd> alpha = out.vectors, next;
  RowSparse M, previous;
  std::vector<std::vector<int32_t>> decisions, previous_decisions;
  Eigen::VectorXd R(static_cast<Eigen::Index>(A) * S), x;
  for (int a = 0; a < A; ++a) R.segment(static_cast<Eigen::Index>(a) * S, S) = pm.RewardVector(a);
  DiscountedSolveOptions so;
  so.tolerance = 0.25 * opts.tolerance * contraction;
  so.stop = stop;
  const ir::RangeRunner run = pm.Runner();
  // One backup H alpha into next, with the decisions (or M_pi) kept; false when cut.
  auto backup = [&]() {
    if (!factored) return FibBackup(pm, alpha, scratch, &next, policy_iteration ? &M : nullptr, stop);
    factored->Backup(alpha, &next, &decisions, run);
    return true;
  };
  // The decisions are those of the last evaluation.
  auto stable = [&]() {
    if (factored) return !previous_decisions.empty() && decisions == previous_decisions;
    return M.nonZeros() == previous.nonZeros() && M.nonZeros() > 0 &&
           std::equal(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros(), previous.innerIndexPtr()) &&
           std::equal(M.valuePtr(), M.valuePtr() + M.nonZeros(), previous.valuePtr());
  };
  // Solves alpha = R + gamma M_pi alpha from x for the decisions of the last backup.
  auto evaluate = [&]() {
    if (!factored) return SolveDiscounted(M, R, g, x, so);
    std::vector<Eigen::VectorXd> in(A), res;
    return SolveDiscounted(
        [&](const Eigen::VectorXd& y, Eigen::VectorXd* o) {
          for (int a = 0; a < A; ++a) in[a] = y.segment(static_cast<Eigen::Index>(a) * S, S);
          factored->Transition(decisions, in, &res, run);
          o->resize(y.size());
          for (int a = 0; a < A; ++a) o->segment(static_cast<Eigen::Index>(a) * S, S) = res[a];
        },
        MaxMass(pm), R, g, x, so);
  };
  bool alpha_is_bound = true;  // alpha itself bounds the FIB from above (so H alpha does too)
  for (int it = 0; it < opts.max_iterations; ++it) {
    if (stop && stop->ShouldStop()) break;
    if (!backup()) break;
    double excess = 0, res = 0;
    for (int a = 0; a < A; ++a) {
      excess = std::max(excess, (next[a] - alpha[a]).maxCoeff());
      res = std::max(res, (next[a] - out.vectors[a]).cwiseAbs().maxCoeff());
    }
    // next = H alpha bounds the FIB when alpha does; otherwise H(alpha + shift) does, and it is
    // at most next + gamma m shift (the least of the two candidates: alpha + shift is above it).
    const double shift = std::max(0.0, excess) / contraction;
    const double lift = alpha_is_bound ? 0.0 : (1.0 - contraction) * shift;
    for (int a = 0; a < A; ++a) out.vectors[a] = out.vectors[a].cwiseMin((next[a].array() + lift).matrix());
    out.iterations = it + 1;
    out.residual = res;
    if (shift <= opts.tolerance && (alpha_is_bound ? res <= opts.tolerance : true)) break;
    if (!policy_iteration) {
      alpha = out.vectors;  // value iteration from the certified vectors
      continue;
    }
    // The same decisions as the last evaluation's: policy iteration has converged (up to the
    // solve's rounding, which the certified shift above already covers).
    if (stable()) break;
    x.resize(R.size());
    for (int a = 0; a < A; ++a) x.segment(static_cast<Eigen::Index>(a) * S, S) = next[a];
    DiscountedSolution sol = evaluate();
    if (sol.stopped && !sol.converged) break;
    for (int a = 0; a < A; ++a) alpha[a] = sol.x.segment(static_cast<Eigen::Index>(a) * S, S);
    alpha_is_bound = false;
    previous = std::move(M);
    M = RowSparse();
    previous_decisions = decisions;
  }
  return out;
}

ActionVectors BlindPolicyVectors(const PointModel& pm, const BoundOptions& opts,
                                 const StopControl* stop) {
  // Each "always a" value solves v = R_a + gamma T_a v (iteratively); v - (its certified error)
  // is a lower bound on it whether or not the solve converged or was cut.
  const int A = pm.num_actions();
  const double g = pm.discount();
  ActionVectors out;
  DiscountedSolveOptions so;
  so.tolerance = 0.5 * opts.tolerance;
  so.stop = stop;
  double res_all = 0;
  int64_t it_all = 0;
  for (int a = 0; a < A; ++a) {
    DiscountedSolution sol =
        pm.factored_product()
            ? SolveDiscounted([&](const Eigen::VectorXd& x, Eigen::VectorXd* out) { pm.MultiplyT(a, x, out); },
                              pm.TransitionMass(a), pm.RewardVector(a), g, {}, so)
            : SolveDiscounted(RowSparse(pm.T(a)), pm.RewardVector(a), g, {}, so);
    Eigen::VectorXd v = (sol.x.array() - sol.bound).matrix();
    v = v.cwiseMax(Eigen::VectorXd::Constant(v.size(), LowerConstant(pm)));
    res_all = std::max(res_all, sol.bound);
    it_all = std::max(it_all, sol.iterations);
    out.vectors.push_back(std::move(v));
  }
  out.iterations = static_cast<int>(it_all);
  out.residual = res_all;
  return out;
}

InitialBounds ComputeInitialBounds(const ir::Model& m, const StopControl* stop, int threads, ir::KernelMode kernels) {
  PointModel pm(m, threads, kernels);
  InitialBounds out;
  SparseBelief b0 = SparseBelief::FromDense(m.start);
  BoundOptions bo;
  bo.tolerance = 1e-10 * std::max(1.0, std::abs(pm.MaxReward()) + std::abs(pm.MinReward()));
  Eigen::VectorXd v = MdpValues(pm, bo, stop);
  out.mdp = b0.Dot(v);
  ActionVectors qmdp = QmdpVectors(pm, v);
  out.qmdp = qmdp.ValueAt(b0);
  ActionVectors fib = FibVectors(pm, bo, stop, &qmdp);
  out.fib = fib.ValueAt(b0);
  out.fib_iterations = fib.iterations;
  out.fib_residual = fib.residual;
  ActionVectors blind = BlindPolicyVectors(pm, bo, stop);
  out.blind = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < pm.num_actions(); ++a) {
    double x = b0.Dot(blind.vectors[a]);
    if (x > out.blind) {
      out.blind = x;
      out.blind_action = a;
    }
  }
  out.blind_iterations = blind.iterations;
  out.blind_residual = blind.residual;
  return out;
}

}  // namespace ipomdpc::solve::point
