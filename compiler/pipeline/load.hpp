#pragma once
// The first stages for every command: a model file read, parsed, checked and validated into the
// IR, with the dump hook after parsing (--dump=ast, .ipomdp only) and after validation
// (--dump=ir). The front end is chosen by the extension: `.pomdp`/`.POMDP` (any case) is
// Cassandra's format, streamed (parse/cassandra: it builds the IR directly and validates it);
// `.pomdpx` APPL's factored XML (parse/pomdpx: flattened into the same IR, validated);
// `.ipomdp` our language (parse/ipomdp -> ast::File -> sema: resolve, lower, validate). Either
// way a row that fails validation points at the source that defined it.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "pipeline/pipeline.hpp"

namespace ipomdpc::pipeline {

struct LoadOptions {
  double tolerance = 1e-5;   ///< probability rows must sum to 1 within this (pomdp-solve's 1e-5)
  bool renormalize = false;  ///< rescale rows off by at most 1e-2, with a warning per row
  /// `-D name=value` definitions for the .ipomdp language (ignored by .POMDP files).
  std::vector<std::pair<std::string, std::string>> defines;
  /// `-W` flags, as gcc's: "error" (every warning is an error), "error=NAME", "no-NAME".
  std::vector<std::string> warning_flags;
  /// --max-memory: a model whose declared sizes need more fails before allocating (0: 80% of RAM).
  uint64_t max_memory = 0;
};

/// Reads, checks and validates a model. Warnings go to `sink`; the first error comes back. When
/// `dumps` ends the run after parsing or validation, the model is returned all the same (empty
/// after --dump=ast alone).
diag::Expected<ir::Model> LoadModel(const std::string& path, const LoadOptions& opts, diag::Sink& sink,
                                    const Dumps& dumps = {});

}  // namespace ipomdpc::pipeline
