// `ipomdpc compile MODEL -o FILE [--format cpp|c|json|dot] [--solver S] [--namespace N]
//                   [--runtime graph|belief] [--safe-action A] [--check GOLDEN] [--depfile FILE]`
// load -> solve -> Extract -> Minimize -> Evaluate -> emit -> write (atomically, only if changed).
// With --check GOLDEN the output is compared with GOLDEN instead (exact for tables, within a
// tolerance for value constants); -o is then optional. --policy FILE compiles a saved policy
// (SARSOP .policy, pomdp-solve .alpha/.pg, ipomdpc JSON) without solving; --save-policy FILE
// also writes the run's JSON graph, which --policy compiles again to the same bytes.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "diag/diagnostic.hpp"
#include "driver/commands.hpp"
#include "driver/compile.hpp"
#include "driver/load.hpp"
#include "emit/depfile.hpp"
#include "emit/golden_check.hpp"
#include "emit/trace_emitter.hpp"
#include "policy/policy_file.hpp"
#include "solve/progress.hpp"
#include "solve/stop.hpp"

namespace ipomdpc::driver {
namespace {

struct CompileCommand {
  std::string model_path, output, check, format = "cpp", runtime = "graph", layout = "auto", scalar = "float";
  LoadOptions load;
  CompileOptions opts;
  int horizon = -1;
  double time_limit = -1;
  int max_nodes = -1;            // --max-nodes (controller solvers)
  double merge_tolerance = -1;   // --merge-tolerance V
  double check_abs = 1e-9, check_rel = 1e-6;
  bool progress = false, quiet = false;
  std::string trace;
  std::string depfile;
  std::string policy, save_policy;  // --policy FILE, --save-policy FILE
  emit::TraceOptions trace_opts;
};

int Run(CompileCommand& c) {
  if (c.output.empty() && c.check.empty() && c.trace.empty())
  {
    ReportError(diag::Error("compile: give -o FILE or --check GOLDEN"));
    return kExitUsage;
  }
  CompileOptions o = c.opts;
  o.format = c.format == "c" ? emit::Format::kC : c.format == "json" ? emit::Format::kJson
           : c.format == "dot" ? emit::Format::kDot : emit::Format::kCpp;
  o.runtime = c.runtime == "belief" ? emit::RuntimeKind::kBelief : emit::RuntimeKind::kGraph;
  o.layout = c.layout == "aligned"  ? emit::Layout::kAligned
             : c.layout == "packed" ? emit::Layout::kPacked
             : c.layout == "rows"   ? emit::Layout::kRows
                                    : emit::Layout::kAuto;
  o.belief_scalar = c.scalar == "fixed" ? emit::BeliefScalar::kFixed : emit::BeliefScalar::kFloat;
  if (c.horizon >= 0) o.solver_options.horizon = c.horizon;
  if (c.time_limit >= 0) o.solver_options.time_limit = c.time_limit;
  if (c.max_nodes >= 0) o.solver_options.max_nodes = c.max_nodes;
  if (c.merge_tolerance >= 0) o.merge_tolerance = c.merge_tolerance;
  o.solver_options.progress = !c.quiet && (c.progress || solve::Progress::StderrIsTerminal());

  diag::Sink sink;
  auto model = LoadModel(c.model_path, c.load, sink);
  PrintDiagnostics(sink);
  if (!model) return ReportError(model.error());

  std::optional<policy::PolicyJson> from_file;
  if (!c.policy.empty()) {
    auto p = policy::ReadPolicyFile(c.policy, *model);
    if (!p) return ReportError(p.error());
    from_file = std::move(*p);
    o.policy = &*from_file;
  }
  o.save_policy = !c.save_policy.empty();
  solve::StopControl::InstallSignalHandler();
  auto result = Compile(*model, o);
  if (!result) return ReportError(result.error());
  if (!result->notes.empty()) std::fputs(result->notes.c_str(), stderr);

  if (!c.check.empty()) {
    auto golden = diag::ReadSourceFile(c.check);
    if (!golden) return ReportError(golden.error());
    if (auto diff = emit::CheckAgainstGolden(result->text, *golden, {c.check_abs, c.check_rel})) {
      std::fputs(diag::Render(*diff).c_str(), stderr);
      std::fprintf(stderr, "ipomdpc: error: %s is out of date for %s\n", c.check.c_str(), c.model_path.c_str());
      return kExitBadModel;
    }
  }
  if (!c.output.empty())
    if (auto err = diag::WriteFileAtomically(c.output, result->text)) return ReportError(*err);
  if (!c.save_policy.empty())
    if (auto err = diag::WriteFileAtomically(c.save_policy, result->policy_json)) return ReportError(*err);
  if (!c.depfile.empty()) {
    // Every file this run read (the model; the golden under --check), for the build tool.
    std::vector<std::string> inputs{c.model_path};
    if (!c.policy.empty()) inputs.push_back(c.policy);
    if (!c.check.empty()) inputs.push_back(c.check);
    const std::string& target = !c.output.empty() ? c.output : !c.trace.empty() ? c.trace : c.check;
    if (auto err = diag::WriteFileAtomically(c.depfile, emit::EmitDepfile(target, inputs))) return ReportError(*err);
  }
  if (!c.trace.empty()) {
    c.trace_opts.safe_action = result->safe_action;
    auto trace = emit::EmitTrace(*model, result->graph, c.trace_opts);
    if (!trace) return ReportError(trace.error());
    if (auto err = diag::WriteFileAtomically(c.trace, *trace)) return ReportError(*err);
  }
  return kExitOk;
}

}  // namespace

void AddCompileCommand(CLI::App& app) {
  auto c = std::make_shared<CompileCommand>();
  CLI::App* cmd = app.add_subcommand("compile", "Compile a model into a policy header (C++/C) or a policy graph (JSON/DOT)");
  cmd->add_option("model", c->model_path, "Model file (.pomdp/.POMDP, .pomdpx or .ipomdp)")->required();
  cmd->add_option("-o,--output", c->output, "Output file (written atomically, only when its content changes)")->type_name("FILE");
  cmd->add_option("--format", c->format, "Output format")->capture_default_str()->check(CLI::IsMember({"cpp", "c", "json", "dot"}));
  cmd->add_option("--solver", c->opts.solver, "Solver: " + [] {
    std::string s;
    for (const auto& n : solve::SolverNames()) s += (s.empty() ? "" : "|") + n;
    return s;
  }() + " (default: by model size)")->check(CLI::IsMember(solve::SolverNames()));
  cmd->add_option("--namespace", c->opts.name_space, "C++ namespace of the generated code (default: the model name)");
  cmd->add_option("--runtime", c->runtime, "graph: policy-graph tables; belief: alpha vectors and the belief update")
      ->capture_default_str()->check(CLI::IsMember({"graph", "belief"}));
  cmd->add_option("--belief-scalar", c->scalar, "--runtime belief: float or fixed (Q15.16 in int32_t)")
      ->capture_default_str()->check(CLI::IsMember({"float", "fixed"}));
  cmd->add_option("--safe-action", c->opts.safe_action, "Action returned for an out-of-range observation (default: the first)");
  cmd->add_option("--layout", c->layout,
                  "Tables: auto (fastest within 1.2 x the information bound + 16 bytes), aligned, packed, "
                  "rows (packed, successor rows start on bytes)")
      ->capture_default_str()->check(CLI::IsMember({"auto", "aligned", "packed", "rows"}));
  cmd->add_option("--check", c->check, "Compare with this golden file instead of (or besides) writing: exact for tables, "
                                       "within --check-tolerance for values")->type_name("GOLDEN");
  cmd->add_option("--check-abs", c->check_abs, "Absolute tolerance for values under --check")->capture_default_str();
  cmd->add_option("--check-rel", c->check_rel, "Relative tolerance for values under --check")->capture_default_str();
  cmd->add_option("--horizon", c->horizon, "Finite horizon (default: the model's, else to convergence)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--epsilon", c->opts.solver_options.epsilon, "Exact solvers: stopping threshold")->capture_default_str();
  cmd->add_option("--precision", c->opts.solver_options.precision, "Point-based solvers: target gap")->capture_default_str();
  cmd->add_option("--time-limit", c->time_limit, "Stop solving after S seconds with the best result so far")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", c->opts.solver_options.seed, "Root seed for randomized solvers")->capture_default_str();
  cmd->add_option("--threads", c->opts.solver_options.threads, "Worker threads (0: all cores); the output never depends on it")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--lp", c->opts.solver_options.lp, "LP back end for pruning: auto, clp, dense or exact (as for solve)")
      ->capture_default_str()->check(CLI::IsMember({"auto", "clp", "dense", "exact"}));
  cmd->add_option("--max-nodes", c->max_nodes, "Controller solvers (bpi, nlp): node budget")->check(CLI::PositiveNumber);
  cmd->add_option("--merge-tolerance", c->merge_tolerance,
                  "Merge policy-graph nodes (same action) whose value vectors differ by at most V (max norm); "
                  "the exact value lost is reported on stderr")
      ->type_name("V")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--progress", c->progress, "Progress lines on stderr even when it is not a terminal");
  cmd->add_flag("-q,--quiet", c->quiet, "No progress lines");
  cmd->add_option("--depfile", c->depfile, "Also write a Make-style depfile naming the output and every file read "
                                         "(for CMake's add_custom_command DEPFILE)")->type_name("FILE");
  cmd->add_option("--trace", c->trace, "Also write a replay trace: sampled observations and the graph's actions "
                                       "(docs/runtime.md)")->type_name("FILE");
  cmd->add_option("--trace-episodes", c->trace_opts.episodes, "Trace: episodes")->capture_default_str();
  cmd->add_option("--trace-steps", c->trace_opts.steps, "Trace: steps per episode")->capture_default_str();
  cmd->add_option("--trace-seed", c->trace_opts.seed, "Trace: random seed")->capture_default_str();
  cmd->add_option("--policy", c->policy,
                  "Compile this policy instead of solving: SARSOP .policy, pomdp-solve .alpha or .pg, or an ipomdpc "
                  ".json graph or vector set")->type_name("FILE");
  cmd->add_option("--save-policy", c->save_policy,
                  "Also write this run's policy graph as JSON (compile --policy FILE gives the same output again)")
      ->type_name("FILE");
  AddModelOptions(cmd, c->load);
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
