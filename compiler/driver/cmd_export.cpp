// `ipomdpc export MODEL --format pomdp -o FILE`: write a model in another format (atomically).
#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "emit/pomdp_writer.hpp"

namespace ipomdpc::driver {

void AddExportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write a model in another format (canonical Cassandra .POMDP)");
  struct Args {
    ModelFlags model;
    std::string format = "pomdp", output;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--format", args->format, "Output format")->check(CLI::IsMember({"pomdp"}))->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Output file ('-' for stdout)")->required();
  AddModelFlags(cmd, args->model, "MODEL");
  cmd->callback([args] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(args->model, &exit_code);
    if (!model) return SetExitCode(exit_code);
    const std::string text = emit::WritePomdp(*model);
    if (args->output == "-") {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else if (auto err = diag::WriteFileAtomically(args->output, text)) {
      return SetExitCode(ReportError(*err));
    }
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
