#pragma once
// Reading a policy file for `ipomdpc simulate --policy FILE`, by extension:
//   .json   ipomdpc's policy-graph or alpha-vector JSON (policy/graph_json.hpp)
//   .alpha  pomdp-solve alpha vectors: an alpha-vector policy (belief tracking)
//   .pg     pomdp-solve policy graph, with the .alpha of the same stem beside it: the graph
//           (start node = the vector best at the model's start belief; unreachable nodes dropped)
//   .policy APPL SARSOP's alpha vectors (policy/sarsop_policy.hpp): an alpha-vector policy

#include <string>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "policy/graph_json.hpp"

namespace ipomdpc::policy {

diag::Expected<PolicyJson> ReadPolicyFile(const std::string& path, const ir::Model& m);

}  // namespace ipomdpc::policy
