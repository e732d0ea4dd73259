#pragma once
// The certified policy graph's canonical text (--dump=policy): node counts through the stage
// (extracted, minimized, handed on), the certified value (or its bounds), then each node's
// action, successors (grouped by target, in observation order) and exact values, with names
// for actions, observations and states and doubles in shortest round-trip form.

#include <string>

#include "ir/model.hpp"
#include "policy/certify.hpp"

namespace ipomdpc::policy {

std::string DumpPolicy(const ir::Model& m, const Certified& c);

}  // namespace ipomdpc::policy
