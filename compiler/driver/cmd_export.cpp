// `ipomdpc export MODEL --format pomdp|pomdpx -o FILE`: write a model in another format (atomically).
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "driver/validators.hpp"
#include "emit/pomdp_writer.hpp"
#include "emit/pomdpx_writer.hpp"

namespace ipomdpc::driver {

void AddExportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write a model in another format (canonical Cassandra .POMDP, or POMDPX)");
  struct Args {
    ModelFlags model;
    std::string format, output;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--format", args->format, "Output format (default: pomdpx for a .pomdpx output, else pomdp)")
      ->check(OneOf("format", {"pomdp", "pomdpx"}));
  cmd->add_option("-o,--output", args->output, "Output file ('-' for stdout)")->required();
  AddModelFlags(cmd, args->model, "MODEL");
  cmd->callback([args] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(args->model, &exit_code);
    if (!model) return SetExitCode(exit_code);
    const bool x = args->format == "pomdpx" ||
                   (args->format.empty() && args->output.size() > 7 &&
                    args->output.compare(args->output.size() - 7, 7, ".pomdpx") == 0);
    const std::string text = x ? emit::WritePomdpx(*model).text : emit::WritePomdp(*model);
    if (args->output == "-") {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else if (auto err = diag::WriteFileAtomically(args->output, text)) {
      return SetExitCode(ReportError(*err));
    }
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
