#include "sweep_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numeric>

#include "policy_registry.hpp"
#include "report.hpp"

namespace victim_search {

using ipomdpc::diag::Expected;
using ipomdpc::diag::UsageError;
using ipomdpc::sweep::Grid;

namespace {

std::optional<double> Number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

const char* kNames[] = {"camera_range", "block_min", "block_max", "block", "mission_time",
                        "decision_period", "frontier", "speed", "policy"};

}  // namespace

const std::vector<SweepName>& SweepNames() {
  static const std::vector<SweepName> names = {
      {"camera_range", "camera detection range for the victims' markers, m (default 5)"},
      {"block_min", "shortest block of the intermediate's novice/expert alternation, s (default 60)"},
      {"block_max", "longest block of the intermediate's alternation, s (default 120)"},
      {"block", "the intermediate's blocks scaled: block=f gives 60f-120f s (default 1)"},
      {"mission_time", "mission length, s (default 600)"},
      {"decision_period", "Algorithm 1's period, s, a multiple of the 0.2 s tick (default 1)"},
      {"frontier", "the robot's frontier choice: largest (default), nearest, utility"},
      {"speed", "cruise speed of every driver (operators and the robot's search), m/s, at most 0.7 (default 0.5)"},
      {"policy", "the mixed-initiative condition's policy (--list-policies; default paper)"},
  };
  return names;
}

std::optional<std::string> ApplySetting(const std::string& name, const std::string& value, ExperimentConfig& config) {
  MissionConfig& m = config.mission;
  if (name == "frontier") {
    if (value == "largest") m.explorer.choice = FrontierChoice::kLargest;
    else if (value == "nearest") m.explorer.choice = FrontierChoice::kNearest;
    else if (value == "utility") m.explorer.choice = FrontierChoice::kUtility;
    else return fmt::format("frontier={}: expected largest, nearest or utility", value);
    return std::nullopt;
  }
  if (name == "policy") {
    const PolicyChoice* p = FindPolicy(value);
    if (!p) return fmt::format("policy={}: no such policy (see --list-policies)", value);
    if (config.conditions.size() < 2) return std::string("policy: the experiment has no mixed-initiative condition");
    config.conditions[1].make_policy = p->make;
    return std::nullopt;
  }
  if (std::find(std::begin(kNames), std::end(kNames), name) == std::end(kNames)) {
    std::vector<std::string> known(std::begin(kNames), std::end(kNames));
    const std::string hint = ipomdpc::diag::DidYouMean(name, known);
    std::string list;
    for (const char* k : kNames) list += (list.empty() ? "" : ", ") + std::string(k);
    return fmt::format("unknown sweep name '{}'{} (known: {})", name, hint.empty() ? "" : "; " + hint, list);
  }
  const std::optional<double> v = Number(value);
  if (!v || *v <= 0) return fmt::format("{}={}: expected a positive number", name, value);
  if (name == "camera_range") {
    m.camera.range = *v;
  } else if (name == "block_min") {
    m.operators.block_min = *v;
  } else if (name == "block_max") {
    m.operators.block_max = *v;
  } else if (name == "block") {
    const OperatorConfig defaults;
    m.operators.block_min = defaults.block_min * *v;
    m.operators.block_max = defaults.block_max * *v;
  } else if (name == "mission_time") {
    m.mission_time = *v;
  } else if (name == "decision_period") {
    const double ticks = *v / m.dt;
    if (std::abs(ticks - std::round(ticks)) > 1e-9) {
      return fmt::format("decision_period={}: expected a multiple of the {} s control tick", value, m.dt);
    }
    m.decision_period = *v;
  } else if (name == "speed") {
    if (*v > m.robot.max_speed)
      return fmt::format("speed={}: above the robot's top speed {} m/s", value, m.robot.max_speed);
    m.robot.cruise_speed = *v;
  }
  return std::nullopt;
}

Expected<SweepPlan> PlanSweep(const std::vector<std::string>& specs, const ExperimentConfig& base) {
  Expected<Grid> grid = ipomdpc::sweep::ParseGrid(specs);
  if (!grid) {
    ipomdpc::diag::Diagnostic d = grid.take_error();
    d.usage = true;
    return d;
  }
  SweepPlan plan;
  plan.grid = std::move(*grid);
  // Every value of every dimension is checked once (an error names the spec), then every cell.
  for (const ipomdpc::sweep::Dimension& dim : plan.grid.dims) {
    for (const std::string& v : dim.values) {
      ExperimentConfig probe = base;
      if (std::optional<std::string> e = ApplySetting(dim.name, v, probe)) return UsageError("--sweep " + *e);
    }
  }
  for (size_t i = 0; i < plan.grid.size(); ++i) {
    ExperimentConfig cell = base;
    const std::vector<std::string> values = plan.grid.Values(i);
    for (size_t d = 0; d < values.size(); ++d) {
      if (std::optional<std::string> e = ApplySetting(plan.grid.dims[d].name, values[d], cell))
        return UsageError("--sweep " + *e);
    }
    if (cell.mission.operators.block_min > cell.mission.operators.block_max) {
      return UsageError(fmt::format("--sweep: block_min {} is above block_max {} in the cell {}",
                                    cell.mission.operators.block_min, cell.mission.operators.block_max,
                                    plan.grid.Key(i)));
    }
    plan.cells.push_back(std::move(cell));
  }
  return plan;
}

// ---- Missions as jobs -------------------------------------------------------------------------

namespace {

template <typename T>
std::string Join(const std::vector<T>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ";" : "", v[i]);
  return s;
}

bool SplitNumbers(const std::string& s, std::vector<double>& out) {
  out.clear();
  if (s.empty()) return true;
  size_t start = 0;
  while (true) {
    const size_t end = s.find(';', start);
    const std::optional<double> v = Number(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (!v) return false;
    out.push_back(*v);
    if (end == std::string::npos) return true;
    start = end + 1;
  }
}

constexpr size_t kMissionFields = 12;

}  // namespace

std::vector<std::string> MissionToFields(const MissionResult& r) {
  return {fmt::format("{}", r.seed),       fmt::format("{}", r.victims),     fmt::format("{}", r.seizures),
          fmt::format("{}", r.seized_time), fmt::format("{}", r.decisions),  fmt::format("{}", r.bumps),
          fmt::format("{}", r.operator_bumps), fmt::format("{}", r.avoidances), fmt::format("{}", r.avoid_time),
          fmt::format("{}", r.found()),    Join(r.find_times),               Join(r.find_order)};
}

std::optional<MissionResult> MissionFromFields(const std::vector<std::string>& f) {
  if (f.size() != kMissionFields) return std::nullopt;
  std::vector<double> n;
  for (size_t i = 0; i < 10; ++i) {
    const std::optional<double> v = Number(f[i]);
    if (!v && f[i] != "0") return std::nullopt;
    n.push_back(v.value_or(0));
  }
  MissionResult r;
  r.seed = std::strtoull(f[0].c_str(), nullptr, 10);
  r.victims = static_cast<int>(n[1]);
  r.seizures = static_cast<int>(n[2]);
  r.seized_time = n[3];
  r.decisions = static_cast<int>(n[4]);
  r.bumps = static_cast<int>(n[5]);
  r.operator_bumps = static_cast<int>(n[6]);
  r.avoidances = static_cast<int>(n[7]);
  r.avoid_time = n[8];
  std::vector<double> order;
  if (!SplitNumbers(f[10], r.find_times) || !SplitNumbers(f[11], order)) return std::nullopt;
  if (order.size() != r.find_times.size() || static_cast<double>(r.find_times.size()) != n[9]) return std::nullopt;
  for (double o : order) r.find_order.push_back(static_cast<int>(o));
  return r;
}

Expected<CellsRun> RunCells(const std::vector<ExperimentConfig>& cells, const std::vector<std::string>& cell_keys,
                            const ipomdpc::sweep::RunOptions& options) {
  // Job j: experiment e, then operator, condition and run as RunExperiment numbers them.
  std::vector<size_t> first(cells.size() + 1, 0);
  for (size_t e = 0; e < cells.size(); ++e) {
    first[e + 1] = first[e] + cells[e].operators.size() * cells[e].conditions.size() *
                                  static_cast<size_t>(std::max(0, cells[e].runs));
  }
  struct Job {
    size_t e, o, c, r;
  };
  const auto locate = [&](size_t j) {
    const size_t e = static_cast<size_t>(std::upper_bound(first.begin(), first.end(), j) - first.begin()) - 1;
    const size_t nc = cells[e].conditions.size(), nr = static_cast<size_t>(cells[e].runs), k = j - first[e];
    return Job{e, k / (nc * nr), (k / nr) % nc, k % nr};
  };
  std::vector<std::string> keys;
  keys.reserve(first.back());
  for (size_t j = 0; j < first.back(); ++j) {
    const Job b = locate(j);
    const ExperimentConfig& x = cells[b.e];
    const std::string& ck = cell_keys[b.e];
    keys.push_back(fmt::format("{}{}operator={} condition={} run={}", ck, ck.empty() ? "" : " ",
                               Name(x.operators[b.o]), x.conditions[b.c].name, b.r));
  }
  const ipomdpc::sweep::JobFunction job = [&](size_t j) {
    const auto start = std::chrono::steady_clock::now();
    const Job b = locate(j);
    const ExperimentConfig& x = cells[b.e];
    const Condition& cond = x.conditions[b.c];
    std::unique_ptr<Policy> policy = cond.make_policy();
    std::unique_ptr<SafetyPolicy> safety = cond.make_safety ? cond.make_safety() : nullptr;
    std::unique_ptr<CombinedPolicy> combined = cond.make_combined ? cond.make_combined() : nullptr;
    const MissionResult r = RunMission(x.mission, x.operators[b.o], *policy,
                                       RunSeed(x.seed, static_cast<int>(b.r)), {}, safety.get(), combined.get());
    ipomdpc::sweep::Outcome out;
    out.fields = MissionToFields(r);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  Expected<ipomdpc::sweep::RunReport> report = ipomdpc::sweep::RunJobs(keys, job, options);
  if (!report) return report.take_error();
  CellsRun run;
  run.report = std::move(*report);
  if (!run.report.root) return run;
  run.results.resize(cells.size());
  run.complete.assign(cells.size(), true);
  for (size_t e = 0; e < cells.size(); ++e) {
    const size_t no = cells[e].operators.size(), nc = cells[e].conditions.size(),
                 nr = static_cast<size_t>(cells[e].runs);
    run.results[e].results.assign(no, std::vector<std::vector<MissionResult>>(nc, std::vector<MissionResult>(nr)));
  }
  for (size_t j = 0; j < keys.size(); ++j) {
    const Job b = locate(j);
    const ipomdpc::sweep::Outcome* o = j < run.report.outcomes.size() ? &run.report.outcomes[j] : nullptr;
    const bool done = o && j < run.report.done.size() && run.report.done[j];
    std::optional<MissionResult> r;
    if (done && o->ok) r = MissionFromFields(o->fields);
    if (!r) {
      run.complete[b.e] = false;
      run.failures.push_back(keys[j] + ": " +
                             (!done ? std::string("not run") : !o->ok ? o->error : "unreadable result fields"));
      continue;
    }
    run.results[b.e].results[b.o][b.c][b.r] = std::move(*r);
  }
  return run;
}

// ---- The findings ---------------------------------------------------------------------------

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  const size_t m = p.size();
  std::vector<size_t> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0;
  for (size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[idx[k]]));
    out[idx[k]] = running;
  }
  return out;
}

const std::vector<Finding>& PaperFindings() {
  static const std::vector<Finding> findings = {
      {"novice", OperatorKind::kNovice, FindingKind::kGain, "novice gains"},
      {"intermediate", OperatorKind::kIntermediate, FindingKind::kGain, "intermediate gains"},
      {"expert", OperatorKind::kExpert, FindingKind::kNoDifference, "expert no difference"},
  };
  return findings;
}

std::vector<std::vector<FindingTest>> TestFindings(const SweepPlan& plan, const CellsRun& run, double alpha) {
  const std::vector<Finding>& findings = PaperFindings();
  std::vector<std::vector<FindingTest>> tests(plan.cells.size(), std::vector<FindingTest>(findings.size()));
  for (size_t f = 0; f < findings.size(); ++f) {
    std::vector<double> ps;
    std::vector<size_t> tested;
    for (size_t cell = 0; cell < plan.cells.size(); ++cell) {
      const ExperimentConfig& x = plan.cells[cell];
      const auto it = std::find(x.operators.begin(), x.operators.end(), findings[f].op);
      if (!run.complete[cell] || it == x.operators.end() || x.conditions.size() < 2) continue;
      const auto& op = run.results[cell].results[static_cast<size_t>(it - x.operators.begin())];
      std::vector<double> mi, teleop;
      for (const MissionResult& r : op[1]) mi.push_back(r.found());
      for (const MissionResult& r : op[0]) teleop.push_back(r.found());
      FindingTest& t = tests[cell][f];
      t.tested = true;
      t.welch = WelchTTest(mi, teleop);
      // One-sided from the two-sided p (the t distribution is symmetric): P(T >= t).
      t.p = findings[f].kind == FindingKind::kNoDifference ? t.welch.p
            : t.welch.t > 0                                ? t.welch.p / 2
                                                           : 1 - t.welch.p / 2;
      ps.push_back(t.p);
      tested.push_back(cell);
    }
    const std::vector<double> adjusted = HolmAdjust(ps);
    for (size_t k = 0; k < tested.size(); ++k) {
      FindingTest& t = tests[tested[k]][f];
      t.p_holm = adjusted[k];
      t.holds = findings[f].kind == FindingKind::kGain ? t.p_holm < alpha : t.p_holm >= alpha;
    }
  }
  return tests;
}

std::string SweepCellsCsv(const Grid& grid, const std::vector<std::vector<FindingTest>>& tests) {
  std::string csv = "cell";
  for (const ipomdpc::sweep::Dimension& d : grid.dims) csv += "," + d.name;
  for (const Finding& f : PaperFindings()) {
    csv += fmt::format(",{0}_teleop,{0}_mi,{0}_t,{0}_df,{0}_p,{0}_p_holm,{0}_holds", f.name);
  }
  csv += "\n";
  for (size_t cell = 0; cell < grid.size(); ++cell) {
    csv += fmt::format("{}", cell);
    for (const std::string& v : grid.Values(cell)) csv += "," + v;
    for (const FindingTest& t : tests[cell]) {
      if (!t.tested) {
        csv += ",,,,,,,";
        continue;
      }
      csv += fmt::format(",{:.4f},{:.4f},{:.4f},{:.3f},{:.6g},{:.6g},{}", t.welch.mean_b, t.welch.mean_a, t.welch.t,
                         t.welch.df, t.p, t.p_holm, t.holds ? 1 : 0);
    }
    csv += "\n";
  }
  return csv;
}

namespace {
std::string FormatP(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); }
}  // namespace

std::string FormatSweepSummary(const SweepPlan& plan, const std::vector<std::vector<FindingTest>>& tests,
                               double alpha) {
  const std::vector<Finding>& findings = PaperFindings();
  const ExperimentConfig& base = plan.cells.front();
  std::string s = fmt::format(
      "Victim search sweep: {} cells x 3 operators x {{teleoperation, mixed-initiative}} x {} runs, seeds {}..{} "
      "in every cell\n",
      plan.cells.size(), base.runs, RunSeed(base.seed, 0), RunSeed(base.seed, base.runs - 1));
  s += fmt::format(
      "Welch's t-test on victims found per cell, mixed-initiative vs teleoperation; p-values corrected across the "
      "{} cells by Holm-Bonferroni, per finding, alpha {}.\n",
      plan.cells.size(), alpha);
  s += "  gains (novice, intermediate): one-sided, holds when the corrected p < alpha;\n";
  s += "  expert no difference: two-sided, holds when the corrected p >= alpha (not rejected, not proven equal).\n\n";
  for (size_t f = 0; f < findings.size(); ++f) {
    size_t holds = 0, tested = 0;
    for (const auto& cell : tests) tested += cell[f].tested, holds += cell[f].holds;
    s += fmt::format("{:<22} holds in {:>4} of {} cells\n", findings[f].text, holds, tested);
  }
  s += "\n";
  std::string header = fmt::format("{:>4}  ", "cell");
  size_t key_width = 4;
  for (size_t c = 0; c < plan.cells.size(); ++c) key_width = std::max(key_width, plan.grid.Key(c).size());
  header += fmt::format("{:<{}}", "values", key_width);
  for (const Finding& f : findings) header += fmt::format("  {:>27}", fmt::format("{} (tele/mi p')", f.name));
  s += header + "\n";
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    s += fmt::format("{:>4}  {:<{}}", c, plan.grid.Key(c), key_width);
    for (const FindingTest& t : tests[c]) {
      if (!t.tested) {
        s += fmt::format("  {:>27}", "not run");
        continue;
      }
      s += fmt::format("  {:>27}", fmt::format("{:.2f}/{:.2f} {:>7} {}", t.welch.mean_b, t.welch.mean_a,
                                                FormatP(t.p_holm), t.holds ? "yes" : "no "));
    }
    s += "\n";
  }
  return s;
}

Expected<std::pair<int, int>> MapAxes(const Grid& grid, const std::string& spec) {
  const int n = static_cast<int>(grid.dims.size());
  if (spec.empty()) return std::pair<int, int>{n > 0 ? 0 : -1, n > 1 ? 1 : -1};
  const size_t comma = spec.find(',');
  const std::string xs = spec.substr(0, comma), ys = comma == std::string::npos ? "" : spec.substr(comma + 1);
  const auto find = [&](const std::string& name) {
    for (int d = 0; d < n; ++d) {
      if (grid.dims[d].name == name) return d;
    }
    return -2;
  };
  const int x = find(xs), y = ys.empty() ? -1 : find(ys);
  if (x < 0 || y == -2 || x == y) {
    std::string names;
    for (const auto& d : grid.dims) names += (names.empty() ? "" : ", ") + d.name;
    return UsageError(fmt::format("--map {}: expected two different swept names 'x,y' (swept: {})", spec, names));
  }
  return std::pair<int, int>{x, y};
}

bool WriteSweepMaps(const std::string& dir, const SweepPlan& plan, const std::vector<std::vector<FindingTest>>& tests,
                    std::pair<int, int> axes, double alpha, bool run_gnuplot) {
  const Grid& grid = plan.grid;
  const int nd = static_cast<int>(grid.dims.size());
  const int ax = axes.first, ay = axes.second;
  const size_t nx = ax >= 0 ? grid.dims[ax].values.size() : 1, ny = ay >= 0 ? grid.dims[ay].values.size() : 1;
  // The facets: the other dimensions' value combinations, in grid order.
  std::vector<int> rest;
  for (int d = 0; d < nd; ++d) {
    if (d != ax && d != ay) rest.push_back(d);
  }
  std::vector<size_t> strides(nd, 1);
  for (int d = nd - 2; d >= 0; --d) strides[d] = strides[d + 1] * grid.dims[d + 1].values.size();
  std::map<std::vector<size_t>, size_t> facet_of;
  std::vector<std::string> facet_titles;
  std::vector<std::vector<size_t>> facet_cells;  // facet -> cells
  for (size_t cell = 0; cell < grid.size(); ++cell) {
    std::vector<size_t> key;
    std::string title;
    for (int d : rest) {
      const size_t v = (cell / strides[d]) % grid.dims[d].values.size();
      key.push_back(v);
      title += fmt::format("{}{}={}", title.empty() ? "" : " ", grid.dims[d].name, grid.dims[d].values[v]);
    }
    auto [it, fresh] = facet_of.emplace(key, facet_titles.size());
    if (fresh) {
      facet_titles.push_back(title);
      facet_cells.emplace_back();
    }
    facet_cells[it->second].push_back(cell);
  }
  const size_t nf = facet_titles.size();
  const size_t cols = static_cast<size_t>(std::ceil(std::sqrt(static_cast<double>(nf))));
  const size_t rows = (nf + cols - 1) / cols;
  // One colour scale for all three maps: the largest gain or loss, rounded up to a whole victim.
  double range = 1;
  for (const auto& cell : tests) {
    for (const FindingTest& t : cell) {
      if (t.tested) range = std::max(range, std::ceil(std::abs(t.welch.mean_a - t.welch.mean_b)));
    }
  }
  const auto tics = [&](int d, size_t n) {
    if (d < 0) return std::string("('' 0)");
    std::string s = "(";
    for (size_t i = 0; i < n; ++i) s += fmt::format("{}'{}' {}", i ? ", " : "", grid.dims[d].values[i], i);
    return s + ")";
  };
  const size_t pw = std::max<size_t>(330, 78 * nx + 150), ph = std::max<size_t>(190, 52 * ny + 110);
  const std::string size = fmt::format("{},{}", std::max<size_t>(760, pw * cols), ph * rows + 60);
  bool ok = true;
  const std::vector<Finding>& findings = PaperFindings();
  for (size_t f = 0; f < findings.size(); ++f) {
    const Finding& fd = findings[f];
    std::string dat = fmt::format("# x y gain(mi - teleop) label: {} (alpha {}, Holm across {} cells)\n", fd.text,
                                  alpha, grid.size());
    for (size_t k = 0; k < nf; ++k) {
      dat += fmt::format("# facet {}: {}\n", k, facet_titles[k].empty() ? "all" : facet_titles[k]);
      for (size_t cell : facet_cells[k]) {
        const size_t xi = ax >= 0 ? (cell / strides[ax]) % nx : 0, yi = ay >= 0 ? (cell / strides[ay]) % ny : 0;
        const FindingTest& t = tests[cell][f];
        if (!t.tested) {
          dat += fmt::format("{} {} NaN \"not run\"\n", xi, yi);
          continue;
        }
        dat += fmt::format("{} {} {:.4f} \"{:+.2f}\\n{}\"\n", xi, yi, t.welch.mean_a - t.welch.mean_b,
                           t.welch.mean_a - t.welch.mean_b, t.holds ? "holds" : "");
      }
      dat += "\n\n";
    }
    const std::string name = fmt::format("map_{}", fd.name);
    std::string body = fmt::format(
        "set palette defined (-1 '#b2182b', 0 '#f7f7f7', 1 '#2166ac')\nset cbrange [{0}:{1}]\n"
        "set cblabel 'victims gained'\nset xrange [-0.5:{2}]\nset yrange [-0.5:{3}]\n"
        "set xtics {4}\nset ytics {5}\nset xlabel '{6}'\nset ylabel '{7}'\nunset key\nset tics scale 0\n",
        -range, range, nx - 0.5, ny - 0.5, tics(ax, nx), tics(ay, ny), ax >= 0 ? grid.dims[ax].name : "",
        ay >= 0 ? grid.dims[ay].name : "");
    body += fmt::format(
        "set multiplot layout {},{} title \"{}: victims found, mixed-initiative - teleoperation (colour and "
        "number), mean of {} runs each\\n'holds': {}; Welch per cell, Holm-Bonferroni across the {} cells, alpha "
        "{}\"\n",
        rows, cols, fd.text, plan.cells.front().runs,
        fd.kind == FindingKind::kGain ? "the gain is significant (one-sided)"
                                      : "a difference is not rejected (two-sided; not proven equal)",
        grid.size(), alpha);
    for (size_t k = 0; k < nf; ++k) {
      body += fmt::format("set title '{}'\n{}", facet_titles[k], k + 1 == nf ? "set colorbox\n" : "unset colorbox\n");
      body += fmt::format(
          "plot '{0}.dat' index {1} using 1:2:(0.5):(0.5):3 with boxxyerror fs solid 1.0 noborder lc palette, "
          "'' index {1} using 1:2:4 with labels font ',8'\n",
          name, k);
    }
    body += "unset multiplot\n";
    std::string script = "# gnuplot script written by victim_search_experiment --sweep; run it in this folder.\n";
    script += fmt::format("set terminal pngcairo size {} font 'Sans,9' noenhanced\nset output '{}.png'\n", size, name) +
              body + "unset output\n";
    script += fmt::format("set terminal svg size {} font 'Sans,9' noenhanced\nset output '{}.svg'\n", size, name) +
              body + "unset output\n";
    WriteFile(dir + "/" + name + ".dat", dat);
    WriteFile(dir + "/" + name + ".gp", script);
    if (run_gnuplot) {
      const std::string cmd = fmt::format("cd '{}' && gnuplot '{}.gp' 2>'{}.gnuplot.log'", dir, name, name);
      ok = std::system(cmd.c_str()) == 0 && ok;
    }
  }
  return ok;
}

// ---- The command ------------------------------------------------------------------------------

std::string SweepFingerprint(const std::string& mode, const std::vector<std::string>& specs,
                             const ExperimentConfig& base, const std::vector<std::string>& policies) {
  const MissionConfig& m = base.mission;
  std::string s = fmt::format("victim_search_experiment {} v1; runs {}; seed {}; operators", mode, base.runs, base.seed);
  for (OperatorKind k : base.operators) s += fmt::format(" {}", Name(k));
  s += "; conditions";
  for (const Condition& c : base.conditions) s += " " + c.name;
  s += "; policies";
  for (const std::string& p : policies) s += " " + p;
  s += fmt::format(
      "; mission_time {}; camera_range {}; block {}-{}; decision_period {}; frontier {}; speed {}; dt {}; sweep",
      m.mission_time, m.camera.range, m.operators.block_min, m.operators.block_max, m.decision_period,
      Name(m.explorer.choice), m.robot.cruise_speed, m.dt);
  for (const std::string& spec : specs) s += " " + spec;
  return s;
}

namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop = true; }
}  // namespace

std::function<bool()> StopOnSignal() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  return [] { return g_stop.load(); };
}

int RunSweepCommand(const SweepCommand& cmd) {
  const auto fail = [](const ipomdpc::diag::Diagnostic& d) {
    fmt::print(stderr, "victim_search_experiment: error: {}\n", d.message);
    return d.usage ? 2 : 1;
  };
  Expected<SweepPlan> plan = PlanSweep(cmd.specs, cmd.base);
  if (!plan) return fail(plan.error());
  Expected<std::pair<int, int>> axes = MapAxes(plan->grid, cmd.map);
  if (!axes) return fail(axes.error());
  const std::string journal = cmd.out_dir + "/sweep_journal.jsonl";
  ipomdpc::sweep::RunOptions options;
  options.threads = cmd.base.threads;
  options.journal = journal;
  options.fingerprint = SweepFingerprint("--sweep", cmd.specs, cmd.base, {cmd.policy});
  options.progress = !cmd.quiet;
  options.should_stop = StopOnSignal();
  // Only the root writes. RunJobs tells a process whether it is the root only afterwards, so the
  // folder and a fresh start belong to the process whose launcher rank is 0 (or that no launcher
  // started): a non-root rank must not remove the journal the root is writing.
  const bool maybe_root = ipomdpc::sweep::LauncherRank() == 0;
  if (maybe_root) {
    std::filesystem::create_directories(cmd.out_dir);
    if (cmd.fresh) std::filesystem::remove(journal);
  }
  const size_t missions = [&] {
    size_t n = 0;
    for (const ExperimentConfig& c : plan->cells) n += c.operators.size() * c.conditions.size() * c.runs;
    return n;
  }();
  if (!cmd.quiet && maybe_root) {
    fmt::print(stderr, "sweep: {} cells, {} missions; journal {}\n", plan->cells.size(), missions, journal);
  }
  Expected<CellsRun> run = RunCells(plan->cells, plan->grid.Keys(), options);
  if (!run) {
    ipomdpc::diag::Diagnostic d = run.take_error();
    fmt::print(stderr, "victim_search_experiment: error: {}\n", d.message);
    fmt::print(stderr, "victim_search_experiment: note: --fresh discards the journal and starts again\n");
    return 2;
  }
  if (!run->report.root) return 0;
  if (run->report.stopped) {
    fmt::print(stderr, "victim_search_experiment: interrupted: {} of {} missions done and kept in {}; the same "
                       "command resumes\n",
               std::count(run->report.done.begin(), run->report.done.end(), true), missions, journal);
    return 130;
  }
  if (!cmd.quiet && run->report.resumed) {
    fmt::print(stderr, "sweep: {} missions read from the journal, {} run now ({} ranks x {} threads)\n",
               run->report.resumed, run->report.ran, run->report.ranks, run->report.threads);
  }
  for (const std::string& f : run->failures) fmt::print(stderr, "victim_search_experiment: job failed: {}\n", f);
  const std::vector<std::vector<FindingTest>> tests = TestFindings(*plan, *run, cmd.alpha);
  const std::string summary = FormatSweepSummary(*plan, tests, cmd.alpha);
  fmt::print("{}", summary);
  WriteFile(cmd.out_dir + "/sweep_cells.csv", SweepCellsCsv(plan->grid, tests));
  WriteFile(cmd.out_dir + "/sweep_summary.txt", summary);
  const bool plots_ok = WriteSweepMaps(cmd.out_dir, *plan, tests, *axes, cmd.alpha, cmd.plots);
  if (!cmd.quiet) {
    fmt::print(stderr, "wrote {}/{{sweep_cells.csv,sweep_summary.txt}} and map_{{novice,intermediate,expert}}{}\n",
               cmd.out_dir, cmd.plots ? " (.png, .svg)" : " (.gp, .dat)");
  }
  if (!plots_ok) {
    fmt::print(stderr, "victim_search_experiment: error: gnuplot failed (see {}/map_*.gnuplot.log)\n", cmd.out_dir);
    return 1;
  }
  return run->failures.empty() ? 0 : 1;
}

}  // namespace victim_search
