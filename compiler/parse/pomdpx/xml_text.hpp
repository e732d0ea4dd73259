#pragma once
// XML documents read with pugixml for the front ends and policy readers that take XML (POMDPX
// models, SARSOP .policy files): the library's byte offsets kept as offsets into the file, so
// diagnostics show `file:line:col` with the source line and a caret.

#include <cstddef>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ipomdpc::parse::xml {

constexpr size_t kNoOffset = ~size_t{0};

struct Token {
  std::string_view text;
  size_t offset;
};

/// Parses `text` as it is (no encoding conversion, so offsets are the file's). On malformed XML
/// returns the offset and the message ("malformed XML: ...").
std::optional<std::pair<size_t, std::string>> Load(pugi::xml_document& doc, const std::string& text);

/// A malformed document pugixml takes (it reads fragments): a second root element, or text
/// beside the root.
std::optional<std::pair<size_t, std::string>> CheckOneRoot(const std::string& text, const pugi::xml_document& doc);

/// An element's offset (its '<'), or a text node's.
size_t At(const std::string& text, const pugi::xml_node& n);
/// An attribute's offset inside its element's start tag (the element's when not found).
size_t AttrAt(const std::string& text, const pugi::xml_node& n, const char* name);
/// The offset of an element's first non-blank text (of a text node: its own).
size_t TextAt(const std::string& text, const pugi::xml_node& e);

/// The whitespace-separated tokens of an element's text, with their offsets in the file (exact
/// where the text stands in the file as it is, i.e. without entities or folded line ends).
/// A child element is an error: `*bad_child` is set to it and the tokens before it returned.
std::vector<Token> Tokens(const std::string& text, const pugi::xml_node& e, pugi::xml_node* bad_child);

}  // namespace ipomdpc::parse::xml
