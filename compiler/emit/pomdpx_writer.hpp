#pragma once
// The POMDPX writer (APPL's factored XML): an ir::Model back to a file that the POMDPX reader
// (parse/pomdpx) reads to the same IR (same ir::ModelHash) and that APPL's pomdpsol accepts
// (one <Var> per <CondProb>, one <ActionVar>, TBL parameters). Doubles are printed in their
// shortest exact form.
//
// A model with an ir::Structure keeps its factors: one <StateVar> per state factor and one
// <ObsVar> per observation factor, when T, O and b0 are exactly products of one distribution
// per factor (checked by multiplying them again in the reader's order, bit for bit). Each
// <CondProb> then names only the parents its distribution depends on. Any other model is
// written with one state variable, one observation variable and one action variable, whose
// values are the model's names.

#include <string>

#include "ir/model.hpp"

namespace ipomdpc::emit {

struct PomdpxWriteResult {
  std::string text;
  bool factored = false;  ///< the state and observation factors were kept
};

PomdpxWriteResult WritePomdpx(const ir::Model& m);

}  // namespace ipomdpc::emit
