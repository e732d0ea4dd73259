// Writes the header of a random policy graph (N nodes, Z observations) with the real emitter,
// for benchmarking the runtime on tables larger than the shared models give:
//   make_synthetic OUT.hpp NAMESPACE NODES OBSERVATIONS auto|aligned|packed|rows
#include <cstdio>
#include <random>
#include <string>

#include "emit/header_emitter.hpp"

int main(int argc, char** argv) {
  using namespace ipomdpc;
  if (argc != 6) return 2;
  const int N = std::stoi(argv[3]), Z = std::stoi(argv[4]);
  ir::Model m;
  m.name = argv[2];
  m.actions = {"follow", "seize"};
  for (int z = 0; z < Z; ++z) m.observations.push_back("z" + std::to_string(z));
  core::PolicyGraph g;
  g.num_observations = Z;
  std::mt19937_64 rng(42);
  for (int n = 0; n < N; ++n) g.action.push_back(static_cast<int>(rng() % 2));
  for (int i = 0; i < N * Z; ++i) g.next.push_back(static_cast<int>(rng() % static_cast<uint64_t>(N)));
  emit::Artifact a;
  a.model = &m;
  a.graph = &g;
  a.options.compiler_version = "bench";
  a.options.solver = "random";
  const std::string layout = argv[5];
  a.options.layout = layout == "aligned"  ? emit::Layout::kAligned
                     : layout == "packed" ? emit::Layout::kPacked
                     : layout == "rows"   ? emit::Layout::kRows
                                          : emit::Layout::kAuto;
  auto text = emit::EmitCpp(a);
  if (!text) return 1;
  return diag::WriteFileAtomically(argv[1], *text) ? 1 : 0;
}
