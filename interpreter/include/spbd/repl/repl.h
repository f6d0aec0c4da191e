// The REPL: lines typed (or piped) in, text out, over a Session. It knows the commands'
// words and their errors; everything they do is the session's.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spbd/session/session.h"

namespace spbd::repl {

struct Options {
  bool echo = false;         // print each prompt and line read, as a transcript
  bool trace = true;         // print trace events while a task runs
  std::string input = "repl";  // the name diagnostics give the input ("repl", or the -e file)
};

// What the front end gives the commands: where text goes, and whether the user has
// asked to interrupt (Ctrl-C), polled every tick while the robot moves.
struct Terminal {
  std::function<void(const std::string&)> print;
  std::function<bool()> interrupted = [] { return false; };
  std::function<void(const std::string&)> status;  // a live status line; may be empty
};

class Repl {
 public:
  Repl(session::Session& session, Terminal terminal, Options options = {});

  // One line of input, without its line end. Lines of a task definition are gathered
  // until its braces close, then defined at once.
  void feed(const std::string& line);
  // At the end of the input: says so if a definition was left open.
  void finish();
  bool quit() const { return quit_; }
  // "spbd 12.3s> ", with the task running if any; "...> " inside a definition.
  std::string prompt() const;
  // Words that complete the last word of `line` (commands, task names, predicates,
  // motor states, files).
  std::vector<std::string> complete(const std::string& line) const;
  // The commands, each with an example.
  static std::string help();

 private:
  struct Word {
    std::string text;
    int column = 1;  // 1-based, in the line
  };
  static std::vector<Word> words_of(const std::string& line);
  void execute(const std::string& line);
  void dispatch(const std::vector<Word>& w, const std::string& line);
  void demo(const std::vector<Word>& w, const std::string& line, const std::string& usage);
  void advance(const session::Advance& how);
  void show(const session::Reply& reply);
  void error_at(const Word& w, const std::string& line, const std::string& message);
  std::optional<double> number(const std::vector<Word>& w, size_t i, const std::string& line, const std::string& what);
  bool arity(const std::vector<Word>& w, size_t lo, size_t hi, const std::string& line, const std::string& usage);
  session::TypedAt at(int column, const std::string& line) const;

  session::Session& session_;
  Terminal terminal_;
  Options options_;
  int line_number_ = 0;
  std::string definition_;  // lines of a task being typed
  int definition_line_ = 0;
  int open_braces_ = 0;
  bool quit_ = false;
};

// How deep the braces of `line` leave a definition: +1 for each "{", -1 for each "}",
// outside comments and strings.
int brace_balance(const std::string& line);

}  // namespace spbd::repl
