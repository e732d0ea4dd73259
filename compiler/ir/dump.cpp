#include "ir/dump.hpp"

namespace ipomdpc::ir {

namespace {

void List(std::string& out, const char* what, const std::vector<std::string>& names) {
  out += std::string(what) + " " + std::to_string(names.size()) + "\n";
  for (size_t i = 0; i < names.size(); ++i) out += "  " + std::to_string(i) + " " + names[i] + "\n";
}

// One line per row with a nonzero entry: "  name: col p, col p".
void Rows(std::string& out, const SparseMatrix& M, const std::vector<std::string>& row_names,
          const std::vector<std::string>& col_names) {
  for (int r = 0; r < M.outerSize(); ++r) {
    std::string line;
    for (SparseMatrix::InnerIterator it(M, r); it; ++it) {
      if (it.value() == 0.0) continue;
      line += (line.empty() ? "" : ", ") + col_names[static_cast<size_t>(it.col())] + " " + FormatDouble(it.value());
    }
    if (!line.empty()) out += "  " + row_names[static_cast<size_t>(r)] + ": " + line + "\n";
  }
}

}  // namespace

std::string DumpModel(const Model& m) {
  std::string out = "ipomdpc-ir 1\n";
  out += "model " + m.name + "\n";
  out += "format " + m.format + "\n";
  out += "discount " + FormatDouble(m.discount) + "\n";
  out += std::string("values ") + (m.values == Values::kCost ? "cost" : "reward") + "\n";
  out += "horizon " + (m.horizon ? std::to_string(*m.horizon) : std::string("none")) + "\n";
  out += "hash " + ModelHash(m) + "\n";
  List(out, "states", m.states);
  List(out, "actions", m.actions);
  List(out, "observations", m.observations);
  if (m.structure) {
    out += "structure\n";
    auto factors = [&](const char* what, const std::vector<Factor>& fs) {
      for (const auto& f : fs) {
        out += std::string("  ") + what + " " + f.name + ":";
        for (const auto& v : f.values) out += " " + v;
        out += "\n";
      }
    };
    factors("state factor", m.structure->state_factors);
    factors("observation factor", m.structure->observation_factors);
    for (const auto& n : m.structure->notes) out += "  note " + n + "\n";
  }
  out += "start\n";
  for (Eigen::Index s = 0; s < m.start.size(); ++s)
    if (m.start[s] != 0.0) out += "  " + m.states[static_cast<size_t>(s)] + " " + FormatDouble(m.start[s]) + "\n";
  for (int a = 0; a < m.num_actions(); ++a) {
    out += "T " + m.actions[static_cast<size_t>(a)] + "\n";
    Rows(out, m.T[static_cast<size_t>(a)], m.states, m.states);
  }
  for (int a = 0; a < m.num_actions(); ++a) {
    out += "O " + m.actions[static_cast<size_t>(a)] + "\n";
    Rows(out, m.O[static_cast<size_t>(a)], m.states, m.observations);
  }
  out += "R\n";
  for (int s = 0; s < m.num_states(); ++s) {
    std::string line;
    for (int a = 0; a < m.num_actions(); ++a)
      if (m.R(s, a) != 0.0)
        line += (line.empty() ? "" : ", ") + m.actions[static_cast<size_t>(a)] + " " + FormatDouble(m.R(s, a));
    if (!line.empty()) out += "  " + m.states[static_cast<size_t>(s)] + ": " + line + "\n";
  }
  return out;
}

}  // namespace ipomdpc::ir
