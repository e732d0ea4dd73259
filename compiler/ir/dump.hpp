#pragma once
// The IR's canonical text (--dump=ir): every field of an ir::Model, in a fixed order, with
// names for states, actions and observations and doubles in shortest round-trip form, so the
// text is stable across runs and platforms and reads back to the same numbers. Zero entries are
// left out. Goldens pin it for every model in models/ (tests/golden/ir/).

#include <string>

#include "ir/model.hpp"

namespace ipomdpc::ir {

std::string DumpModel(const Model& m);

}  // namespace ipomdpc::ir
