// `ipomdpc compile MODEL -o FILE [--format cpp|c|json|dot] [--solver S] [--namespace N]
//                   [--runtime graph|belief] [--safe-action A] [--check GOLDEN] [--depfile FILE]`
// The whole pipeline (pipeline/pipeline.hpp): load -> solve -> certify -> emit, then the file
// written (atomically, only if changed). With --check GOLDEN the output is compared with GOLDEN
// instead (exact for tables, within a tolerance for value constants); -o is then optional.
// --policy FILE compiles a saved policy (SARSOP .policy, pomdp-solve .alpha/.pg, ipomdpc JSON)
// instead of solving; --save-policy FILE also writes the run's JSON graph, which --policy
// compiles again to the same bytes.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "core/stop.hpp"
#include "diag/diagnostic.hpp"
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/solver_flags.hpp"
#include "driver/validators.hpp"
#include "emit/depfile.hpp"
#include "emit/emitters.hpp"
#include "emit/golden_check.hpp"
#include "emit/trace_emitter.hpp"
#include "pipeline/pipeline.hpp"
#include "policy/policy_file.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::driver {
namespace {

struct CompileCommand {
  ModelFlags model;
  SolverFlags solver;
  pipeline::EmitSettings emit;
  std::string output, check, format = "cpp", runtime = "graph", layout = "auto", scalar = "float",
              belief_vectors = "graph";
  double check_abs = 1e-9, check_rel = 1e-6;
  std::string trace;
  std::string depfile;
  std::string policy, save_policy;  // --policy FILE, --save-policy FILE
  emit::TraceOptions trace_opts;
};

pipeline::Options OptionsOf(const CompileCommand& c) {
  pipeline::Options o;
  o.solver = c.solver.Options();
  o.merge_tolerance = c.solver.MergeTolerance();
  o.merge_within_gap = c.solver.MergeWithinGap();
  o.dumps = DumpsOf(c.model);
  pipeline::EmitSettings e = c.emit;
  e.format = emit::EmitterNamed(c.format)->format;  // --format is checked against FormatNames()
  e.runtime = c.runtime == "belief" ? emit::RuntimeKind::kBelief : emit::RuntimeKind::kGraph;
  e.layout = c.layout == "aligned"  ? emit::Layout::kAligned
             : c.layout == "packed" ? emit::Layout::kPacked
             : c.layout == "rows"   ? emit::Layout::kRows
                                    : emit::Layout::kAuto;
  e.belief_scalar = c.scalar == "fixed" ? emit::BeliefScalar::kFixed : emit::BeliefScalar::kFloat;
  e.belief_vectors = c.belief_vectors == "solver" ? emit::BeliefVectors::kSolver : emit::BeliefVectors::kGraph;
  o.emit = e;
  o.save_policy = !c.save_policy.empty();
  return o;
}

// The outputs besides the emitted file's own: --check, -o, --depfile, --trace.
int WriteOutputs(CompileCommand& c, const ir::Model& model, const pipeline::Result& result) {
  if (!c.check.empty()) {
    auto golden = diag::ReadSourceFile(c.check);
    if (!golden) return ReportError(golden.error());
    if (auto diff = emit::CheckAgainstGolden(result.text, *golden, {c.check_abs, c.check_rel})) {
      std::fputs(diag::Render(*diff).c_str(), stderr);
      std::fprintf(stderr, "ipomdpc: error: %s is out of date for %s\n", c.check.c_str(), c.model.path.c_str());
      return kExitBadModel;
    }
  }
  if (c.output == "-")
    std::fwrite(result.text.data(), 1, result.text.size(), stdout);
  else if (!c.output.empty())
    if (auto err = diag::WriteFileAtomically(c.output, result.text)) return ReportError(*err);
  if (!c.save_policy.empty())
    if (auto err = diag::WriteFileAtomically(c.save_policy, result.policy_json)) return ReportError(*err);
  if (!c.depfile.empty()) {
    // Every file this run read (the model, --policy; the golden under --check), for the build tool.
    std::vector<std::string> inputs{c.model.path};
    if (!c.policy.empty()) inputs.push_back(c.policy);
    if (!c.check.empty()) inputs.push_back(c.check);
    const std::string& target = !c.output.empty() ? c.output : !c.trace.empty() ? c.trace : c.check;
    if (auto err = diag::WriteFileAtomically(c.depfile, emit::EmitDepfile(target, inputs))) return ReportError(*err);
  }
  if (!c.trace.empty()) {
    c.trace_opts.safe_action = result.safe_action;
    auto trace = emit::EmitTrace(model, result.certified->graph, c.trace_opts);
    if (!trace) return ReportError(trace.error());
    if (auto err = diag::WriteFileAtomically(c.trace, *trace)) return ReportError(*err);
  }
  return kExitOk;
}

// Every output is checked before any work (its folder exists and is writable); '-' is stdout,
// for -o only.
int CheckOutputs(const CompileCommand& c) {
  const std::pair<std::string, const std::string*> outputs[] = {
      {"-o", &c.output}, {"--save-policy", &c.save_policy}, {"--depfile", &c.depfile}, {"--trace", &c.trace}};
  for (const auto& out : outputs) {
    const std::string& path = *out.second;
    if (path.empty() || (path == "-" && out.first == "-o")) continue;
    if (path == "-") return ReportError(diag::UsageError(out.first + " -: only -o writes to stdout ('-')"));
    if (auto err = diag::CheckWritable(path, out.first)) return ReportError(*err);
  }
  return kExitOk;
}

int Run(CompileCommand& c) {
  if (c.output.empty() && c.check.empty() && c.trace.empty() && c.model.dump.empty()) {
    ReportError(diag::Error("compile: give -o FILE (- for stdout) or --check GOLDEN"));
    return kExitUsage;
  }
  if (int bad = CheckOutputs(c)) return bad;
  int exit_code = kExitOk;
  auto model = LoadForCommand(c.model, &exit_code);
  if (!model) return exit_code;
  if (auto safe = pipeline::ResolveSafeAction(*model, c.emit.safe_action); !safe) return ReportError(safe.error());
  if (c.policy.empty() && c.model.dump.empty())
    std::fputs(c.solver.DefaultsNote(solve::DefaultSolverFor(*model, c.solver.Options().horizon)).c_str(), stderr);
  pipeline::Options o = OptionsOf(c);
  std::optional<policy::PolicyJson> from_file;
  if (!c.policy.empty()) {
    auto p = policy::ReadPolicyFile(c.policy, *model);
    if (!p) return ReportError(p.error());
    from_file = std::move(*p);
    o.policy = &*from_file;
  }
  o.max_memory = c.model.load.max_memory;
  o.started = CommandStart();  // --time-limit counts the loading too
  core::StopControl::InstallSignalHandler();
  auto result = pipeline::Run(*model, o);
  if (!result) return ReportError(result.error());
  if (!result->notes.empty()) std::fputs(result->notes.c_str(), stderr);
  if (result->ended_after_dump) return kExitOk;
  // A run cut short (time limit, Ctrl-C) writes nothing unless asked: a build must not take a
  // half-solved policy for an up-to-date one.
  const int cut = ReportCut(c.solver, *result, *model, c.output.empty() ? "the outputs" : "the header");
  if (cut != kExitOk && !c.solver.write_partial) return cut;
  if (int written = WriteOutputs(c, *model, *result)) return written;
  return cut;
}

}  // namespace

void AddCompileCommand(CLI::App& app) {
  auto c = std::make_shared<CompileCommand>();
  CLI::App* cmd = app.add_subcommand("compile", "Compile a model into a policy header (C++/C) or a policy graph (JSON/DOT)");
  cmd->add_option("-o,--output", c->output, "Output file (written atomically, only when its content changes; - for stdout)")->type_name("FILE");
  cmd->add_option("--format", c->format, "Output format")->capture_default_str()->check(OneOf("format", emit::FormatNames()));
  cmd->add_option("--namespace", c->emit.name_space, "C++ namespace of the generated code (default: the model name)");
  cmd->add_option("--runtime", c->runtime, "graph: policy-graph tables; belief: alpha vectors and the belief update")
      ->capture_default_str()->check(OneOf("runtime", {"graph", "belief"}));
  cmd->add_option("--belief-scalar", c->scalar, "--runtime belief: float or fixed (Q15.16 in int32_t)")
      ->capture_default_str()->check(OneOf("belief scalar", {"float", "fixed"}));
  cmd->add_option("--belief-vectors", c->belief_vectors,
                  "--runtime belief: graph (the certified graph's node values, one per node) or solver (the "
                  "solver's whole vector set: tighter, often thousands of vectors)")
      ->capture_default_str()->check(OneOf("belief vectors", {"graph", "solver"}));
  cmd->add_option("--safe-action", c->emit.safe_action, "Action returned for an out-of-range observation (default: the first)");
  cmd->add_option("--layout", c->layout,
                  "Tables: auto (fastest within 1.2 x the information bound + 16 bytes), aligned, packed, "
                  "rows (packed, successor rows start on bytes)")
      ->capture_default_str()->check(OneOf("layout", {"auto", "aligned", "packed", "rows"}));
  cmd->add_option("--check", c->check, "Compare with this golden file instead of (or besides) writing: exact for tables, "
                                       "within --check-tolerance for values")->type_name("GOLDEN");
  cmd->add_option("--check-abs", c->check_abs, "Absolute tolerance for values under --check")->capture_default_str();
  cmd->add_option("--check-rel", c->check_rel, "Relative tolerance for values under --check")->capture_default_str();
  AddSolverFlags(cmd, c->solver);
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
  AddModelFlags(cmd, c->model, "model", /*policy_dump=*/true);
  cmd->callback([c] { SetExitCode(Run(*c)); });
}

}  // namespace ipomdpc::driver
