#include "policy/certify.hpp"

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
  if (!opts.merge_tolerance) {
    out.graph = std::move(exact);
  } else {
    MinimizeOptions mo;
    mo.merge_tolerance = *opts.merge_tolerance;
    out.graph = Minimize(*extracted, mo);
    auto before = core::Evaluate(m, exact, opts.eval);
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
  if (!opts.merge_tolerance && out.extract.evaluated && dim > core::kDirectMaxDimUnbudgeted) {
    // A large graph: minimization kept the extracted graph's exact value (an equivalent graph),
    // so its evaluation, iterative and certified, is not repeated.
    core::Evaluation same;
    same.value_at_start = out.extract.certified_value;
    ev = same;
  } else {
    ev = core::Evaluate(m, out.graph, eo);
  }
  auto sense = [&](double v) { return ir::FormatDouble(m.values == ir::Values::kCost ? -v : v); };
  if (ev && ev->error_bound > 0) {
    // Cut: no certified value, but bounds on it (the values handed on are the extraction's).
    const double lo = ev->value_at_start - ev->error_bound, hi = ev->value_at_start + ev->error_bound;
    out.value_bounds = {lo, hi};
    const bool cost = m.values == ir::Values::kCost;
    out.notes += std::string("ipomdpc: warning: the policy graph's exact evaluation was cut by ") +
                 core::StopControl::CauseOf(opts.eval.stop) +
                 "; no certified value, but its value at the start belief lies in [" + sense(cost ? hi : lo) +
                 ", " + sense(cost ? lo : hi) + "]\n";
  } else if (!ev && !opts.merge_tolerance && out.extract.value_bounds) {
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
    if (opts.merge_tolerance) SetExactValues(out.graph, *ev);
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
