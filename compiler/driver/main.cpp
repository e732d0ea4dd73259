// ipomdpc: the I-POMDP policy compiler.
//   parse -> sema -> ir::Model -> solve -> policy graph -> emit
// Each subcommand runs a prefix of that pipeline; see docs/cli.md.

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "driver/commands.hpp"
#include "pipeline/version.hpp"

namespace ipomdpc::driver {
namespace {
int exit_code = kExitOk;
}
void SetExitCode(int code) { exit_code = code; }
int ExitCode() { return exit_code; }

namespace {

// "ipomdpc frobnicate": the commands and the closest one, before CLI11 sees it.
bool UnknownCommand(const CLI::App& app, const char* word) {
  if (word[0] == '-') return false;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (const auto& n : names)
    if (n == word) return false;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string hint = diag::DidYouMean(word, names);
  std::fprintf(stderr, "ipomdpc: error: unknown command '%s'%s (the commands: %s; ipomdpc --help)\n", word,
               hint.empty() ? "" : ("; " + hint).c_str(), list.c_str());
  return true;
}

// An unexpected argument such as --tim-limit: the closest option of the command it was given to.
void SuggestOptions(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) return;
  const CLI::App* cmd = &app;
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->parsed()) cmd = sub;
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd->get_options())
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  for (const std::string& extra : cmd->remaining()) {
    if (extra.rfind("--", 0) != 0) continue;
    const std::string hint = diag::DidYouMean(extra.substr(0, extra.find('=')), names);
    if (!hint.empty()) std::fprintf(stderr, "ipomdpc: note: %s: %s\n", extra.c_str(), hint.c_str());
  }
}

}  // namespace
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
  AddSweepCommand(app);
  if (argc > 1 && UnknownCommand(app, argv[1])) return kExitUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    if (code != 0) SuggestOptions(app, e);
    return code == 0 ? 0 : kExitUsage;
  }
  return ExitCode();
}
