// The command form of the edits, shared by `spbd edit` and the REPL: a list of words.
#include <algorithm>
#include <charconv>
#include <vector>

#include "spbd/syntax/edit.h"

namespace spbd::syntax {
namespace {

// An operation's words after its name, and an example of it.
struct OpForm {
  EditOp op;
  std::string_view name;
  std::string_view args;
  std::string_view example;
  std::string_view what;
};

constexpr OpForm kForms[] = {
    {EditOp::Choose, "choose", "TASK STEP ATOM", "choose demo_1 3 \"at(1.02, 0.00)\"",
     "move a predicate from seen { } into the guard"},
    {EditOp::Unchoose, "unchoose", "TASK STEP ATOM", "unchoose demo_1 3 movedBy",
     "move a predicate from the guard back into seen { }"},
    {EditOp::Accept, "accept", "TASK STEP", "accept demo_1 3", "keep the guessed guard (drops 'guessed')"},
    {EditOp::SetArgs, "set_args", "TASK STEP ATOM ARGS", "set_args demo_1 1 movedBy \"1.0\"",
     "change a predicate's arguments"},
    {EditOp::Add, "add", "TASK STEP ATOM", "add demo_1 2 \"clear(front)\"",
     "add a predicate that was not observed to the guard"},
    {EditOp::Discard, "discard", "TASK STEP", "discard demo_1 4", "remove a step (a transition) and its line"},
    {EditOp::Insert, "insert", "TASK STEP TEXT", "insert demo_1 4 \"turn_left until turnedBy(90)\"",
     "insert a step so that it becomes step STEP"},
    {EditOp::SetBreak, "break", "TASK [STEP] GUARD", "break naive_tracking \"adjacent(front)\"",
     "set the break condition of a task (or of the block that is STEP)"},
    {EditOp::SetBreak, "break_not", "TASK [STEP] GUARD", "break_not patrol \"clear(front)\"",
     "set the break condition to the negation of GUARD"},
    {EditOp::RemoveBreak, "unbreak", "TASK [STEP] [GUARD]", "unbreak naive_tracking",
     "remove a break condition"},
    {EditOp::AddBranch, "branch", "TASK [STEP] GUARD STEP_TEXT", "branch patrol \"objectSpotted(intruder, center)\" chase",
     "add an 'on GUARD -> STEP_TEXT' branch"},
    {EditOp::RemoveBranch, "unbranch", "TASK [STEP] [GUARD]", "unbranch patrol", "remove a branch"},
    {EditOp::Combine, "combine", "and|or|loop NAME TASK...", "combine loop patrol patrol_step",
     "a new task NAME that runs the tasks in sequence, as a choice, or in a loop"},
    {EditOp::Parameterize, "param", "TASK STEP ATOM NAME [ARG]", "param square 1 movedBy side",
     "turn a literal argument into a parameter with that default"},
    {EditOp::Rename, "rename", "TASK NAME", "rename demo_1 go_to_door", "rename a task and every call of it"},
    {EditOp::Motor, "motor", "TASK STEP STATE", "motor demo_1 2 forward",
     "turn a goal step (achieve at(...)) into the motor state shown there, its goal into seen { }"},
    {EditOp::Replace, "replace", "OFFSET OLD NEW", "replace 120 \"1.0\" \"1.02\"",
     "replace the bytes OLD at OFFSET by NEW (what undo does)"},
};

const OpForm* form_named(std::string_view name) {
  for (const OpForm& f : kForms)
    if (f.name == name) return &f;
  return nullptr;
}

// "3", "3.2": a step path, not a guard (which begins with a letter, 'not' or '(').
bool is_step_path(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
}

bool parse_int(const std::string& s, int& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class CommandReader {
 public:
  CommandReader(const OpForm& form, std::vector<std::string> words) : form_(form), w_(std::move(words)) {}

  std::optional<Edit> read(std::string& error) {
    Edit e;
    e.op = form_.op;
    if (!fill(e)) {
      error = "usage: " + std::string(form_.name) + " " + std::string(form_.args) + "   (example: " +
              std::string(form_.example) + ")";
      return std::nullopt;
    }
    return e;
  }

 private:
  bool count(size_t lo, size_t hi) const { return w_.size() >= lo && w_.size() <= hi; }
  // TASK [STEP] then `rest` more words: the step is there when the second word is a path.
  bool task_and_body(Edit& e, size_t rest_lo, size_t rest_hi) {
    if (w_.empty()) return false;
    e.task = w_[0];
    size_t i = 1;
    if (w_.size() > 1 && is_step_path(w_[1])) e.step = w_[i++];
    size_t rest = w_.size() - i;
    if (rest < rest_lo || rest > rest_hi) return false;
    tail_ = i;
    return true;
  }

  bool fill(Edit& e) {
    switch (form_.op) {
      case EditOp::Choose: case EditOp::Unchoose: case EditOp::Add:
        if (!count(3, 3)) return false;
        e.task = w_[0], e.step = w_[1], e.atom = w_[2];
        return true;
      case EditOp::Accept: case EditOp::Discard:
        if (!count(2, 2)) return false;
        e.task = w_[0], e.step = w_[1];
        return true;
      case EditOp::SetArgs:
        if (!count(4, 4)) return false;
        e.task = w_[0], e.step = w_[1], e.atom = w_[2], e.args = w_[3];
        return true;
      case EditOp::Insert:
        if (!count(3, 3)) return false;
        e.task = w_[0], e.step = w_[1], e.text = w_[2];
        return true;
      case EditOp::SetBreak:
        if (!task_and_body(e, 1, 1)) return false;
        e.guard = w_[tail_];
        e.negate = form_.name == "break_not";
        return true;
      case EditOp::RemoveBreak: case EditOp::RemoveBranch:
        if (!task_and_body(e, 0, 1)) return false;
        if (tail_ < w_.size()) e.guard = w_[tail_];
        return true;
      case EditOp::AddBranch:
        if (!task_and_body(e, 2, 2)) return false;
        e.guard = w_[tail_], e.handler = w_[tail_ + 1];
        return true;
      case EditOp::Combine:
        if (w_.size() < 3) return false;
        e.how = w_[0], e.name = w_[1];
        e.tasks.assign(w_.begin() + 2, w_.end());
        return true;
      case EditOp::Parameterize:
        if (!count(4, 5)) return false;
        e.task = w_[0], e.step = w_[1], e.atom = w_[2], e.name = w_[3];
        return w_.size() == 4 || (parse_int(w_[4], e.arg) && e.arg > 0);
      case EditOp::Rename:
        if (!count(2, 2)) return false;
        e.task = w_[0], e.name = w_[1];
        return true;
      case EditOp::Motor:
        if (!count(3, 3)) return false;
        e.task = w_[0], e.step = w_[1], e.name = w_[2];
        return true;
      case EditOp::Replace: {
        int offset = 0;
        if (!count(3, 3) || !parse_int(w_[0], offset) || offset < 0) return false;
        e.offset = static_cast<uint32_t>(offset), e.old_text = w_[1], e.new_text = w_[2];
        return true;
      }
    }
    return false;
  }

  const OpForm& form_;
  std::vector<std::string> w_;
  size_t tail_ = 0;
};

}  // namespace

std::string_view edit_op_name(EditOp op) {
  for (const OpForm& f : kForms)
    if (f.op == op) return f.name;
  return "?";
}

std::optional<EditOp> edit_op_named(std::string_view name) {
  const OpForm* f = form_named(name);
  return f ? std::optional<EditOp>(f->op) : std::nullopt;
}

ParsedEdit parse_edit_command(const std::vector<std::string>& args) {
  ParsedEdit out;
  if (args.empty()) {
    out.error = "say which edit to make; the edits are:\n" + edit_command_help();
    return out;
  }
  const OpForm* f = form_named(args[0]);
  if (!f) {
    out.error = "unknown edit '" + args[0] + "'; the edits are:\n" + edit_command_help();
    return out;
  }
  out.edit = CommandReader(*f, {args.begin() + 1, args.end()}).read(out.error);
  return out;
}

namespace {

size_t line_begin(std::string_view s, size_t off) {
  size_t nl = off == 0 ? std::string_view::npos : s.rfind('\n', off - 1);
  return nl == std::string_view::npos ? 0 : nl + 1;
}
size_t after_line(std::string_view s, size_t off) {
  size_t nl = s.find('\n', off);
  return nl == std::string_view::npos ? s.size() : nl + 1;
}
bool whole_lines(std::string_view s) { return s.empty() || s.back() == '\n'; }

// The lines of `s`, without their line endings.
std::vector<std::string_view> split_lines(std::string_view s) {
  std::vector<std::string_view> out;
  while (!s.empty()) {
    size_t nl = s.find('\n');
    std::string_view line = s.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back(line);
    s = nl == std::string_view::npos ? std::string_view() : s.substr(nl + 1);
  }
  return out;
}

}  // namespace

std::string change_hunk(std::string_view before, const TextChange& c, std::string_view name) {
  // The whole lines the change touches, before and after it.
  size_t begin = line_begin(before, c.offset), end = c.offset + c.removed.size();
  bool lines_only = begin == c.offset && whole_lines(c.removed) && whole_lines(c.inserted);
  size_t stop = lines_only ? end : after_line(before, end);
  std::string old_text(before.substr(begin, stop - begin));
  std::string new_text = std::string(before.substr(begin, c.offset - begin)) + c.inserted +
                         std::string(before.substr(end, stop - end));
  std::vector<std::string_view> olds = split_lines(old_text), news = split_lines(new_text);
  // Lines the same at the top and the bottom are not part of the change (an inserted line
  // that begins like the line after it makes the byte-level change start mid-line).
  size_t line = 1 + static_cast<size_t>(std::count(before.begin(), before.begin() + static_cast<long>(begin), '\n'));
  size_t top = 0, bottom = 0;
  while (top < olds.size() && top < news.size() && olds[top] == news[top]) ++top;
  while (bottom < olds.size() - top && bottom < news.size() - top &&
         olds[olds.size() - 1 - bottom] == news[news.size() - 1 - bottom])
    ++bottom;
  olds = {olds.begin() + static_cast<long>(top), olds.end() - static_cast<long>(bottom)};
  news = {news.begin() + static_cast<long>(top), news.end() - static_cast<long>(bottom)};
  line += top;
  std::string body;
  for (size_t i = 0; i < olds.size() || i < news.size(); ++i) {
    bool paired = olds.size() == news.size();  // line for line: unchanged lines are context
    if (paired && olds[i] == news[i]) {
      body += " " + std::string(olds[i]) + "\n";
    } else if (paired) {
      body += "-" + std::string(olds[i]) + "\n+" + std::string(news[i]) + "\n";
    }
  }
  if (olds.size() != news.size()) {
    for (auto l : olds) body += "-" + std::string(l) + "\n";
    for (auto l : news) body += "+" + std::string(l) + "\n";
  }
  return "--- " + std::string(name) + "\n+++ " + std::string(name) + "\n@@ -" + std::to_string(line) + "," +
         std::to_string(olds.size()) + " +" + std::to_string(line) + "," + std::to_string(news.size()) + " @@\n" + body;
}

std::string edit_command_help() {
  std::string out;
  for (const OpForm& f : kForms) {
    out += "  " + std::string(f.name) + " " + std::string(f.args) + "\n      " + std::string(f.what) +
           "; e.g. " + std::string(f.example) + "\n";
  }
  return out;
}

}  // namespace spbd::syntax
