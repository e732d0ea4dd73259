#include "diag/diagnostic.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace ipomdpc::diag {

std::pair<uint32_t, uint32_t> SourceFile::LineCol(size_t offset) const {
  offset = std::min(offset, text_.size());
  uint32_t line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text_[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<uint32_t>(offset - line_start + 1)};
}

std::string_view SourceFile::LineText(size_t offset) const {
  offset = std::min(offset, text_.size());
  size_t begin = 0;
  if (offset > 0) {
    size_t p = text_.rfind('\n', offset - 1);
    begin = p == std::string::npos ? 0 : p + 1;
  }
  size_t end = text_.find('\n', offset);
  if (end == std::string::npos) end = text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

Diagnostic Error(Location loc, std::string message) {
  return Diagnostic{Severity::kError, std::move(loc), std::move(message), {}, {}};
}
Diagnostic Error(std::string message) { return Error(Location{}, std::move(message)); }
Diagnostic Warning(Location loc, std::string name, std::string message) {
  return Diagnostic{Severity::kWarning, std::move(loc), std::move(message), std::move(name), {}};
}
Diagnostic Note(Location loc, std::string message) {
  return Diagnostic{Severity::kNote, std::move(loc), std::move(message), {}, {}};
}
Diagnostic UsageError(Location loc, std::string message) {
  Diagnostic d = Error(std::move(loc), std::move(message));
  d.usage = true;
  return d;
}
Diagnostic UsageError(std::string message) { return UsageError(Location{}, std::move(message)); }

const std::vector<std::string>& WarningNames() {
  // Every name a diag::Warning(loc, NAME, ...) of the compiler uses (diagnostic_test checks the
  // sources against this list).
  static const std::vector<std::string> names{
      "define-ignored",   "missing-rewards", "never-observed", "pomdpx-uniform-belief", "renormalized",
      "start-state-index", "unreachable-state", "unused-let",   "unused-parameter",      "zmdp-extension"};
  return names;
}

namespace {

const char* SeverityName(Severity s) {
  switch (s) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNote: return "note";
  }
  return "error";
}

// Replaces bytes that would garble a terminal (control characters, non-UTF-8 bytes are kept
// as-is only when printable ASCII) so a binary file's "line" prints safely.
std::string Printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c == '\t' || (c >= 0x20 && c < 0x7f)) out.push_back(static_cast<char>(c));
    else out.push_back('?');
  }
  return out;
}

void RenderOne(const Diagnostic& d, std::string& out) {
  if (d.loc.valid()) {
    auto [line, col] = d.loc.file->LineCol(d.loc.offset);
    out += d.loc.file->name() + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
  } else {
    out += "ipomdpc: ";
  }
  out += SeverityName(d.severity);
  out += ": ";
  out += d.message;
  if (!d.warning_name.empty()) out += " [-W" + d.warning_name + "]";
  out += "\n";
  if (!d.loc.valid()) return;
  std::string_view text = d.loc.file->LineText(d.loc.offset);
  auto col = d.loc.file->LineCol(d.loc.offset).second;
  size_t caret = col - 1;
  // Cut very long lines to a window around the caret.
  constexpr size_t kWidth = 120;
  size_t begin = 0;
  std::string prefix, suffix;
  if (text.size() > kWidth) {
    begin = caret > kWidth / 2 ? caret - kWidth / 2 : 0;
    if (begin > 0) prefix = "...";
    if (begin + kWidth < text.size()) suffix = "...";
    text = text.substr(begin, kWidth);
  }
  out += prefix + Printable(text) + suffix + "\n";
  std::string pad = prefix.empty() ? "" : "   ";
  for (size_t i = begin; i < caret && i - begin < text.size(); ++i)
    pad += text[i - begin] == '\t' ? '\t' : ' ';
  out += pad + "^\n";
}

}  // namespace

std::string Render(const Diagnostic& d) {
  std::string out;
  RenderOne(d, out);
  for (const Diagnostic& n : d.notes) RenderOne(n, out);
  return out;
}

std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  // Optimal string alignment: Levenshtein plus the transposition of two adjacent characters
  // ("hlep" -> "help" is one edit), over three rows of the table.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<size_t> before(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          row[j] = std::min(row[j], before[j - 2] + 1);
      }
      std::swap(before, prev);
      std::swap(prev, row);
    }
    return prev[b.size()];
  };
  size_t limit = std::max<size_t>(1, name.size() / 3);
  const std::string* best = nullptr;
  size_t best_d = limit + 1;
  for (const std::string& c : candidates) {
    if (c.size() > name.size() + limit || name.size() > c.size() + limit) continue;
    size_t dd = distance(name, c);
    if (dd < best_d) {
      best_d = dd;
      best = &c;
    }
  }
  return best ? "did you mean '" + *best + "'?" : std::string();
}

void Sink::Report(Diagnostic d) {
  if (d.severity == Severity::kWarning) {
    if (std::find(ignored_.begin(), ignored_.end(), d.warning_name) != ignored_.end()) return;
    if (all_errors_ || std::find(errors_for_.begin(), errors_for_.end(), d.warning_name) != errors_for_.end())
      d.severity = Severity::kError;
  }
  diags_.push_back(std::move(d));
}

bool Sink::has_errors() const {
  return std::any_of(diags_.begin(), diags_.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

Expected<std::shared_ptr<const SourceFile>> ReadSourceFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Error("cannot open '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return Error("cannot read '" + path + "': it is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Error("cannot open '" + path + "': " + std::strerror(errno));
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return Error("cannot read '" + path + "'");
  return std::make_shared<const SourceFile>(path, std::move(text));
}

std::optional<Diagnostic> CheckWritable(const std::string& path, const std::string& what) {
  const auto fail = [&](const std::string& why) { return Error(what + " " + path + ": " + why); };
  if (path.empty()) return fail("empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return fail("is a directory");
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0) return fail("directory '" + dir + "' does not exist");
  if (!S_ISDIR(st.st_mode)) return fail("'" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return fail("directory '" + dir + "' is not writable");
  return std::nullopt;
}

std::optional<Diagnostic> WriteFileAtomically(const std::string& path, std::string_view content) {
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      if (ss.str() == content) return std::nullopt;
    }
  }
  std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return Error("cannot write '" + path + "': " + std::strerror(errno));
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Error("cannot write '" + path + "': " + std::strerror(errno));
  }
  return std::nullopt;
}

}  // namespace ipomdpc::diag
