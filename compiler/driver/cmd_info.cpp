// `ipomdpc info MODEL [--json]`: the model summary, for people or (with --json) for tools.
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/summary.hpp"

namespace ipomdpc::driver {

namespace {
// Up to `limit` names, then "... (N more)".
std::string NameList(const std::vector<std::string>& names, size_t limit = 20) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < limit; ++i) out += (i ? " " : "") + names[i];
  if (names.size() > limit) out += " ... (" + std::to_string(names.size() - limit) + " more)";
  return out;
}
}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print a model's summary (sizes, nonzeros, hash, structure)");
  auto args = std::make_shared<ReportFlags>();
  AddReportFlags(cmd, *args);
  cmd->callback([args] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(args->model, &exit_code);
    if (!model) return SetExitCode(exit_code);
    const std::string hash = ir::ModelHash(*model);
    const ir::KernelMode kernels = ir::ParseKernelMode(args->kernels).value_or(ir::KernelMode::kAuto);
    if (args->json) {
      std::fputs((SummaryJson(*model, hash, kernels).dump(2) + "\n").c_str(), stdout);
    } else {
      std::string out = SummaryParagraph(*model, hash);
      out += "States: " + NameList(model->states) + "\n";
      out += "Actions: " + NameList(model->actions) + "\n";
      out += "Observations: " + NameList(model->observations) + "\n";
      out += StructureText(*model, kernels);
      out += KernelsText(*model, kernels);
      std::fputs(out.c_str(), stdout);
    }
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
