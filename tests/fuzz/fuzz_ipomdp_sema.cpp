// libFuzzer target: the .ipomdp middle end (resolve and check, size limit, lower, then
// ir::Validate as the driver does) on inputs that parse. The parser linked here is a copy built
// without coverage feedback (CMakeLists.txt), so inputs that only reach new parser paths add
// nothing and the corpus stays on models that reach sema; the parser itself is
// fuzz_ipomdp_parse's. Every parsed input either lowers to a model or gives one rendered error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "parse/ipomdp/parser.hpp"
#include "sema/lower.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ipomdpc;
  auto file = std::make_shared<diag::SourceFile>("fuzz.ipomdp", std::string(reinterpret_cast<const char*>(data), size));
  auto ast = parse::ipomdp::Parse(file);
  if (!ast) return 0;
  diag::Sink sink;
  sema::LowerOptions opts;
  // Lowering evaluates every rule at every state: a 1 MiB limit (a few thousand states) keeps
  // each input to milliseconds, and bigger models are rejected by the size check, fuzzed too.
  opts.max_memory = uint64_t{1} << 20;
  auto model = sema::Lower(*ast, opts, sink);
  if (!model) {
    if (diag::Render(model.error()).find("error: ") == std::string::npos) std::abort();
    return 0;
  }
  diag::Sink vsink;
  (void)ir::Validate(*model, {}, vsink);  // lowering may leave a row for Validate to reject
  return 0;
}
