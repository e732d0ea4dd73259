#pragma once
// The byte layout of generated tables, shared by every emitter and mirrored by the runtime's
// ipomdp::table_read / table_read_rows (runtime/include/ipomdp/table.hpp): a plain array of the
// smallest unsigned type (8/16/32 bits) or, when the entry width is another number of bits, a
// little-endian bit stream in bytes with 3 bytes of padding so a reader may load 4 bytes. The
// successor table is 2-D (one row per node); packed, its rows are either contiguous or each
// starts on a byte ("rows"), which takes the node-dependent part of the bit arithmetic off the
// per-tick dependent chain.

#include <cstdint>
#include <string>
#include <vector>

#include "emit/artifact.hpp"

namespace ipomdpc::emit {

/// The fixed allowance beside 1.2 x the information bound that --layout auto may spend on speed
/// (the 3 bytes of read padding, byte-aligned rows, plain arrays for small tables).
inline constexpr double kFixedHeaderBytes = 16;

/// Bits to index `count` distinct values: ceil(log2 count), at least 1.
unsigned BitsFor(uint64_t count);

struct Table {
  unsigned bits = 0;               ///< width of one entry
  bool packed = false;             ///< bit stream in bytes (element type uint8_t)
  bool byte_rows = false;          ///< packed with every row starting on a byte
  unsigned element_bits = 0;       ///< 8, 16 or 32: width of one array element
  uint64_t row_bits = 0;           ///< bits from one row's start to the next's (2-D tables)
  std::vector<uint64_t> elements;  ///< the array as emitted
  uint64_t bytes() const { return elements.size() * (element_bits / 8); }
};

/// Lays out `values`, each < 2^bits, as a 1-D table according to `layout` (kRows = kPacked):
/// kAuto packs when that saves bytes.
Table LayOut(const std::vector<uint64_t>& values, unsigned bits, Layout layout);

/// Lays out a 2-D table of `values.size() / cols` rows of `cols` entries. kAuto takes the fastest
/// layout within 1.2 x the information bound `bound_bytes` + kFixedHeaderBytes (plain array,
/// then byte-aligned packed rows, then contiguous packed rows, which is always within it).
Table LayOutRows(const std::vector<uint64_t>& values, uint64_t cols, unsigned bits, Layout layout,
                 double bound_bytes);

/// C type name of an unsigned element: "std::uint8_t" (cpp) or "uint8_t" (c).
std::string UnsignedType(unsigned element_bits, bool cpp);

/// The information bound of a successor table: nodes x observations x ceil(log2 nodes) / 8 bytes.
double InformationBoundBytes(int nodes, int observations);

/// The graph's tables: successor[node][z] (rows next.row_bits apart) and action[node], laid out.
struct GraphTables {
  Table next, action;
  unsigned node_bits = 0;  ///< smallest of 8/16/32 that holds a node index (the node type)
  /// "aligned", "packed" or "packed rows": the successor table's layout, for comments and JSON.
  std::string next_layout() const {
    return !next.packed ? "aligned" : next.byte_rows ? "packed rows" : "packed";
  }
};
GraphTables LayOutGraph(const core::PolicyGraph& g, int num_actions, Layout layout);

}  // namespace ipomdpc::emit
