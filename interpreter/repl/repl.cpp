// The REPL's commands: the words typed, checked with errors at their columns, turned
// into session calls. Lines that begin a task are gathered until their braces close.
#include "spbd/repl/repl.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "spbd/syntax/edit.h"

namespace spbd::repl {

namespace {

struct Command {
  const char* name;
  const char* usage;
  const char* example;
  const char* what;
};

// In the order help lists them.
constexpr Command kCommands[] = {
    {"help", "help", "help", "this list"},
    {"load", "load FILE", "load examples/t05_square.task", "read a .task file (its tasks replace the session's)"},
    {"open", "open FILE", "open my_tasks.task", "load the file, or begin it new if it is not there yet (save writes it)"},
    {"save", "save [FILE]", "save my_tasks.task", "write the tasks, exactly as typed, to the file (atomically)"},
    {"check", "check", "check", "report the tasks' errors and warnings"},
    {"fmt", "fmt", "fmt", "print the tasks in the canonical layout"},
    {"list", "list", "list", "print the tasks' text"},
    {"task", "task NAME { ... }", "task hop { forward until movedBy(0.5) }",
     "define or redefine a task; it may go on over several lines"},
    {"run", "run NAME [name=value...] [for S]", "run square side=1.5",
     "play a task back (for S: pause after S seconds of robot time)"},
    {"step", "step [N | transition]", "step transition", "advance the paused task one tick, N ticks or to its next transition"},
    {"continue", "continue [for S]", "continue for 5", "go on with the paused task"},
    {"pause", "pause", "pause", "while a task runs: Ctrl-C pauses it; pause says where it is"},
    {"stop", "stop", "stop", "end the task and stop the robot"},
    {"edit", "edit OP ARGS...", "edit choose square 1 movedBy(1.0)",
     "an intention-capture edit of the tasks (edit help lists them; docs/editing.md)"},
    {"undo", "undo", "undo", "take back the last edit"},
    {"transitions", "transitions TASK", "transitions demo_1",
     "the transitions of the recording TASK was compiled from, and the step each became"},
    {"restore", "restore TASK K", "restore demo_1 4", "put transition K's step back into TASK (undo takes it back)"},
    {"?", "? PREDICATE", "? near(robot, _)", "whether a predicate holds now; with _, which ones do"},
    {"facts", "facts", "facts", "every predicate that holds now, with measured values"},
    {"goto", "goto X Y", "goto 2 1.5", "drive to (X, Y), metres, planning around obstacles"},
    {"forward", "forward D", "forward 0.5", "drive D metres forward (backward if negative)"},
    {"turn", "turn A", "turn 90", "turn A degrees (counter-clockwise; negative: clockwise)"},
    {"place", "place X Y [A]", "place 1 2 90",
     "put the simulated robot at (X, Y), metres, facing A degrees (default: as it faces), standing still"},
    {"reset", "reset [TASK]", "reset demo_1",
     "put the simulated world back as its file starts it: robots, moving objects (TASK: the robot where TASK's demonstration began)"},
    {"demo", "demo start [FILE] | stop", "demo start",
     "record a demonstration while you drive the robot (goto, forward, turn)"},
    {"demo compile", "demo compile [NAME]", "demo compile fetch", "make the last demonstration a task (its guesses marked)"},
    {"show", "show", "show", "the robot's pose, the tasks, what runs, the last trace lines"},
    {"render", "render FILE.png", "render hall.png", "draw the overhead view with the robot's path"},
    {"trace", "trace on|off", "trace off", "print trace events while a task runs, or not"},
    {"quit", "quit", "quit", "leave (Ctrl-D too)"},
};

const Command* find_command(const std::string& name) {
  for (const Command& c : kCommands)
    if (name == c.name) return &c;
  if (name == "exit") return find_command("quit");
  return nullptr;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// "at(1, 0)" typed with quotes, as a shell would need them, is at(1, 0).
std::string unquoted(const std::string& word) {
  if (word.size() >= 2 && (word.front() == '"' || word.front() == '\'') && word.back() == word.front())
    return word.substr(1, word.size() - 2);
  return word;
}

}  // namespace

int brace_balance(const std::string& line) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '#') {
      break;
    } else if (c == '"') {
      in_string = true;
    } else {
      depth += c == '{' ? 1 : c == '}' ? -1 : 0;
    }
  }
  return depth;
}

Repl::Repl(session::Session& session, Terminal terminal, Options options)
    : session_(session), terminal_(std::move(terminal)), options_(std::move(options)) {
  if (options_.trace)
    session_.on_event([this](const runtime::TraceEvent& e) {
      if (options_.trace) terminal_.print(runtime::to_text(e) + "\n");
    });
}

std::string Repl::help() {
  std::string out = "Commands (each with an example):\n";
  for (const Command& c : kCommands) {
    std::string usage = c.usage;
    out += "  " + usage + std::string(usage.size() < 34 ? 34 - usage.size() : 1, ' ') + c.what + "\n";
    out += std::string(36, ' ') + "e.g. " + c.example + "\n";
  }
  out += "Lines starting with # are comments. Ctrl-C pauses a running task; Ctrl-D or quit leaves.\n";
  return out;
}

std::string Repl::prompt() const {
  if (open_braces_ > 0) return "...> ";
  char t[32];
  std::snprintf(t, sizeof t, "%.1fs", session_.time());
  std::string running = session_.running() || session_.demonstrating() ? " " + session_.running_task() : "";
  return std::string("spbd ") + t + running + "> ";
}

session::TypedAt Repl::at(int column, const std::string& line) const {
  return {options_.input, line_number_, column, line};
}

std::vector<Repl::Word> Repl::words_of(const std::string& line) {
  std::vector<Word> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size() || line[i] == '#') break;
    size_t start = i;
    int depth = 0;  // an atom with spaces, "at(1.02, 0.00)", is one word
    while (i < line.size() && (depth > 0 || !std::isspace(static_cast<unsigned char>(line[i])))) {
      depth += line[i] == '(' ? 1 : line[i] == ')' && depth > 0 ? -1 : 0;
      ++i;
    }
    out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

void Repl::feed(const std::string& raw) {
  std::string line = !raw.empty() && raw.back() == '\r' ? raw.substr(0, raw.size() - 1) : raw;
  ++line_number_;
  if (options_.echo) terminal_.print(prompt() + line + "\n");
  if (open_braces_ > 0) {
    definition_ += "\n" + line;
    open_braces_ += brace_balance(line);
    if (open_braces_ <= 0) {
      open_braces_ = 0;
      show(session_.define(definition_, {options_.input, definition_line_, 1, ""}));
    }
    return;
  }
  execute(line);
}

void Repl::finish() {
  if (open_braces_ > 0)
    terminal_.print(options_.input + ":" + std::to_string(line_number_) +
                    ": error: the input ended inside the definition begun on line " +
                    std::to_string(definition_line_) + "; close it with }\n");
  open_braces_ = 0;
  session_.stop();
}

void Repl::execute(const std::string& line) {
  std::vector<Word> w = words_of(line);
  if (w.empty()) return;
  if (w[0].text == "task") {
    int depth = brace_balance(line);
    definition_line_ = line_number_;
    if (depth > 0) {
      definition_ = line;
      open_braces_ = depth;
      return;
    }
    return show(session_.define(line, {options_.input, line_number_, 1, ""}));
  }
  if (starts_with(w[0].text, "?")) {
    size_t q = line.find('?');
    size_t from = line.find_first_not_of(" \t", q + 1);
    if (from == std::string::npos) return error_at(w[0], line, "ask about a predicate, as in: ? near(robot, _)");
    return show(session_.query(line.substr(from), at(static_cast<int>(from) + 1, line)));
  }
  dispatch(w, line);
}

void Repl::show(const session::Reply& reply) {
  if (!reply.text.empty()) terminal_.print(reply.text);
}

void Repl::error_at(const Word& w, const std::string& line, const std::string& message) {
  std::string caret = std::string(static_cast<size_t>(w.column - 1), ' ') + std::string(std::max<size_t>(w.text.size(), 1), '^');
  terminal_.print(options_.input + ":" + std::to_string(line_number_) + ":" + std::to_string(w.column) +
                  ": error: " + message + "\n  " + line + "\n  " + caret + "\n");
}

std::optional<double> Repl::number(const std::vector<Word>& w, size_t i, const std::string& line,
                                   const std::string& what) {
  double v = 0;
  const std::string& t = w[i].text;
  auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc() && end == t.data() + t.size() && std::isfinite(v)) return v;
  error_at(w[i], line, what + " is a number, not '" + t + "'");
  return std::nullopt;
}

bool Repl::arity(const std::vector<Word>& w, size_t lo, size_t hi, const std::string& line, const std::string& usage) {
  if (w.size() - 1 >= lo && w.size() - 1 <= hi) return true;
  const Word& at_word = w.size() - 1 > hi ? w[hi + 1] : w.back();
  error_at(at_word, line, (w.size() - 1 > hi ? "too many words: " : "missing words: ") + std::string("use ") + usage);
  return false;
}

void Repl::advance(const session::Advance& how) {
  session::Reply r = session_.advance(how, terminal_.interrupted);
  show(r);
}

void Repl::dispatch(const std::vector<Word>& w, const std::string& line) {
  const std::string& name = w[0].text;
  const Command* c = find_command(name);
  if (!c) {
    std::vector<std::string_view> names;
    for (const Command& k : kCommands)
      if (!std::strchr(k.name, ' ')) names.push_back(k.name);
    std::string message = "there is no command '" + name + "'";
    if (auto near = syntax::closest_word(name, names); !near.empty()) message += "; did you mean '" + std::string(near) + "'?";
    return error_at(w[0], line, message + " (help lists them)");
  }
  std::string cmd = c->name;
  if (cmd == "help") return terminal_.print(help());
  if (cmd == "quit") return void(quit_ = true);
  if (cmd == "load") return arity(w, 1, 1, line, c->usage) ? show(session_.load(w[1].text)) : void();
  if (cmd == "open") return arity(w, 1, 1, line, c->usage) ? show(session_.open(w[1].text)) : void();
  if (cmd == "save") return arity(w, 0, 1, line, c->usage) ? show(session_.save(w.size() > 1 ? w[1].text : "")) : void();
  if (cmd == "check") return arity(w, 0, 0, line, c->usage) ? show(session_.check()) : void();
  if (cmd == "fmt") return arity(w, 0, 0, line, c->usage) ? show(session_.formatted()) : void();
  if (cmd == "list") {
    if (!arity(w, 0, 0, line, c->usage)) return;
    std::string text = session_.text();
    return terminal_.print(text.empty() ? "no tasks yet\n" : text.back() == '\n' ? text : text + "\n");
  }
  if (cmd == "show") return arity(w, 0, 0, line, c->usage) ? show(session_.show()) : void();
  if (cmd == "facts") return arity(w, 0, 0, line, c->usage) ? show(session_.facts()) : void();
  if (cmd == "render") return arity(w, 1, 1, line, c->usage) ? show(session_.render(w[1].text)) : void();
  if (cmd == "demo") return demo(w, line, "demo start [FILE], demo stop or demo compile [NAME]");
  if (cmd == "stop") {
    if (!arity(w, 0, 0, line, c->usage)) return;
    if (!session_.running() && !session_.demonstrating()) return terminal_.print("nothing is running\n");
    return show(session_.stop());
  }
  if (cmd == "pause") {
    if (!arity(w, 0, 0, line, c->usage)) return;
    if (!session_.running()) return terminal_.print("nothing is running\n");
    return terminal_.print("paused at " + session_.running_task() + " (continue, step or stop)\n");
  }
  if (cmd == "edit") {
    if (w.size() == 2 && w[1].text == "help") return terminal_.print(syntax::edit_command_help());
    if (w.size() < 2) return error_at(w[0], line, "which edit? edit help lists them");
    std::vector<std::string> words;
    for (size_t i = 1; i < w.size(); ++i) words.push_back(unquoted(w[i].text));
    return show(session_.edit(words));
  }
  if (cmd == "undo") return arity(w, 0, 0, line, c->usage) ? show(session_.undo()) : void();
  if (cmd == "transitions") return arity(w, 1, 1, line, c->usage) ? show(session_.transitions(w[1].text).reply) : void();
  if (cmd == "restore") {
    if (!arity(w, 2, 2, line, c->usage)) return;
    auto k = number(w, 2, line, "the transition");
    if (!k) return;
    if (*k < 1 || *k != std::floor(*k)) return error_at(w[2], line, "the transition is a whole number, 1 or more");
    return show(session_.restore(w[1].text, static_cast<size_t>(*k)));
  }
  if (cmd == "trace") {
    if (!arity(w, 1, 1, line, c->usage)) return;
    if (w[1].text != "on" && w[1].text != "off") return error_at(w[1], line, "trace is on or off");
    options_.trace = w[1].text == "on";
    return;
  }
  if (cmd == "run") {
    if (w.size() < 2) return error_at(w[0], line, "run which task? use " + std::string(c->usage));
    std::vector<std::string> args;
    session::Advance how;
    for (size_t i = 2; i < w.size(); ++i) {
      if (w[i].text == "for") {
        if (i + 2 != w.size()) return error_at(w[i], line, "for takes one number of seconds, at the end");
        auto s = number(w, i + 1, line, "the time");
        if (!s) return;
        how = {session::Advance::Until::Seconds, *s};
        break;
      }
      if (w[i].text.find('=') == std::string::npos)
        return error_at(w[i], line, "an argument is name=value, as in side=1.5");
      args.push_back(w[i].text);
    }
    session::Reply begun = session_.begin(w[1].text, args);
    if (!begun.ok || !session_.running()) return show(begun);
    return advance(how);
  }
  if (cmd == "continue") {
    session::Advance how;
    if (w.size() == 3 && w[1].text == "for") {
      auto s = number(w, 2, line, "the time");
      if (!s) return;
      how = {session::Advance::Until::Seconds, *s};
    } else if (w.size() != 1) {
      return error_at(w[1], line, "use " + std::string(c->usage));
    }
    return advance(how);
  }
  if (cmd == "step") {
    if (!arity(w, 0, 1, line, c->usage)) return;
    session::Advance how{session::Advance::Until::Ticks, 1};
    if (w.size() == 2 && w[1].text == "transition") how = {session::Advance::Until::Transition, 0};
    else if (w.size() == 2) {
      auto n = number(w, 1, line, "the number of ticks");
      if (!n) return;
      if (*n < 1 || *n != std::floor(*n)) return error_at(w[1], line, "the number of ticks is a whole number, 1 or more");
      how.amount = *n;
    }
    return advance(how);
  }
  if (cmd == "reset") {
    if (!arity(w, 0, 1, line, c->usage)) return;
    return show(w.size() == 1 ? session_.reset_world() : session_.put_at_demonstration_start(w[1].text));
  }
  if (cmd == "place") {
    if (!arity(w, 2, 3, line, c->usage)) return;
    std::vector<double> v;
    for (size_t i = 1; i < w.size(); ++i) {
      auto n = number(w, i, line, i == 1 ? "x" : i == 2 ? "y" : "the heading");
      if (!n) return;
      v.push_back(*n);
    }
    double yaw = v.size() > 2 ? v[2] * std::numbers::pi / 180 : session_.pose().yaw;
    return show(session_.place({v[0], v[1], yaw}));
  }
  if (cmd == "goto" || cmd == "forward" || cmd == "turn") {
    size_t n = cmd == "goto" ? 2 : 1;
    if (!arity(w, n, n, line, c->usage)) return;
    std::vector<double> values;
    for (size_t i = 1; i <= n; ++i) {
      auto v = number(w, i, line, cmd == "turn" ? "the angle" : cmd == "forward" ? "the distance" : i == 1 ? "x" : "y");
      if (!v) return;
      values.push_back(*v);
    }
    session::Reply begun = session_.drive(cmd == "goto" ? "goto" : cmd == "forward" ? "move_by" : "turn_by", values);
    if (!begun.ok || (!session_.running() && !session_.demonstrating())) return show(begun);
    return advance({});
  }
}

void Repl::demo(const std::vector<Word>& w, const std::string& line, const std::string& usage) {
  if (w.size() < 2) return error_at(w[0], line, "demo what? use " + usage);
  const std::string& what = w[1].text;
  if (what == "start") return arity(w, 1, 2, line, usage) ? show(session_.demo_start(w.size() > 2 ? w[2].text : "")) : void();
  if (what == "stop") return arity(w, 1, 1, line, usage) ? show(session_.demo_stop()) : void();
  if (what == "compile")
    return arity(w, 1, 2, line, usage) ? show(session_.demo_compile(w.size() > 2 ? w[2].text : "")) : void();
  return error_at(w[1], line, "demo " + what + "? use " + usage);
}

std::vector<std::string> Repl::complete(const std::string& line) const {
  std::vector<Word> w = words_of(line);
  bool fresh = line.empty() || std::isspace(static_cast<unsigned char>(line.back()));
  std::string last = fresh || w.empty() ? "" : w.back().text;
  size_t index = fresh ? w.size() : w.size() - 1;
  std::vector<std::string> candidates;
  if (index == 0) {
    for (const Command& c : kCommands)
      if (!std::strchr(c.name, ' ')) candidates.push_back(c.name);  // "demo compile" is demo's
  } else if (w[0].text == "run" || w[0].text == "transitions" || w[0].text == "restore") {
    candidates = session_.task_names();
  } else if (w[0].text == "demo" && index == 1) {
    candidates = {"start", "stop", "compile"};
  } else if (w[0].text == "load" || w[0].text == "open" || w[0].text == "save" || w[0].text == "render") {
    namespace fs = std::filesystem;
    fs::path prefix(last);
    fs::path dir = prefix.has_parent_path() ? prefix.parent_path() : ".";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::string shown = (prefix.has_parent_path() ? (dir / e.path().filename()).string() : e.path().filename().string());
      candidates.push_back(shown + (e.is_directory() ? "/" : ""));
    }
  } else {
    candidates = session_.task_names();
    for (const std::string& p : session_.predicate_names()) candidates.push_back(p);
    for (const char* m : {"neutral", "forward", "backward", "turn_left", "turn_right", "until", "loop", "break", "when"})
      candidates.push_back(m);
  }
  std::string stem = last;
  if (size_t cut = stem.find_last_of("({,"); cut != std::string::npos) stem = stem.substr(cut + 1);
  std::vector<std::string> out;
  for (const std::string& c : candidates)
    if (starts_with(c, stem)) out.push_back(c);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace spbd::repl
