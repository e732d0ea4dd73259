#include "driver/compile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "driver/version.hpp"
#include "emit/graph_emitters.hpp"
#include "emit/header_emitter.hpp"
#include "policy/certify.hpp"
#include "solve/worker_pool.hpp"

namespace ipomdpc::driver {

std::string CanonicalOptions(const CompileOptions& o, const std::string& solver) {
  static const char* kFormats[] = {"cpp", "c", "json", "dot"};
  static const char* kLayouts[] = {"auto", "aligned", "packed", "rows"};
  const auto& s = o.solver_options;
  std::string t;
  t += fmt::format("format={}\n", kFormats[static_cast<int>(o.format)]);
  t += fmt::format("solver={}\n", solver);
  t += fmt::format("namespace={}\n", o.name_space);
  t += fmt::format("safe-action={}\n", o.safe_action);
  t += fmt::format("runtime={}\n", o.runtime == emit::RuntimeKind::kGraph ? "graph" : "belief");
  t += fmt::format("layout={}\n", kLayouts[static_cast<int>(o.layout)]);
  if (o.runtime == emit::RuntimeKind::kBelief)
    t += fmt::format("belief-scalar={}\n", o.belief_scalar == emit::BeliefScalar::kFloat ? "float" : "fixed");
  if (s.horizon) t += fmt::format("horizon={}\n", *s.horizon);
  t += fmt::format("epsilon={}\n", ir::FormatDouble(s.epsilon));
  t += fmt::format("precision={}\n", ir::FormatDouble(s.precision));
  t += fmt::format("seed={}\n", s.seed);
  t += fmt::format("lp={}\n", s.lp);
  t += fmt::format("prune-tolerance={}\n", ir::FormatDouble(s.prune_tolerance));
  if (s.max_nodes) t += fmt::format("max-nodes={}\n", *s.max_nodes);
  if (o.merge_tolerance) t += fmt::format("merge-tolerance={}\n", ir::FormatDouble(*o.merge_tolerance));
  // time_limit, threads and progress are left out: they do not change a converged result.
  return t;
}

double PostSolveReserve(double time_limit) {
  return std::min(1.0, std::max(0.1 * time_limit, std::min(0.3, 0.25 * time_limit)));
}

double FinishSecondsEstimate(const ir::Model& m, int64_t vectors, bool writes_vectors) {
  // Per-element costs measured on search_and_safety, RockSample[7,8] and hallway (see
  // docs/point-solvers.md, "Time limits"): the export of each vector (values, witness,
  // successors), the plans' graph (the pairs it visits, about a tenth of vectors x states, each
  // a T row times O rows, three passes), and written vectors (text).
  const double S = m.num_states(), Z = m.num_observations(), A = std::max(1, m.num_actions());
  const double row = (static_cast<double>(m.TransitionNonzeros()) / (A * S)) *
                     (static_cast<double>(m.ObservationNonzeros()) / (A * S));
  const double k = static_cast<double>(vectors);
  double t = 0.05 + 2e-9 * k * (S + Z) + 0.1 * k * S * row * 3 * 1.5e-9;
  if (writes_vectors) t += 3e-7 * k * S;
  return t;
}

diag::Expected<CompileResult> Compile(const ir::Model& m, const CompileOptions& opts) {
  CompileResult out;
  out.solver = opts.solver.empty() ? solve::DefaultSolverFor(m) : opts.solver;

  int safe_action = 0;
  if (!opts.safe_action.empty()) {
    safe_action = -1;
    for (int a = 0; a < m.num_actions(); ++a)
      if (m.actions[static_cast<size_t>(a)] == opts.safe_action) safe_action = a;
    if (safe_action < 0) {
      std::string hint = diag::DidYouMean(opts.safe_action, m.actions);
      return diag::Error("--safe-action: model '" + m.name + "' has no action '" + opts.safe_action + "'" +
                         (hint.empty() ? "" : "; " + hint));
    }
  }

  out.safe_action = safe_action;

  // solve
  solve::SolverOptions so = opts.solver_options;
  so.solver = out.solver;
  so.finish_seconds = [&m](int64_t vectors) { return FinishSecondsEstimate(m, vectors, false); };
  auto solver = solve::MakeSolver(so);
  if (!solver) return solver.take_error();
  // --time-limit bounds the whole compile: `budget` runs out at the limit; the solver stops
  // PostSolveReserve earlier so that extraction, minimization, evaluation and emission (which poll
  // `budget` where their cost is unbounded: evaluation of large graphs) finish within it.
  const solve::StopControl budget(so.time_limit);
  std::optional<double> solver_limit = so.time_limit;
  if (solver_limit) solver_limit = std::max(0.0, *solver_limit - PostSolveReserve(*solver_limit));
  solve::StopControl stop(solver_limit);
  auto solved = (**solver)(m, stop);
  if (!solved) return solved.take_error();
  if (solved->stats.interrupted || solved->stats.timed_out)
    out.notes += fmt::format("ipomdpc: warning: solver {} stopped early ({}); emitting its best policy so far\n",
                             out.solver, solved->stats.interrupted ? "interrupted" : "time limit");

  // policy graph, evaluated over the finite horizon when there is one (needed at discount 1)
  policy::EvaluateOptions eo;
  eo.horizon = so.horizon ? so.horizon : m.horizon;
  eo.stop = &budget;
  eo.threads = solve::ResolveThreads(so.threads);
  // (policy/certify.hpp: Extract -> Minimize, merging within --merge-tolerance -> Evaluate)
  policy::CertifyOptions co;
  co.merge_tolerance = opts.merge_tolerance;
  co.eval = eo;
  auto certified = policy::Certify(m, solved->value_function, co);
  if (!certified) return certified.take_error();
  out.notes += certified->notes;
  out.graph = std::move(certified->graph);
  out.certified_value = certified->certified_value;
  out.value_lost = certified->value_lost;

  // emit
  emit::Artifact a;
  a.model = &m;
  a.graph = &out.graph;
  a.value_function = &solved->value_function;
  a.certified_value = out.certified_value;
  a.certified_horizon = eo.horizon;
  a.certified_value_bounds = certified->value_bounds;
  a.options.name_space = opts.name_space;
  a.options.compiler_version = kVersion;
  a.options.solver = out.solver;
  a.options.options_text = CanonicalOptions(opts, out.solver);
  a.options.safe_action = safe_action;
  a.options.runtime = opts.runtime;
  a.options.layout = opts.layout;
  a.options.belief_scalar = opts.belief_scalar;
  diag::Expected<std::string> text = std::string();
  switch (opts.format) {
    case emit::Format::kCpp: text = emit::EmitCpp(a); break;
    case emit::Format::kC: text = emit::EmitC(a); break;
    case emit::Format::kJson: text = emit::EmitJson(a); break;
    case emit::Format::kDot: text = emit::EmitDot(a); break;
  }
  if (!text) return text.take_error();
  out.text = std::move(*text);
  return out;
}

}  // namespace ipomdpc::driver
