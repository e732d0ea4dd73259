#pragma once
// Every emitter in one table, as flatc registers its code generators with their flags
// (flatbuffers src/flatc_main.cpp): the --format name, the Format value, the function. The
// pipeline and `ipomdpc compile --format` look emitters up here, so adding one is a row in
// emitters.cpp and its Format value (docs/architecture.md).

#include <string>
#include <string_view>
#include <vector>

#include "diag/diagnostic.hpp"
#include "emit/artifact.hpp"

namespace ipomdpc::emit {

struct Emitter {
  Format format;
  const char* name;  ///< `--format NAME`, and the `format=` line of the input hash
  /// Text in, text out: emitters never open files (the driver writes them).
  diag::Expected<std::string> (*emit)(const Artifact&);
};

/// In `--help` order.
const std::vector<Emitter>& Emitters();
/// The emitter of a format (every Format value has one).
const Emitter& EmitterFor(Format format);
/// The emitter named `name`, or null.
const Emitter* EmitterNamed(std::string_view name);
/// The --format names, in `--help` order.
std::vector<std::string> FormatNames();

}  // namespace ipomdpc::emit
