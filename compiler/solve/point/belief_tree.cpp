#include "solve/point/belief_tree.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "solve/point/bounds.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

namespace {
Eigen::VectorXd CornerMax(const std::vector<Eigen::VectorXd>& v) {
  Eigen::VectorXd c = v[0];
  for (const auto& x : v) c = c.cwiseMax(x);
  return c;
}
}  // namespace

SearchState::SearchState(const ir::Model& m, const SolverOptions& opts, const StopControl& stop)
    : pm_(m, PointThreads(opts), PointKernels(opts)),
      stop_(stop),
      precision_(opts.point.precision),
      upper_(Eigen::VectorXd::Zero(m.num_states()), {}),
      progress_(opts.progress),
      observer_(opts.point.observer), finish_(opts.point.finish_seconds), max_memory_(opts.point.max_memory) {
  upper_ = InitSearchBounds(pm_, m, stop, &lower_);
  lower_.SetWorkers(pm_.workers());
  upper_.SetWorkers(pm_.workers());
  upper_.SetInterrupt([this] { return OutOfTime(); });
  NodeFor(SparseBelief::FromDense(m.start), 0);
}

void SearchState::Refresh(int n, int upper_action) {
  if (!pm_.pool() || !nodes_[n].expanded) return;
  // Entries 2 child + (whether its upper bound is read next), merged per child.
  children_.clear();
  const auto& all = nodes_[n].edges;
  for (size_t a = 0; a < all.size(); ++a) {
    const int upper = upper_action < 0 || static_cast<int>(a) == upper_action;
    for (const Edge& e : all[a]) children_.push_back(2 * e.child + upper);
  }
  std::sort(children_.begin(), children_.end());
  size_t kept = 0;
  for (int c : children_) {
    if (kept > 0 && children_[kept - 1] / 2 == c / 2)
      children_[kept - 1] |= c & 1;
    else
      children_[kept++] = c;
  }
  children_.resize(kept);
  if (children_.size() < 2) return;
  pm_.pool()->Run(static_cast<int>(children_.size()), [&](int task, int worker) {
    TreeNode& c = nodes_[children_[task] / 2];
    lower_.Value(c.b, &c.lcache, worker);
    if (children_[task] & 1) upper_.Value(c.b, &c.ucache, worker);
  });
}

int SearchState::GreedyUpperAction(int n) {
  Expand(n);
  Refresh(n);
  int best_a = 0;
  double best_q = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < pm_.num_actions(); ++a) {
    const double q = UpperQ(n, a);
    nodes_[n].q_upper[a] = q;
    if (q > best_q) {
      best_q = q;
      best_a = a;
    }
  }
  return best_a;
}

SolveResult SearchState::RunTrials(const std::string& solver, const PointOptions& o,
                                   const std::function<void(double eps)>& trial) {
  int trials = 0;
  bool converged = false;
  while (true) {
    const double gap = Upper(root()) - Lower(root());
    if (gap <= o.precision) {
      converged = true;
      break;
    }
    if (OutOfTime()) break;
    if (max_memory_ && !MeasureMemory()) break;
    trial(TrialEpsilon(gap, o, trials));
    ++trials;
    ReportProgress(solver);
  }
  return Finish(solver, trials, converged);
}

int SearchState::NodeFor(SparseBelief b, int depth) {
  uint64_t h = b.Hash();
  auto& bucket = index_[h];
  for (int i : bucket)
    if (nodes_[i].b == b) return i;
  int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_.back().b = std::move(b);
  nodes_.back().depth = depth;
  bucket.push_back(id);
  return id;
}

void SearchState::Expand(int n) {
  if (nodes_[n].expanded) return;
  const int A = pm_.num_actions();
  std::vector<std::vector<Edge>> edges(A);
  std::vector<double> reward(A);
  int depth = nodes_[n].depth + 1;
  for (int a = 0; a < A; ++a) {
    reward[a] = pm_.Reward(nodes_[n].b, a);
    pm_.Successors(nodes_[n].b, a, &succ_scratch_);
    for (auto& s : succ_scratch_) {
      int c = NodeFor(std::move(s.b), depth);
      edges[a].push_back({s.z, s.p, c});
    }
  }
  TreeNode& nd = nodes_[n];
  nd.edges = std::move(edges);
  nd.reward = std::move(reward);
  nd.q_upper.assign(A, std::numeric_limits<double>::infinity());
  nd.q_lower.assign(A, -std::numeric_limits<double>::infinity());
  nd.expanded = true;
}

double SearchState::Upper(int n) {
  return upper_.Value(nodes_[n].b, &nodes_[n].ucache);
}

double SearchState::Q(int n, int a, double (SearchState::*bound)(int)) {
  Expand(n);
  double q = nodes_[n].reward[a];
  const double g = pm_.discount();
  for (const Edge& e : nodes_[n].edges[a]) q += g * e.p * (this->*bound)(e.child);
  return q;
}

void SearchState::Backup(int n, int descended) {
  Expand(n);
  // The upper Q of the actions not descended is taken as it was (below): their children's
  // upper bounds are not read, so not refreshed (on hallway that was 4/5 of the children's
  // sawtooth scans, for nodes a trial may never pass again).
  Refresh(n, descended);
  const int A = pm_.num_actions();
  ++backups;
  // Lower bound: a point backup with the children's cached best vectors.
  std::vector<std::vector<SuccessorRef>> refs(A);
  for (int a = 0; a < A; ++a)
    for (const Edge& e : nodes_[n].edges[a])
      refs[a].push_back({e.z, e.p, &nodes_[e.child].b, &nodes_[e.child].lcache});
  BackupResult r = lower_.Backup(pm_, nodes_[n].b, refs, &nodes_[n].lcache);
  double cur = Lower(n);
  if (r.value > cur + 1e-12 * (1 + std::abs(cur))) {
    if (VectorFits()) {
      lower_.Add(std::move(r.alpha));
    } else {  // stop growing: the backup's Q values are kept, the vector is not
      memory_full_ = true;
      ++refused_;
    }
  }
  peak_vectors = std::max<int64_t>(peak_vectors, static_cast<int64_t>(lower_.size()));
  nodes_[n].q_lower = r.q;
  // Upper bound.
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    double q = (descended >= 0 && a != descended && std::isfinite(nodes_[n].q_upper[a]))
                   ? nodes_[n].q_upper[a]
                   : UpperQ(n, a);
    nodes_[n].q_upper[a] = q;
    best = std::max(best, q);
  }
  upper_.Update(nodes_[n].b, best, &nodes_[n].ucache);
}

void SearchState::ReportProgress(const std::string& solver, bool force) {
  if (observer_) observer_(stop_.Elapsed(), Lower(root()), Upper(root()));
  if (!progress_.enabled()) return;
  double t = stop_.Elapsed();
  if (!force && t - last_report_ < 0.25) return;
  last_report_ = t;
  double lo = Lower(root()), up = Upper(root());
  progress_.Report(fmt::format("{}: {:8.2f}s  lower {:.6g}  upper {:.6g}  gap {:.3g}  vectors {}  "
                               "beliefs {}  upper points {}",
                               solver, t, lo, up, up - lo, lower_.size(), nodes_.size(),
                               upper_.size()),
                   true);
}

double ResidentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size = 0, resident = 0;
  const int got = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  if (got != 2) return 0;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

bool SearchState::MeasureMemory() {
  // Every 16th trial, or every trial once the vectors' estimate is past half the limit.
  const double limit = static_cast<double>(max_memory_);
  if (measure_countdown_-- > 0 && other_bytes_ + 4 * lower_.Bytes() < 0.5 * limit) return true;
  measure_countdown_ = 15;
  const double rss = ResidentBytes();
  if (rss <= 0) return true;
  other_bytes_ = std::max(0.0, rss - lower_.Bytes());
  if (rss <= 0.97 * limit) return true;
  memory_stopped_ = true;
  return false;
}

bool SearchState::VectorFits() const {
  if (!max_memory_) return true;
  // At the solver's end the vectors are exported (one more copy of each, while the set and the
  // tree are still there); the stages after it hold about three copies of the exported vectors,
  // but only once the set (two copies with the transposed one) and the tree are gone: room for
  // the set's growth and one more copy of every vector, within 95% of the limit. (Three more
  // copies, the first version, stopped the 10^5-state member at 147 vectors and 2.9 GB.)
  const double vec = static_cast<double>(pm_.num_states()) * sizeof(double);
  const double k = static_cast<double>(lower_.stored_and_archived() + 1);
  const double need = other_bytes_ + lower_.Bytes() + lower_.BytesOfAdd() + k * vec;
  return need <= 0.95 * static_cast<double>(max_memory_);
}

SolveResult SearchState::Finish(const std::string& solver, int iterations, bool converged) {
  SolveResult res = FinishRun([&] { return std::move(lower_).Export(pm_.num_states(), pm_.num_observations()); },
                              solver, iterations, converged, Lower(root()), Upper(root()),
                              std::max<int64_t>(peak_vectors, static_cast<int64_t>(lower_.size())), stop_, finish_,
                              [&] { ReportProgress(solver, true); });
  pm_.ReportKernels(&res.stats);
  res.stats.memory_refused_vectors = refused_;
  res.stats.memory_stopped = memory_stopped_;
  return res;
}

SawtoothUpperBound InitSearchBounds(const PointModel& pm, const ir::Model& m, const StopControl& stop,
                                    AlphaSet* lower) {
  BoundOptions bo;
  bo.tolerance = 1e-10 * std::max(1.0, std::abs(pm.MaxReward()) + std::abs(pm.MinReward()));
  ActionVectors blind = BlindPolicyVectors(pm, bo, &stop);
  for (int a = 0; a < pm.num_actions(); ++a) {
    Alpha al;
    al.v = blind.vectors[a];
    al.action = a;
    al.witness = SparseBelief::FromDense(m.start);
    lower->Add(std::move(al));
  }
  ActionVectors fib = FibVectors(pm, bo, &stop);
  return SawtoothUpperBound(CornerMax(fib.vectors), fib.vectors);
}

}  // namespace ipomdpc::solve::point
