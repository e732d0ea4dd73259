#include "driver/compile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "driver/version.hpp"
#include "emit/graph_emitters.hpp"
#include "emit/header_emitter.hpp"
#include "policy/certify.hpp"
#include "policy/minimize.hpp"
#include "solve/point/improve.hpp"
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

namespace {

// The emit stage: the artifact of the compiled graph, in the requested format (and, with
// save_policy, as the JSON graph too).
diag::Expected<CompileResult> Emit(const ir::Model& m, const CompileOptions& opts, const solve::ValueFunction* vf,
                                   std::optional<std::pair<double, double>> value_bounds,
                                   std::optional<int> horizon, CompileResult out) {
  emit::Artifact a;
  a.model = &m;
  a.graph = &out.graph;
  a.value_function = vf;
  a.certified_value = out.certified_value;
  a.certified_horizon = horizon;
  a.certified_value_bounds = value_bounds;
  a.options.name_space = opts.name_space;
  a.options.compiler_version = kVersion;
  a.options.solver = out.solver;
  a.options.options_text = CanonicalOptions(opts, out.solver);
  a.options.safe_action = out.safe_action;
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
  if (opts.save_policy) {
    auto json = emit::EmitJson(a);
    if (!json) return json.take_error();
    out.policy_json = std::move(*json);
  }
  return out;
}

// --policy FILE: the file's vectors are certified as a solver's would be; a graph with exact
// node values (ipomdpc's JSON, minimized when it was saved) is kept node for node, so every
// format drawn from it shows the same graph, and its recorded certified value is kept when the
// exact evaluation here agrees with it.
diag::Expected<CompileResult> FromPolicyFile(const ir::Model& m, const CompileOptions& opts, CompileResult out) {
  const policy::PolicyJson& p = *opts.policy;
  out.solver = p.solver;
  const solve::StopControl budget(opts.solver_options.time_limit);
  policy::EvaluateOptions eo;
  eo.horizon = opts.solver_options.horizon ? opts.solver_options.horizon : m.horizon;
  eo.stop = &budget;
  eo.threads = solve::ResolveThreads(opts.solver_options.threads);
  if (!p.is_graph) {
    policy::CertifyOptions co;
    co.merge_tolerance = opts.merge_tolerance;
    co.eval = eo;
    auto certified = policy::Certify(m, p.vectors, co);
    if (!certified) return certified.take_error();
    // Vectors without plans (SARSOP's, pomdp-solve's .alpha) whose graph is worth less than
    // they are: plans for them by point backups at the beliefs their policy reaches.
    const double claimed = p.vectors.ValueAt(m.start);
    if (certified->certified_value && m.discount < 1 &&
        *certified->certified_value < claimed - 1e-9 * std::max(1.0, std::abs(claimed))) {
      solve::ValueFunction seed;
      seed.closed = true;
      const policy::PolicyGraph& g = certified->graph;
      for (int n = 0; n < g.num_nodes(); ++n) {
        solve::AlphaVector v;
        v.values = g.values[static_cast<size_t>(n)];
        v.action = g.action[static_cast<size_t>(n)];
        for (int z = 0; z < g.num_observations; ++z) v.successor.push_back(g.Next(n, z));
        seed.vectors.push_back(std::move(v));
      }
      solve::point::ImproveOptions io;
      io.stop = &budget;
      io.target = claimed;
      solve::point::ImproveReport report;
      const solve::ValueFunction plans = solve::point::ImproveAtBeliefs(m, seed, p.vectors, io, &report);
      auto better = policy::Certify(m, plans, co);
      if (better && better->certified_value && *better->certified_value > *certified->certified_value) {
        out.notes += certified->notes;
        out.notes += fmt::format(
            "ipomdpc: note: the vectors' graph is worth {} at the start belief, the vectors {}: plans by point "
            "backups at {} beliefs their policy reaches ({} sweeps, {} vectors) give a graph worth {}\n",
            ir::FormatDouble(*certified->certified_value), ir::FormatDouble(claimed), report.beliefs,
            report.sweeps, report.vectors_added, ir::FormatDouble(*better->certified_value));
        certified = std::move(better);
      }
    }
    out.notes += certified->notes;
    out.graph = std::move(certified->graph);
    out.certified_value = certified->certified_value;
    out.value_lost = certified->value_lost;
    return Emit(m, opts, &p.vectors, certified->value_bounds, eo.horizon, std::move(out));
  }
  policy::PolicyGraph g = p.graph;
  const bool has_values = static_cast<int>(g.values.size()) == g.num_nodes();
  if (!has_values || opts.merge_tolerance) {
    policy::MinimizeOptions mo;
    if (opts.merge_tolerance) mo.merge_tolerance = *opts.merge_tolerance;
    g = policy::Minimize(g, mo);
  }
  policy::EvaluateOptions e2 = eo;
  e2.bound_when_cut = true;
  auto ev = policy::Evaluate(m, g, e2);
  std::optional<std::pair<double, double>> bounds;
  if (!ev) {
    out.notes += "ipomdpc: warning: the policy graph could not be evaluated exactly (" + ev.error().message +
                 "); no certified value\n";
  } else if (ev->error_bound > 0) {
    bounds = std::make_pair(ev->value_at_start - ev->error_bound, ev->value_at_start + ev->error_bound);
  } else {
    double v = ev->value_at_start;
    if (p.certified_value && std::abs(*p.certified_value - v) <= 1e-9 * std::max(1.0, std::abs(v))) {
      v = *p.certified_value;
    } else if (p.certified_value) {
      out.notes += "ipomdpc: warning: the file's certified value " + ir::FormatDouble(*p.certified_value) +
                   " is not the graph's exact value " + ir::FormatDouble(v) + " here; using the exact value\n";
    }
    out.certified_value = v;
    if (!has_values || opts.merge_tolerance) {
      g.values.resize(static_cast<size_t>(g.num_nodes()));
      for (int i = 0; i < g.num_nodes(); ++i) g.values[static_cast<size_t>(i)] = ev->V.row(i).transpose();
    }
  }
  // The nodes' value vectors are the alpha vectors of --runtime belief.
  solve::ValueFunction vf;
  for (int i = 0; i < g.num_nodes() && static_cast<int>(g.values.size()) == g.num_nodes(); ++i)
    vf.vectors.push_back({g.values[static_cast<size_t>(i)], g.action[static_cast<size_t>(i)], {}, {}});
  out.graph = std::move(g);
  return Emit(m, opts, &vf, bounds, eo.horizon, std::move(out));
}

}  // namespace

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

  // A policy from a file (--policy): no solver runs.
  if (opts.policy) return FromPolicyFile(m, opts, std::move(out));

  // solve
  solve::SolverOptions so = opts.solver_options;
  so.solver = out.solver;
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

  return Emit(m, opts, &solved->value_function, certified->value_bounds, eo.horizon, std::move(out));
}

}  // namespace ipomdpc::driver
