#pragma once
// A sweep's grid: named dimensions, each a list of values as text, and their Cartesian product.
// `name=v1,v2,...` lists the values; `name=lo:hi:n` is n evenly spaced values from lo to hi (both
// included), written in shortest round-trip form. Points are numbered with the last dimension
// varying fastest, so a grid's numbering (and every file written from it) is the same on every
// run and machine.

#include <cstddef>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"

namespace ipomdpc::sweep {

struct Dimension {
  std::string name;
  std::vector<std::string> values;
};

/// Parses one `name=v1,v2,...` or `name=lo:hi:n` (n >= 1; n = 1 is lo alone). Errors name the
/// spec: an empty name or value, a range whose ends are not numbers, n not a positive integer.
diag::Expected<Dimension> ParseDimension(const std::string& spec);

struct Grid {
  std::vector<Dimension> dims;

  /// Points in the product (1 for no dimension: a single run).
  size_t size() const;
  /// The values of point i, one per dimension.
  std::vector<std::string> Values(size_t point) const;
  /// "name=value name=value ...": the point's identity in a journal and in messages.
  std::string Key(size_t point) const;
  /// Every point's key, in order.
  std::vector<std::string> Keys() const;
};

/// A grid from the specs in order; a name given twice is an error.
diag::Expected<Grid> ParseGrid(const std::vector<std::string>& specs);

}  // namespace ipomdpc::sweep
