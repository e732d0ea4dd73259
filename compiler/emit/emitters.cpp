#include "emit/emitters.hpp"

#include "emit/graph_emitters.hpp"
#include "emit/header_emitter.hpp"

namespace ipomdpc::emit {

const std::vector<Emitter>& Emitters() {
  static const std::vector<Emitter> table = {
      {Format::kCpp, "cpp", EmitCpp},
      {Format::kC, "c", EmitC},
      {Format::kJson, "json", EmitJson},
      {Format::kDot, "dot", EmitDot},
  };
  return table;
}

const Emitter& EmitterFor(Format format) {
  for (const Emitter& e : Emitters())
    if (e.format == format) return e;
  return Emitters().front();  // unreachable: every Format has a row
}

const Emitter* EmitterNamed(std::string_view name) {
  for (const Emitter& e : Emitters())
    if (name == e.name) return &e;
  return nullptr;
}

std::vector<std::string> FormatNames() {
  std::vector<std::string> names;
  for (const Emitter& e : Emitters()) names.push_back(e.name);
  return names;
}

}  // namespace ipomdpc::emit
