// World diagnostics, rendered like the language's (syntax::render) for the same look.
#include "spbd/world/world_diagnostic.h"

#include <algorithm>

#include "spbd/syntax/diagnostic.h"

namespace spbd::world {

void WorldDiagnostics::error(std::string file, uint32_t offset, std::string message) {
  list_.push_back({WorldDiagnostic::Severity::Error, std::move(file), offset, std::move(message)});
}

void WorldDiagnostics::warning(std::string file, uint32_t offset, std::string message) {
  list_.push_back({WorldDiagnostic::Severity::Warning, std::move(file), offset, std::move(message)});
}

bool WorldDiagnostics::has_errors() const {
  return std::any_of(list_.begin(), list_.end(),
                     [](const WorldDiagnostic& d) { return d.severity == WorldDiagnostic::Severity::Error; });
}

std::string WorldDiagnostics::render() const {
  std::string out;
  for (const WorldDiagnostic& d : list_) {
    bool error = d.severity == WorldDiagnostic::Severity::Error;
    auto text = texts_.find(d.file);
    if (d.offset == WorldDiagnostic::kWholeFile || text == texts_.end()) {
      out += d.file + ": " + (error ? "error: " : "warning: ") + d.message + "\n";
      continue;
    }
    syntax::SourceText src(d.file, text->second);
    syntax::Diagnostic sd{error ? syntax::Severity::Error : syntax::Severity::Warning, d.offset, d.offset,
                          d.message, {}};
    out += syntax::render(sd, src);
  }
  return out;
}

}  // namespace spbd::world
