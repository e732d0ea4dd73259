// `ipomdpc check MODEL`: read and validate a model, print a one-paragraph summary.
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/summary.hpp"

namespace ipomdpc::driver {

void AddCheckCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Validate a model and print a one-paragraph summary");
  auto model_flags = std::make_shared<ModelFlags>();
  AddModelFlags(cmd, *model_flags, "MODEL");
  cmd->callback([model_flags] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(*model_flags, &exit_code);
    if (!model) return SetExitCode(exit_code);
    std::fputs(SummaryParagraph(*model, ir::ModelHash(*model)).c_str(), stdout);
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
