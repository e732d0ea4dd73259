#include "driver/load.hpp"

#include <cstdio>

#include "driver/commands.hpp"
#include "driver/validators.hpp"

namespace ipomdpc::driver {

namespace {
const core::StopControl::Clock::time_point kCommandStart = core::StopControl::Clock::now();
}  // namespace

core::StopControl::Clock::time_point CommandStart() { return kCommandStart; }

void AddModelFlags(CLI::App* cmd, ModelFlags& flags, const std::string& positional, bool policy_dump) {
  cmd->add_option(positional, flags.path, "Model file (.pomdp/.POMDP, .pomdpx or .ipomdp)")->required();
  pipeline::LoadOptions& opts = flags.load;
  cmd->add_option("--tolerance", opts.tolerance, "How far a probability row may be from summing to 1")
      ->capture_default_str()
      ->check(Positive());
  cmd->add_flag("--renormalize", opts.renormalize,
                "Rescale rows that are off by at most 1e-2 (warning per row) instead of failing");
  cmd->add_option_function<std::vector<std::string>>(
         "-D,--define",
         [&opts](const std::vector<std::string>& defs) {
           for (const auto& d : defs) {
             auto eq = d.find('=');
             if (eq == std::string::npos || eq == 0)
               throw CLI::ValidationError("-D", "expected name=value, got '" + d + "'");
             opts.defines.emplace_back(d.substr(0, eq), d.substr(eq + 1));
           }
         },
         "Define a model parameter (.ipomdp): -D name=value")
      ->type_name("NAME=VALUE");
  cmd->add_option("--max-memory", opts.max_memory,
                  "Fail before allocating when the model's declared sizes need more memory than this (e.g. 4GB; "
                  "default: 80% of RAM)")
      ->transform(CLI::AsSizeValue(false))
      ->type_name("SIZE");
  cmd->add_option("-W", opts.warning_flags,
                  "-Werror: warnings are errors; -Werror=NAME: this one (e.g. unreachable-state); -Wno-NAME: silence it")
      ->type_name("FLAG")
      ->check(WarningFlag());
  std::vector<std::string> stages{"ast", "ir"};
  if (policy_dump) stages.push_back("policy");
  cmd->add_option("--dump", flags.dump,
                  std::string("Print a stage's canonical text on stdout and stop after it (repeatable): ast (.ipomdp "
                              "syntax tree), ir (the model)") +
                      (policy_dump ? ", policy (the certified policy graph)" : ""))
      ->type_name("STAGE")
      ->check(OneOf("stage", stages));
}

void AddReportFlags(CLI::App* cmd, ReportFlags& flags) {
  cmd->add_flag("--json", flags.json, "Print a JSON object instead of text");
  cmd->add_option("--kernels", flags.kernels,
                  "On a model with factors: auto (factored kernels where they are faster), flat or factored")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "flat", "factored"}));
  AddModelFlags(cmd, flags.model, "MODEL");
}

pipeline::Dumps DumpsOf(const ModelFlags& flags) {
  pipeline::Dumps d;
  for (const std::string& s : flags.dump)
    d.stages.push_back(s == "ast" ? pipeline::Stage::kAst : s == "ir" ? pipeline::Stage::kIr : pipeline::Stage::kPolicy);
  d.write = [](pipeline::Stage, const std::string& text) { std::fwrite(text.data(), 1, text.size(), stdout); };
  return d;
}

std::optional<ir::Model> LoadForCommand(const ModelFlags& flags, int* exit_code) {
  diag::Sink sink;
  const pipeline::Dumps dumps = DumpsOf(flags);
  auto model = pipeline::LoadModel(flags.path, flags.load, sink, dumps);
  PrintDiagnostics(sink);
  if (!model) {
    *exit_code = ReportError(model.error());
    return std::nullopt;
  }
  if (dumps.EndsAfter(pipeline::Stage::kIr)) {
    *exit_code = kExitOk;
    return std::nullopt;
  }
  return std::move(*model);
}

void PrintDiagnostics(const diag::Sink& sink) {
  for (const auto& d : sink.diagnostics()) std::fputs(diag::Render(d).c_str(), stderr);
}

int ReportError(const diag::Diagnostic& d) {
  std::fputs(diag::Render(d).c_str(), stderr);
  return d.usage ? kExitUsage : kExitBadModel;
}

}  // namespace ipomdpc::driver
