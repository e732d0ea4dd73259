#include "solve/controller/bnb.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <unordered_map>
#include <string>
#include <vector>

#include "core/evaluate.hpp"
#include "solve/point/belief.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/sawtooth.hpp"

namespace ipomdpc::solve::controller {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// A belief-tree branch is closed with the upper bound once its weight (probability times
// gamma^depth) falls below this, or once a bound has expanded kTreeBudget tree nodes: any cut is
// valid, these only trade the bound's tightness for its cost. Cheap bounds won (tiger.95, 5
// nodes: 10.7 s at weight 1e-3 and 4,096 tree nodes, 2.5 s at 1e-2, 0.7 s at 0.1 and 32; 6
// nodes: 2.6 s at 0.1 and 32, 42.6 s at 0.3 and 16; cheese.95, 2 nodes: 51.6 s, 28.0 s, 4.0 s):
// the upper bound U, already backed up at the beliefs near b0, does most of the work.
constexpr double kTreeMinWeight = 0.1;
constexpr int kTreeBudget = 32;
// Relative margin by which a subtree's bound must exceed the incumbent to be searched.
constexpr double kRelativeTolerance = 1e-9;

// The upper bound U on V* the search closes its belief trees with: the sawtooth over the fast
// informed bound (solve/point/sawtooth.hpp), tightened by upper-bound backups
//   U(b) <= max_a R(b, a) + gamma sum_z P(z | b, a) U(tau(b, a, z))
// at the beliefs reachable from b0 (breadth first, at most kUpperBeliefs of them), swept
// deepest first at most kUpperSweeps times. Each backup of an upper bound is an upper bound on
// V* (the Bellman operator is monotone and V* its fixed point), so U stays one throughout.
constexpr int kUpperBeliefs = 1000;
constexpr int kUpperSweeps = 60;
constexpr size_t kUpperCache = size_t{1} << 17;  // remembered beliefs (then forgotten at once)

class UpperBound {
 public:
  UpperBound(const ir::Model& m, const StopControl& stop)
      : pm_(m), upper_(Eigen::VectorXd::Zero(m.num_states()), {}) {
    point::BoundOptions bo;
    const point::ActionVectors fib = point::FibVectors(pm_, bo, &stop);
    Eigen::VectorXd corners = fib.vectors[0];
    for (const auto& v : fib.vectors) corners = corners.cwiseMax(v);
    upper_ = point::SawtoothUpperBound(corners, fib.vectors);
    // The beliefs reachable from b0, breadth first.
    std::vector<point::SparseBelief> beliefs{point::SparseBelief::FromDense(m.start)};
    std::unordered_map<uint64_t, std::vector<size_t>> seen;
    seen[beliefs[0].Hash()].push_back(0);
    std::vector<std::vector<point::Successor>> succ(static_cast<size_t>(m.num_actions()));
    for (size_t i = 0; i < beliefs.size() && beliefs.size() < kUpperBeliefs; ++i) {
      for (int a = 0; a < m.num_actions(); ++a) {
        pm_.Successors(beliefs[i], a, &succ[static_cast<size_t>(a)]);
        for (const auto& sc : succ[static_cast<size_t>(a)]) {
          auto& bucket = seen[sc.b.Hash()];
          bool known = false;
          for (size_t k : bucket) known = known || beliefs[k] == sc.b;
          if (known || beliefs.size() >= kUpperBeliefs) continue;
          bucket.push_back(beliefs.size());
          beliefs.push_back(sc.b);
        }
      }
    }
    std::vector<double> q;
    for (int sweep = 0; sweep < kUpperSweeps && !stop.ShouldStop(); ++sweep) {
      bool changed = false;
      for (size_t i = beliefs.size(); i-- > 0 && !stop.ShouldStop();) {
        for (int a = 0; a < m.num_actions(); ++a) pm_.Successors(beliefs[i], a, &succ[static_cast<size_t>(a)]);
        const double v = upper_.Backup(pm_, beliefs[i], succ, &q);
        const double before = upper_.Value(beliefs[i]);
        if (v < before - 1e-12 * std::max(1.0, std::abs(before))) changed = upper_.Update(beliefs[i], v) || changed;
      }
      upper_.Prune();
      if (!changed) break;
    }
  }

  /// U at an unnormalized belief b (mass times U at b normalized), remembered per belief.
  double operator()(const Eigen::VectorXd& b) {
    const double mass = b.sum();
    if (mass <= 0) return 0;
    point::SparseBelief sb = point::SparseBelief::FromDense(b / mass);
    const uint64_t h = sb.Hash();
    auto it = cache_.find(h);
    if (it != cache_.end() && it->second.first == sb) return mass * it->second.second;
    const double u = upper_.Value(sb);
    if (cache_.size() >= kUpperCache) cache_.clear();
    cache_[h] = {std::move(sb), u};
    return mass * u;
  }

 private:
  point::PointModel pm_;
  point::SawtoothUpperBound upper_;
  std::unordered_map<uint64_t, std::pair<point::SparseBelief, double>> cache_;  // lookup only
};

class Search {
 public:
  Search(const ir::Model& m, int max_nodes, const StopControl& stop, bool progress)
      : m_(m), S_(m.num_states()), A_(m.num_actions()), Z_(m.num_observations()), N_(max_nodes),
        gamma_(m.discount), stop_(stop), progress_(progress) {
    // M[a Z + z](s, s') = T[a](s, s') O[a](s', z), dense; relevant[a Z + z]: O[a](., z) != 0.
    M_.assign(static_cast<size_t>(A_) * Z_, Eigen::MatrixXd::Zero(S_, S_));
    relevant_.assign(static_cast<size_t>(A_) * Z_, false);
    for (int a = 0; a < A_; ++a) {
      Eigen::MatrixXd O = Eigen::MatrixXd(m.O[a]);
      Eigen::MatrixXd T = Eigen::MatrixXd(m.T[a]);
      for (int z = 0; z < Z_; ++z) {
        M_[Index(a, z)] = T * O.col(z).asDiagonal();
        relevant_[Index(a, z)] = (O.col(z).array() > 0).any();
      }
    }
    upper_ = std::make_unique<UpperBound>(m, stop);
    action_.assign(N_, -1);
    next_.assign(static_cast<size_t>(N_) * Z_, -1);
  }

  void SetIncumbent(const core::PolicyGraph& g, double value) {
    best_ = g;
    best_value_ = value;
  }

  /// Runs the search; returns the certified upper bound.
  double Run() {
    count_ = 1;
    const double root = Upper(m_.start);
    root_ = root;
    open_ = kNegInf;
    finished_ = Descend(0, -1);
    if (!finished_) open_ = std::max(open_, root);
    Report(true);
    return std::max(open_, best_value_);
  }

  bool finished() const { return finished_; }
  double root() const { return root_; }
  const core::PolicyGraph& best() const { return best_; }
  double best_value() const { return best_value_; }
  int64_t bounded() const { return bounded_; }
  int64_t evaluated() const { return evaluated_; }

  /// Exact values (nodes x states) of the deterministic controller (action, next) of `nodes`
  /// nodes by a dense LU.
  Eigen::MatrixXd Evaluate(const std::vector<int>& action, const std::vector<int>& next, int nodes) const {
    const int K = nodes * S_;
    Eigen::MatrixXd L = Eigen::MatrixXd::Identity(K, K);
    Eigen::VectorXd r(K);
    for (int n = 0; n < nodes; ++n) {
      const int a = action[n];
      r.segment(n * S_, S_) = m_.R.col(a);
      for (int z = 0; z < Z_; ++z) {
        if (!relevant_[Index(a, z)]) continue;
        const int n2 = next[static_cast<size_t>(n) * Z_ + z];
        L.block(n * S_, n2 * S_, S_, S_) -= gamma_ * M_[Index(a, z)];
      }
    }
    Eigen::VectorXd v = L.partialPivLu().solve(r);
    Eigen::MatrixXd V(nodes, S_);
    for (int n = 0; n < nodes; ++n) V.row(n) = v.segment(n * S_, S_).transpose();
    return V;
  }

 private:
  size_t Index(int a, int z) const { return static_cast<size_t>(a) * Z_ + z; }

  double Upper(const Eigen::VectorXd& b) { return (*upper_)(b); }

  // The bound on b . V_n through the assigned part of the controller (see bnb.hpp): U(b) where
  // n's action is unassigned, at an unassigned successor, or where the tree is cut.
  double Tree(const Eigen::VectorXd& b, int n, double weight) {
    const double u = Upper(b);
    const int a = action_[n];
    if (a < 0 || ++tree_nodes_ > kTreeBudget || weight < kTreeMinWeight) return u;
    double v = m_.R.col(a).dot(b);
    const double total = b.sum();
    for (int z = 0; z < Z_; ++z) {
      if (!relevant_[Index(a, z)]) continue;
      Eigen::VectorXd bz = M_[Index(a, z)].transpose() * b;
      const double mass = bz.sum();
      if (mass <= 0) continue;
      const int n2 = next_[static_cast<size_t>(n) * Z_ + z];
      v += gamma_ * (n2 < 0 ? Upper(bz) : Tree(bz, n2, weight * gamma_ * mass / total));
    }
    return std::min(u, v);
  }

  double Bound() {
    ++bounded_;
    tree_nodes_ = 0;
    return Tree(m_.start, 0, 1.0);
  }

  // The position after (j, slot): slot -1 is node j's action, slot z its successor for z. The
  // successors of observations node j's action cannot produce are fixed to 0 on the way.
  std::pair<int, int> After(int j, int slot) {
    int z = slot + 1;
    while (z < Z_ && !relevant_[Index(action_[j], z)]) {
      next_[static_cast<size_t>(j) * Z_ + z] = 0;
      ++z;
    }
    if (z < Z_) return {j, z};
    return {j + 1, -1};
  }

  void ClearFrom(int j, int slot) {
    for (int z = std::max(slot, 0); z < Z_; ++z) next_[static_cast<size_t>(j) * Z_ + z] = -1;
    if (slot < 0) action_[j] = -1;
  }

  void Consider() {
    ++evaluated_;
    const Eigen::MatrixXd V = Evaluate(action_, next_, count_);
    const double value = V.row(0).dot(m_.start);
    if (value > best_value_) {
      best_value_ = value;
      best_.num_observations = Z_;
      best_.start = 0;
      best_.action.assign(action_.begin(), action_.begin() + count_);
      best_.next.assign(next_.begin(), next_.begin() + static_cast<size_t>(count_) * Z_);
      best_.values.clear();
      for (int n = 0; n < count_; ++n) best_.values.push_back(V.row(n).transpose());
    }
  }

  double Margin() const { return kRelativeTolerance * std::max(1.0, std::abs(best_value_)); }

  void Report(bool force) {
    if (!progress_.enabled()) return;
    if (!force && (bounded_ & 1023) != 0) return;
    progress_.Report(fmt::format("bnb: {} nodes, best {:.6f}, {} bounded, {} evaluated, {:.1f} s", N_, best_value_,
                                 bounded_, evaluated_, stop_.Elapsed()),
                     force);
  }

  // Assigns the variable at (j, slot) in every way, best bound first. Returns false when the
  // stop cut it (open_ then covers what was not searched).
  bool Descend(int j, int slot) {
    if (stop_.ShouldStop()) return false;
    struct Child {
      double bound;
      int value;
    };
    std::vector<Child> children;
    const int saved_count = count_;
    const int options = slot < 0 ? A_ : std::min(count_ + 1, N_);
    for (int c = 0; c < options; ++c) {
      Assign(j, slot, c);
      auto [j2, slot2] = After(j, slot);
      if (j2 == count_) {
        Consider();  // complete: its exact value is its bound
      } else {
        children.push_back({Bound(), c});
      }
      ClearFrom(j, slot);
      count_ = saved_count;
    }
    Report(false);
    std::stable_sort(children.begin(), children.end(), [](const Child& x, const Child& y) { return x.bound > y.bound; });
    for (size_t i = 0; i < children.size(); ++i) {
      if (children[i].bound <= best_value_ + Margin()) break;
      Assign(j, slot, children[i].value);
      auto [j2, slot2] = After(j, slot);
      const bool done = Descend(j2, slot2);
      ClearFrom(j, slot);
      count_ = saved_count;
      if (!done) {
        for (size_t k = i; k < children.size(); ++k) open_ = std::max(open_, children[k].bound);
        return false;
      }
    }
    return true;
  }

  void Assign(int j, int slot, int c) {
    if (slot < 0) {
      action_[j] = c;
    } else {
      next_[static_cast<size_t>(j) * Z_ + slot] = c;
      if (c == count_) ++count_;  // a new node, numbered next
    }
  }

  const ir::Model& m_;
  const int S_, A_, Z_, N_;
  const double gamma_;
  const StopControl& stop_;
  Progress progress_;
  std::vector<Eigen::MatrixXd> M_;
  std::vector<bool> relevant_;
  std::unique_ptr<UpperBound> upper_;
  std::vector<int> action_, next_;
  int count_ = 1;
  int tree_nodes_ = 0;
  core::PolicyGraph best_;
  double best_value_ = kNegInf;
  double open_ = kNegInf;
  double root_ = 0;
  bool finished_ = false;
  int64_t bounded_ = 0, evaluated_ = 0;
};

}  // namespace

diag::Expected<BnbResult> RunBnb(const ir::Model& m, const SolverOptions& opts, const StopControl& stop,
                                 const core::PolicyGraph* incumbent) {
  if (m.discount >= 1.0) return diag::Error("bnb needs a discount below 1");
  if (opts.horizon || m.horizon) return diag::Error("bnb searches infinite-horizon controllers (no --horizon)");
  const int N = opts.controller.max_nodes.value_or(opts.controller.bnb_max_nodes);
  if (N < 1) return diag::Error("bnb needs a node budget of at least 1");
  const int64_t S = m.num_states();
  if (S * S * m.num_actions() * m.num_observations() > kBnbMaxDenseEntries)
    return diag::Error(fmt::format("bnb is for small models: {} states x {} actions x {} observations is too large",
                                   S, m.num_actions(), m.num_observations()));
  Search search(m, N, stop, opts.progress);
  if (incumbent && incumbent->num_nodes() >= 1 && incumbent->num_nodes() <= N) {
    auto ev = core::Evaluate(m, *incumbent);
    if (ev.ok()) {
      core::PolicyGraph g = *incumbent;
      g.values.clear();
      for (int n = 0; n < g.num_nodes(); ++n) g.values.push_back(ev->V.row(n).transpose());
      search.SetIncumbent(g, ev->value_at_start);
    }
  }
  BnbResult out;
  out.upper = search.Run();
  out.optimal = search.finished() || out.upper <= search.best_value();
  out.graph = search.best();
  out.value = search.best_value();
  if (out.optimal) out.upper = out.value;
  out.policy_upper = search.root();
  out.bounded = search.bounded();
  out.evaluated = search.evaluated();
  out.seconds = stop.Elapsed();
  if (out.graph.num_nodes() == 0) return diag::Error("bnb was stopped before it found a controller");
  return out;
}

}  // namespace ipomdpc::solve::controller
