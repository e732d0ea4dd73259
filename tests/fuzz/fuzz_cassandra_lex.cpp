// libFuzzer target: the .POMDP tokenizer alone, in both of its modes. The token stream of the
// text in memory (what ParseCassandra reads) must equal, token for token, the stream of the same
// bytes read through a FILE* in 4 KiB chunks (ParseCassandraFile's streaming mode, whose window
// refills and long-token growth no other target reaches); every token's text must be the input
// bytes at its offset, offsets must increase, and each kind must match its text.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "parse/cassandra/lexer.hpp"

namespace {
using ipomdpc::parse::cassandra::Lexer;
using ipomdpc::parse::cassandra::Tok;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// The kind agrees with the text (the scanner's rules, restated).
bool KindMatches(Tok kind, std::string_view t) {
  switch (kind) {
    case Tok::kColon: return t == ":";
    case Tok::kStar: return t == "*";
    case Tok::kPlus: return t == "+";
    case Tok::kMinus: return t == "-";
    case Tok::kInt:
      for (char c : t)
        if (!IsDigit(c)) return false;
      return !t.empty();
    case Tok::kReal: return !t.empty() && IsDigit(t[0]);
    case Tok::kIdent: return !t.empty() && IsAlpha(t[0]);
    case Tok::kBad: return t.size() == 1;
    case Tok::kEnd: return t.empty();
  }
  return false;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // fmemopen takes a non-const buffer but never writes to it in "r" mode.
  std::FILE* f = size > 0 ? fmemopen(const_cast<uint8_t*>(data), size, "r") : nullptr;
  Lexer mem(text);
  std::optional<Lexer> stream;
  if (f) stream.emplace(f, 4096);
  uint64_t last_end = 0;
  for (;;) {
    const auto& a = mem.Next();
    if (a.kind != Tok::kEnd) {
      if (a.offset < last_end || a.offset + a.text.size() > size) std::abort();
      if (text.substr(a.offset, a.text.size()) != a.text) std::abort();
      last_end = a.offset + a.text.size();
    }
    if (!KindMatches(a.kind, a.text)) std::abort();
    if (f) {
      const auto& b = stream->Next();
      if (b.kind != a.kind || b.offset != a.offset || b.text != a.text) std::abort();
    }
    if (a.kind == Tok::kEnd) break;
  }
  if (f) {
    if (stream->read_error()) std::abort();
    std::fclose(f);
  }
  return 0;
}
