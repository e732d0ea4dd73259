// libFuzzer target: the .ipomdp parser alone (the PEGTL grammar and the parse tree -> ast::File
// conversion) on arbitrary bytes. Every input either parses or gives one rendered error with a
// location. Sema is left to fuzz_ipomdp_sema, so each execution costs one parse.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "parse/ipomdp/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ipomdpc;
  auto file = std::make_shared<diag::SourceFile>("fuzz.ipomdp", std::string(reinterpret_cast<const char*>(data), size));
  auto ast = parse::ipomdp::Parse(file);
  if (!ast) {
    const diag::Diagnostic& e = ast.error();
    if (!e.loc.valid() || e.loc.offset > size) std::abort();  // syntax errors point into the file
    if (diag::Render(e).find("error: ") == std::string::npos) std::abort();
  }
  return 0;
}
