// ipomdp runtime configuration. Every macro the runtime reads is listed here, one line each.
// Define them on the command line or in an optional profile header "ipomdp_profile.h" found on
// the include path (as ETL's etl_profile.h); this header includes it first when it exists.
#ifndef IPOMDP_CONFIG_HPP_INCLUDED
#define IPOMDP_CONFIG_HPP_INCLUDED

// IPOMDP_NO_PROFILE         - define to skip looking for "ipomdp_profile.h".
// IPOMDP_NO_TABLE_CHECK     - define to skip the compile-time check of every generated table
//                             entry (for very large tables that exceed constexpr step limits).
// IPOMDP_FALLBACK_KEEP_ACTION - define to make a failed step (an out-of-range observation; in the
//                             belief runtime also one of probability 0) return the current action
//                             instead of the policy's safe action (node or belief kept either way).
// IPOMDP_NO_FLOAT           - define on targets without floating point: the belief runtime then
//                             only accepts fixed-point tables.

#if !defined(IPOMDP_NO_PROFILE) && defined(__has_include)
#if __has_include("ipomdp_profile.h")
#include "ipomdp_profile.h"
#endif
#endif

#endif  // IPOMDP_CONFIG_HPP_INCLUDED
