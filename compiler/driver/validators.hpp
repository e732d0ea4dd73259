#pragma once
// CLI11 validators with messages for people: "--time-limit: must be >= 0, not -1" rather than a
// range to DBL_MAX, "must be a number, not 'abc'", "unknown solver 'sarsp'; did you mean
// 'sarsop'?" (diag::DidYouMean). Every numeric and every enumerated flag of the driver uses them.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace ipomdpc::driver {

/// A number > 0 (`integer`: and a whole number).
CLI::Validator Positive(bool integer = false);
/// A number >= 0 (`integer`: and a whole number).
CLI::Validator NonNegative(bool integer = false);
/// One of `names`; `what` names the kind in the message ("solver", "format").
CLI::Validator OneOf(const std::string& what, std::vector<std::string> names);
/// A -W flag: error, error=NAME or no-NAME with NAME one of diag::WarningNames().
CLI::Validator WarningFlag();

}  // namespace ipomdpc::driver
