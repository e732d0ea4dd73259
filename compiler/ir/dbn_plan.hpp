#pragma once
// Elimination plans over a DBN (ir/dbn.hpp), shared by the factored kernels.
//
// A stage of an elimination is a dense table over some next-state variables N_i (the value of
// component i after the step) and some current-state variables C_i, laid out in mixed radix in
// the canonical order N_0, C_0, N_1, C_1, ... (absent variables skipped, the first most
// significant). Stage tables are at most a few times |S| on the models this pays for; a plan
// whose best order needs a larger one is not made (the kernels then say so and callers stay
// flat).

#include <cstdint>
#include <functional>
#include <vector>

#include "ir/dbn.hpp"

namespace ipomdpc::ir::dbn_plan {

struct Var {
  int32_t comp = 0;
  bool next = false;
};

struct Stage {
  std::vector<Var> vars;
  std::vector<int64_t> stride;  ///< per var
  int64_t size = 1;
  /// Stride of N_c (C_c) in this stage, or -1 when absent.
  int64_t NextStride(int c) const;
  int64_t CurStride(int c) const;
};

/// The stage over N_i for next[i] and C_i for cur[i].
Stage MakeStage(const std::vector<int32_t>& sizes, const std::vector<char>& next, const std::vector<char>& cur);

/// Per index of `from`: the index of `to` with the digits of the variables both have (0 for the
/// variables only `to` has).
std::vector<int32_t> RecodeMap(const Stage& from, const Stage& to, const std::vector<int32_t>& sizes);

/// Per index of `st`: the row of `cpt` at its parents' digits, read from the C variables
/// (next = false) or the N variables (next = true) of `st`, which must all be present.
std::vector<int32_t> RowMap(const Stage& st, const Cpt& cpt, bool next, const std::vector<int32_t>& sizes);

/// The order of [0, k) minimising sum_t cost(done before t, t's element), a bitmask of the
/// elements already placed (exact by dynamic programming over subsets up to k = 16, greedy
/// above); ties go to the smaller element first. Costs are doubles, +inf forbids a move.
std::vector<int> BestOrder(int k, const std::function<double(uint64_t done, int next)>& cost);

/// The product of the domain sizes of the variables: N_i for i in `next_mask`, C_i for i in
/// `cur_mask`.
double StageSize(const std::vector<int32_t>& sizes, uint64_t next_mask, uint64_t cur_mask);

/// Whether every table of `cpt` maps parent configuration r of its only parent c to c = r with
/// probability 1 (the component keeps its value).
bool IsIdentity(const Cpt& cpt, int c);

/// Largest stage a plan may use: 16 |S|, at least 2^16, at most 2^30 entries.
int64_t MaxStage(int64_t num_states);

}  // namespace ipomdpc::ir::dbn_plan
