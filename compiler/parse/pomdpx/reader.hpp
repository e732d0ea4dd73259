#pragma once
// The POMDPX front end (APPL's factored XML format, PomdpX File Format v1.0 and pomdpx.xsd):
// XML by pugixml, then the variables, the factors of b0, T, O and R as dense tables, flattened
// into the flat sparse ir::Model the Cassandra reader also produces, with ir::Structure naming
// the state and observation factors.
//
// Accepted: <Description> (kept as a note), <Discount>, <Variable> (<StateVar vnamePrev vnameCurr
// fullyObs> with <NumValues> (values s0, s1, ...) or <ValueEnum>; <ObsVar> (o0, ...), one
// <ActionVar> (a0, ...), <RewardVar>), <InitialStateBelief>, <StateTransitionFunction>,
// <ObsFunction>, <RewardFunction> with <CondProb>/<Func> (<Var> may list several variables, a
// joint factor), <Parameter type="TBL"> (<Entry> <Instance> with values, indices, '*' and '-';
// <ProbTable> with numbers, identity or uniform; <ValueTable>; entries not given are 0, a later
// entry overrides an earlier one) and type="DD" (<DAG>, <Node var>, <Edge val>, <Terminal>,
// <SubDAG type="deterministic|persistent|uniform|template">, <SubDAGTemplate id>). Rewards of
// every <Func> are summed; a reward that depends on the end state or the observation is
// reduced to R(s, a) by its expectation.
//
// Flattening (docs/pomdpx.md):
//   state  = the state variables in declaration order, mixed radix, the first most significant;
//            name = the values joined by '/'
//   observation = the fully observable state variables (their end values, in declaration order),
//            then the observation variables, mixed radix; a model with neither has one
//            observation "none". A fully observable variable is observed exactly, as APPL's
//            MOMDP solvers assume.
// Errors are `file:line:col: error:` with the XML library's byte offsets mapped to lines; the
// first error is reported and reading stops. The --max-memory estimate is checked before any
// table or matrix is allocated.

#include <cstdint>
#include <memory>
#include <string>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"

namespace ipomdpc::parse {

struct PomdpxOptions {
  double tolerance = 1e-5;   ///< a conditional distribution must sum to 1 within this
  bool renormalize = false;  ///< rescale distributions off by at most renormalize_bound (warning)
  double renormalize_bound = 1e-2;
  uint64_t max_memory = 0;   ///< fail before allocating past this many bytes (0: 80% of RAM)
};

/// Reads a POMDPX model held in memory.
diag::Expected<ir::Model> ParsePomdpx(std::shared_ptr<const diag::SourceFile> file, const PomdpxOptions& opts,
                                      diag::Sink& sink);

/// Reads a POMDPX model file.
diag::Expected<ir::Model> ParsePomdpxFile(const std::string& path, const PomdpxOptions& opts, diag::Sink& sink);

}  // namespace ipomdpc::parse
