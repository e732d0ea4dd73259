// libFuzzer target: Cassandra's .POMDP front end on arbitrary bytes. Any input must either give
// a model that passes ir::Validate (the parser's contract: it only returns valid models) or one
// rendered error with a location; no crash, no hang, no sanitizer report. Nothing else runs
// per input (no ModelHash), so the executions go to the parser.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "parse/cassandra/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ipomdpc;
  auto file = std::make_shared<diag::SourceFile>("fuzz.POMDP", std::string(reinterpret_cast<const char*>(data), size));
  diag::Sink sink;
  // As a user with --max-memory 1MB: a declared size past the limit must be a clear error before
  // anything is allocated. With 16 MiB, inputs like `states: 500000` still made half a million
  // state names each (ParseNames took a third of the time); 1 MiB keeps every input cheap, and
  // the size checks are fuzzed just the same.
  parse::CassandraOptions opts;
  opts.max_memory = uint64_t{1} << 20;
  auto model = parse::ParseCassandra(file, opts, sink);
  if (!model) {
    if (diag::Render(model.error()).find("error: ") == std::string::npos) std::abort();
    return 0;
  }
  diag::Sink vsink;
  ir::ValidateOptions v;
  if (!ir::Validate(*model, v, vsink)) std::abort();  // the parser must only return valid models
  return 0;
}
