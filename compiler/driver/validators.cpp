#include "driver/validators.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "diag/diagnostic.hpp"

namespace ipomdpc::driver {
namespace {

// The check of Positive and NonNegative: "" when `text` is a number in range, else why not.
std::string CheckNumber(const std::string& text, bool integer, bool strict) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || std::isnan(x))
    return "'" + text + "' is not " + (integer ? "a whole number" : "a number");
  if (errno == ERANGE && std::isinf(x)) return "'" + text + "' is too large";
  if (integer && x != std::floor(x)) return "'" + text + "' is not a whole number";
  if (strict ? !(x > 0) : !(x >= 0)) return std::string("must be ") + (strict ? "> 0" : ">= 0") + ", not " + text;
  return "";
}

CLI::Validator NumberValidator(bool integer, bool strict) {
  return CLI::Validator([integer, strict](std::string& s) { return CheckNumber(s, integer, strict); },
                        strict ? "POSITIVE" : "NONNEGATIVE");
}

}  // namespace

CLI::Validator Positive(bool integer) { return NumberValidator(integer, true); }
CLI::Validator NonNegative(bool integer) { return NumberValidator(integer, false); }

CLI::Validator OneOf(const std::string& what, std::vector<std::string> names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
  return CLI::Validator(
      [what, names, list](std::string& s) -> std::string {
        for (const auto& n : names)
          if (s == n) return "";
        const std::string hint = diag::DidYouMean(s, names);
        return "unknown " + what + " '" + s + "'" + (hint.empty() ? "" : "; " + hint) + " (one of " + list + ")";
      },
      "{" + list + "}");
}

CLI::Validator WarningFlag() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s == "error") return "";
        std::string name;
        if (s.rfind("error=", 0) == 0) name = s.substr(6);
        else if (s.rfind("no-", 0) == 0) name = s.substr(3);
        else return "-W" + s + ": expected -Werror, -Werror=NAME or -Wno-NAME";
        const auto& names = diag::WarningNames();
        for (const auto& n : names)
          if (n == name) return "";
        const std::string hint = diag::DidYouMean(name, names);
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        return "no warning is named '" + name + "'" + (hint.empty() ? "" : "; " + hint) +
               " (the warnings: " + list + ")";
      },
      "FLAG");
}

}  // namespace ipomdpc::driver
