#include "parse/pomdpx/xml_text.hpp"

#include <cctype>
#include <cstring>

namespace ipomdpc::parse::xml {

namespace {
bool Blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
}  // namespace

std::optional<std::pair<size_t, std::string>> Load(pugi::xml_document& doc, const std::string& text) {
  const pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (r) return std::nullopt;
  std::string what = r.description();
  if (!what.empty()) what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
  if (r.status == pugi::status_no_document_element)
    return std::make_pair(size_t{0}, std::string("malformed XML: no root element"));
  return std::make_pair(static_cast<size_t>(r.offset), "malformed XML: " + what);
}

std::optional<std::pair<size_t, std::string>> CheckOneRoot(const std::string& text, const pugi::xml_document& doc) {
  int roots = 0;
  for (pugi::xml_node c = doc.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element && ++roots == 2)
      return std::make_pair(At(text, c), "malformed XML: a second root element <" + std::string(c.name()) +
                                             "> (a document has one)");
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata)
      return std::make_pair(TextAt(text, c), std::string("malformed XML: text outside the root element"));
  }
  return std::nullopt;
}

size_t At(const std::string& text, const pugi::xml_node& n) {
  const ptrdiff_t o = n.offset_debug();
  if (o < 0) return kNoOffset;
  size_t off = static_cast<size_t>(o);
  if (n.type() == pugi::node_element && off > 0 && off <= text.size() && text[off - 1] == '<') --off;
  return off;
}

size_t AttrAt(const std::string& text, const pugi::xml_node& n, const char* name) {
  const size_t start = At(text, n);
  if (start == kNoOffset) return start;
  const size_t end = text.find('>', start);
  const size_t len = std::strlen(name);
  for (size_t p = text.find(name, start); p != std::string::npos && p < end; p = text.find(name, p + 1)) {
    size_t q = p + len;
    while (q < text.size() && Blank(text[q])) ++q;
    if (Blank(text[p - 1]) && q < text.size() && text[q] == '=') return p;
  }
  return start;
}

size_t TextAt(const std::string& text, const pugi::xml_node& e) {
  if (e.type() == pugi::node_pcdata || e.type() == pugi::node_cdata) {
    const std::string_view v = e.value();
    size_t skip = 0;
    while (skip < v.size() && Blank(v[skip])) ++skip;
    const size_t raw = e.offset_debug() < 0 ? kNoOffset : static_cast<size_t>(e.offset_debug());
    if (raw == kNoOffset) return raw;
    return raw + v.size() <= text.size() && text.compare(raw, v.size(), v) == 0 ? raw + skip : raw;
  }
  for (pugi::xml_node c = e.first_child(); c; c = c.next_sibling())
    if ((c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) && c.offset_debug() >= 0) {
      const std::string_view v = c.value();
      size_t skip = 0;
      while (skip < v.size() && Blank(v[skip])) ++skip;
      const size_t raw = static_cast<size_t>(c.offset_debug());
      return raw + v.size() <= text.size() && text.compare(raw, v.size(), v) == 0 ? raw + skip : raw;
    }
  return At(text, e);
}

std::vector<Token> Tokens(const std::string& text, const pugi::xml_node& e, pugi::xml_node* bad_child) {
  std::vector<Token> out;
  for (pugi::xml_node c = e.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element) {
      *bad_child = c;
      return out;
    }
    if (c.type() != pugi::node_pcdata && c.type() != pugi::node_cdata) continue;
    const std::string_view v = c.value();
    const size_t raw = c.offset_debug() < 0 ? kNoOffset : static_cast<size_t>(c.offset_debug());
    const bool exact = raw != kNoOffset && raw + v.size() <= text.size() && text.compare(raw, v.size(), v) == 0;
    size_t i = 0;
    while (i < v.size()) {
      while (i < v.size() && Blank(v[i])) ++i;
      if (i >= v.size()) break;
      size_t j = i;
      while (j < v.size() && !Blank(v[j])) ++j;
      out.push_back({v.substr(i, j - i), raw == kNoOffset ? At(text, e) : exact ? raw + i : raw});
      i = j;
    }
  }
  return out;
}

}  // namespace ipomdpc::parse::xml
