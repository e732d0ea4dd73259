#include "solve/point/belief_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "solve/point/belief_tree.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

BeliefSetState::BeliefSetState(const ir::Model& m, const SolverOptions& opts, const StopControl& stop)
    : pm_(m, PointThreads(opts), PointKernels(opts)), stop_(stop), upper_(Eigen::VectorXd::Zero(m.num_states()), {}), progress_(opts.progress),
      observer_(opts.point.observer), finish_(opts.point.finish_seconds) {
  upper_ = InitSearchBounds(pm_, m, stop, &lower_);
  Add(SparseBelief::FromDense(m.start));
}

bool BeliefSetState::Contains(const SparseBelief& b) const {
  auto it = index_.find(b.Hash());
  if (it == index_.end()) return false;
  for (int i : it->second)
    if (beliefs_[i] == b) return true;
  return false;
}

int BeliefSetState::Add(SparseBelief b) {
  auto& bucket = index_[b.Hash()];
  for (int i : bucket)
    if (beliefs_[i] == b) return i;
  int id = static_cast<int>(beliefs_.size());
  bucket.push_back(id);
  std::vector<std::vector<Successor>> succ(pm_.num_actions());
  for (int a = 0; a < pm_.num_actions(); ++a) pm_.Successors(b, a, &succ[a]);
  beliefs_.push_back(std::move(b));
  succ_.push_back(std::move(succ));
  cache_.emplace_back();
  ucache_.emplace_back();
  return id;
}

BackupResult BeliefSetState::BackupLower(int i) {
  return lower_.Backup(pm_, beliefs_[i], MakeRefs(succ_[i]), &cache_[i]);
}

void BeliefSetState::BackupUpper(int i) {
  std::vector<double> q;
  double u = upper_.Backup(pm_, beliefs_[i], succ_[i], &q);
  upper_.Update(beliefs_[i], u, &ucache_[i]);
}

void BeliefSetState::ReportProgress(const std::string& solver, bool force) {
  if (observer_) observer_(stop_.Elapsed(), Lower(0), Upper(0));
  if (!progress_.enabled()) return;
  double t = stop_.Elapsed();
  if (!force && t - last_report_ < 0.25) return;
  last_report_ = t;
  double lo = Lower(0), up = Upper(0);
  progress_.Report(fmt::format("{}: {:8.2f}s  lower {:.6g}  upper {:.6g}  gap {:.3g}  vectors {}  "
                               "beliefs {}",
                               solver, t, lo, up, up - lo, lower_.size(), beliefs_.size()),
                   true);
}

SolveResult BeliefSetState::Finish(const std::string& solver, int iterations, bool converged) {
  SolveResult res = FinishRun([&] { return std::move(lower_).Export(pm_.num_states(), pm_.num_observations()); },
                              solver, iterations, converged, Lower(0), Upper(0),
                              std::max<int64_t>(peak_vectors, static_cast<int64_t>(lower_.size())), stop_, finish_,
                              [&] { ReportProgress(solver, true); });
  pm_.ReportKernels(&res.stats);
  return res;
}

}  // namespace ipomdpc::solve::point
