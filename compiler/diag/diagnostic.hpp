#pragma once
// Diagnostics in the compiler convention:
//   file:line:col: error: message
//   <the source line>
//        ^
// Every stage reports through these types; exceptions never cross a stage boundary.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ipomdpc::diag {

/// A source text with its name, kept alive by every location that points into it.
class SourceFile {
 public:
  SourceFile(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {}
  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  /// 1-based line and column (in bytes) of a byte offset; computed on demand (errors are rare).
  std::pair<uint32_t, uint32_t> LineCol(size_t offset) const;
  /// The text of the line holding `offset`, without its line terminator.
  std::string_view LineText(size_t offset) const;

 private:
  std::string name_;
  std::string text_;
};

/// A point in a source file. `file` may be null for diagnostics with no location.
struct Location {
  std::shared_ptr<const SourceFile> file;
  size_t offset = 0;
  bool valid() const { return file != nullptr; }
};

enum class Severity { kError, kWarning, kNote };

struct Diagnostic {
  Severity severity = Severity::kError;
  Location loc;
  std::string message;
  /// Warnings have names ("unreachable-state") so they can be silenced or made errors.
  std::string warning_name;
  /// Further diagnostics attached to this one ("note: previously defined here").
  std::vector<Diagnostic> notes;
  /// The command line is wrong, not the model (a bad -D value, an unknown --safe-action): the
  /// driver exits with its usage status (2).
  bool usage = false;
};

Diagnostic Error(Location loc, std::string message);
Diagnostic Error(std::string message);  // no location: "ipomdpc: error: ..."
Diagnostic Warning(Location loc, std::string name, std::string message);
Diagnostic Note(Location loc, std::string message);
/// An error in the command line (Diagnostic::usage set).
Diagnostic UsageError(Location loc, std::string message);
Diagnostic UsageError(std::string message);

/// The name of every named warning (-Wno-NAME, -Werror=NAME), sorted.
const std::vector<std::string>& WarningNames();

/// Renders one diagnostic (and its notes) with source line and caret. Lines longer than
/// 120 columns are cut around the caret. Tabs in the prefix are kept so the caret lines up.
std::string Render(const Diagnostic& d);

/// "did you mean 'x'?" for an unknown name, or empty when nothing is close enough: edit distance
/// (insertions, deletions, substitutions and transpositions of adjacent characters: optimal
/// string alignment) at most max(1, len/3), as ninja's SpellcheckString. Every "did you mean"
/// of the compiler and the command line comes from here.
std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates);

/// A result that is either a value or an error diagnostic. [[nodiscard]] so it can't be ignored.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  Expected(Diagnostic error) : v_(std::move(error)) {}  // NOLINT
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Diagnostic& error() const { return std::get<1>(v_); }
  Diagnostic&& take_error() { return std::get<1>(std::move(v_)); }

 private:
  std::variant<T, Diagnostic> v_;
};

/// Collects warnings (and errors, when a stage reports more than one) in the order they arise.
/// A warning named in `errors_for` becomes an error (-Werror=name); in `ignored` it is dropped.
class Sink {
 public:
  void Report(Diagnostic d);
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }
  bool has_errors() const;
  void IgnoreWarning(std::string name) { ignored_.push_back(std::move(name)); }
  void PromoteWarning(std::string name) { errors_for_.push_back(std::move(name)); }
  void PromoteAllWarnings() { all_errors_ = true; }

 private:
  std::vector<Diagnostic> diags_;
  std::vector<std::string> ignored_;
  std::vector<std::string> errors_for_;
  bool all_errors_ = false;
};

/// Reads a whole file. Errors (missing, unreadable, a directory) come back as a diagnostic.
Expected<std::shared_ptr<const SourceFile>> ReadSourceFile(const std::string& path);

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file. Does nothing when the file already has this content.
std::optional<Diagnostic> WriteFileAtomically(const std::string& path, std::string_view content);

/// Checks, before any work, that WriteFileAtomically(path, ...) can succeed: the folder exists,
/// is a folder and is writable, and `path` is not a folder. `what` names the option in the
/// message ("-o").
std::optional<Diagnostic> CheckWritable(const std::string& path, const std::string& what);

}  // namespace ipomdpc::diag
