#include "ir/dbn.hpp"

namespace ipomdpc::ir {

double Cpt::MeanSupport(int a) const {
  const Table& t = table(a);
  return t.rows() > 0 ? static_cast<double>(t.value.size()) / t.rows() : 0.0;
}

int64_t Cpt::MemoryBytes() const {
  int64_t b = static_cast<int64_t>(parents.size()) * 4;
  for (const auto& t : tables)
    b += static_cast<int64_t>(t.offset.size()) * 4 + static_cast<int64_t>(t.value.size()) * (4 + 8);
  return b;
}

int64_t Dbn::num_states() const {
  int64_t n = 1;
  for (int32_t s : state_sizes) n *= s;
  return n;
}

int64_t Dbn::num_observations() const {
  int64_t n = 1;
  for (int32_t s : observation_sizes) n *= s;
  return n;
}

int64_t Dbn::MemoryBytes() const {
  int64_t b = 0;
  for (const auto& c : transition) b += c.MemoryBytes();
  for (const auto& c : observation) b += c.MemoryBytes();
  return b;
}

std::vector<int64_t> Strides(const std::vector<int32_t>& sizes) {
  std::vector<int64_t> st(sizes.size(), 1);
  for (int c = static_cast<int>(sizes.size()) - 2; c >= 0; --c) st[c] = st[c + 1] * sizes[c + 1];
  return st;
}

int ParentRow(const Cpt& cpt, const std::vector<int32_t>& sizes, const int* digits) {
  int r = 0;
  for (int32_t p : cpt.parents) r = r * sizes[p] + digits[p];
  return r;
}

namespace {

// Rows of the product of per-component CPTs: row x (a tuple over `from_sizes`) of the result
// is the product, in component order, of the CPT rows at x (first component most significant).
SparseMatrix Expand(const std::vector<Cpt>& cpts, const std::vector<int32_t>& from_sizes,
                    const std::vector<int32_t>& to_sizes, int a) {
  int64_t rows = 1, cols = 1;
  for (int32_t s : from_sizes) rows *= s;
  for (int32_t s : to_sizes) cols *= s;
  const std::vector<int64_t> to_stride = Strides(to_sizes);
  const std::vector<int64_t> from_stride = Strides(from_sizes);
  const size_t k = cpts.size();
  std::vector<int32_t> outer(rows + 1, 0), inner;
  std::vector<double> values;
  std::vector<int> digits(from_sizes.size());
  std::vector<int> begin(k), end(k), pos(k);
  for (int64_t x = 0; x < rows; ++x) {
    int64_t rest = x;
    for (size_t c = 0; c < from_sizes.size(); ++c) {
      digits[c] = static_cast<int>(rest / from_stride[c]);
      rest %= from_stride[c];
    }
    bool empty = false;
    for (size_t c = 0; c < k; ++c) {
      const Cpt::Table& t = cpts[c].table(a);
      const int r = ParentRow(cpts[c], from_sizes, digits.data());
      begin[c] = pos[c] = t.offset[r];
      end[c] = t.offset[r + 1];
      empty |= begin[c] == end[c];
    }
    if (k == 0) {
      inner.push_back(0);
      values.push_back(1.0);
    }
    while (k > 0 && !empty) {
      int64_t col = 0;
      double p = 1.0;
      for (size_t c = 0; c < k; ++c) {
        const Cpt::Table& t = cpts[c].table(a);
        col += t.value[pos[c]] * to_stride[c];
        p *= t.prob[pos[c]];
      }
      if (p > 0.0) {
        inner.push_back(static_cast<int32_t>(col));
        values.push_back(p);
      }
      size_t c = k;
      while (c > 0) {
        --c;
        if (++pos[c] < end[c]) break;
        pos[c] = begin[c];
        if (c == 0) empty = true;  // odometer wrapped: row done
      }
    }
    outer[x + 1] = static_cast<int32_t>(values.size());
  }
  Eigen::Map<const SparseMatrix> map(rows, cols, static_cast<int32_t>(values.size()), outer.data(), inner.data(),
                                     values.data());
  return SparseMatrix(map);
}

}  // namespace

SparseMatrix ExpandTransition(const Dbn& dbn, int a) {
  return Expand(dbn.transition, dbn.state_sizes, dbn.state_sizes, a);
}

SparseMatrix ExpandObservation(const Dbn& dbn, int a) {
  return Expand(dbn.observation, dbn.state_sizes, dbn.observation_sizes, a);
}

bool DbnFits(const Dbn& dbn, const Model& m) {
  if (dbn.num_states() != m.num_states() || dbn.num_observations() != m.num_observations() ||
      dbn.num_actions != m.num_actions() || dbn.transition.size() != dbn.state_sizes.size() ||
      dbn.observation.size() != dbn.observation_sizes.size())
    return false;
  auto fits = [&](const std::vector<Cpt>& cpts) {
    for (const Cpt& c : cpts) {
      if (c.tables.size() != (c.reads_action ? static_cast<size_t>(dbn.num_actions) : 1u)) return false;
      int64_t rows = 1;
      for (int32_t p : c.parents) rows *= dbn.state_sizes[p];
      for (const auto& t : c.tables)
        if (t.rows() != rows) return false;
    }
    return true;
  };
  return fits(dbn.transition) && fits(dbn.observation);
}

}  // namespace ipomdpc::ir
