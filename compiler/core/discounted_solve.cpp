#include "core/discounted_solve.hpp"

#include <algorithm>
#include <cmath>

#include "core/worker_pool.hpp"

namespace ipomdpc::core {

namespace {

// Sequential, in index order: the same bytes on every run and for every thread count.
double Dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0;
  const double* pa = a.data();
  const double* pb = b.data();
  for (Eigen::Index i = 0, n = a.size(); i < n; ++i) s += pa[i] * pb[i];
  return s;
}

double MaxAbs(const Eigen::VectorXd& a) {
  double m = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i]));
  return m;
}

}  // namespace

double RowMass(const RowSparse& P) {
  double m = 1;
  for (int i = 0; i < P.outerSize(); ++i) {
    double s = 0;
    for (RowSparse::InnerIterator it(P, i); it; ++it) s += it.value();
    m = std::max(m, s);
  }
  return m;
}

DiscountedSolution SolveDiscounted(const ApplyFn& P, double mass, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts) {
  const double contraction = 1.0 - gamma * std::max(1.0, mass);
  const Eigen::Index n = r.size();
  Eigen::VectorXd px(n);
  // A x = x - gamma P x; the residual of x is r - A x.
  auto apply_a = [&](const Eigen::VectorXd& x, Eigen::VectorXd* out) {
    P(x, &px);
    *out = x - gamma * px;
  };
  auto residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd* res) {
    apply_a(x, res);
    *res = r - *res;
  };
  DiscountedSolution out;
  out.x = guess.size() == n ? guess : r;
  Eigen::VectorXd res(n);
  residual(out.x, &res);
  out.residual = out.guess_residual = MaxAbs(res);
  out.bound = out.residual / contraction;
  // What rounding leaves of the residual (a few ulps of the largest values, amplified by
  // 1 / (1 - gamma) twice): a tolerance below it is met at the floor.
  const double floor = 64 * Eigen::NumTraits<double>::epsilon() *
                       std::max(MaxAbs(r), MaxAbs(out.x) * contraction) / (contraction * contraction);
  const double tolerance = std::max(opts.tolerance, floor);
  if (out.bound <= tolerance) {
    out.converged = true;
    return out;
  }
  auto stop_now = [&] { return opts.stop && opts.stop->ShouldStop(); };
  bool use_krylov = true;
  int stalls = 0;
  Eigen::VectorXd y(n), rk(n), r0(n), p(n), v(n), s(n), t(n);
  for (int64_t chunk = 0;; ++chunk) {
    // Polled before the first chunk too: the start's residual already bounds its error, and a
    // chunk started past the limit ran on for up to a second (hallway's 873-node graph under
    // load, 20 iterations of two products each).
    if (stop_now() || (chunk > 0 && out.iterations >= opts.max_iterations)) {
      out.stopped = true;
      return out;
    }
    y = out.x;
    bool broke = false;
    if (use_krylov) {
      // BiCGSTAB (van der Vorst 1992) from y, restarted at every chunk.
      residual(y, &rk);
      r0 = rk;
      double rho = 1, alpha = 1, omega = 1;
      v.setZero();
      p.setZero();
      for (int k = 0; k < opts.chunk; ++k) {
        if (k > 0 && stop_now()) {  // the chunk's iterate is not certified: the best so far stands
          out.stopped = true;
          return out;
        }
        const double rho1 = Dot(r0, rk);
        if (rho1 == 0 || !std::isfinite(rho1)) {
          broke = k == 0;
          break;
        }
        const double beta = (rho1 / rho) * (alpha / omega);
        rho = rho1;
        p = rk + beta * (p - omega * v);
        apply_a(p, &v);
        const double r0v = Dot(r0, v);
        if (r0v == 0 || !std::isfinite(r0v)) {
          broke = k == 0;
          break;
        }
        alpha = rho / r0v;
        s = rk - alpha * v;
        apply_a(s, &t);
        const double tt = Dot(t, t);
        omega = tt > 0 ? Dot(t, s) / tt : 0;
        y += alpha * p + omega * s;
        rk = s - omega * t;
        ++out.iterations;
        if (omega == 0 || !std::isfinite(omega)) break;
      }
      if (broke || !y.allFinite()) {
        use_krylov = false;
        continue;
      }
    } else {
      const int64_t sweeps =
          std::min<int64_t>(opts.chunk, std::max<int64_t>(1, opts.max_iterations - out.iterations));
      for (int64_t k = 0; k < sweeps; ++k) {
        if (k > 0 && stop_now()) {
          out.stopped = true;
          return out;
        }
        P(y, &px);
        y = r + gamma * px;
      }
      out.iterations += sweeps;
    }
    residual(y, &res);
    const double res_y = MaxAbs(res);
    const double bound = res_y / contraction;
    // A Krylov chunk that does not halve the residual has stalled; value iteration (rate
    // gamma per sweep) only when the residual does not go down at all.
    if (bound >= out.bound || (use_krylov && bound > 0.5 * out.bound)) ++stalls;
    if (bound < out.bound) {
      out.x.swap(y);
      out.bound = bound;
      out.residual = res_y;
    }
    if (out.bound <= tolerance) {
      out.converged = true;
      return out;
    }
    if (use_krylov && stalls >= 3) {  // breakdown or rounding: value iteration takes over
      use_krylov = false;
      stalls = 0;
    } else if (!use_krylov && stalls >= 8) {
      // Value iteration no longer lowers the residual: this is the floor of double rounding.
      out.converged = true;
      return out;
    }
  }
}

DiscountedSolution SolveDiscounted(const RowSparse& P, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts) {
  const auto* outer = P.outerIndexPtr();
  const auto* inner = P.innerIndexPtr();
  const auto* vals = P.valuePtr();
  const int rows = static_cast<int>(P.rows());
  auto rows_of = [&](const double* x, double* y, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      double acc = 0;
      for (int j = outer[i]; j < outer[i + 1]; ++j) acc += vals[j] * x[inner[j]];
      y[i] = acc;
    }
  };
  ApplyFn apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd* y) {
    y->resize(rows);
    if (!opts.pool || opts.pool->size() < 2 || P.nonZeros() < (int64_t{1} << 17)) {
      rows_of(x.data(), y->data(), 0, rows);
      return;
    }
    const int tasks = 4 * opts.pool->size();
    opts.pool->Run(tasks, [&](int task, int) {
      rows_of(x.data(), y->data(), static_cast<int>(static_cast<int64_t>(rows) * task / tasks),
              static_cast<int>(static_cast<int64_t>(rows) * (task + 1) / tasks));
    });
  };
  return SolveDiscounted(apply, RowMass(P), r, gamma, guess, opts);
}

}  // namespace ipomdpc::core
