#include "pipeline/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "pipeline/version.hpp"
#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/worker_pool.hpp"
#include "emit/emitters.hpp"
#include "policy/dump.hpp"
#include "policy/extract.hpp"
#include "policy/minimize.hpp"
#include "sema/size_limit.hpp"
#include "solve/point/improve.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::pipeline {

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kAst: return "ast";
    case Stage::kIr: return "ir";
    case Stage::kPolicy: return "policy";
  }
  return "";
}

bool Dumps::Wants(Stage s) const { return std::find(stages.begin(), stages.end(), s) != stages.end(); }

bool Dumps::EndsAfter(Stage s) const {
  if (stages.empty()) return false;
  return std::all_of(stages.begin(), stages.end(), [s](Stage t) { return t <= s; });
}

bool Dumps::After(Stage s, const std::function<std::string()>& render) const {
  if (Wants(s) && write) write(s, render());
  return EndsAfter(s);
}

std::string CanonicalOptions(const Options& o, const std::string& solver) {
  static const char* kLayouts[] = {"auto", "aligned", "packed", "rows"};
  const EmitSettings e = o.emit.value_or(EmitSettings{});
  std::string t;
  t += fmt::format("format={}\n", emit::EmitterFor(e.format).name);
  t += fmt::format("solver={}\n", solver);
  t += fmt::format("namespace={}\n", e.name_space);
  t += fmt::format("safe-action={}\n", e.safe_action);
  t += fmt::format("runtime={}\n", e.runtime == emit::RuntimeKind::kGraph ? "graph" : "belief");
  t += fmt::format("layout={}\n", kLayouts[static_cast<int>(e.layout)]);
  if (e.runtime == emit::RuntimeKind::kBelief) {
    t += fmt::format("belief-scalar={}\n", e.belief_scalar == emit::BeliefScalar::kFloat ? "float" : "fixed");
    t += fmt::format("belief-vectors={}\n", e.belief_vectors == emit::BeliefVectors::kGraph ? "graph" : "solver");
  }
  t += solve::CanonicalSettings(o.solver);
  if (o.merge_tolerance) t += fmt::format("merge-tolerance={}\n", ir::FormatDouble(*o.merge_tolerance));
  else if (o.merge_within_gap && solve::FamilyOf(solver) == solve::SolverFamily::kPoint)
    t += "merge-tolerance=gap\n";  // also for a saved graph of such a solver: it was merged so
  return t;
}

std::optional<double> MergeToleranceWithinGap(const core::SolveStats& stats, double precision, double discount) {
  if (!stats.lower || !stats.upper || !(discount < 1)) return std::nullopt;
  // Merging nodes whose vectors differ by at most V loses at most V gamma / (1 - gamma) at b0
  // (each step's redirected edge at most V, discounted), so V = gap (1 - gamma) / gamma keeps
  // the merged graph within the solver's gap of the whole one. A gap of a run cut short can be
  // large: never beyond the target precision. (V = gap itself lost 0.59 of hallway's 0.85 at
  // --precision 0.5.)
  const double gap = std::clamp(*stats.upper - *stats.lower, 0.0, precision);
  return gap * (1 - discount) / discount;
}

double PostSolveReserve(double time_limit) {
  return std::min(1.0, std::max(0.1 * time_limit, std::min(0.3, 0.25 * time_limit)));
}

double FinishSecondsEstimate(const ir::Model& m, int64_t vectors, bool writes_vectors) {
  // The export of each vector and the plans' graph (policy::PlansSeconds), and written vectors
  // (text); docs/point-solvers.md, "Time limits".
  // The plans' graph, and the belief method's graph before it (its best vectors, backup
  // residual and evaluation), minimization and certification, together about as much again
  // and a half: on search_and_safety after a 120-s solve (about 4,200 vectors, load 6) the
  // plans' graph took 8 s, the rest 12 s with the tree's teardown; at 1.6 x PlansSeconds the
  // plans were not tried for lack of time (certified 34.02 against a lower bound of 34.96).
  double t = 0.05 + 2.6 * policy::PlansSeconds(m, vectors);
  if (writes_vectors) t += 3e-7 * static_cast<double>(vectors) * m.num_states();
  return t;
}

namespace {

}  // namespace

diag::Expected<int> ResolveSafeAction(const ir::Model& m, const std::string& name) {
  if (name.empty()) return 0;
  for (int a = 0; a < m.num_actions(); ++a)
    if (m.actions[static_cast<size_t>(a)] == name) return a;
  std::string hint = diag::DidYouMean(name, m.actions);
  return diag::UsageError("--safe-action: model '" + m.name + "' has no action '" + name + "'" +
                     (hint.empty() ? "" : "; " + hint));
}

namespace {

// The emit stage in `format` (compile's --format; also kJson for --save-policy).
diag::Expected<std::string> Emit(const ir::Model& m, const Result& r, const Options& o, emit::Format format) {
  const EmitSettings& e = *o.emit;
  emit::Artifact a;
  a.model = &m;
  a.graph = &r.certified->graph;
  a.value_function = &r.solved.value_function;
  a.certified_value = r.certified->certified_value;
  a.certified_horizon = r.certified_horizon;
  a.certified_value_bounds = r.certified->value_bounds;
  a.complete = r.complete;
  a.cut_by = r.cut == Cut::kInterrupt ? "an interrupt" : r.cut == Cut::kTimeLimit ? "the time limit" : "";
  if (o.policy && !o.policy->run_complete && r.complete) {  // this run is complete, the policy's was not
    a.complete = false;
    a.cut_by = o.policy->run_cut_by;
  }
  a.options.name_space = e.name_space;
  a.options.compiler_version = kVersion;
  a.options.solver = r.solver;
  a.options.options_text = CanonicalOptions(o, r.solver);
  a.options.safe_action = r.safe_action;
  a.options.runtime = e.runtime;
  a.options.layout = e.layout;
  a.options.belief_scalar = e.belief_scalar;
  a.options.belief_vectors = e.belief_vectors;
  return emit::EmitterFor(format).emit(a);
}

// Vectors from a file (they come without plans): certified as a solver's would be; when their
// graph is worth less at b0 than they are, plans by point backups at the beliefs their policy
// reaches (solve/point/improve.hpp), and the better graph.
diag::Expected<policy::Certified> CertifyFileVectors(const ir::Model& m, const core::ValueFunction& vectors,
                                                     const policy::CertifyOptions& co) {
  auto certified = policy::Certify(m, vectors, co);
  if (!certified) return certified;
  const double claimed = vectors.ValueAt(m.start);
  if (!certified->certified_value || m.discount >= 1 ||
      *certified->certified_value >= claimed - 1e-9 * std::max(1.0, std::abs(claimed)))
    return certified;
  core::ValueFunction seed;
  seed.closed = true;
  const core::PolicyGraph& g = certified->graph;
  for (int n = 0; n < g.num_nodes(); ++n) {
    core::AlphaVector v;
    v.values = g.values[static_cast<size_t>(n)];
    v.action = g.action[static_cast<size_t>(n)];
    for (int z = 0; z < g.num_observations; ++z) v.successor.push_back(g.Next(n, z));
    seed.vectors.push_back(std::move(v));
  }
  solve::point::ImproveOptions io;
  io.stop = co.eval.stop;
  io.target = claimed;
  solve::point::ImproveReport report;
  const core::ValueFunction plans = solve::point::ImproveAtBeliefs(m, seed, vectors, io, &report);
  auto better = policy::Certify(m, plans, co);
  if (!better || !better->certified_value || *better->certified_value <= *certified->certified_value)
    return certified;
  better->notes = certified->notes +
                  fmt::format("ipomdpc: note: the vectors' graph is worth {} at the start belief, the vectors {}: "
                              "plans by point backups at {} beliefs their policy reaches ({} sweeps, {} vectors) "
                              "give a graph worth {}\n",
                              ir::FormatDouble(*certified->certified_value), ir::FormatDouble(claimed),
                              report.beliefs, report.sweeps, report.vectors_added,
                              ir::FormatDouble(*better->certified_value)) +
                  better->notes;
  return better;
}

// A graph from a file: one with exact node values (an ipomdpc JSON graph, minimized when it was
// saved) is kept node for node, so every format drawn from it shows the same graph, and its
// recorded certified value is kept when the exact evaluation here agrees with it; one without
// (a .pg) is minimized first. `vf` gets the nodes' value vectors (the vectors of --runtime belief).
policy::Certified CertifyFileGraph(const ir::Model& m, const policy::PolicyJson& p, const policy::CertifyOptions& co,
                                   core::ValueFunction* vf) {
  policy::Certified out;
  core::PolicyGraph g = p.graph;
  const bool has_values = static_cast<int>(g.values.size()) == g.num_nodes();
  out.extracted_nodes = g.num_nodes();
  if (!has_values || co.merge_tolerance) {
    policy::MinimizeOptions mo;
    if (co.merge_tolerance) mo.merge_tolerance = *co.merge_tolerance;
    g = policy::Minimize(g, mo);
  }
  out.minimized_nodes = g.num_nodes();
  core::EvaluateOptions eo = co.eval;
  eo.bound_when_cut = true;
  auto ev = core::Evaluate(m, g, eo);
  if (!ev) {
    out.notes += "ipomdpc: warning: the policy graph could not be evaluated exactly (" + ev.error().message +
                 "); no certified value\n";
  } else if (ev->error_bound > 0) {
    out.value_bounds = std::make_pair(ev->value_at_start - ev->error_bound, ev->value_at_start + ev->error_bound);
  } else {
    double v = ev->value_at_start;
    if (p.certified_value && std::abs(*p.certified_value - v) <= 1e-9 * std::max(1.0, std::abs(v))) {
      v = *p.certified_value;
    } else if (p.certified_value) {
      out.notes += "ipomdpc: warning: the file's certified value " + ir::FormatDouble(*p.certified_value) +
                   " is not the graph's exact value " + ir::FormatDouble(v) + " here; using the exact value\n";
    }
    out.certified_value = v;
    if (!has_values || co.merge_tolerance) {
      g.values.resize(static_cast<size_t>(g.num_nodes()));
      for (int i = 0; i < g.num_nodes(); ++i) g.values[static_cast<size_t>(i)] = ev->V.row(i).transpose();
    }
  }
  for (int i = 0; i < g.num_nodes() && static_cast<int>(g.values.size()) == g.num_nodes(); ++i)
    vf->vectors.push_back({g.values[static_cast<size_t>(i)], g.action[static_cast<size_t>(i)], {}, {}});
  out.graph = std::move(g);
  return out;
}

}  // namespace

diag::Expected<Result> Run(const ir::Model& m, const Options& o) {
  Result out;
  out.solver = o.policy                 ? o.policy->solver
               : o.solver.solver.empty() ? solve::DefaultSolverFor(m, o.solver.horizon)
                                         : o.solver.solver;
  if (o.emit) {
    auto safe = ResolveSafeAction(m, o.emit->safe_action);
    if (!safe) return safe.take_error();
    out.safe_action = *safe;
  }

  // solve (or the policy of a file: no solver runs). --time-limit bounds the whole run:
  // `budget` runs out at the limit; the solver stops PostSolveReserve earlier so that
  // extraction, minimization, evaluation and emission (which poll `budget` where their cost is
  // unbounded: evaluation of large graphs) finish within it.
  solve::SolverOptions so = o.solver;
  so.solver = out.solver;
  // Counted from the command's start when known (loading counts too). The first Ctrl-C stops the
  // solver only: the policy found so far is still extracted and certified within the limit (a
  // second Ctrl-C ends the process: core::StopControl).
  const core::StopControl budget = core::StopControl::DeadlineOnly(
      o.started ? *o.started : core::StopControl::Clock::now(), o.budget ? std::nullopt : so.time_limit);
  if (o.policy) {
    out.solved.stats.solver = out.solver;
    if (!o.policy->is_graph) out.solved.value_function = o.policy->vectors;
  } else {
    if (!so.point.max_memory) so.point.max_memory = o.max_memory ? o.max_memory : sema::DefaultMaxMemory();
    if (!so.point.finish_seconds)
      so.point.finish_seconds = [&m, w = o.writes_solver_files](int64_t vectors) {
        return FinishSecondsEstimate(m, vectors, w);
      };
    auto solver = solve::MakeSolver(so);
    if (!solver) return solver.take_error();
    std::optional<double> solver_limit = so.time_limit;
    if (solver_limit)  // what the loading left of the limit, less the stages after the solver's share
      solver_limit = std::max(0.0, std::min(*solver_limit, budget.Remaining()) - PostSolveReserve(*solver_limit));
    const core::StopControl own_stop(solver_limit);
    auto solved = (**solver)(m, o.budget ? *o.budget : own_stop);
    if (!solved) return solved.take_error();
    out.solved = std::move(*solved);
    const core::SolveStats& st = out.solved.stats;
    if (st.memory_refused_vectors > 0 || st.memory_stopped)
      out.notes += fmt::format(
          "ipomdpc: note: {} kept within --max-memory {} MiB: {} backups' vectors not added{} ({} vectors at the end)\n",
          out.solver, so.point.max_memory >> 20, st.memory_refused_vectors,
          st.memory_stopped ? "; stopped when the process reached 97% of it" : "",
          out.solved.value_function.vectors.size());
    if ((st.interrupted || st.timed_out) && solve::FamilyOf(out.solver) == solve::SolverFamily::kExact &&
        out.solver != "mdp")  // its |A| vectors do not grow
      out.notes += fmt::format(
          "ipomdpc: note: {} stopped after {} epochs with {} vectors (at most {} in an epoch): an exact solver's "
          "vector set can grow exponentially with the horizon, even on tiny models; the point-based solvers "
          "(sarsop, hsvi2, perseus, pbvi) bound their work by a gap instead: --solver sarsop\n",
          out.solver, st.iterations, out.solved.value_function.vectors.size(), st.peak_vectors);
  }

  // certify: the policy graph, evaluated over the finite horizon when there is one (needed at
  // discount 1); without emit a solver that found no vectors has nothing to certify.
  if (!o.policy && !o.emit && out.solved.value_function.vectors.empty() && !out.solved.graph) return out;
  if (core::StopControl::Interrupted())
    core::Progress(so.progress).Report("ipomdpc: interrupted: certifying the policy found so far (Ctrl-C again to quit)", true);
  policy::CertifyOptions co;
  co.merge_tolerance = o.merge_tolerance;
  if (!co.merge_tolerance && o.merge_within_gap && !o.policy &&
      solve::FamilyOf(out.solver) == solve::SolverFamily::kPoint)
    co.merge_tolerance = MergeToleranceWithinGap(out.solved.stats, so.point.precision, m.discount);
  out.merge_tolerance = co.merge_tolerance;
  co.eval.horizon = so.horizon ? so.horizon : m.horizon;
  co.eval.stop = o.budget ? nullptr : &budget;
  co.eval.threads = core::ResolveThreads(so.threads);
  diag::Expected<policy::Certified> certified = diag::Error("");
  if (o.policy && o.policy->is_graph)
    certified = CertifyFileGraph(m, *o.policy, co, &out.solved.value_function);
  else if (o.policy)
    certified = CertifyFileVectors(m, o.policy->vectors, co);
  else
    certified = policy::Certify(m, out.solved, co);
  if (!certified) return certified.take_error();
  out.certified_horizon = co.eval.horizon;
  if (co.merge_tolerance && !o.merge_tolerance) {  // merged within the solver's gap: say so
    const std::string given = "ipomdpc: note: --merge-tolerance " + ir::FormatDouble(*co.merge_tolerance) + ": ";
    const size_t at = certified->notes.find(given);
    if (at != std::string::npos && certified->graph.num_nodes() == certified->minimized_nodes)
      certified->notes.erase(at, certified->notes.find('\n', at) + 1 - at);  // nothing merged: nothing to say
    else if (at != std::string::npos)
      certified->notes.replace(at, given.size(),
                               "ipomdpc: note: merged within " + out.solver + "'s gap (tolerance " +
                                   ir::FormatDouble(*co.merge_tolerance) +
                                   " = gap (1 - discount) / discount; --merge-tolerance 0 keeps the graph whole): ");
  }
  out.notes += certified->notes;
  out.certified = std::move(*certified);
  // Complete: nothing cut the solver or the evaluation short.
  const core::SolveStats& st = out.solved.stats;
  const bool cut = st.interrupted || st.timed_out || !out.certified->certified_value ||
                   core::StopControl::Interrupted();
  out.cut = !cut ? Cut::kNone
            : (st.interrupted || core::StopControl::Interrupted()) ? Cut::kInterrupt
                                                                    : Cut::kTimeLimit;
  out.complete = out.cut == Cut::kNone;
  if (o.dumps.After(Stage::kPolicy, [&] { return policy::DumpPolicy(m, *out.certified); })) {
    out.ended_after_dump = true;
    return out;
  }

  // emit
  if (!o.emit) return out;
  auto text = Emit(m, out, o, o.emit->format);
  if (!text) return text.take_error();
  out.text = std::move(*text);
  if (o.save_policy) {
    auto json = Emit(m, out, o, emit::Format::kJson);
    if (!json) return json.take_error();
    out.policy_json = std::move(*json);
  }
  return out;
}

}  // namespace ipomdpc::pipeline
