#include "policy/graph_json.hpp"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

namespace ipomdpc::policy {

namespace {

using ordered = nlohmann::ordered_json;

ordered Header(const ir::Model& m, const char* format, const std::string& generator) {
  ordered j;
  j["format"] = format;
  j["version"] = 1;
  if (!generator.empty()) j["generator"] = generator;
  j["model"] = m.name;
  j["model_hash"] = ir::ModelHash(m);
  j["discount"] = m.discount;
  j["states"] = m.states;
  j["actions"] = m.actions;
  j["observations"] = m.observations;
  return j;
}

ordered Vector(const Eigen::VectorXd& v) {
  ordered a = ordered::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

diag::Diagnostic ErrorAt(const std::shared_ptr<const diag::SourceFile>& file, size_t offset,
                         std::string msg) {
  return diag::Error(diag::Location{file, offset}, std::move(msg));
}

}  // namespace

ordered PolicyGraphJson(const ir::Model& m, const core::PolicyGraph& g, const std::string& generator) {
  ordered j = Header(m, "ipomdpc-policy-graph", generator);
  j["start"] = g.start;
  ordered nodes = ordered::array();
  const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes());
  for (int n = 0; n < g.num_nodes(); ++n) {
    ordered node;
    node["action"] = g.action[n];
    ordered next = ordered::array();
    for (int z = 0; z < g.num_observations; ++z) next.push_back(g.Next(n, z));
    node["next"] = next;
    if (has_values) node["value"] = Vector(g.values[n]);
    nodes.push_back(node);
  }
  j["nodes"] = nodes;
  return j;
}

std::string WritePolicyGraphJson(const ir::Model& m, const core::PolicyGraph& g, const std::string& generator) {
  return PolicyGraphJson(m, g, generator).dump(2) + "\n";
}

std::string WriteAlphaVectorsJson(const ir::Model& m, const core::ValueFunction& vf,
                                  const std::string& generator) {
  ordered j = Header(m, "ipomdpc-alpha-vectors", generator);
  ordered vs = ordered::array();
  for (const auto& v : vf.vectors) {
    ordered o;
    o["action"] = v.action;
    o["values"] = Vector(v.values);
    vs.push_back(o);
  }
  j["vectors"] = vs;
  return j.dump(2) + "\n";
}

diag::Expected<PolicyJson> ReadPolicyJson(const std::shared_ptr<const diag::SourceFile>& file,
                                          const ir::Model& m) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(file->text());
  } catch (const nlohmann::json::parse_error& e) {
    size_t off = e.byte > 0 ? e.byte - 1 : 0;
    if (off > file->text().size()) off = file->text().size();
    std::string what = e.what();
    auto p = what.find("parse error");
    return ErrorAt(file, off, "invalid JSON: " + (p == std::string::npos ? what : what.substr(p)));
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range 406: a number that overflows a double
    return ErrorAt(file, 0, std::string("invalid JSON: ") + e.what());
  }
  auto err = [&](std::string msg) { return ErrorAt(file, 0, std::move(msg)); };
  try {
    if (!j.is_object() || !j.contains("format")) return err("not a policy file: no \"format\" key");
    const std::string format = j.at("format").get<std::string>();
    const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
    auto check_names = [&](const char* key,
                           const std::vector<std::string>& names) -> std::optional<diag::Diagnostic> {
      if (!j.contains(key)) return std::nullopt;
      auto v = j.at(key).get<std::vector<std::string>>();
      if (v != names)
        return err(std::string("the policy's \"") + key + "\" do not match the model's (" +
                   std::to_string(v.size()) + " vs " + std::to_string(names.size()) + ")");
      return std::nullopt;
    };
    for (auto [key, names] : {std::pair<const char*, const std::vector<std::string>*>{"states", &m.states},
                              {"actions", &m.actions},
                              {"observations", &m.observations}})
      if (auto e = check_names(key, *names)) return *e;
    if (j.contains("model_hash")) {
      const std::string h = j.at("model_hash").get<std::string>(), mine = ir::ModelHash(m);
      if (h != mine)
        return err("the policy was made for another model: its model_hash " + h.substr(0, 16) +
                   "... is not this model's " + mine.substr(0, 16) + "...");
    }
    // A JSON integer that fits an int; false for anything else (a float, 1e51 or 2^40 as an index
    // would be undefined or wrap in nlohmann's get<int>).
    auto int_of = [](const nlohmann::json& a, int* out) -> bool {
      if (a.is_number_unsigned()) {
        const uint64_t u = a.get<uint64_t>();
        if (u > static_cast<uint64_t>(std::numeric_limits<int>::max())) return false;
        *out = static_cast<int>(u);
        return true;
      }
      if (!a.is_number_integer()) return false;
      const int64_t v = a.get<int64_t>();
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return false;
      *out = static_cast<int>(v);
      return true;
    };
    auto action_of = [&](const nlohmann::json& a, int* out) -> bool {
      if (a.is_number_integer()) {
        if (!int_of(a, out)) return false;
      } else if (a.is_string()) {
        auto it = std::find(m.actions.begin(), m.actions.end(), a.get<std::string>());
        if (it == m.actions.end()) return false;
        *out = static_cast<int>(it - m.actions.begin());
      } else {
        return false;
      }
      return *out >= 0 && *out < A;
    };
    auto vector_of = [&](const nlohmann::json& a, Eigen::VectorXd* out) -> bool {
      auto v = a.get<std::vector<double>>();
      if (static_cast<int>(v.size()) != S) return false;
      *out = Eigen::Map<Eigen::VectorXd>(v.data(), S);
      return true;
    };
    PolicyJson out;
    out.solver = j.value("solver", std::string("json"));
    if (j.contains("certified_value") && j.at("certified_value").is_number())
      out.certified_value = j.at("certified_value").get<double>();
    if (j.contains("run_complete") && j.at("run_complete").is_boolean()) {
      out.run_complete = j.at("run_complete").get<bool>();
      out.run_cut_by = j.value("run_cut_by", std::string("a limit"));
    }
    if (format == "ipomdpc-policy-graph") {
      out.is_graph = true;
      core::PolicyGraph& g = out.graph;
      g.num_observations = Z;
      const auto& nodes = j.at("nodes");
      const int n = static_cast<int>(nodes.size());
      if (n == 0) return err("the policy graph has no nodes");
      g.start = 0;
      if (j.contains("start") && !int_of(j.at("start"), &g.start)) return err("\"start\" is not a node");
      if (g.start < 0 || g.start >= n) return err("\"start\" is not a node");
      bool all_values = true;
      for (int i = 0; i < n; ++i) {
        const auto& node = nodes[i];
        int a = 0;
        if (!action_of(node.at("action"), &a)) return err("node " + std::to_string(i) + ": unknown action");
        g.action.push_back(a);
        const auto& next = node.at("next");
        if (!next.is_array()) return err("node " + std::to_string(i) + ": \"next\" is not a list of nodes");
        if (static_cast<int>(next.size()) != Z)
          return err("node " + std::to_string(i) + ": \"next\" has " + std::to_string(next.size()) +
                     " entries, the model " + std::to_string(Z) + " observations");
        for (const auto& e : next) {
          int x = -1;
          if (!int_of(e, &x) || x < 0 || x >= n)
            return err("node " + std::to_string(i) + ": successor " + e.dump() + " is not a node");
          g.next.push_back(x);
        }
        Eigen::VectorXd v;
        if (node.contains("value") && vector_of(node.at("value"), &v)) {
          g.values.push_back(v);
        } else {
          all_values = false;
        }
      }
      if (!all_values) g.values.clear();
    } else if (format == "ipomdpc-alpha-vectors" || format == "ipomdpc-solve") {
      // ipomdpc-solve (solve -o PREFIX.json): the vectors in the model's sense (costs negated).
      const double sense = format == "ipomdpc-solve" && j.value("values", std::string("reward")) == "cost" ? -1 : 1;
      out.is_graph = false;
      if (format == "ipomdpc-solve") out.solver = j.value("solver", std::string("json"));
      for (const auto& v : j.at("vectors")) {
        core::AlphaVector av;
        if (!action_of(v.at("action"), &av.action)) return err("alpha vector with an unknown action");
        if (!vector_of(v.at("values"), &av.values))
          return err("alpha vector size does not match the model's states");
        av.values *= sense;
        out.vectors.vectors.push_back(std::move(av));
      }
      if (out.vectors.vectors.empty()) return err("no alpha vectors");
    } else {
      return err("unknown policy format '" + format + "'");
    }
    return out;
  } catch (const nlohmann::json::exception& e) {
    return err(std::string("malformed policy file: ") + e.what());
  }
}

}  // namespace ipomdpc::policy
