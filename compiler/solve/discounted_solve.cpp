#include "solve/discounted_solve.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>

namespace ipomdpc::solve {

namespace {
// Largest row sum of P (1 for a stochastic matrix, up to the validation tolerance).
double MaxRowMass(const RowSparse& P) {
  double m = 0;
  for (int i = 0; i < P.outerSize(); ++i) {
    double s = 0;
    for (RowSparse::InnerIterator it(P, i); it; ++it) s += it.value();
    m = std::max(m, s);
  }
  return m;
}

double Contraction(const RowSparse& P, double gamma) {
  return 1.0 - gamma * std::max(1.0, MaxRowMass(P));
}
}  // namespace

double ResidualBound(const RowSparse& P, const Eigen::VectorXd& r, double gamma, const Eigen::VectorXd& x) {
  return (r + gamma * (P * x) - x).lpNorm<Eigen::Infinity>() / Contraction(P, gamma);
}

DiscountedSolution SolveDiscounted(const RowSparse& P, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts) {
  const double contraction = Contraction(P, gamma);
  auto bound_of = [&](const Eigen::VectorXd& x) {
    return (r + gamma * (P * x) - x).lpNorm<Eigen::Infinity>() / contraction;
  };
  DiscountedSolution out;
  out.x = guess.size() == r.size() ? guess : r;
  out.bound = bound_of(out.x);
  // What rounding leaves of the residual (a few ulps of the largest values, amplified by
  // 1 / (1 - gamma) twice): a tolerance below it is met at the floor.
  const double floor = 64 * Eigen::NumTraits<double>::epsilon() *
                       std::max(r.lpNorm<Eigen::Infinity>(), out.x.lpNorm<Eigen::Infinity>() * contraction) /
                       (contraction * contraction);
  const double tolerance = std::max(opts.tolerance, floor);
  if (out.bound <= tolerance) {
    out.converged = true;
    return out;
  }
  const int64_t dim = r.size();
  RowSparse A(dim, dim);
  {
    RowSparse I(dim, dim);
    I.setIdentity();
    A = I - gamma * P;
  }
  A.makeCompressed();
  Eigen::BiCGSTAB<RowSparse> krylov;
  krylov.compute(A);
  krylov.setTolerance(Eigen::NumTraits<double>::epsilon());
  krylov.setMaxIterations(opts.chunk);
  bool use_krylov = true;
  int stalls = 0;
  for (int64_t chunk = 0;; ++chunk) {
    if (chunk > 0 && ((opts.stop && opts.stop->ShouldStop()) || out.iterations >= opts.max_iterations)) {
      out.stopped = true;
      return out;
    }
    Eigen::VectorXd y;
    if (use_krylov) {
      y = krylov.solveWithGuess(r, out.x);
      out.iterations += std::max<int64_t>(1, krylov.iterations());
      if (krylov.info() == Eigen::NumericalIssue || !y.allFinite()) {
        use_krylov = false;
        continue;
      }
    } else {
      y = out.x;
      const int64_t sweeps =
          std::min<int64_t>(opts.chunk, std::max<int64_t>(1, opts.max_iterations - out.iterations));
      for (int64_t k = 0; k < sweeps; ++k) y = r + gamma * (P * y);
      out.iterations += sweeps;
    }
    const double bound = bound_of(y);
    // A Krylov chunk that does not halve the residual has stalled; value iteration (rate
    // gamma per sweep) only when the residual does not go down at all.
    if (bound >= out.bound || (use_krylov && bound > 0.5 * out.bound)) ++stalls;
    if (bound < out.bound) {
      out.x.swap(y);
      out.bound = bound;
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

}  // namespace ipomdpc::solve
