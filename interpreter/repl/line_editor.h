// A small line editor for the REPL on a terminal: editing keys, history kept in a file
// across sessions, tab completion. No dependency beyond POSIX termios.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace spbd::repl {

class LineEditor {
 public:
  // `history_file` empty: no history kept across sessions.
  LineEditor(int in_fd, int out_fd, std::string history_file);
  ~LineEditor();

  // One line, edited; nullopt at Ctrl-D on an empty line or the end of input.
  // Ctrl-C drops the line being typed and gives an empty one.
  std::optional<std::string> read(const std::string& prompt,
                                  const std::function<std::vector<std::string>(const std::string&)>& complete);
  void remember(const std::string& line);
  const std::vector<std::string>& history() const { return history_; }

 private:
  void raw(bool on);
  void restore();  // the terminal as it was before the editor
  void redraw(const std::string& prompt, const std::string& line, size_t cursor);
  void write_out(const std::string& s);
  int read_key();

  int in_, out_;
  std::string history_file_;
  std::vector<std::string> history_;
  bool raw_ = false;
  bool terminal_ = false;  // the input is a terminal whose mode could be read
  struct Saved;
  Saved* saved_ = nullptr;
};

}  // namespace spbd::repl
