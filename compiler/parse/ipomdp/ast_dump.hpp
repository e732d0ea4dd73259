#pragma once
// The syntax tree's canonical text (--dump=ast): one line per declaration, in the order
// ast::File keeps them (by kind, then source order), nested cases indented, every expression
// fully parenthesized so the text shows how the parser grouped it. Numbers keep their source
// spelling (sema types `1` as an integer and `1.0` as a real).

#include <string>

#include "parse/ipomdp/ast.hpp"

namespace ipomdpc::parse::ipomdp {

std::string DumpAst(const ast::File& file);

}  // namespace ipomdpc::parse::ipomdp
