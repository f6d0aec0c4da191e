// spbd fmt FILE...: print .task files in the canonical layout, check it, or rewrite in place.
#include <iostream>

#include "cli/commands.h"
#include "spbd/storage/files.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"

namespace spbd::cli {
namespace {

struct FmtOptions {
  std::vector<std::string> files;
  bool check = false;
  bool in_place = false;
};

// One file: 0 formatted (or already canonical), 1 would change / has syntax errors, 2 I/O.
int format_one(const std::string& path, const FmtOptions& o) {
  storage::ReadResult in = storage::read_file(path, syntax::kMaxTextBytes);
  if (!in.text) {
    std::cerr << "spbd fmt: " << in.error << "\n";
    return kExitUsage;
  }
  syntax::ParseResult parsed = syntax::parse(*in.text);
  std::optional<std::string> out = parsed.ok() ? syntax::format(*parsed.tree) : std::nullopt;
  if (!out) {
    std::cerr << syntax::render_all(parsed.diagnostics, syntax::SourceText(path, *in.text));
    std::cerr << "spbd fmt: " << path << ": not formatted, fix the errors first\n";
    return kExitDiagnostics;
  }
  bool changes = *out != *in.text;
  if (o.check) {
    if (changes) std::cout << path << ": would be reformatted\n";
    return changes ? kExitDiagnostics : kExitOk;
  }
  if (!o.in_place) {
    std::cout << *out;
    return kExitOk;
  }
  if (!changes) return kExitOk;
  std::string error = storage::save_atomically(path, *out);
  if (error.empty()) return kExitOk;
  std::cerr << "spbd fmt: " << error << "\n";
  return kExitUsage;
}

}  // namespace

Run add_fmt(CLI::App& app) {
  auto* cmd = app.add_subcommand("fmt", "Format .task files in spbd's canonical layout.");
  auto o = std::make_shared<FmtOptions>();
  cmd->add_option("files", o->files, "the .task files ('-' reads standard input)")->required();
  auto* check = cmd->add_flag("--check", o->check, "print the files that are not formatted; change nothing");
  cmd->add_flag("-i,--in-place", o->in_place, "rewrite the files in place (atomically)")->excludes(check);
  cmd->footer("Without --check or -i, prints the formatted text. Comments and blank lines are kept.\n"
              "Exit status: 0 done, 1 a file has syntax errors (or, with --check, would change),\n"
              "2 unreadable file or failed save.");
  return [o] {
    int status = kExitOk;
    for (const std::string& path : o->files) status = std::max(status, format_one(path, *o));
    return status;
  };
}

}  // namespace spbd::cli
