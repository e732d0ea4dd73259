// `ipomdpc bounds MODEL [--json]`: the cheap bounds on the optimal value at the start belief:
// upper bounds from the MDP (value iteration), QMDP and the fast informed bound (FIB), and the
// lower bound of the best blind (always-the-same-action) policy. See docs/point-solvers.md.

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "ir/dbn_choice.hpp"
#include "ir/model.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/point_common.hpp"
#include "core/stop.hpp"

namespace ipomdpc::driver {

void AddBoundsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bounds", "Print bounds on the optimal value at the start belief (MDP, QMDP, FIB, blind policy)");
  auto args = std::make_shared<ReportFlags>();
  AddReportFlags(cmd, *args);
  cmd->callback([args] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(args->model, &exit_code);
    if (!model) return SetExitCode(exit_code);
    if (auto err = solve::point::CheckPointModel(*model)) return SetExitCode(ReportError(*err));
    core::StopControl::InstallSignalHandler();
    core::StopControl stop;
    solve::point::InitialBounds b = solve::point::ComputeInitialBounds(
        *model, &stop, 1, ir::ParseKernelMode(args->kernels).value_or(ir::KernelMode::kAuto));
    const std::string& blind_action = model->actions[b.blind_action];
    if (args->json) {
      nlohmann::ordered_json j;
      j["model"] = model->name;
      j["hash"] = ir::ModelHash(*model);
      j["upper"] = {{"mdp", b.mdp}, {"qmdp", b.qmdp}, {"fib", b.fib}};
      j["lower"] = {{"blind", b.blind}, {"blind_action", blind_action}};
      j["gap"] = b.fib - b.blind;
      j["fib_iterations"] = b.fib_iterations;
      j["blind_iterations"] = b.blind_iterations;
      j["interrupted"] = core::StopControl::Interrupted();
      std::fputs((j.dump(2) + "\n").c_str(), stdout);
    } else {
      std::string out;
      out += fmt::format("Bounds on V*(b0) for {}:\n", model->name);
      out += fmt::format("  upper  MDP    {}\n", ir::FormatDouble(b.mdp));
      out += fmt::format("  upper  QMDP   {}\n", ir::FormatDouble(b.qmdp));
      out += fmt::format("  upper  FIB    {}  ({} iterations)\n", ir::FormatDouble(b.fib), b.fib_iterations);
      out += fmt::format("  lower  blind  {}  (always '{}')\n", ir::FormatDouble(b.blind), blind_action);
      out += fmt::format("  gap (FIB - blind) {}\n", ir::FormatDouble(b.fib - b.blind));
      if (core::StopControl::Interrupted()) out += "  (interrupted: the bounds are valid but not converged)\n";
      std::fputs(out.c_str(), stdout);
    }
    SetExitCode(kExitOk);
  });
}

}  // namespace ipomdpc::driver
