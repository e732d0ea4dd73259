#include "pipeline/load.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iterator>
#include <optional>

#include "ir/dump.hpp"
#include "parse/cassandra/parser.hpp"
#include "parse/ipomdp/ast_dump.hpp"
#include "parse/ipomdp/parser.hpp"
#include "parse/pomdpx/reader.hpp"
#include "sema/lower.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::pipeline {

namespace {

std::string LowerExtension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// -W flags on the sink.
std::optional<diag::Diagnostic> ApplyWarningFlags(const std::vector<std::string>& flags, diag::Sink& sink) {
  for (const std::string& w : flags) {
    if (w == "error") sink.PromoteAllWarnings();
    else if (w.rfind("error=", 0) == 0 && w.size() > 6) sink.PromoteWarning(w.substr(6));
    else if (w.rfind("no-", 0) == 0 && w.size() > 3) sink.IgnoreWarning(w.substr(3));
    else return diag::UsageError("-W" + w + ": expected -Werror, -Werror=NAME or -Wno-NAME");
  }
  return std::nullopt;
}

ir::ValidateOptions Validation(const LoadOptions& opts) {
  ir::ValidateOptions v;
  v.tolerance = opts.tolerance;
  v.renormalize_tolerance = opts.renormalize ? 1e-2 : 0.0;
  return v;
}

// The human's POMDP of a planner that sees part of the state (sema/planner.hpp). First the exact
// incremental pruning while its sets hold at most kExactMaxVectors vectors: a run that converges
// so is the optimum, the same on every machine (a count, not the clock, decides: with a 1-s
// limit instead, a loaded machine took the other branch and changed the model's hash).
// Otherwise SARSOP to a gap of kPlannerGap of the value range max|R| / (1 - discount), within
// kPlannerSeconds: the gap, not the clock, ends that run too. (The limits in seconds are safety
// nets for models far larger than a human's, not the rule.) The lower
// bound's vectors, which the controller reads, settle long before the upper bound closes (on
// models/victim_search_planners.ipomdp's novice, where incprune holds 2,526 vectors at horizon 10:
// 14.567 at this gap, reached in 0.1 s, and 14.574 after 10 s aimed at a gap of 1e-4).
constexpr int64_t kExactMaxVectors = 256;
constexpr double kExactSeconds = 30;
constexpr double kPlannerGap = 5e-3;
constexpr double kPlannerSeconds = 20;
// SARSOP's trial schedule for it: fixed here, not the solvers' default, since the controller it
// yields is part of what the model means (and of its hash).
constexpr double kPlannerTrialRatios[] = {0.7, 0.35};

diag::Expected<core::SolveResult> RunSolver(const solve::SolverOptions& o, const ir::Model& h) {
  auto solver = solve::MakeSolver(o);
  if (!solver) return solver.take_error();
  return (**solver)(h, core::StopControl(o.time_limit));
}

diag::Expected<sema::PlannerSolution> SolvePlanner(const ir::Model& h, const std::string& what) {
  sema::PlannerSolution out;
  const auto take = [&](const core::SolveResult& r) {
    for (const auto& v : r.value_function.vectors) out.vectors.push_back(v.values);
  };
  solve::SolverOptions exact;
  exact.solver = "incprune";
  exact.time_limit = kExactSeconds;
  exact.exact.max_vectors = kExactMaxVectors;
  exact.threads = 1;
  auto optimum = RunSolver(exact, h);
  if (optimum && optimum->stats.converged && !optimum->stats.timed_out && !optimum->stats.interrupted) {
    take(*optimum);
    out.lower = out.upper = optimum->value_function.ValueAt(h.start);
    out.solver = "incprune (exact; converged after " + std::to_string(optimum->stats.iterations) + " iterations), " +
                 std::to_string(out.vectors.size()) + " vectors";
    return out;
  }
  const double r_max = h.R.cwiseAbs().maxCoeff();
  solve::SolverOptions o;
  o.solver = "sarsop";
  o.time_limit = kPlannerSeconds;
  o.threads = 1;
  o.point.precision = std::max(1e-12, kPlannerGap * r_max / (1.0 - h.discount));
  o.point.trial_ratios.assign(std::begin(kPlannerTrialRatios), std::end(kPlannerTrialRatios));
  auto result = RunSolver(o, h);
  if (!result) return diag::Error(what + ": its POMDP: " + result.error().message);
  take(*result);
  out.lower = result->stats.lower.value_or(0.0);
  out.upper = result->stats.upper.value_or(out.lower);
  char gap[32];
  std::snprintf(gap, sizeof gap, "%.3g", o.point.precision);
  out.solver = "incprune did not converge within " + std::to_string(kExactMaxVectors) + " vectors; sarsop to a gap of " + gap +
               (result->stats.timed_out ? " (cut at " + ir::FormatDouble(kPlannerSeconds) + " s)" : std::string()) +
               ", " + std::to_string(out.vectors.size()) + " vectors";
  return out;
}

// parse/ipomdp -> [ast] -> sema (resolve, lower, validate).
diag::Expected<ir::Model> LoadIpomdp(const std::string& path, const LoadOptions& opts, diag::Sink& sink,
                                     const Dumps& dumps) {
  auto source = diag::ReadSourceFile(path);
  if (!source) return source.take_error();
  auto file = parse::ipomdp::Parse(*source);
  if (!file) return file.take_error();
  if (dumps.After(Stage::kAst, [&] { return parse::ipomdp::DumpAst(*file); })) return ir::Model{};
  sema::LowerOptions l;
  for (const auto& [name, value] : opts.defines) l.defines.push_back({name, value});
  l.max_memory = opts.max_memory;
  l.validate = Validation(opts);
  l.solve_planner = SolvePlanner;
  return sema::Lower(*file, l, sink);
}

// The front ends that build and validate the IR themselves (no syntax tree): their options.
template <class FrontEndOptions>
FrontEndOptions DirectOptions(const LoadOptions& opts) {
  FrontEndOptions o;
  o.tolerance = opts.tolerance;
  o.renormalize = opts.renormalize;
  o.max_memory = opts.max_memory;
  return o;
}

// --dump=ast of such a model: an error naming what it is (`kind`) and what reads it (`reader`).
std::optional<diag::Diagnostic> NoSyntaxTree(const std::string& path, const Dumps& dumps, const std::string& kind,
                                             const std::string& reader) {
  if (!dumps.Wants(Stage::kAst)) return std::nullopt;
  return diag::Error("--dump=ast: '" + path + "' is a " + kind + " model, which has no syntax tree (its " + reader +
                     " builds the IR directly); --dump=ir shows the IR");
}

// parse/cassandra (which builds and validates the IR itself).
diag::Expected<ir::Model> LoadCassandra(const std::string& path, const LoadOptions& opts, diag::Sink& sink,
                                        const Dumps& dumps) {
  if (auto e = NoSyntaxTree(path, dumps, "Cassandra", "parser")) return *e;
  return parse::ParseCassandraFile(path, DirectOptions<parse::CassandraOptions>(opts), sink);
}

// parse/pomdpx (APPL's factored XML, flattened; it builds and validates the IR itself).
diag::Expected<ir::Model> LoadPomdpx(const std::string& path, const LoadOptions& opts, diag::Sink& sink,
                                     const Dumps& dumps) {
  if (auto e = NoSyntaxTree(path, dumps, "POMDPX", "reader")) return *e;
  return parse::ParsePomdpxFile(path, DirectOptions<parse::PomdpxOptions>(opts), sink);
}

}  // namespace

diag::Expected<ir::Model> LoadModel(const std::string& path, const LoadOptions& opts, diag::Sink& sink,
                                    const Dumps& dumps) {
  if (auto e = ApplyWarningFlags(opts.warning_flags, sink)) return *e;
  const std::string ext = LowerExtension(path);
  diag::Expected<ir::Model> model = diag::Error("");
  if ((ext == "pomdp" || ext == "pomdpx") && !opts.defines.empty())
    sink.Report(diag::Warning({}, "define-ignored",
                              "-D " + opts.defines.front().first + "=" + opts.defines.front().second + ": '" + path +
                                  "' is a " + (ext == "pomdpx" ? "POMDPX" : "Cassandra") +
                                  " model, which has no parameters (only .ipomdp models do); -D is ignored"));
  if (ext == "pomdp") {
    model = LoadCassandra(path, opts, sink, dumps);
  } else if (ext == "pomdpx") {
    model = LoadPomdpx(path, opts, sink, dumps);
  } else if (ext == "ipomdp") {
    model = LoadIpomdp(path, opts, sink, dumps);
  } else {
    return diag::Error("cannot read '" + path + "': unknown model format '." + ext +
                       "' (expected .pomdp/.POMDP, .pomdpx or .ipomdp)");
  }
  if (model && sink.has_errors())  // warnings made errors; they are in the sink already
    return diag::Error("'" + path + "': warnings are treated as errors (-Werror)");
  if (model && !dumps.EndsAfter(Stage::kAst)) dumps.After(Stage::kIr, [&] { return ir::DumpModel(*model); });
  return model;
}

}  // namespace ipomdpc::pipeline
