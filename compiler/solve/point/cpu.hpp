#pragma once
// Run-time choice of the point solvers' vector kernels. A kernel with an AVX2 version compiles it
// with a target attribute beside the portable one and picks it once when the machine runs it;
// both give the same bits (each kernel says why), so results do not depend on the machine.

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define IPOMDPC_AVX2_KERNELS 1
#endif

namespace ipomdpc::solve::point {

/// True when the AVX2 kernels can run here (AVX2 and FMA).
inline bool CpuRunsAvx2() {
#ifdef IPOMDPC_AVX2_KERNELS
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace ipomdpc::solve::point
