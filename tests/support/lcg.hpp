#pragma once
// A fixed pseudo-random generator for the tests that draw their cases: the same cases on every
// machine and standard library (std::uniform_*_distribution is not specified to the bit).

#include <cstdint>

namespace ipomdpc::testing {

struct Lcg {
  uint64_t x = 7;
  /// Uniform in [0, 1).
  double Uniform() {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  }
  /// Uniform in 0 .. n - 1.
  int Below(int n) { return static_cast<int>(Uniform() * n); }
};

}  // namespace ipomdpc::testing
