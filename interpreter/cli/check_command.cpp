// spbd check FILE...: parse and check .task files, print diagnostics.
#include <iostream>

#include "cli/commands.h"
#include "spbd/program/program.h"
#include "spbd/storage/files.h"
#include "spbd/syntax/parser.h"

namespace spbd::cli {

Run add_check(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Check .task files: syntax, tasks, calls, predicates.");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("files", *files, "the .task files to check ('-' reads standard input)")->required();
  cmd->footer("Prints each problem as file:line:col: error: message, with the line and a caret.\n"
              "Exit status: 0 no errors (warnings may be printed), 1 errors found, 2 unreadable file.");
  return [files] {
    int status = kExitOk;
    for (const std::string& path : *files) {
      storage::ReadResult in = storage::read_file(path, syntax::kMaxTextBytes);
      if (!in.text) {
        std::cerr << "spbd check: " << in.error << "\n";
        status = kExitUsage;
        continue;
      }
      program::CheckResult r = program::check_text(std::move(*in.text));
      syntax::SourceText src(path == "-" ? "<stdin>" : path, r.program.tree->text());
      std::cerr << syntax::render_all(r.diagnostics, src);
      if (!r.ok() && status == kExitOk) status = kExitDiagnostics;
    }
    return status;
  };
}

}  // namespace spbd::cli
