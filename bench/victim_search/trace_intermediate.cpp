// Where the intermediate operator's victims go (docs/victim_search.md, "the intermediate"): runs
// the intermediate operator under teleoperation, the oracle and the compiled policies, splits
// every mission into its novice and expert blocks (the simulator's ground truth) and measures per
// block kind: victims found, time, distance driven, time stuck, time seized, new ground seen, and,
// at each start of an expert block after the first, how far the robot is from where the expert
// left it and how much longer the expert's remaining tour (nearest neighbour + 2-opt from there,
// over the victims not yet found, shortest paths on the true map) is than from where it stopped.
//   victim_search_trace [--runs N] [--seed S] [--show-run R] [--policies teleoperation oracle paper ...]
//                       [--set NAME=VALUE ...]   (the simulator's settings, as victim_search_experiment --sweep)
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>

#include "experiment.hpp"
#include "mission.hpp"
#include "path_planner.hpp"
#include "policy_registry.hpp"
#include "sweep_study.hpp"

using namespace victim_search;

namespace {

double RemainingTour(const World& w, const std::vector<DistanceField>& to_victim, int from,
                     const std::vector<uint8_t>& found) {
  std::vector<int> left;
  for (size_t v = 0; v < w.victims.size(); ++v) {
    if (!found[v]) left.push_back(static_cast<int>(v));
  }
  const int n = static_cast<int>(left.size());
  if (n == 0) return 0;
  std::vector<double> start(n), d(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    start[i] = to_victim[left[i]].dist[from];
    for (int j = 0; j < n; ++j) {
      const Vec2& vj = w.victims[left[j]];
      d[i * n + j] = to_victim[left[i]].dist[w.geo.IndexAt(vj.x, vj.y)];
    }
  }
  const std::vector<int> order = PlanVisitingOrder(start, d, n);
  double length = start[order[0]];
  for (int k = 0; k + 1 < n; ++k) length += d[order[k] * n + order[k + 1]];
  return length;
}

struct Totals {
  double finds = 0, time = 0, dist = 0, stuck = 0, seized = 0, new_m2 = 0, victim_seconds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Where the intermediate operator's victims go, per block kind and condition"};
  int runs = 30, show_run = -1;
  uint64_t root = 1;
  std::vector<std::string> policies{"teleoperation", "oracle", "paper"};
  app.add_option("--runs", runs, "runs (seeds root*1000 + r, as the experiment)")->check(CLI::Range(1, 100000));
  app.add_option("--seed", root, "root seed");
  app.add_option("--show-run", show_run, "print this run's blocks one by one");
  app.add_option("--policies", policies, "conditions: teleoperation, oracle, autonomy or a compiled policy");
  std::vector<std::string> settings;
  app.add_option("--set", settings,
                 "a simulator setting NAME=VALUE (camera_range, block, block_min, block_max, mission_time, "
                 "decision_period, frontier, speed: docs/victim_search.md), repeatable");
  CLI11_PARSE(app, argc, argv);
  ExperimentConfig config;
  config.conditions = {{"teleoperation", [] { return std::make_unique<AlwaysFollow>(); }},
                       {"mixed-initiative", [] { return std::make_unique<AlwaysFollow>(); }}};
  for (const std::string& set : settings) {
    const size_t eq = set.find('=');
    const std::string name = set.substr(0, eq);
    std::optional<std::string> error = eq == std::string::npos || name == "policy"
                                           ? std::optional<std::string>("expected NAME=VALUE, NAME a simulator setting")
                                           : ApplySetting(name, set.substr(eq + 1), config);
    if (error) {
      fmt::print(stderr, "victim_search_trace: error: --set {}: {}\n", set, *error);
      return 2;
    }
  }

  for (const std::string& name : policies) {
    if (name != "teleoperation" && !FindPolicy(name)) {
      fmt::print(stderr, "victim_search_trace: error: no policy '{}'\n", name);
      return 2;
    }
    Totals block[2];  // [0] novice blocks, [1] expert blocks
    double gap = 0, extra = 0, victims = 0;
    int restarts = 0;
    for (int r = 0; r < runs; ++r) {
      const uint64_t seed = RunSeed(root, r);
      const MissionConfig m = config.mission;
      const World world = GenerateWorld(m.world, seed);
      std::unique_ptr<Operator> op = MakeOperator(OperatorKind::kIntermediate, world, m.robot, DeriveSeed(seed, 0x0e), m.operators);
      std::unique_ptr<Policy> policy =
          name == "teleoperation" ? std::make_unique<AlwaysFollow>() : FindPolicy(name)->make();
      std::vector<DistanceField> to_victim;
      for (const Vec2& v : world.victims) to_victim.push_back(Dijkstra(world.geo, world.blocked, world.geo.IndexAt(v.x, v.y)));
      Mission mission(m, world, *op, *policy);
      int kind = -1;
      double block_start = 0;
      Totals current;
      bool have_expert_end = false;
      Pose expert_end{};
      long seen = 0;
      for (uint8_t c : mission.seen()) seen += c;
      const auto close_block = [&](double t) {
        if (kind < 0) return;
        current.time = t - block_start;
        if (r == show_run)
          fmt::print("{:<14} {:<7} {:6.1f}-{:6.1f} s: {} found, {:5.1f} m driven, {:5.1f} s stuck, {:5.1f} s seized\n",
                     name, kind ? "expert" : "novice", block_start, t, current.finds, current.dist, current.stuck,
                     current.seized);
        Totals& b = block[kind];
        b.finds += current.finds, b.time += current.time, b.dist += current.dist, b.stuck += current.stuck;
        b.seized += current.seized, b.new_m2 += current.new_m2, b.victim_seconds += current.victim_seconds;
        current = {};
      };
      while (true) {
        const Pose before = mission.robot().pose;
        const int now = op->ActingAsExpert() ? 1 : 0;
        const int found_before = mission.result().found();
        if (!mission.Step()) break;
        if (now != kind) {
          close_block(mission.time() - m.dt);
          kind = now;
          block_start = mission.time() - m.dt;
          if (kind == 1 && have_expert_end) {
            const double g = std::hypot(before.x - expert_end.x, before.y - expert_end.y);
            const double e = RemainingTour(world, to_victim, world.geo.IndexAt(before.x, before.y), mission.found()) -
                             RemainingTour(world, to_victim, world.geo.IndexAt(expert_end.x, expert_end.y), mission.found());
            gap += g, extra += e, ++restarts;
            if (r == show_run) fmt::print("{:<14} expert restarts {:.1f} m from where it stopped: remaining tour {:+.1f} m\n", name, g, e);
          }
        }
        const Pose after = mission.robot().pose;
        const double step = std::hypot(after.x - before.x, after.y - before.y);
        long seen_now = 0;
        for (uint8_t c : mission.seen()) seen_now += c;
        current.dist += step;
        current.stuck += step < 0.01 ? m.dt : 0;
        current.seized += mission.seizing() ? m.dt : 0;
        current.new_m2 += (seen_now - seen) * world.geo.resolution * world.geo.resolution;
        current.victim_seconds += (mission.result().victims - found_before) * m.dt;
        current.finds += mission.result().found() - found_before;
        seen = seen_now;
        if (kind == 1) have_expert_end = true, expert_end = after;
      }
      close_block(mission.time());
      victims += mission.result().found();
    }
    const double n = runs;
    fmt::print("{}: {:.2f} victims per run ({} runs, intermediate operator)\n", name, victims / n, runs);
    for (int k : {1, 0}) {
      const Totals& b = block[k];
      fmt::print(
          "  {} blocks: {:.2f} found in {:.0f} s, {:.0f} m driven, {:.0f} s stuck, {:.0f} s seized, {:.2f} m^2/s new "
          "ground, {:.3f} finds per remaining victim per 100 s\n",
          k ? "expert" : "novice", b.finds / n, b.time / n, b.dist / n, b.stuck / n, b.seized / n,
          b.new_m2 / b.time, 100 * b.finds / b.victim_seconds);
    }
    fmt::print("  expert restarts ({:.1f} per run): {:.1f} m from where it stopped, remaining tour {:+.1f} m\n",
               restarts / n, restarts ? gap / restarts : 0.0, restarts ? extra / restarts : 0.0);
  }
  return 0;
}
