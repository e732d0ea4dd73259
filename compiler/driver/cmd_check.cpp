// `ipomdpc check MODEL`: read and validate a model, print a one-paragraph summary.
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/summary.hpp"

namespace ipomdpc::driver {

void AddCheckCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Validate a model and print a one-paragraph summary");
  struct Args {
    std::string model;
    LoadOptions load;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("MODEL", args->model, "Model file (.pomdp/.POMDP, .pomdpx or .ipomdp)")->required();
  AddModelOptions(cmd, args->load);
  cmd->callback([args] {
    diag::Sink sink;
    auto model = LoadModel(args->model, args->load, sink);
    PrintDiagnostics(sink);
    if (!model) return SetExitCode(ReportError(model.error()));
    std::fputs(SummaryParagraph(*model, ir::ModelHash(*model)).c_str(), stdout);
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
