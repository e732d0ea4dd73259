// `ipomdpc bounds MODEL [--json] [--time-limit S] [--threads N]`: the cheap bounds on the optimal value at the start belief:
// upper bounds from the MDP (value iteration), QMDP and the fast informed bound (FIB), and the
// lower bound of the best blind (always-the-same-action) policy. See docs/point-solvers.md.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <nlohmann/json.hpp>

#include "driver/commands.hpp"
#include "driver/load.hpp"
#include "ir/dbn_choice.hpp"
#include "ir/model.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/point_common.hpp"
#include "core/stop.hpp"
#include "core/worker_pool.hpp"
#include "diag/diagnostic.hpp"

namespace ipomdpc::driver {

void AddBoundsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bounds", "Print bounds on the optimal value at the start belief (MDP, QMDP, FIB, blind policy)");
  auto args = std::make_shared<ReportFlags>();
  AddReportFlags(cmd, *args);
  auto time_limit = std::make_shared<double>(0.0);
  auto threads = std::make_shared<int>(0);
  cmd->add_option("--time-limit", *time_limit,
                  "Stop after S seconds in all (loading included) with the bounds so far, which are valid "
                  "but not converged; exit status 3 (default 0: no limit; Ctrl-C stops too, status 130)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", *threads, "Worker threads for the bound sweeps (0: all cores); results never depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, time_limit, threads] {
    int exit_code = kExitOk;
    auto model = LoadForCommand(args->model, &exit_code);
    if (!model) return SetExitCode(exit_code);
    if (!(model->discount < 1.0))
      return SetExitCode(ReportError(diag::Error(
          "model '" + model->name + "' is undiscounted (discount " + ir::FormatDouble(model->discount) +
          "): its MDP, QMDP, FIB and blind bounds are infinite-horizon discounted values; an exact solver "
          "evaluates a finite horizon instead (ipomdpc solve --horizon N)")));
    if (auto err = solve::point::CheckPointModel(*model)) return SetExitCode(ReportError(*err));
    core::StopControl::InstallSignalHandler();
    // The hash --json prints is a pass over every entry (1 s on a 30,720-state member of
    // search_and_safety's family): taken first, so that the limit counts it.
    const std::string hash = args->json ? ir::ModelHash(*model) : std::string();
    const core::StopControl stop(CommandStart(), *time_limit > 0 ? std::optional<double>(*time_limit) : std::nullopt);
    solve::point::InitialBounds b = solve::point::ComputeInitialBounds(
        *model, &stop, core::ResolveThreads(*threads),
        ir::ParseKernelMode(args->kernels).value_or(ir::KernelMode::kAuto));
    const bool interrupted = core::StopControl::Interrupted(), timed_out = !interrupted && stop.TimedOut();
    const std::string& blind_action = model->actions[b.blind_action];
    if (args->json) {
      nlohmann::ordered_json j;
      j["model"] = model->name;
      j["hash"] = hash;
      j["upper"] = {{"mdp", b.mdp}, {"qmdp", b.qmdp}, {"fib", b.fib}};
      j["lower"] = {{"blind", b.blind}, {"blind_action", blind_action}};
      j["gap"] = b.fib - b.blind;
      j["fib_iterations"] = b.fib_iterations;
      j["blind_iterations"] = b.blind_iterations;
      j["interrupted"] = interrupted;
      j["timed_out"] = timed_out;
      std::fputs((j.dump(2) + "\n").c_str(), stdout);
    } else {
      std::string out;
      out += fmt::format("Bounds on V*(b0) for {}:\n", model->name);
      out += fmt::format("  upper  MDP    {}\n", ir::FormatDouble(b.mdp));
      out += fmt::format("  upper  QMDP   {}\n", ir::FormatDouble(b.qmdp));
      out += fmt::format("  upper  FIB    {}  ({} iterations)\n", ir::FormatDouble(b.fib), b.fib_iterations);
      out += fmt::format("  lower  blind  {}  (always '{}')\n", ir::FormatDouble(b.blind), blind_action);
      out += fmt::format("  gap (FIB - blind) {}\n", ir::FormatDouble(b.fib - b.blind));
      if (interrupted) out += "  (interrupted: the bounds are valid but not converged)\n";
      if (timed_out) out += "  (stopped by the time limit: the bounds are valid but not converged)\n";
      std::fputs(out.c_str(), stdout);
    }
    if (timed_out)
      std::fprintf(stderr, "ipomdpc: warning: bounds cut by --time-limit %s: valid, not converged\n",
                   ir::FormatDouble(*time_limit).c_str());
    SetExitCode(interrupted ? kExitInterrupted : timed_out ? kExitPartial : kExitOk);
  });
}

}  // namespace ipomdpc::driver
