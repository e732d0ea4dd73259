#pragma once
// APPL SARSOP's policy files (pomdpsol -o x.policy): XML
//   <Policy version type="value" model>
//     <AlphaVector vectorLength="|S|" numObsValue="1" numVectors="N">
//       <Vector action="a" obsValue="0">v_0 ... v_{|S|-1}</Vector>           dense
//       <SparseVector action="a" obsValue="0"><Entry>s v</Entry>...</SparseVector>   absent = 0
//     </AlphaVector>
//   </Policy>
// The vectors are lower-bound planes in the reward sense: the policy takes the action of the
// vector best at the belief. A MOMDP policy (numObsValue > 1: a POMDPX model with fully
// observable variables) is not read (its vectors are over the hidden variables only).

#include <memory>
#include <string>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::policy {

/// Reads a .policy's vectors for model `m` (sizes checked; closed = false, no successors).
diag::Expected<core::ValueFunction> ReadSarsopPolicy(const std::shared_ptr<const diag::SourceFile>& file,
                                                      const ir::Model& m);

/// Writes the vectors as pomdpsol does (dense <Vector>s, numbers in their shortest exact form),
/// so that pomdpeval/pomdpsim/polgraph read them and ReadSarsopPolicy gives them back exactly.
std::string WriteSarsopPolicy(const core::ValueFunction& vf, const ir::Model& m);

}  // namespace ipomdpc::policy
