// Policy-stage figures (issue 6): per model, the policy graph's nodes before and after
// minimization, its certified (exact) value against the solver's value at b0, and the time of
// each stage. Usage: policy_bench [--time-limit S] MODEL[:SOLVER] ...
//   (default solver: incprune for models the exact solvers finish, else sarsop)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pipeline/load.hpp"
#include "core/evaluate.hpp"
#include "policy/extract.hpp"
#include "policy/minimize.hpp"
#include "solve/solver.hpp"

using namespace ipomdpc;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  double time_limit = 30;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--time-limit" && i + 1 < argc) {
      time_limit = std::atof(argv[++i]);
    } else {
      args.push_back(a);
    }
  }
  std::printf("%-22s %-9s %6s %7s %7s %13s %13s %9s %9s %9s\n", "model", "solver", "conv", "vectors", "graph",
              "minimized", "solver V(b0)", "certified", "solve s", "policy s");
  for (const auto& arg : args) {
    std::string path = arg, solver;
    if (auto c = arg.rfind(':'); c != std::string::npos && c > 1) {
      path = arg.substr(0, c);
      solver = arg.substr(c + 1);
    }
    diag::Sink sink;
    auto m = pipeline::LoadModel(path, {}, sink);
    if (!m) {
      std::printf("%s: %s\n", path.c_str(), m.error().message.c_str());
      continue;
    }
    if (solver.empty()) solver = m->num_states() <= 16 ? "incprune" : "sarsop";
    solve::SolverOptions o;
    o.solver = solver;
    o.time_limit = time_limit;
    o.controller.max_nodes = 16;
    auto s = solve::MakeSolver(o);
    if (!s) {
      std::printf("%s: %s\n", path.c_str(), s.error().message.c_str());
      continue;
    }
    core::StopControl stop(o.time_limit);
    const double t0 = Now();
    auto r = (**s)(*m, stop);
    const double t1 = Now();
    if (!r) {
      std::printf("%s: %s\n", path.c_str(), r.error().message.c_str());
      continue;
    }
    policy::ExtractReport rep;
    auto g = policy::Extract(*m, r->value_function, &rep);
    if (!g) {
      std::printf("%s: %s\n", path.c_str(), g.error().message.c_str());
      continue;
    }
    core::PolicyGraph mg = policy::Minimize(*g);
    auto ev = core::Evaluate(*m, mg);
    const double t2 = Now();
    std::string name = m->name.empty() ? path : m->name;
    std::printf("%-22s %-9s %6s %7zu %7d %13d %13.6f %9.6f %9.2f %9.3f\n", name.c_str(), solver.c_str(),
                r->stats.converged ? "yes" : "no", r->value_function.vectors.size(), g->num_nodes(),
                mg.num_nodes(), r->value_function.ValueAt(m->start), ev ? ev->value_at_start : 0.0 / 0.0,
                t1 - t0, t2 - t1);
    if (!rep.message.empty()) std::printf("  note: %s\n", rep.message.c_str());
  }
  return 0;
}
