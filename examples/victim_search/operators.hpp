#pragma once
// The simulated operators (joystick commands at every tick), the paper's three profiles:
// novice: drives in random directions; expert: knows where the victims are and visits them in an
// efficient order along shortest paths; intermediate: novice half of the time, expert the other
// half (alternating blocks of 60-120 s by default, OperatorConfig).

#include <memory>
#include <string>
#include <vector>

#include "path_planner.hpp"
#include "policy.hpp"
#include "rng.hpp"
#include "robot.hpp"
#include "world.hpp"

namespace victim_search {

enum class OperatorKind { kNovice = 0, kIntermediate = 1, kExpert = 2 };

/// The operators' own choices (docs/victim_search.md, "What is simulated").
struct OperatorConfig {
  /// The intermediate's novice and expert blocks last uniformly [block_min, block_max] seconds:
  /// "half of the time" each in the paper, over blocks long enough for either way of searching to
  /// show (a few of the novice's 2-6 s headings, a leg or two of the expert's tour).
  double block_min = 60;
  double block_max = 120;
};
inline const char* Name(OperatorKind k) {
  return k == OperatorKind::kNovice ? "novice" : k == OperatorKind::kIntermediate ? "intermediate" : "expert";
}

/// What an operator sees: the robot's pose (camera feed), the mission clock, which victims the
/// team has found, and whether the robot just bumped into something.
struct OperatorView {
  Pose pose;
  double time = 0;
  const std::vector<uint8_t>* found = nullptr;
  bool bumped = false;
  bool robot_in_control = false;  // the robot holds the initiative (the operator is told)
  bool safety_override = false;   // the safety initiative steered away last tick (the operator is told)
};

class Operator {
 public:
  virtual ~Operator() = default;
  virtual DriveCommand Command(const OperatorView& view) = 0;
  /// Whether the operator is searching as the expert right now (the simulator's ground truth,
  /// which the robot never sees; only the `oracle` reference condition reads it).
  virtual bool ActingAsExpert() const { return false; }
};

class NoviceOperator final : public Operator {
 public:
  NoviceOperator(const RobotConfig& robot, uint64_t seed) : robot_(robot), rng_(seed) {}
  DriveCommand Command(const OperatorView& view) override;

 private:
  RobotConfig robot_;
  Rng rng_;
  double heading_ = 0;
  double until_ = -1;
  double turn_ = 0;
};

class ExpertOperator final : public Operator {
 public:
  ExpertOperator(const World& world, const RobotConfig& robot);
  DriveCommand Command(const OperatorView& view) override;
  bool ActingAsExpert() const override { return true; }
  /// The planned visiting order (victim indices); replanned from where the robot is each time
  /// the current target is found (by anyone).
  const std::vector<int>& order() const { return order_; }
  /// Plans the visiting order afresh from where the robot is at the next command (when the
  /// expert takes the robot over after someone else drove it).
  void ReplanNext() { replan_ = true; }

 private:
  const World& world_;
  RobotConfig robot_;
  void PlanOrder(int from_cell, const std::vector<uint8_t>& found);
  std::vector<DistanceField> to_victim_;  // Dijkstra from each victim on the true map
  std::vector<int> order_;
  int target_ = -1;
  double turn_ = 0;
  bool replan_ = false;
  bool driven_by_robot_ = false;
  double careful_until_ = -1;  // after a safety override: follow the path cell by cell
};

class IntermediateOperator final : public Operator {
 public:
  /// Alternates novice and expert blocks of [min_block, max_block] seconds.
  IntermediateOperator(const World& world, const RobotConfig& robot, uint64_t seed, double min_block = 60,
                       double max_block = 120);
  DriveCommand Command(const OperatorView& view) override;
  bool ActingAsExpert() const override { return expert_now_; }
  bool expert_now() const { return expert_now_; }

 private:
  NoviceOperator novice_;
  ExpertOperator expert_;
  Rng rng_;
  bool expert_now_ = false;
  double until_ = -1;
  double min_block_, max_block_;
};

/// The oracle reference condition: seizes exactly while the operator is not acting as the expert
/// (always with the novice, in the intermediate's novice blocks, never with the expert). It reads
/// the simulator's ground truth, which no real robot has, so it bounds what any follow/seize rule
/// can gain by taking the initiative from a poor operator and handing it back to a good one.
class OraclePolicy final : public Policy {
 public:
  void Reset() override {}
  void Attach(const Operator& op) override { op_ = &op; }
  RobotAction Decide(const Observation&) override {
    return op_ && op_->ActingAsExpert() ? RobotAction::kFollow : RobotAction::kSeize;
  }
  std::string name() const override { return "oracle"; }

 private:
  const Operator* op_ = nullptr;
};

std::unique_ptr<Operator> MakeOperator(OperatorKind kind, const World& world, const RobotConfig& robot,
                                       uint64_t seed, const OperatorConfig& config = {});

/// An open visiting order from `start` over the points with pairwise distances `d` (row-major,
/// n x n) and start distances `from_start`: nearest neighbour, then 2-opt until no improvement.
std::vector<int> PlanVisitingOrder(const std::vector<double>& from_start, const std::vector<double>& d,
                                   int n);

}  // namespace victim_search
