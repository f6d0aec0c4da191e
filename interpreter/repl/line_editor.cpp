// The REPL's line editor: raw mode while a line is typed (cooked again while a command
// runs, so that Ctrl-C reaches the REPL as SIGINT), history, completion.
#include "repl/line_editor.h"

#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>

namespace spbd::repl {

namespace {

constexpr size_t kHistoryKept = 1000;
enum Key { kEnd = -1, kUp = 1000, kDown, kLeft, kRight, kHome, kEndKey, kDelete };

// The longest prefix the candidates share.
std::string common_prefix(const std::vector<std::string>& words) {
  if (words.empty()) return "";
  std::string p = words[0];
  for (const std::string& w : words) p.resize(std::mismatch(p.begin(), p.end(), w.begin(), w.end()).first - p.begin());
  return p;
}

}  // namespace

struct LineEditor::Saved {
  termios mode;
};

LineEditor::LineEditor(int in_fd, int out_fd, std::string history_file)
    : in_(in_fd), out_(out_fd), history_file_(std::move(history_file)) {
  if (history_file_.empty()) return;
  std::ifstream in(history_file_);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) history_.push_back(line);
  if (history_.size() > kHistoryKept) history_.erase(history_.begin(), history_.end() - kHistoryKept);
}

LineEditor::~LineEditor() {
  restore();
  delete saved_;
}

// Raw while a line is typed. Between lines (while a command runs) the terminal stays
// non-canonical, echo off, but with signals on: Ctrl-C arrives as SIGINT, and whatever
// else is typed ahead (Ctrl-D too) waits as bytes for the next read(). In canonical mode
// a typed-ahead Ctrl-D would be taken by the terminal as an end of file, and lost.
void LineEditor::raw(bool on) {
  if (!saved_) {
    saved_ = new Saved;
    if (tcgetattr(in_, &saved_->mode) != 0) return void(terminal_ = false);
    terminal_ = true;
  }
  if (!terminal_ || on == raw_) return;
  termios r = saved_->mode;
  r.c_lflag &= ~static_cast<tcflag_t>(ECHO | ICANON | IEXTEN | (on ? ISIG : 0));
  r.c_iflag &= ~static_cast<tcflag_t>(IXON | ICRNL);
  r.c_cc[VMIN] = 1;
  r.c_cc[VTIME] = 0;
  if (tcsetattr(in_, TCSADRAIN, &r) == 0) raw_ = on;
}

void LineEditor::restore() {
  if (saved_ && terminal_) tcsetattr(in_, TCSADRAIN, &saved_->mode);
}

void LineEditor::write_out(const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    ssize_t n = ::write(out_, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

void LineEditor::redraw(const std::string& prompt, const std::string& line, size_t cursor) {
  std::string s = "\r\033[K" + prompt + line;
  if (cursor < line.size()) s += "\033[" + std::to_string(line.size() - cursor) + "D";
  write_out(s);
}

int LineEditor::read_key() {
  unsigned char c = 0;
  while (true) {
    ssize_t n = ::read(in_, &c, 1);
    if (n == 1) break;
    if (n < 0 && errno == EINTR) continue;
    return kEnd;
  }
  if (c != 27) return c;
  unsigned char seq[3] = {0, 0, 0};
  if (::read(in_, &seq[0], 1) != 1 || ::read(in_, &seq[1], 1) != 1) return 27;
  if (seq[0] != '[' && seq[0] != 'O') return 27;
  switch (seq[1]) {
    case 'A': return kUp;
    case 'B': return kDown;
    case 'C': return kRight;
    case 'D': return kLeft;
    case 'H': return kHome;
    case 'F': return kEndKey;
    case '3': return ::read(in_, &seq[2], 1) == 1 ? kDelete : 27;
    default: return 27;
  }
}

std::optional<std::string> LineEditor::read(const std::string& prompt,
                                            const std::function<std::vector<std::string>(const std::string&)>& complete) {
  raw(true);
  std::string line;
  size_t cursor = 0, recalled = history_.size();
  redraw(prompt, line, cursor);
  while (true) {
    int k = read_key();
    if (k == kEnd || (k == 4 && line.empty())) return raw(false), write_out("\r\n"), std::nullopt;
    if (k == '\r' || k == '\n') return raw(false), write_out("\r\n"), line;
    if (k == 3) {  // Ctrl-C: drop the line
      write_out("^C\r\n");
      line.clear(), cursor = 0, recalled = history_.size();
    } else if (k == 127 || k == 8) {
      if (cursor > 0) line.erase(--cursor, 1);
    } else if (k == kDelete || k == 4) {
      if (cursor < line.size()) line.erase(cursor, 1);
    } else if (k == kLeft || k == 2) {
      if (cursor > 0) --cursor;
    } else if (k == kRight || k == 6) {
      if (cursor < line.size()) ++cursor;
    } else if (k == kHome || k == 1) {
      cursor = 0;
    } else if (k == kEndKey || k == 5) {
      cursor = line.size();
    } else if (k == 11) {  // Ctrl-K
      line.erase(cursor);
    } else if (k == 21) {  // Ctrl-U
      line.erase(0, cursor), cursor = 0;
    } else if (k == kUp || k == 16 || k == kDown || k == 14) {
      bool up = k == kUp || k == 16;
      if (up && recalled > 0) --recalled;
      else if (!up && recalled < history_.size()) ++recalled;
      line = recalled < history_.size() ? history_[recalled] : "";
      cursor = line.size();
    } else if (k == '\t') {
      std::string before = line.substr(0, cursor);
      std::vector<std::string> words = complete ? complete(before) : std::vector<std::string>{};
      size_t stem_begin = before.find_last_of(" \t({,") == std::string::npos ? 0 : before.find_last_of(" \t({,") + 1;
      std::string stem = before.substr(stem_begin);
      std::string common = common_prefix(words);
      if (common.size() > stem.size()) {
        std::string add = common.substr(stem.size()) + (words.size() == 1 && common.back() != '/' ? " " : "");
        line.insert(cursor, add), cursor += add.size();
      } else if (words.size() > 1) {
        std::string list = "\r\n";
        for (const std::string& w : words) list += w + "  ";
        write_out(list + "\r\n");
      }
    } else if (k >= 32 && k < 256 && k != 127) {
      line.insert(cursor++, 1, static_cast<char>(k));
    }
    redraw(prompt, line, cursor);
  }
}

void LineEditor::remember(const std::string& line) {
  if (line.empty() || (!history_.empty() && history_.back() == line)) return;
  history_.push_back(line);
  if (history_file_.empty()) return;
  std::ofstream(history_file_, std::ios::app) << line << "\n";
}

}  // namespace spbd::repl
