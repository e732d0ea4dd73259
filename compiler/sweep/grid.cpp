#include "sweep/grid.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <set>

namespace ipomdpc::sweep {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t from = 0;
  for (size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      parts.push_back(s.substr(from, i - from));
      from = i + 1;
    }
  }
  return parts;
}

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

// Shortest round-trip text of a double ("0.5", "1", "1e-06").
std::string Shortest(double v) {
  if (v == 0) v = 0;  // -0 -> 0
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : fmt::format("{}", v);
}

}  // namespace

diag::Expected<Dimension> ParseDimension(const std::string& spec) {
  const size_t eq = spec.find('=');
  const auto bad = [&](const std::string& why) {
    return diag::Error(fmt::format("bad sweep dimension '{}': {} (expected NAME=V1,V2,... or NAME=LO:HI:N)", spec, why));
  };
  if (eq == std::string::npos) return bad("no '='");
  Dimension d;
  d.name = spec.substr(0, eq);
  if (d.name.empty()) return bad("empty name");
  const std::string rest = spec.substr(eq + 1);
  if (rest.empty()) return bad("no values");
  const std::vector<std::string> range = Split(rest, ':');
  if (range.size() == 3 && rest.find(',') == std::string::npos) {
    double lo = 0, hi = 0, n = 0;
    if (!ParseNumber(range[0], &lo) || !ParseNumber(range[1], &hi))
      return bad(fmt::format("range ends '{}' and '{}' must be numbers", range[0], range[1]));
    if (!ParseNumber(range[2], &n) || n < 1 || n != std::floor(n) || n > 1e6)
      return bad(fmt::format("the count '{}' must be a positive integer", range[2]));
    const int count = static_cast<int>(n);
    for (int i = 0; i < count; ++i) {
      // The ends exactly as given; the inner points by interpolation.
      if (i == 0) d.values.push_back(Shortest(lo));
      else if (i == count - 1) d.values.push_back(Shortest(hi));
      else  // to 12 significant digits, so that 0:0.3:4 gives 0.1, not 0.09999999999999999
        d.values.push_back(Shortest(std::stod(fmt::format("{:.12g}", lo + (hi - lo) * i / (count - 1)))));
    }
    return d;
  }
  if (range.size() != 1) return bad("a range has three parts, LO:HI:N");
  for (const std::string& v : Split(rest, ',')) {
    if (v.empty()) return bad("empty value");
    d.values.push_back(v);
  }
  return d;
}

size_t Grid::size() const {
  size_t n = 1;
  for (const Dimension& d : dims) n *= d.values.size();
  return n;
}

std::vector<std::string> Grid::Values(size_t point) const {
  std::vector<std::string> v(dims.size());
  for (size_t k = dims.size(); k-- > 0;) {
    const size_t n = dims[k].values.size();
    v[k] = dims[k].values[point % n];
    point /= n;
  }
  return v;
}

std::string Grid::Key(size_t point) const {
  const std::vector<std::string> v = Values(point);
  std::string key;
  for (size_t k = 0; k < dims.size(); ++k) key += (k ? " " : "") + dims[k].name + "=" + v[k];
  return key;
}

std::vector<std::string> Grid::Keys() const {
  std::vector<std::string> keys(size());
  for (size_t i = 0; i < keys.size(); ++i) keys[i] = Key(i);
  return keys;
}

diag::Expected<Grid> ParseGrid(const std::vector<std::string>& specs) {
  Grid g;
  std::set<std::string> names;
  for (const std::string& s : specs) {
    auto d = ParseDimension(s);
    if (!d) return d.error();
    if (!names.insert(d->name).second)
      return diag::Error(fmt::format("sweep dimension '{}' is given twice", d->name));
    g.dims.push_back(std::move(*d));
  }
  if (g.size() > 10'000'000) return diag::Error(fmt::format("the sweep grid has {} points (at most 10^7)", g.size()));
  return g;
}

}  // namespace ipomdpc::sweep
