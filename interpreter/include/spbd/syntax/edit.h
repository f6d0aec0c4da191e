// Intention-capture edits: operations on the lossless tree that change only the text they
// must (comments, blank lines and layout elsewhere stay byte for byte), each returning the
// change it made and its inverse, so that undo restores the bytes exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"

namespace spbd::syntax {

// docs/editing.md has an example of each.
enum class EditOp {
  Choose,        // move `atom` from the step's seen { } into its guard (adding 'until')
  Unchoose,      // move `atom` from the step's guard back into seen { }
  Accept,        // keep the guessed guard: drop 'guessed'
  SetArgs,       // give `atom` (in the guard, seen or an achieve's goal) the arguments `args`
  Add,           // add `atom`, a predicate that was not observed, to the guard
  Discard,       // remove the step and its line
  Insert,        // insert `text` (one step) so that it becomes step `step`
  SetBreak,      // set the body's 'break when guard' (or 'break when not guard': negate)
  RemoveBreak,   // remove the body's break condition (the one whose guard is `guard`)
  AddBranch,     // add 'on guard -> handler' to the body
  RemoveBranch,  // remove the branch whose guard is `guard` (or the only one)
  Combine,       // a new task `name` of the `tasks` in 'and', 'or' or 'loop' (`how`)
  Parameterize,  // turn a literal argument of `atom` (an atom, a command, a task call) into parameter `name` with that default
  Rename,        // rename the task to `name`, and every call of it
  Motor,         // turn the goal step 'achieve G' into the motor step `name` (forward, ...), G into its seen { }
  Replace,       // a raw text change (offset, old, new): what undo applies
};

// The name of an operation in the command and JSON forms ("choose", "set_args", ...).
std::string_view edit_op_name(EditOp op);
std::optional<EditOp> edit_op_named(std::string_view name);

// One operation and its arguments. A step is addressed by its task and its path: "3" is
// the task's third step, "3.2" the second step of the block that is the third step (only
// steps count, not breaks or branches). An empty path (for breaks and branches) means
// the task's own body. Atoms are written as in the text: "at(1.02, 0.00)"; numbers match
// by value, and a bare name ("at") matches the one atom of that name.
struct Edit {
  EditOp op = EditOp::Choose;
  std::string task;
  std::string step;
  std::string atom;
  std::string args;     // SetArgs: "1.0, 0.0" or "at(1.0, 0.0)"
  std::string text;     // Insert: the step's text
  std::string guard;    // SetBreak, RemoveBreak, AddBranch, RemoveBranch
  bool negate = false;  // SetBreak: break when not (guard)
  std::string handler;  // AddBranch: the step after '->'
  std::string name;     // Combine: the new task; Parameterize: the parameter; Rename: the new name;
                        // Motor: the motor state
  std::string how;      // Combine: "and", "or" or "loop"
  std::vector<std::string> tasks;  // Combine
  int arg = 0;          // Parameterize: which argument (1-based); 0: the atom's only literal
  uint32_t offset = 0;  // Replace: where `old` stands
  std::string old_text, new_text;  // Replace
};

// A change of the text: at `offset`, the bytes `removed` became `inserted`.
struct TextChange {
  uint32_t offset = 0;
  std::string removed;
  std::string inserted;
  // The change that undoes this one.
  TextChange inverse() const { return {offset, inserted, removed}; }
};

struct EditResult {
  std::string text;    // the whole new text
  TextChange change;   // the smallest single change from the old text to `text`
  TextChange undo;     // applied to `text`, gives back the old text byte for byte
  std::string summary; // one line for people: "step 3 of 'demo_1': chose at(1.02, 0.00)"
};

// An edit either applies, or says why not. When `at_text`, the error's offsets point at
// the text at fault (render it as file:line:col with a caret); else the edit itself is
// wrong (no such task, a malformed atom) and the offsets mean nothing.
struct EditOutcome {
  std::optional<EditResult> result;
  Diagnostic error;
  bool at_text = false;
  bool ok() const { return result.has_value(); }
};

// Applies one edit to `text`. Text with syntax errors is refused with its first
// diagnostic; every result parses without errors (else the edit is refused).
EditOutcome apply_edit(std::string_view text, const Edit& edit);

// Applies a raw change (an undo); refused unless the text holds `removed` at `offset`.
EditOutcome apply_change(std::string_view text, const TextChange& change);

// The edit as an Edit::Replace, so that an undo can travel as an edit.
Edit replace_edit(const TextChange& change);

// What a change did, for people: a unified-diff-like hunk of the lines it touched in
// `before` ("@@ -3,1 +3,1 @@", then "-old" and "+new" lines), headed by `name`.
std::string change_hunk(std::string_view before, const TextChange& change, std::string_view name);

// The command form shared by the CLI and the REPL: the words after "edit FILE", e.g.
// {"choose", "demo_1", "3", "at(1.02, 0.00)"}. On a mistake, `error` says what the
// operation wants.
struct ParsedEdit {
  std::optional<Edit> edit;
  std::string error;
};
ParsedEdit parse_edit_command(const std::vector<std::string>& args);

// One line per operation: its command form and an example (for --help and the REPL).
std::string edit_command_help();

}  // namespace spbd::syntax
