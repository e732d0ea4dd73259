#include "driver/load.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "driver/commands.hpp"
#include "parse/cassandra/parser.hpp"
#include "parse/pomdpx/reader.hpp"
#include "sema/lower.hpp"

namespace ipomdpc::driver {

namespace {
std::string LowerExtension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

namespace {
diag::Expected<ir::Model> LoadByExtension(const std::string& path, const LoadOptions& opts, diag::Sink& sink);
}  // namespace

diag::Expected<ir::Model> LoadModel(const std::string& path, const LoadOptions& opts, diag::Sink& sink) {
  for (const std::string& w : opts.warning_flags) {
    if (w == "error") sink.PromoteAllWarnings();
    else if (w.rfind("error=", 0) == 0 && w.size() > 6) sink.PromoteWarning(w.substr(6));
    else if (w.rfind("no-", 0) == 0 && w.size() > 3) sink.IgnoreWarning(w.substr(3));
    else return diag::Error("-W" + w + ": expected -Werror, -Werror=NAME or -Wno-NAME");
  }
  auto model = LoadByExtension(path, opts, sink);
  if (model && sink.has_errors())  // warnings made errors; they are in the sink already
    return diag::Error("'" + path + "': warnings are treated as errors (-Werror)");
  return model;
}

namespace {
diag::Expected<ir::Model> LoadByExtension(const std::string& path, const LoadOptions& opts, diag::Sink& sink) {
  const std::string ext = LowerExtension(path);
  if (ext == "pomdp") {
    parse::CassandraOptions c;
    c.tolerance = opts.tolerance;
    c.renormalize = opts.renormalize;
    c.max_memory = opts.max_memory;
    return parse::ParseCassandraFile(path, c, sink);
  }
  if (ext == "pomdpx") {
    parse::PomdpxOptions x;
    x.tolerance = opts.tolerance;
    x.renormalize = opts.renormalize;
    x.max_memory = opts.max_memory;
    return parse::ParsePomdpxFile(path, x, sink);
  }
  if (ext == "ipomdp") {  // the language: parse/ipomdp -> sema (checks, lowering)
    sema::LowerOptions l;
    for (const auto& [name, value] : opts.defines) l.defines.push_back({name, value});
    l.max_memory = opts.max_memory;
    auto model = sema::LoadIpomdpFile(path, l, sink);
    if (!model) return model;
    ir::ValidateOptions v;
    v.tolerance = opts.tolerance;
    v.renormalize_tolerance = opts.renormalize ? 1e-2 : 0.0;
    diag::Sink vsink;
    bool ok = ir::Validate(*model, v, vsink);
    for (const auto& d : vsink.diagnostics())
      if (d.severity != diag::Severity::kError) sink.Report(d);
    for (const auto& d : vsink.diagnostics())
      if (d.severity == diag::Severity::kError) return d;
    if (!ok) return diag::Error("'" + path + "' failed validation");
    return model;
  }
  return diag::Error("cannot read '" + path + "': unknown model format '." + ext +
                     "' (expected .pomdp/.POMDP, .pomdpx or .ipomdp)");
}
}  // namespace

void AddModelOptions(CLI::App* cmd, LoadOptions& opts) {
  cmd->add_option("--tolerance", opts.tolerance, "How far a probability row may be from summing to 1")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--renormalize", opts.renormalize,
                "Rescale rows that are off by at most 1e-2 (warning per row) instead of failing");
  cmd->add_option_function<std::vector<std::string>>(
         "-D,--define",
         [&opts](const std::vector<std::string>& defs) {
           for (const auto& d : defs) {
             auto eq = d.find('=');
             if (eq == std::string::npos || eq == 0)
               throw CLI::ValidationError("-D", "expected name=value, got '" + d + "'");
             opts.defines.emplace_back(d.substr(0, eq), d.substr(eq + 1));
           }
         },
         "Define a model parameter (.ipomdp): -D name=value")
      ->type_name("NAME=VALUE");
  cmd->add_option("--max-memory", opts.max_memory,
                  "Fail before allocating when the model's declared sizes need more memory than this (e.g. 4GB; "
                  "default: 80% of RAM)")
      ->transform(CLI::AsSizeValue(false))
      ->type_name("SIZE");
  cmd->add_option("-W", opts.warning_flags,
                  "-Werror: warnings are errors; -Werror=NAME: this one (e.g. unreachable-state); -Wno-NAME: silence it")
      ->type_name("FLAG");
}

void PrintDiagnostics(const diag::Sink& sink) {
  for (const auto& d : sink.diagnostics()) std::fputs(diag::Render(d).c_str(), stderr);
}

int ReportError(const diag::Diagnostic& d) {
  std::fputs(diag::Render(d).c_str(), stderr);
  return kExitBadModel;
}

}  // namespace ipomdpc::driver
