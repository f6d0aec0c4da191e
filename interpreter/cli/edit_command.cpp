// spbd edit FILE OP ARGS...: one intention-capture edit, applied to the file atomically.
#include <iostream>

#include "cli/commands.h"
#include "spbd/program/edit_json.h"
#include "spbd/storage/files.h"
#include "spbd/syntax/edit.h"
#include "spbd/syntax/parser.h"

namespace spbd::cli {
namespace {

struct EditOptions {
  std::string file;
  std::vector<std::string> words;
  std::string json;
  std::string undo_file;
  bool dry_run = false;
};

// The edit the words or --json describe; an error message if they describe none.
std::optional<syntax::Edit> read_edit(const EditOptions& o) {
  if (!o.json.empty()) {
    if (!o.words.empty()) {
      std::cerr << "spbd edit: give the edit either as words or with --json, not both\n";
      return std::nullopt;
    }
    program::EditFromJson j = program::edit_from_json(o.json);
    if (!j.edit) std::cerr << "spbd edit: " << j.error << "\n";
    return j.edit;
  }
  syntax::ParsedEdit p = syntax::parse_edit_command(o.words);
  if (!p.edit) std::cerr << "spbd edit: " << p.error << (p.error.back() == '\n' ? "" : "\n");
  return p.edit;
}

int refuse(const syntax::EditOutcome& out, const std::string& path, const std::string& text) {
  if (out.at_text) std::cerr << syntax::render(out.error, syntax::SourceText(path, text));
  else std::cerr << path << ": error: " << out.error.message << "\n";
  std::cerr << "spbd edit: " << path << " is unchanged\n";
  return kExitDiagnostics;
}

int run_edit(const EditOptions& o) {
  std::optional<syntax::Edit> edit = read_edit(o);
  if (!edit) return kExitUsage;
  if (o.file == "-" && !o.dry_run) {
    std::cerr << "spbd edit: standard input cannot be written back; use '-' with --dry-run, or name a file\n";
    return kExitUsage;
  }
  std::string name = o.file == "-" ? "<stdin>" : o.file;
  storage::ReadResult in = storage::read_file(o.file, syntax::kMaxTextBytes);
  if (!in.text) {
    std::cerr << "spbd edit: " << in.error << "\n";
    return kExitUsage;
  }
  syntax::EditOutcome out = syntax::apply_edit(*in.text, *edit);
  if (!out.ok()) return refuse(out, name, *in.text);
  const syntax::EditResult& r = *out.result;
  std::cout << name << ": " << r.summary << (o.dry_run ? " (not written: --dry-run)" : "") << "\n"
            << syntax::change_hunk(*in.text, r.change, name);
  if (o.dry_run) return kExitOk;
  if (std::string error = storage::save_atomically(o.file, r.text); !error.empty()) {
    std::cerr << "spbd edit: " << error << "\n";
    return kExitUsage;
  }
  if (o.undo_file.empty()) return kExitOk;
  std::string undo = program::edit_to_json(syntax::replace_edit(r.undo)) + "\n";
  if (std::string error = storage::save_atomically(o.undo_file, undo); !error.empty()) {
    std::cerr << "spbd edit: the edit was made, but its undo was not saved: " << error << "\n";
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace

Run add_edit(CLI::App& app) {
  auto* cmd = app.add_subcommand("edit", "Apply one intention-capture edit to a .task file.");
  auto o = std::make_shared<EditOptions>();
  cmd->add_option("file", o->file, "the .task file to edit ('-' reads standard input, with --dry-run)")->required();
  cmd->add_option("edit", o->words, "the edit: an operation and its arguments (below)");
  cmd->add_option("--json", o->json, "the edit as a JSON object, as the touch editor sends it");
  cmd->add_flag("-n,--dry-run", o->dry_run, "print what would change; write nothing");
  cmd->add_option("--undo-file", o->undo_file,
                  "after the edit, write its inverse here as JSON; spbd edit FILE --json \"$(cat F)\" undoes it");
  cmd->footer("Edits (STEP is a step's number in its task: 3, or 3.2 for the second step of the block\n"
              "that is step 3; ATOM a predicate as written, e.g. \"at(1.02, 0.00)\", or only its name):\n" +
              syntax::edit_command_help() +
              "Put '--' before the edit when an argument begins with '-'. JSON keys are the argument\n"
              "names: {\"op\": \"choose\", \"task\": \"demo_1\", \"step\": \"3\", \"atom\": \"at(1.02, 0.00)\"}\n"
              "(docs/editing.md). Only the text the edit must change changes; comments, blank lines and\n"
              "the layout elsewhere stay byte for byte.\n"
              "Exit status: 0 edited, 1 the edit does not apply (the file is unchanged), 2 bad usage,\n"
              "unreadable file or failed save.");
  return [o] { return run_edit(*o); };
}

}  // namespace spbd::cli
