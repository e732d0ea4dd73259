#include "policy/certify.hpp"

#include <string>

#include "policy/minimize.hpp"

namespace ipomdpc::policy {

namespace {

void SetExactValues(core::PolicyGraph& g, const core::Evaluation& ev) {
  g.values.resize(g.num_nodes());
  for (int i = 0; i < g.num_nodes(); ++i) g.values[i] = ev.V.row(i).transpose();
}

// Minimize (and merge), evaluate exactly, and say what happened.
diag::Expected<Certified> CertifyExtracted(const ir::Model& m, diag::Expected<core::PolicyGraph> extracted,
                                           Certified out, const CertifyOptions& opts) {
  if (!extracted) return extracted.take_error();
  if (!out.extract.message.empty()) out.notes += "ipomdpc: note: " + out.extract.message + "\n";
  out.extracted_nodes = extracted->num_nodes();

  core::PolicyGraph exact = Minimize(*extracted);
  out.minimized_nodes = exact.num_nodes();
  const int64_t exact_dim = static_cast<int64_t>(exact.num_nodes()) * m.num_states();
  bool merged = opts.merge_tolerance.has_value();
  if (merged) {
    MinimizeOptions mo;
    mo.merge_tolerance = *opts.merge_tolerance;
    bool merge_cut = false;
    mo.stop = opts.eval.stop;
    mo.merge_cut = &merge_cut;
    core::PolicyGraph g = Minimize(*extracted, mo);
    if (merge_cut) {
      merged = false;
      out.notes += std::string("ipomdpc: note: not merged: merging within the tolerance was cut by ") +
                   core::StopControl::CauseOf(opts.eval.stop) + "; the graph is kept whole\n";
    } else if (out.extract.evaluated && exact_dim > core::kDirectMaxDimUnbudgeted &&
               static_cast<double>(g.num_nodes()) > 0.99 * exact.num_nodes()) {
      // A large graph whose value the extraction already has (iterative evaluations: minutes on
      // search_and_safety's 10,297-node graph) is kept whole when merging saves under 1% of it.
      merged = false;
      if (g.num_nodes() < exact.num_nodes())  // nothing to say when merging saved nothing
        out.notes += "ipomdpc: note: not merged: merging within the tolerance " + ir::FormatDouble(*opts.merge_tolerance) +
                   " would save " + std::to_string(exact.num_nodes() - g.num_nodes()) + " of " +
                   std::to_string(exact.num_nodes()) + " nodes (under 1%), and the whole graph's value is known\n";
    } else {
      out.graph = std::move(g);
    }
  }
  // The extraction certified the unmerged graph (`exact`, kept while merged): it stands when the
  // merged one's evaluation is cut.
  const bool can_fall_back = merged && out.extract.evaluated;
  if (!merged) {
    out.graph = std::move(exact);
  } else {
    // A large graph's value is the extraction's (exact minimization keeps it), not evaluated again.
    const bool known = out.extract.evaluated && exact_dim > core::kDirectMaxDimUnbudgeted;
    auto before = known ? diag::Expected<core::Evaluation>(core::Evaluation{}) : core::Evaluate(m, exact, opts.eval);
    if (before && known) before->value_at_start = out.extract.certified_value;
    if (before) {
      out.value_before_merge = before->value_at_start;
    } else {
      out.notes += "ipomdpc: warning: the graph before merging could not be evaluated exactly (" +
                   before.error().message + "); the value lost by merging is unknown\n";
    }
  }

  core::EvaluateOptions eo = opts.eval;
  eo.bound_when_cut = true;
  const int64_t dim = static_cast<int64_t>(out.graph.num_nodes()) * m.num_states();
  diag::Expected<core::Evaluation> ev = diag::Error("not evaluated");
  if (!merged && out.extract.evaluated && dim > core::kDirectMaxDimUnbudgeted) {
    // A large graph: minimization kept the extracted graph's exact value (an equivalent graph),
    // so its evaluation, iterative and certified, is not repeated.
    core::Evaluation same;
    same.value_at_start = out.extract.certified_value;
    ev = same;
  } else {
    ev = core::Evaluate(m, out.graph, eo);
  }
  auto sense = [&](double v) { return ir::FormatDouble(m.values == ir::Values::kCost ? -v : v); };
  if (can_fall_back && (!ev || ev->error_bound > 0)) {
    out.notes += std::string("ipomdpc: note: the merged graph's exact evaluation was cut by ") +
                 core::StopControl::CauseOf(opts.eval.stop) + "; the unmerged graph (" +
                 std::to_string(exact.num_nodes()) + " nodes, certified by the extraction) is kept\n";
    out.graph = std::move(exact);
    merged = false;
    out.value_before_merge.reset();
    core::Evaluation same;
    same.value_at_start = out.extract.certified_value;
    ev = same;
  }
  if (ev && ev->error_bound > 0) {
    // Cut: no certified value, but bounds on it (the values handed on are the extraction's).
    const double lo = ev->value_at_start - ev->error_bound, hi = ev->value_at_start + ev->error_bound;
    out.value_bounds = {lo, hi};
    const bool cost = m.values == ir::Values::kCost;
    out.notes += std::string("ipomdpc: warning: the policy graph's exact evaluation was cut by ") +
                 core::StopControl::CauseOf(opts.eval.stop) +
                 "; no certified value, but its value at the start belief lies in [" + sense(cost ? hi : lo) +
                 ", " + sense(cost ? lo : hi) + "]\n";
  } else if (!ev && !merged && out.extract.value_bounds) {
    // The extraction's cut evaluation bounds the same value: exact minimization keeps it.
    out.value_bounds = out.extract.value_bounds;
    const bool cost = m.values == ir::Values::kCost;
    const double lo = out.value_bounds->first, hi = out.value_bounds->second;
    out.notes += std::string("ipomdpc: warning: the policy graph's exact evaluation was cut by ") +
                 core::StopControl::CauseOf(opts.eval.stop) +
                 "; no certified value, but its value at the start belief lies in [" + sense(cost ? hi : lo) +
                 ", " + sense(cost ? lo : hi) + "] (from the extracted graph's evaluation)\n";
  } else if (ev) {
    out.certified_value = ev->value_at_start;
    // Unmerged, the values are already exact (extraction's, of an equivalent graph): kept as they
    // are, so the emitted bytes do not depend on a second LU's rounding.
    if (merged) SetExactValues(out.graph, *ev);
  } else {
    out.notes += "ipomdpc: warning: the policy graph could not be evaluated exactly (" + ev.error().message +
                 "); no certified value\n";
  }
  if (out.value_before_merge && out.certified_value) {
    out.value_lost = *out.value_before_merge - *out.certified_value;
    out.notes += "ipomdpc: note: --merge-tolerance " + ir::FormatDouble(*opts.merge_tolerance) + ": " +
                 std::to_string(out.minimized_nodes) + " -> " + std::to_string(out.graph.num_nodes()) +
                 " nodes, certified value " + sense(*out.value_before_merge) + " -> " +
                 sense(*out.certified_value) + " (lost " + ir::FormatDouble(*out.value_lost) + ")\n";
  }
  return out;
}

}  // namespace

diag::Expected<Certified> Certify(const ir::Model& m, const core::ValueFunction& vf, const CertifyOptions& opts) {
  Certified out;
  auto extracted = Extract(m, vf, &out.extract, opts.eval);
  return CertifyExtracted(m, std::move(extracted), std::move(out), opts);
}

diag::Expected<Certified> Certify(const ir::Model& m, const core::SolveResult& solved, const CertifyOptions& opts) {
  if (!solved.graph) return Certify(m, solved.value_function, opts);
  Certified out;
  auto extracted = Extract(m, *solved.graph, &out.extract, opts.eval);
  return CertifyExtracted(m, std::move(extracted), std::move(out), opts);
}

}  // namespace ipomdpc::policy
