#pragma once
// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014):
// the compiler's one small random generator. The same stream on every platform and standard
// library, unlike std::uniform_*_distribution; solvers derive every random choice from the root
// seed (--seed) through it.

#include <cstdint>

namespace ipomdpc::core {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : s_(seed) {}
  uint64_t Next() {
    uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1): the top 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Uniform in [0, n), as floor(Uniform() * n).
  int Below(int n) { return static_cast<int>(Uniform() * n); }

 private:
  uint64_t s_;
};

}  // namespace ipomdpc::core
