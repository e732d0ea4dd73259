// `ipomdpc solve MODEL --solver S [--horizon N] [--epsilon E] [--time-limit S] [--lp clp|exact]
//                     [--threads N] [--max-nodes N] [--merge-tolerance V] [--json] [-o PREFIX]`
// Runs the pipeline (pipeline/pipeline.hpp) up to the policy stage: any registered solver on a
// model, then extract, minimize and evaluate exactly (policy/certify.hpp), and reports the value
// function and the minimized graph's node count and certified value; with --merge-tolerance also
// the exact value lost by merging. -o writes PREFIX.alpha, PREFIX.pg (pomdp-solve's formats, the
// solver's own vectors) and PREFIX.json; --format sarsop-policy (or -o NAME.policy) writes APPL
// SARSOP's .policy instead.

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "core/stop.hpp"
#include "diag/diagnostic.hpp"
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/solver_flags.hpp"
#include "driver/validators.hpp"
#include "emit/alpha_writer.hpp"
#include "pipeline/pipeline.hpp"
#include "policy/sarsop_policy.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::driver {

namespace {

struct SolveCommand {
  ModelFlags model;
  SolverFlags solver;
  bool json = false;
  std::string output_prefix;
  std::string output_format = "pomdp-solve";
};

// Certify's notes on stderr. In text mode the summary's "merge:" line says what the merge note
// says: the note is left out there, so the merge is reported once.
void PrintNotes(const SolveCommand& c, const pipeline::Result& r) {
  if (!r.certified) return;
  std::istringstream notes(r.notes);
  for (std::string line; std::getline(notes, line);)
    if (c.json || !r.certified->value_lost ||
        (line.rfind("ipomdpc: note: --merge-tolerance ", 0) != 0 && line.rfind("ipomdpc: note: merged within ", 0) != 0))
      std::fprintf(stderr, "%s\n", line.c_str());
}

// -o PREFIX: the solver's own vectors as pomdp-solve's .alpha and .pg, and the JSON summary;
// with --format sarsop-policy or -o NAME.policy, as SARSOP's .policy.
bool IsPolicyFile(const std::string& prefix) {
  return prefix.size() > 7 && prefix.compare(prefix.size() - 7, 7, ".policy") == 0;
}

// The files -o PREFIX writes: checked before any work. '-' (stdout) only for a single .policy.
int CheckOutputs(const SolveCommand& c) {
  const std::string& prefix = c.output_prefix;
  if (prefix.empty()) return kExitOk;
  const bool single = c.output_format == "sarsop-policy" || IsPolicyFile(prefix);
  if (prefix == "-")
    return single ? kExitOk
                  : ReportError(diag::UsageError(
                        "-o -: solve -o writes three files (PREFIX.alpha, PREFIX.pg, PREFIX.json); stdout ('-') "
                        "only takes one (--format sarsop-policy)"));
  if (auto err = diag::CheckWritable(single && IsPolicyFile(prefix) ? prefix : prefix + (single ? ".policy" : ".alpha"), "-o"))
    return ReportError(*err);
  return kExitOk;
}

std::optional<diag::Diagnostic> WriteSolverFiles(const std::string& prefix, const std::string& format,
                                                 const ir::Model& m, const core::SolveResult& r) {
  const bool policy_file = IsPolicyFile(prefix);
  if (prefix == "-") {
    const std::string text = policy::WriteSarsopPolicy(r.value_function, m);
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::nullopt;
  }
  if (format == "sarsop-policy" || policy_file)
    return diag::WriteFileAtomically(policy_file ? prefix : prefix + ".policy",
                                     policy::WriteSarsopPolicy(r.value_function, m));
  const std::pair<std::string, std::string> files[] = {
      {prefix + ".alpha", emit::WriteAlpha(r.value_function, m)},
      {prefix + ".pg", emit::WritePolicyGraph(r.value_function)},
      {prefix + ".json", emit::WriteValueFunctionJson(r, m)},
  };
  for (const auto& [path, text] : files)
    if (auto err = diag::WriteFileAtomically(path, text)) return err;
  return std::nullopt;
}

// --json: the solver's summary, then the policy stage's results.
void PrintJson(const ir::Model& m, const pipeline::Result& res) {
  const core::SolveResult& r = res.solved;
  const double sense = m.values == ir::Values::kCost ? -1 : 1;
  nlohmann::ordered_json j = emit::SolveSummaryJson(r, m, true);
  if (const auto& cert = res.certified) {
    // policy_graph_nodes: after minimization (SolveSummaryJson counts the solver's vectors).
    j["policy_graph_nodes"] = cert->graph.num_nodes();
    j["policy_graph_extracted_nodes"] = cert->extracted_nodes;
    j["certified_value"] = cert->certified_value ? nlohmann::ordered_json(sense * *cert->certified_value)
                                                 : nlohmann::ordered_json(nullptr);
    if (cert->value_bounds) {  // evaluation cut by the limit: bounds on the certified value
      const double a = sense * cert->value_bounds->first, b = sense * cert->value_bounds->second;
      j["certified_value_bounds"] = {std::min(a, b), std::max(a, b)};
    }
    if (cert->certified_value) {
      // Gaps in the maximization sense (>= 0 when the solver's claims hold).
      j["value_at_start_minus_certified"] = r.value_function.ValueAt(m.start) - *cert->certified_value;
      if (r.stats.upper) j["upper_minus_certified"] = *r.stats.upper - *cert->certified_value;
    }
    if (r.stats.controller_bound) {  // bnb: no deterministic controller of the budget is worth more
      j["controller_bound"] = sense * *r.stats.controller_bound;
      j["controller_optimal"] = r.stats.converged;
    }
    if (cert->value_before_merge || res.merge_tolerance) {
      j["merge_tolerance"] = res.merge_tolerance ? nlohmann::ordered_json(*res.merge_tolerance) : nlohmann::ordered_json(0);
      j["policy_graph_nodes_before_merge"] = cert->minimized_nodes;
      j["certified_value_before_merge"] = cert->value_before_merge
                                              ? nlohmann::ordered_json(sense * *cert->value_before_merge)
                                              : nlohmann::ordered_json(nullptr);
      j["value_lost_by_merge"] =
          cert->value_lost ? nlohmann::ordered_json(*cert->value_lost) : nlohmann::ordered_json(nullptr);
    }
  }
  j["run_complete"] = res.complete;
  std::printf("%s\n", j.dump(2).c_str());
}

// The text summary.
void PrintText(const SolveCommand& c, const ir::Model& m, const pipeline::Result& res) {
  const core::SolveResult& r = res.solved;
  const double sense = m.values == ir::Values::kCost ? -1 : 1;
  const auto& st = r.stats;
  std::printf("solver:          %s\n", st.solver.c_str());
  // The solver's own claim; the policy graph's exact value is "certified value" below.
  if (!r.value_function.vectors.empty())
    std::printf("value at start:  %s (the solver's vectors%s)\n",
                ir::FormatDouble(sense * r.value_function.ValueAt(m.start)).c_str(),
                st.interrupted || st.timed_out ? ", stopped early: not certified" : "");
  if (st.lower && st.upper)
    std::printf("bounds:          [%.9g, %.9g], gap %.3g\n", *st.lower, *st.upper, *st.upper - *st.lower);
  std::printf("alpha vectors:   %zu\n", r.value_function.vectors.size());
  if (st.controller_bound)
    std::printf("controllers:     %s\n",
                st.converged ? "optimal among the deterministic controllers of the node budget (branch and bound)"
                             : ("none of the node budget's deterministic controllers is worth more than " +
                                ir::FormatDouble(sense * *st.controller_bound) + " (the search was cut)")
                                   .c_str());
  if (const auto& cert = res.certified) {
    std::printf("policy graph:    %d nodes minimized (%d extracted)\n", cert->graph.num_nodes(),
                cert->extracted_nodes);
    if (cert->certified_value)
      std::printf("certified value: %s\n", ir::FormatDouble(sense * *cert->certified_value).c_str());
    if (cert->value_bounds) {
      const double a = sense * cert->value_bounds->first, b = sense * cert->value_bounds->second;
      std::printf("certified value: in [%s, %s] (evaluation cut by the limit)\n",
                  ir::FormatDouble(std::min(a, b)).c_str(), ir::FormatDouble(std::max(a, b)).c_str());
    }
    // The default merge within the gap is said when it merged something; --merge-tolerance always.
    if (cert->value_lost && (!c.solver.MergeWithinGap() || cert->graph.num_nodes() < cert->minimized_nodes))
      std::printf("merge:           tolerance %s%s, %d -> %d nodes, value lost %s\n",
                  ir::FormatDouble(res.merge_tolerance.value_or(0)).c_str(),
                  c.solver.MergeWithinGap() ? " (within the solver's gap; --merge-tolerance 0 keeps the graph whole)" : "",
                  cert->minimized_nodes, cert->graph.num_nodes(), ir::FormatDouble(*cert->value_lost).c_str());
  }
  std::printf("run:             %s\n", res.complete ? "complete"
                                      : res.cut == pipeline::Cut::kInterrupt ? "partial (interrupted)"
                                                                              : "partial (time limit)");
  std::printf("iterations:      %d (%s)\n", st.iterations,
              st.converged ? "converged" : st.timed_out ? "time limit" : st.interrupted ? "interrupted" : "not converged");
  if (solve::FamilyOf(st.solver) == solve::SolverFamily::kExact)  // the point and controller solvers have none
    std::printf("residual:        %.3e\n", st.bellman_residual);
  if (!st.lp_backend.empty())
    std::printf("pruning:         lp %s, tolerance %g\n", st.lp_backend.c_str(), st.prune_tolerance);
  std::printf("seconds:         %.3f\n", st.seconds);
}

int Run(SolveCommand& c) {
  if (int bad = CheckOutputs(c)) return bad;
  int exit_code = kExitOk;
  auto model = LoadForCommand(c.model, &exit_code);
  if (!model) return exit_code;
  const ir::Model& m = *model;
  if (c.model.dump.empty()) std::fputs(c.solver.DefaultsNote(solve::DefaultSolverFor(m, c.solver.Options().horizon)).c_str(), stderr);
  pipeline::Options o;
  o.solver = c.solver.Options();
  o.merge_tolerance = c.solver.MergeTolerance();
  o.merge_within_gap = c.solver.MergeWithinGap();
  o.dumps = DumpsOf(c.model);
  o.writes_solver_files = !c.output_prefix.empty();
  o.max_memory = c.model.load.max_memory;
  o.started = CommandStart();  // --time-limit counts the loading too
  core::StopControl::InstallSignalHandler();
  auto result = pipeline::Run(m, o);
  if (!result) return ReportError(result.error());
  PrintNotes(c, *result);
  if (result->ended_after_dump) return kExitOk;
  // A run cut short (time limit, Ctrl-C) writes no files unless asked; its summary is printed.
  const int cut = ReportCut(c.solver, *result, m, "the -o files");
  if (!c.output_prefix.empty() && (cut == kExitOk || c.solver.write_partial))
    if (auto err = WriteSolverFiles(c.output_prefix, c.output_format, m, result->solved)) return ReportError(*err);
  if (c.output_prefix == "-") return cut;  // stdout holds the .policy
  if (c.json)
    PrintJson(m, *result);
  else
    PrintText(c, m, *result);
  return cut;
}

}  // namespace

void AddSolveCommand(CLI::App& app) {
  auto c = std::make_shared<SolveCommand>();
  CLI::App* cmd = app.add_subcommand("solve", "Solve a model and report its value function (alpha vectors, policy graph)");
  AddSolverFlags(cmd, c->solver);
  cmd->add_flag("--json", c->json, "Print the summary as JSON");
  cmd->add_option("-o,--output", c->output_prefix,
                  "Write PREFIX.alpha, PREFIX.pg and PREFIX.json (a NAME.policy: SARSOP's .policy; - with --format "
      "sarsop-policy: stdout), each readable by simulate --policy and compile --policy")
      ->type_name("PREFIX");
  cmd->add_option("--format", c->output_format, "Files -o writes: pomdp-solve (.alpha/.pg/.json) or sarsop-policy")
      ->check(OneOf("format", {"pomdp-solve", "sarsop-policy"}))
      ->capture_default_str();
  AddModelFlags(cmd, c->model, "model", /*policy_dump=*/true);
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
