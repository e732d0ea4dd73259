#include "emit/alpha_writer.hpp"

#include <cmath>
#include <deque>

namespace ipomdpc::emit {

namespace {
double InModelSense(double v, const ir::Model& m) { return m.values == ir::Values::kCost ? -v : v; }

nlohmann::ordered_json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}
}  // namespace

std::string WriteAlpha(const core::ValueFunction& vf, const ir::Model& m) {
  std::string out;
  for (const auto& v : vf.vectors) {
    out += std::to_string(v.action) + "\n";
    for (int s = 0; s < v.values.size(); ++s) {
      if (s) out += ' ';
      out += ir::FormatDouble(InModelSense(v.values[s], m));
    }
    out += "\n\n";
  }
  return out;
}

std::string WritePolicyGraph(const core::ValueFunction& vf) {
  std::string out;
  for (size_t i = 0; i < vf.vectors.size(); ++i) {
    const auto& v = vf.vectors[i];
    out += std::to_string(i) + " " + std::to_string(v.action) + " ";
    for (int s : v.successor) out += " " + (s >= 0 ? std::to_string(s) : std::string("-"));
    out += "\n";
  }
  return out;
}

int ReachableFromStart(const core::ValueFunction& vf, const ir::Model& m) {
  int start = vf.BestAt(m.start);
  if (start < 0) return 0;
  std::vector<char> seen(vf.vectors.size(), 0);
  std::deque<int> todo{start};
  seen[start] = 1;
  int count = 0;
  while (!todo.empty()) {
    int n = todo.front();
    todo.pop_front();
    ++count;
    for (int s : vf.vectors[n].successor)
      if (s >= 0 && s < static_cast<int>(seen.size()) && !seen[s]) {
        seen[s] = 1;
        todo.push_back(s);
      }
  }
  return count;
}

nlohmann::ordered_json SolveSummaryJson(const core::SolveResult& r, const ir::Model& m,
                                        bool include_timing) {
  const auto& st = r.stats;
  const auto& vf = r.value_function;
  nlohmann::ordered_json j;
  j["solver"] = st.solver;
  j["model"] = m.name;
  j["model_hash"] = ir::ModelHash(m);
  j["values"] = m.values == ir::Values::kCost ? "cost" : "reward";
  j["value_at_start"] = vf.vectors.empty() ? nlohmann::ordered_json(nullptr)
                                           : Number(InModelSense(vf.ValueAt(m.start), m));
  j["alpha_vectors"] = vf.vectors.size();
  j["policy_graph_nodes"] = vf.vectors.size();
  j["policy_graph_closed"] = vf.closed;
  j["policy_graph_reachable"] = vf.closed ? nlohmann::ordered_json(ReachableFromStart(vf, m))
                                          : nlohmann::ordered_json(nullptr);
  j["iterations"] = st.iterations;
  j["converged"] = st.converged;
  j["bellman_residual"] = Number(st.bellman_residual);
  if (st.lower) j["lower"] = Number(*st.lower);
  if (st.upper) j["upper"] = Number(*st.upper);
  if (st.lower && st.upper) j["gap"] = Number(*st.upper - *st.lower);
  j["interrupted"] = st.interrupted;
  j["timed_out"] = st.timed_out;
  if (!st.lp_backend.empty()) {
    j["lp"] = st.lp_backend;
    j["prune_tolerance"] = st.prune_tolerance;
  }
  j["peak_vectors"] = st.peak_vectors;
  if (include_timing) j["seconds"] = st.seconds;
  if (include_timing && !st.transition_kernel.empty())  // run facts, like the time
    j["kernels"] = {{"transition_product", st.transition_kernel},
                    {"fib_backup", st.fib_kernel},
                    {"belief_updates", {{"flat", st.flat_belief_updates}, {"factored", st.factored_belief_updates}}}};
  return j;
}

std::string WriteValueFunctionJson(const core::SolveResult& r, const ir::Model& m) {
  // "format" first, so that `simulate --policy` and `compile --policy` read it
  // (policy/graph_json.hpp, schema "ipomdpc-solve": the vectors in the model's sense).
  nlohmann::ordered_json j;
  j["format"] = "ipomdpc-solve";
  j["version"] = 1;
  const nlohmann::ordered_json summary = SolveSummaryJson(r, m, false);
  for (auto it = summary.begin(); it != summary.end(); ++it) j[it.key()] = it.value();
  nlohmann::ordered_json vecs = nlohmann::ordered_json::array();
  for (const auto& v : r.value_function.vectors) {
    nlohmann::ordered_json e;
    e["action"] = v.action;
    e["action_name"] = v.action >= 0 && v.action < m.num_actions() ? m.actions[v.action] : "";
    std::vector<double> vals(v.values.size());
    for (int s = 0; s < v.values.size(); ++s) vals[s] = InModelSense(v.values[s], m);
    e["values"] = vals;
    e["successors"] = v.successor;
    vecs.push_back(std::move(e));
  }
  j["vectors"] = std::move(vecs);
  return j.dump(1) + "\n";
}

}  // namespace ipomdpc::emit
