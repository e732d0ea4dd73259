#include "emit/table_layout.hpp"

namespace ipomdpc::emit {
namespace {

unsigned AlignedBits(unsigned bits) { return bits <= 8 ? 8 : bits <= 16 ? 16 : 32; }

Table Aligned(const std::vector<uint64_t>& values, unsigned bits, uint64_t cols) {
  Table t;
  t.bits = t.element_bits = AlignedBits(bits);
  t.row_bits = cols * t.bits;
  t.elements = values;
  return t;
}

// Bit stream of rows `row_bits` apart (row_bits = cols * bits: contiguous), 3 bytes of padding.
Table Packed(const std::vector<uint64_t>& values, unsigned bits, uint64_t cols, uint64_t row_bits) {
  Table t;
  t.bits = bits;
  t.packed = true;
  t.byte_rows = row_bits != cols * bits || row_bits % 8 == 0;
  t.element_bits = 8;
  t.row_bits = row_bits;
  const uint64_t rows = cols ? values.size() / cols : 0;
  t.elements.assign((rows * row_bits + 7) / 8 + 3, 0);
  for (size_t i = 0; i < values.size(); ++i) {
    uint64_t bit = (i / cols) * row_bits + (i % cols) * bits;
    for (unsigned k = 0; k < bits; ++k, ++bit)
      if ((values[i] >> k) & 1u) t.elements[bit / 8] |= uint64_t{1} << (bit % 8);
  }
  return t;
}

}  // namespace

unsigned BitsFor(uint64_t count) {
  unsigned bits = 1;
  while (bits < 64 && (uint64_t{1} << bits) < count) ++bits;
  return bits;
}

Table LayOut(const std::vector<uint64_t>& values, unsigned bits, Layout layout) {
  const uint64_t n = values.size();
  const unsigned aligned = AlignedBits(bits);
  const uint64_t aligned_bytes = n * (aligned / 8);
  const uint64_t packed_bytes = (n * bits + 7) / 8 + 3;
  bool pack = false;
  if (bits <= 24 && bits != aligned) {
    if (layout == Layout::kPacked || layout == Layout::kRows) pack = true;
    if (layout == Layout::kAuto) pack = packed_bytes < aligned_bytes;
  }
  return pack ? Packed(values, bits, n, n * bits) : Aligned(values, bits, n);
}

Table LayOutRows(const std::vector<uint64_t>& values, uint64_t cols, unsigned bits, Layout layout,
                 double bound_bytes) {
  const unsigned aligned = AlignedBits(bits);
  if (bits > 24 || bits == aligned || layout == Layout::kAligned || cols == 0)
    return Aligned(values, bits, cols);
  const uint64_t rows = values.size() / cols;
  const uint64_t contiguous = cols * bits, byte_aligned = (contiguous + 7) / 8 * 8;
  if (layout == Layout::kPacked) return Packed(values, bits, cols, contiguous);
  if (layout == Layout::kRows) return Packed(values, bits, cols, byte_aligned);
  const double budget = 1.2 * bound_bytes + kFixedHeaderBytes;
  if (static_cast<double>(values.size() * (aligned / 8)) <= budget) return Aligned(values, bits, cols);
  if (static_cast<double>(rows * byte_aligned / 8 + 3) <= budget)
    return Packed(values, bits, cols, byte_aligned);
  return Packed(values, bits, cols, contiguous);
}

std::string UnsignedType(unsigned element_bits, bool cpp) {
  return std::string(cpp ? "std::" : "") + "uint" + std::to_string(element_bits) + "_t";
}

double InformationBoundBytes(int nodes, int observations) {
  unsigned b = 0;
  while ((uint64_t{1} << b) < static_cast<uint64_t>(nodes)) ++b;
  return static_cast<double>(nodes) * observations * b / 8.0;
}

GraphTables LayOutGraph(const core::PolicyGraph& g, int num_actions, Layout layout) {
  GraphTables t;
  std::vector<uint64_t> next(g.next.begin(), g.next.end()), action(g.action.begin(), g.action.end());
  const unsigned nb = BitsFor(static_cast<uint64_t>(g.num_nodes()));
  t.next = LayOutRows(next, static_cast<uint64_t>(g.num_observations), nb, layout,
                      InformationBoundBytes(g.num_nodes(), g.num_observations));
  t.action = LayOut(action, BitsFor(static_cast<uint64_t>(num_actions)), layout);
  t.node_bits = AlignedBits(nb);
  return t;
}

}  // namespace ipomdpc::emit
