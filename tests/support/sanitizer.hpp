#pragma once
// The sanitized build (scripts/sanitize: clang with AddressSanitizer and UndefinedBehaviorSanitizer
// at -O1) runs the compiler several times slower: 4x measured on the hardening checks' CPU times
// (the 10^12-state .ipomdp model: 0.11 -> 0.48 s), 5x on the point solvers within a time budget
// (pbvi on RockSample_4_4 reached 15.4 in the time the release build reaches 16.1 in 2 s). Every
// time bound or budget in a test is scaled by the larger factor there.

namespace ipomdpc::support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

inline constexpr double kSanitizerSlowdown = kSanitized ? 5.0 : 1.0;

}  // namespace ipomdpc::support
