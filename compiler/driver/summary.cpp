#include "driver/summary.hpp"

#include <fmt/format.h>

#include <climits>

#include "ir/dbn_choice.hpp"

namespace ipomdpc::driver {

namespace {
std::string Plural(int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
int64_t StartSupport(const ir::Model& m) {
  int64_t n = 0;
  for (Eigen::Index s = 0; s < m.start.size(); ++s) n += m.start(s) != 0.0;
  return n;
}
// Reward range in the file's own sense (costs for `values: cost`).
std::pair<double, double> RewardRange(const ir::Model& m) {
  if (m.R.size() == 0) return {0.0, 0.0};
  double sign = m.values == ir::Values::kCost ? -1.0 : 1.0;
  double lo = sign * m.R.maxCoeff(), hi = sign * m.R.minCoeff();
  if (lo > hi) std::swap(lo, hi);
  return {lo + 0.0, hi + 0.0};
}
}  // namespace

std::string SummaryParagraph(const ir::Model& m, const std::string& hash) {
  auto [rmin, rmax] = RewardRange(m);
  std::string kind = m.format == "ipomdp" ? "an I-POMDP model" : "a POMDP";
  std::string out = fmt::format(
      "{}: {} ({}) with {}, {} and {}; discount {}, values {}{}. Nonzeros: T {}, O {}, R {} of {}. "
      "Start belief on {}. {} from {} to {} per step. Model hash {}.\n",
      m.name.empty() ? std::string("model") : m.name, kind, m.format, Plural(m.num_states(), "state", "states"),
      Plural(m.num_actions(), "action", "actions"), Plural(m.num_observations(), "observation", "observations"),
      ir::FormatDouble(m.discount), m.values == ir::Values::kCost ? "cost" : "reward",
      m.horizon ? fmt::format(", horizon {}", *m.horizon) : std::string(), m.TransitionNonzeros(),
      m.ObservationNonzeros(), m.RewardNonzeros(), m.R.size(), Plural(StartSupport(m), "state", "states"),
      m.values == ir::Values::kCost ? "Expected costs" : "Expected rewards", ir::FormatDouble(rmin),
      ir::FormatDouble(rmax), hash);
  return out;
}

namespace {
bool BeliefPerCall(const ir::FactoredSummary& f) {
  return f.belief_ok && f.large &&
         (f.successors_factored_from != INT64_MAX || f.mode == ir::KernelMode::kFactored);
}
const char* BeliefKernel(const ir::FactoredSummary& f) {
  if (!BeliefPerCall(f)) return "flat";
  return f.mode == ir::KernelMode::kFactored ? "factored" : "per belief";
}
nlohmann::ordered_json KernelsJsonOf(const std::optional<ir::FactoredSummary>& f) {
  if (!f) return {{"transition_product", "flat"}, {"fib_backup", "flat"}, {"belief_update", "flat"}};
  return {{"transition_product", f->product.factored ? "factored" : "flat"},
          {"fib_backup", f->fib.factored ? "factored" : "flat"},
          {"belief_update", BeliefKernel(*f)}};
}
}  // namespace

std::string KernelsText(const ir::Model& m, ir::KernelMode mode) {
  auto f = ir::SummarizeFactored(m, mode);
  if (!f) return "Kernels: flat (the model has no factored transition)\n";
  return fmt::format("Kernels: T w {}, FIB backup {}, belief update {}\n", f->product.factored ? "factored" : "flat",
                     f->fib.factored ? "factored" : "flat",
                     std::string(BeliefKernel(*f)) == "per belief" ? "per belief (flat on small supports)"
                                                                   : BeliefKernel(*f));
}

nlohmann::ordered_json KernelsJson(const ir::Model& m, ir::KernelMode mode) {
  return KernelsJsonOf(ir::SummarizeFactored(m, mode));
}

std::string StructureText(const ir::Model& m, ir::KernelMode mode) {
  if (!m.structure) return "";
  std::string out = "Structure:\n";
  auto factors = [&](const char* what, const std::vector<ir::Factor>& fs) {
    for (const auto& f : fs) {
      out += fmt::format("  {} factor {} ({} values):", what, f.name, f.values.size());
      for (const auto& v : f.values) out += " " + v;
      out += "\n";
    }
  };
  factors("state", m.structure->state_factors);
  factors("observation", m.structure->observation_factors);
  for (const auto& n : m.structure->notes) out += "  " + n + "\n";
  if (auto f = ir::SummarizeFactored(m, mode))
    for (const auto& line : f->Lines()) out += "  " + line + "\n";
  return out;
}

nlohmann::ordered_json SummaryJson(const ir::Model& m, const std::string& hash, ir::KernelMode mode) {
  nlohmann::ordered_json j;
  auto [rmin, rmax] = RewardRange(m);
  j["format"] = m.format;
  j["name"] = m.name;
  j["states"] = m.num_states();
  j["actions"] = m.num_actions();
  j["observations"] = m.num_observations();
  j["discount"] = m.discount;
  j["values"] = m.values == ir::Values::kCost ? "cost" : "reward";
  j["horizon"] = m.horizon ? nlohmann::ordered_json(*m.horizon) : nlohmann::ordered_json(nullptr);
  j["nonzeros"] = {{"T", m.TransitionNonzeros()}, {"O", m.ObservationNonzeros()}, {"R", m.RewardNonzeros()}};
  j["start_support"] = StartSupport(m);
  j["reward_min"] = rmin;
  j["reward_max"] = rmax;
  j["memory_bytes"] = m.MemoryBytes();
  j["model_hash"] = hash;
  if (m.structure) {
    auto factors = [](const std::vector<ir::Factor>& fs) {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const auto& f : fs) a.push_back({{"name", f.name}, {"values", f.values}});
      return a;
    };
    j["structure"] = {{"state_factors", factors(m.structure->state_factors)},
                      {"observation_factors", factors(m.structure->observation_factors)},
                      {"notes", m.structure->notes}};
  }
  const std::optional<ir::FactoredSummary> f = ir::SummarizeFactored(m, mode);
  if (f) {
    auto components = [](const std::vector<ir::FactoredSummary::Component>& cs) {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const auto& c : cs) a.push_back({{"name", c.name}, {"parents", c.parents}, {"reads_action", c.reads_action}});
      return a;
    };
    nlohmann::ordered_json fj;
    fj["transition"] = components(f->transition);
    fj["observation"] = components(f->observation);
    fj["cpt_bytes"] = {{"T", f->transition_cpt_bytes}, {"O", f->observation_cpt_bytes}};
    fj["flat_bytes"] = {{"T", f->flat_t_bytes}, {"O", f->flat_o_bytes}};
    fj["transition_product"] = {{"kernel", f->product.factored ? "factored" : "flat"},
                                {"factored_ops", f->product.factored_ops},
                                {"flat_ops", f->product.flat_ops},
                                {"order", f->product_order}};
    fj["fib_backup"] = {{"kernel", f->fib.factored ? "factored" : "flat"},
                        {"factored_ops", f->fib.factored_ops},
                        {"flat_ops", f->fib.flat_ops}};
    fj["min_factored_nonzeros"] = ir::kMinFactoredNonzeros;
    fj["successors_factored_from"] = f->successors_factored_from == INT64_MAX
                                         ? nlohmann::ordered_json(nullptr)
                                         : nlohmann::ordered_json(f->successors_factored_from);
    fj["notes"] = f->notes;
    j["factored"] = std::move(fj);
  }
  j["kernels"] = KernelsJsonOf(f);
  return j;
}

}  // namespace ipomdpc::driver
