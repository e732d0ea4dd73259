// ipomdpc: the I-POMDP policy compiler.
//   parse -> sema -> ir::Model -> solve -> policy graph -> emit
// Each subcommand runs a prefix of that pipeline; see docs/cli.md.

#include <cstdio>

#include "driver/commands.hpp"
#include "pipeline/version.hpp"

namespace ipomdpc::driver {
namespace {
int exit_code = kExitOk;
}
void SetExitCode(int code) { exit_code = code; }
int ExitCode() { return exit_code; }
}  // namespace ipomdpc::driver

int main(int argc, char** argv) {
  using namespace ipomdpc::driver;
  CLI::App app{"ipomdpc: an offline I-POMDP policy compiler", "ipomdpc"};
  app.set_version_flag("--version", std::string("ipomdpc ") + ipomdpc::pipeline::kVersion);
  app.require_subcommand(1);
  // One line per subcommand (declared in commands.hpp, defined in cmd_*.cpp).
  AddCheckCommand(app);
  AddInfoCommand(app);
  AddExportCommand(app);
  AddSolveCommand(app);
  AddCompileCommand(app);
  AddSimulateCommand(app);
  AddParetoCommand(app);
  AddBoundsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  return ExitCode();
}
