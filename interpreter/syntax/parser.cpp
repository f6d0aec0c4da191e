// The recursive-descent parser. Each function carries its grammar rule (grammar/spbd.ebnf).
// Trivia and bad tokens are passed through into whichever node is open; errors become
// diagnostics and Error nodes; nesting is bounded by kMaxNesting.
#include "spbd/syntax/parser.h"

#include <algorithm>
#include <cctype>
#include <optional>

#include "syntax/builder.h"
#include "syntax/token_check.h"
#include "syntax/tokens.h"

namespace spbd::syntax {
namespace {

using K = TokenKind;

// A name as messages quote it: a name of any length gives a short message.
std::string short_name(std::string_view name) {
  return std::string(name.substr(0, 40)) + (name.size() > 40 ? "..." : "");
}

// What a list or body is, for its messages ("the arguments of 'at'"): kept as pieces and
// put together only when a message is made, as most lists and bodies have none.
struct What {
  std::string_view prefix;
  std::string_view name = {};  // quoted short (short_name)
  std::string_view suffix = {};
  std::string str() const { return std::string(prefix) + short_name(name) + std::string(suffix); }
};

class Parser {
 public:
  Parser(std::string_view text, const TokenArrays& tokens, std::vector<Diagnostic>& diags)
      : text_(text),
        offs_(tokens.offsets.data()),
        kinds_(tokens.kinds.data()),
        ntoks_(static_cast<uint32_t>(tokens.kinds.size())),
        diags_(diags),
        b_(tokens.kinds.size()) {
    advance();
  }

  TreeBuilder& builder() { return b_; }

  // file -> { task }
  void parse_file() {
    b_.start(NodeKind::File, 0);
    while (!at(K::Eof)) {
      failed_step_ = false;
      if (at(K::KwTask)) parse_task();
      else if (at(K::RBrace)) stray_close();
      else top_level_junk();
    }
    flush_trivia();
    b_.token(cur_);  // the Eof token, so that every token is in the tree
    b_.finish();
  }

 private:
  // ---- the cursor over significant tokens ----
  K peek() const { return kinds_[cur_]; }
  bool at(K k) const { return peek() == k; }
  K peek_second() const {
    uint32_t i = cur_ + 1;
    while (i < ntoks_ && skippable(kinds_[i])) ++i;
    return i < ntoks_ ? kinds_[i] : K::Eof;
  }
  static bool skippable(K k) { return is_trivia(k) || k == K::Error; }
  std::string_view text_of(uint32_t t) const { return text_.substr(offs_[t], offs_[t + 1] - offs_[t]); }
  std::string_view cur_text() const { return text_of(cur_); }
  std::string cur_name() const { return short_name(cur_text()); }

  // Moves cur_ to the first significant token from pos_ on. (Eight kinds at a time with
  // bit tricks, instead of this loop, was 4 % slower in all.)
  void advance() {
    cur_ = pos_;
    newline_before_ = false;
    while (skippable(kinds_[cur_])) {
      if (kinds_[cur_] == K::Newline) newline_before_ = true;
      ++cur_;
    }
  }
  void flush_trivia() {
    b_.tokens(pos_, cur_);
    pos_ = cur_;
  }
  void bump() {
    b_.tokens(pos_, cur_ + 1);  // the trivia before the token, and the token
    step_over_cur();
  }
  // A node of the current token alone, as start(kind); bump(); finish() makes it.
  void leaf(NodeKind kind) {
    flush_trivia();
    b_.leaf(kind, cur_);
    step_over_cur();
  }
  void step_over_cur() {
    prev_end_ = offs_[cur_ + 1];
    pos_ = cur_ + 1;
    advance();
  }
  bool eat(K k) {
    if (!at(k)) return false;
    bump();
    return true;
  }
  void start(NodeKind kind) {
    flush_trivia();
    b_.start(kind, cur_);
  }
  TreeBuilder::Checkpoint checkpoint() {
    flush_trivia();
    return b_.checkpoint(cur_);
  }
  void finish() { b_.finish(); }

  // ---- diagnostics ----
  // One diagnostic per step (or task header): what follows a first mistake in the
  // same step is almost always a consequence of it.
  void error_at(uint32_t begin, uint32_t end, std::string message,
                std::vector<Diagnostic::Note> notes = {}) {
    if (failed_step_) return;
    failed_step_ = true;
    if (diags_.size() > 4 * kMaxDiagnostics) return;  // parse() keeps the first ones in order
    diags_.push_back({Severity::Error, begin, end, std::move(message), std::move(notes)});
  }
  // An error about the current token, or, when it starts a new line, about the place
  // right after the previous line's last token (where the missing piece belongs).
  void error_here(std::string message, std::vector<Diagnostic::Note> notes = {}) {
    if (newline_before_ || at(K::Eof)) error_at(prev_end_, prev_end_, std::move(message), std::move(notes));
    else error_at(offs_[cur_], offs_[cur_ + 1], std::move(message), std::move(notes));
  }
  // An error about the current token itself (at the end of the file: after the last token).
  void error_token(std::string message) {
    if (at(K::Eof)) error_at(prev_end_, prev_end_, std::move(message));
    else error_at(offs_[cur_], offs_[cur_ + 1], std::move(message));
  }
  // What stands where something else was expected: the line's end if the next token
  // is on a later line (unless `token_itself`), else the token.
  std::string found(bool token_itself = false) const {
    if (newline_before_ && !token_itself) return "the end of the line";
    if (at(K::Ident) || at(K::Number)) return "'" + cur_name() + "'";
    return std::string(describe(peek()));
  }
  // Would a diagnostic made now be kept?
  bool reporting() const { return !failed_step_ && diags_.size() <= 4 * kMaxDiagnostics; }
  // "line:col" of an offset, for a message. Counting columns is linear in the line's
  // length, so it is skipped for messages that will not be kept, and it goes on from
  // the last offset asked when that is on the same line and earlier: a long line of
  // broken steps costs one pass, not one pass per message.
  std::string where(uint32_t offset) {
    if (!reporting()) return {};
    if (!lines_) lines_.emplace("", text_);
    Located& last = last_where_;
    std::string_view piece;
    if (offset >= last.offset) piece = text_.substr(last.offset, offset - last.offset);
    if (last.at.line == 0 || offset < last.offset || piece.find('\n') != std::string_view::npos) {
      last = {offset, lines_->locate(offset)};
    } else {  // the piece is one line: its last column, less one, is its length in characters
      last.at.column += SourceText("", piece).locate(static_cast<uint32_t>(piece.size())).column - 1;
      last.offset = offset;
    }
    return std::to_string(last.at.line) + ":" + std::to_string(last.at.column);
  }

  // ---- recovery ----
  enum class Stop { StepEnd, NextTask };
  // Skips to the end of the current step (or to the next task), balancing braces,
  // into one Error node. Iterative, so that deeply nested junk costs no stack.
  void recover(Stop stop) {
    start(NodeKind::Error);
    int braces = 0;
    bool first = true;
    while (!at(K::Eof)) {
      bool line_start = newline_before_ && !first;
      if (braces == 0 && stop == Stop::StepEnd &&
          (line_start || at(K::Semicolon) || at(K::RBrace)))
        break;
      if (braces == 0 && at(K::KwTask) && (line_start || stop == Stop::NextTask) && !first) break;
      if (at(K::LBrace)) ++braces;
      if (at(K::RBrace) && braces > 0) --braces;
      bump();
      first = false;
    }
    finish();
  }
  void stray_close() {
    error_token("this '}' closes nothing: there is no open task or block here");
    start(NodeKind::Error);
    bump();
    finish();
  }
  void top_level_junk() {
    error_token("expected 'task' to begin a task, as in: task patrol { ... }; found " + found(true));
    recover(Stop::NextTask);
  }
  bool too_deep() {
    if (depth_ < kMaxNesting) return false;
    error_token("blocks or conditions are nested more than " + std::to_string(kMaxNesting) +
                " deep here; spbd reads at most that many levels");
    recover(Stop::StepEnd);
    return true;
  }

  // ---- tasks ----
  // task -> "task" NAME [ params ] [ "from" STRING ] body
  void parse_task() {
    failed_step_ = false;
    uint32_t opened = offs_[cur_];
    start(NodeKind::Task);
    bump();
    std::string_view name = parse_task_name();
    if (at(K::LParen)) parse_params(name);
    if (eat(K::KwFrom) && !eat(K::String))
      error_here("expected the recording's file name in quotes after 'from', as in: "
                 "from \"demos/demo_1.json\"");
    What what{"task '", name, "'"};
    if (at(K::LBrace)) parse_body(what, opened);
    else {
      error_here("expected '{' to begin the steps of " + what.str() + "; found " + found());
      recover(Stop::NextTask);
    }
    finish();
  }

  // The name as written (messages quote it short).
  std::string_view parse_task_name() {
    if (at(K::Ident)) {
      std::string_view name = cur_text();
      bump();
      return name;
    }
    if (!spelling(peek()).empty() && std::isalpha(static_cast<unsigned char>(spelling(peek())[0]))) {
      std::string_view word = cur_text();
      error_here("'" + std::string(word) + "' is a word of the language and cannot name a task");
      bump();
      return word;
    }
    error_here("expected the task's name after 'task', as in: task patrol { ... }");
    return "?";
  }

  // params -> "(" [ param { "," param } ] ")"
  void parse_params(std::string_view task) {
    start(NodeKind::ParamList);
    bump();
    parse_comma_list({"the parameters of task '", task, "'"}, [&] { parse_param(); });
    finish();
  }

  // param -> NAME [ "=" value ]
  void parse_param() {
    if (!at(K::Ident)) {
      error_here("expected a parameter name, as in: task square(side = 1.0); found " + found());
      return;
    }
    start(NodeKind::Param);
    std::string_view name = cur_text();
    bump();
    if (eat(K::Equals) && !parse_value())
      error_here("expected a value for parameter '" + short_name(name) + "' after '=', as in: " +
                 short_name(name) + " = 1.0");
    finish();
  }

  // Items separated by ',' up to ')'; the '(' was just bumped by the caller.
  template <class Item>
  void parse_comma_list(const What& what, Item item) {
    uint32_t open = prev_end_ - 1;
    // A list never holds '{', '}' or ';': they end the step, and the list is unclosed.
    while (!at(K::RParen) && !at(K::Eof) && !at(K::LBrace) && !at(K::RBrace) && !at(K::Semicolon)) {
      size_t before = cur_;
      item();
      if (eat(K::Comma)) {
        if (at(K::RParen)) error_here("expected a value after ',' (or remove the ',')");
        continue;
      }
      if (cur_ == before && !at(K::RParen)) bump();  // never stall on a token no item takes
      else if (!at(K::RParen)) break;
    }
    if (eat(K::RParen)) return;
    bool item_follows = !newline_before_ && (at(K::Number) || at(K::Ident) || at(K::Underscore));
    if (item_follows) error_here("expected ',' between " + what.str() + "; found " + found());
    else error_here("expected ')' to close " + what.str() + ", opened at " + where(open) + "; found " + found());
  }

  // value -> NUMBER | NAME | "_"
  bool parse_value() {
    if (!at(K::Number) && !at(K::Ident) && !at(K::Underscore)) return false;
    leaf(NodeKind::Value);
    return true;
  }

  // ---- bodies and steps ----
  // body -> "{" [ item ] { sep [ item ] } "}"      sep -> NEWLINE | ";"
  void parse_body(const What& what, uint32_t opened) {
    start(NodeKind::Body);
    bump();
    while (true) {
      if (eat(K::RBrace)) break;
      if (at(K::Eof) || (at(K::KwTask) && newline_before_)) {
        failed_step_ = false;
        error_here("'}' expected to close " + what.str() + " opened at " + where(opened),
                   {{opened, what.str() + " begins here"}});
        break;
      }
      if (eat(K::Semicolon)) continue;
      failed_step_ = false;
      parse_item();
      end_of_step();
    }
    finish();
  }

  // After a step: a new line, ';' or '}' must follow. After a broken step, skip quietly.
  void end_of_step() {
    if (at(K::Semicolon) || at(K::RBrace) || at(K::Eof) || newline_before_) return;
    error_here("expected the end of the step, found " + found() +
               "; put each step on its own line or separate steps with ';'");
    recover(Stop::StepEnd);
  }

  // item -> step | break | branch
  void parse_item() {
    if (at(K::KwBreak)) return parse_break();
    if (at(K::KwOn)) return parse_branch();
    parse_step();
  }

  // step -> motor_step | achieve_step | command_step | call_step | block
  void parse_step() {
    switch (peek()) {
      case K::Ident: return parse_named_step();
      case K::KwAchieve: return parse_achieve();
      case K::KwAnd:
      case K::KwOr:
      case K::KwLoop: return parse_block();
      case K::KwUntil:
        error_token("'until' needs a motor state before it, as in: forward until movedBy(1.0)");
        return recover(Stop::StepEnd);
      default:
        error_token("expected a step: a motor state (forward, turn_left, ...), 'achieve', a command "
                   "(goto, turn_to, move_by, turn_by), a task to call or a block; found " + found(true));
        return recover(Stop::StepEnd);
    }
  }

  void parse_named_step() {
    std::string_view word = cur_text();
    if (is_motor_state(word)) return parse_motor_step();
    if (find_command(word)) return parse_command_step();
    if (peek_second() == K::KwUntil) return parse_unknown_motor_state();
    parse_call();
  }

  // motor_step -> MOTOR [ "until" guard ] [ provenance ]
  void parse_motor_step() {
    start(NodeKind::MotorStep);
    bump();
    if (eat(K::KwUntil)) parse_guard_after("'until'");
    parse_provenance();
    finish();
  }

  void parse_unknown_motor_state() {
    std::string word = cur_name();
    std::vector<std::string_view> states(std::begin(kMotorStates), std::end(kMotorStates));
    std::string_view near = closest_word(word, states);
    std::string msg = "unknown motor state '" + word + "'";
    msg += near.empty() ? "; the motor states are neutral, forward, backward, turn_left and turn_right"
                        : "; did you mean '" + std::string(near) + "'?";
    error_token(msg);
    parse_motor_step();  // the rest of the step is still read
  }

  // command_step -> COMMAND "(" [ value { "," value } ] ")" [ provenance ]
  void parse_command_step() {
    std::string_view name = cur_text();
    start(NodeKind::CommandStep);
    bump();
    if (at(K::LParen) && !newline_before_) parse_value_list({"the arguments of '", name, "'"});
    else error_here("expected '(' and the arguments of '" + short_name(name) + "', as in: " +
                    command_example(short_name(name)));
    parse_provenance();
    finish();
  }

  static std::string command_example(const std::string& name) {
    if (name == "goto") return "goto(1.5, 2.0)";
    if (name == "move_by") return "move_by(0.5)";
    return name + "(90)";
  }

  // achieve_step -> "achieve" atom { "and" atom } [ provenance ]
  void parse_achieve() {
    start(NodeKind::AchieveStep);
    bump();
    if (at(K::Ident)) {
      parse_atom();
      while (at_operator(K::KwAnd)) {
        bump();
        if (!at(K::Ident) || newline_before_) {
          error_here("expected what else to achieve after 'and', as in: achieve at(1, 2) and orientation(90); found " + found());
          break;
        }
        parse_atom();
      }
    } else {
      error_here("expected what to achieve after 'achieve', as in: achieve at(0, 0); found " + found());
    }
    parse_provenance();
    finish();
  }

  // call_step -> NAME [ "(" [ arg { "," arg } ] ")" ]
  void parse_call() {
    std::string_view name = cur_text();
    start(NodeKind::CallStep);
    bump();
    if (at(K::LParen) && !newline_before_) {
      start(NodeKind::ArgList);
      bump();
      parse_comma_list({"the arguments of '", name, "'"}, [&] { parse_arg(name); });
      finish();
    }
    finish();
  }

  // arg -> NAME "=" value
  void parse_arg(std::string_view task) {
    start(NodeKind::Arg);
    if (at(K::Ident) && peek_second() == K::Equals) {
      std::string_view name = cur_text();
      bump();
      bump();
      if (!parse_value()) error_here("expected a value for '" + short_name(name) + "' after '='");
    } else if (parse_value()) {
      error_at(prev_token_offset(), prev_end_,
               "give the arguments of '" + short_name(task) + "' by name, as in: " + short_name(task) +
                   "(side = 2.5)");
    } else {
      error_here("expected an argument, as in: " + short_name(task) + "(side = 2.5); found " + found());
    }
    finish();
  }
  uint32_t prev_token_offset() const {
    return offs_[pos_ - 1];
  }

  // block -> ( "and" | "or" | "loop" [ count ] ) body      count -> NUMBER | NAME
  void parse_block() {
    if (too_deep()) return;
    uint32_t opened = offs_[cur_];
    What what{"the '", cur_text(), "' block"};
    bool is_loop = at(K::KwLoop);
    start(NodeKind::Block);
    bump();
    if (is_loop && (at(K::Number) || (at(K::Ident) && peek_second() == K::LBrace))) parse_value();
    ++depth_;
    if (at(K::LBrace)) parse_body(what, opened);
    else error_here("expected '{' to begin " + what.str() + "; found " + found());
    --depth_;
    finish();
  }

  // break -> "break" "when" guard
  void parse_break() {
    start(NodeKind::Break);
    bump();
    if (!eat(K::KwWhen))
      error_here("expected 'when' after 'break', as in: break when adjacent(front)");
    parse_guard_after("'break when'");
    finish();
  }

  // branch -> "on" guard "->" step
  void parse_branch() {
    start(NodeKind::Branch);
    bump();
    parse_guard_after("'on'");
    if (eat(K::Arrow)) {
      if (!too_deep()) {
        ++depth_;
        parse_step();
        --depth_;
      }
    } else if (!failed_step_) {
      error_here("expected '->' and what to do instead, as in: on adjacent(front) -> back_off; found " +
                 found());
    }
    finish();
  }

  // ---- guards ----
  void parse_guard_after(std::string_view keyword) {
    bool starts = at(K::Ident) || at(K::KwNot) || at(K::LParen);
    if (starts && (!newline_before_ || parens_ > 0)) return parse_or();
    error_here("expected a condition after " + std::string(keyword) +
               ", such as movedBy(0.5) or clear(front); found " + found());
  }

  // A guard is written on one line; inside parentheses it may span lines. So at the
  // start of a line, 'and' / 'or' begin a block.
  bool at_operator(K k) const { return at(k) && (parens_ > 0 || !newline_before_); }

  // guard -> conj { "or" conj }
  // Each operator wraps all that came before it ((a or b) or c), so a chain is as deep
  // in the tree as it is long: its operators count as levels of nesting.
  void parse_or() {
    auto cp = checkpoint();
    parse_and();
    int levels = 0;
    while (at_operator(K::KwOr) && !too_deep()) {
      b_.start_at(cp, NodeKind::OrGuard);
      bump();
      ++depth_, ++levels;
      parse_operand_of("'or'", [&] { parse_and(); });
      finish();
    }
    depth_ -= levels;
  }

  // conj -> neg { "and" neg }
  void parse_and() {
    auto cp = checkpoint();
    parse_not();
    int levels = 0;
    while (at_operator(K::KwAnd) && !too_deep()) {
      b_.start_at(cp, NodeKind::AndGuard);
      bump();
      ++depth_, ++levels;
      parse_operand_of("'and'", [&] { parse_not(); });
      finish();
    }
    depth_ -= levels;
  }

  template <class Operand>
  void parse_operand_of(std::string_view op, Operand operand) {
    bool starts = at(K::Ident) || at(K::KwNot) || at(K::LParen);
    if (starts && (!newline_before_ || parens_ > 0)) return operand();
    error_here("expected a condition after " + std::string(op) + "; found " + found());
  }

  // neg -> "not" neg | primary
  void parse_not() {
    if (!at(K::KwNot)) return parse_primary();
    if (too_deep()) return;
    start(NodeKind::NotGuard);
    bump();
    ++depth_;
    parse_operand_of("'not'", [&] { parse_not(); });
    --depth_;
    finish();
  }

  // primary -> atom | "(" guard ")"
  void parse_primary() {
    if (at(K::Ident)) return parse_atom();
    if (!at(K::LParen)) {
      error_here("expected a condition, such as movedBy(0.5) or clear(front); found " + found());
      return;
    }
    if (too_deep()) return;
    uint32_t open = offs_[cur_];
    start(NodeKind::ParenGuard);
    bump();
    ++depth_, ++parens_;
    if (at(K::Ident) || at(K::KwNot) || at(K::LParen)) parse_or();
    else error_here("expected a condition inside '('; found " + found());
    --depth_, --parens_;
    if (!eat(K::RParen) && !failed_step_)
      error_here("expected ')' to close the '(' at " + where(open) + "; found " + found());
    finish();
  }

  // atom -> NAME [ "(" [ value { "," value } ] ")" ]
  void parse_atom() {
    std::string_view name = cur_text();
    start(NodeKind::Atom);
    bump();
    if (at(K::LParen) && !newline_before_) parse_value_list({"the arguments of '", name, "'"});
    finish();
  }

  // "(" [ value { "," value } ] ")"
  void parse_value_list(const What& what) {
    start(NodeKind::ValueList);
    bump();
    parse_comma_list(what, [&] { parse_plain_value(); });
    finish();
  }

  void parse_plain_value() {
    if (at(K::Ident) && peek_second() == K::Equals) {
      error_here("write plain values here, in order, without 'name ='");
      start(NodeKind::Error);
      bump();
      bump();
      finish();
    }
    if (!parse_value()) error_here("expected a value (a number or a name); found " + found());
  }

  // ---- provenance ----
  // provenance -> pose [ "guessed" ] [ seen ] | "guessed" [ seen ] | seen
  void parse_provenance() {
    if (!at(K::At) && !at(K::KwGuessed) && !at(K::KwSeen)) return;
    start(NodeKind::Provenance);
    if (at(K::At)) parse_pose();
    eat(K::KwGuessed);
    if (at(K::KwSeen)) parse_seen();
    finish();
  }

  // pose -> "@" "(" NUMBER "," NUMBER "," NUMBER ")"
  void parse_pose() {
    start(NodeKind::Pose);
    bump();
    if (at(K::LParen)) parse_value_list({"the pose"});
    else error_here("expected '(' after '@': a pose is written @(x, y, angle)");
    finish();
  }

  // seen -> "seen" "{" { atom } "}"
  void parse_seen() {
    uint32_t opened = offs_[cur_];
    start(NodeKind::Seen);
    bump();
    if (!eat(K::LBrace)) {
      error_here("expected '{' after 'seen', as in: seen { clear(front) }");
      return finish();
    }
    while (at(K::Ident)) parse_atom();
    if (!eat(K::RBrace))
      error_here("expected '}' to close 'seen' opened at " + where(opened) +
                 " (it lists only predicates, such as clear(front)); found " + found());
    finish();
  }

  std::string_view text_;
  const uint32_t* offs_;   // the tokens' offsets and kinds (tokens.h), Eof last
  const TokenKind* kinds_;
  uint32_t ntoks_;
  std::vector<Diagnostic>& diags_;
  TreeBuilder b_;
  uint32_t pos_ = 0;  // next token to put in the tree (may be trivia)
  uint32_t cur_ = 0;  // next significant token
  bool newline_before_ = false;  // a line ends between the previous significant token and cur_
  uint32_t prev_end_ = 0;        // end offset of the last significant token
  int depth_ = 0;
  int parens_ = 0;
  bool failed_step_ = false;  // an error was reported in the current step
  std::optional<SourceText> lines_;
  struct Located {
    uint32_t offset = 0;
    LineCol at{0, 0};  // line 0: nothing located yet
  } last_where_;
};

// Token checks and the parser report separately; the reader wants them by place.
void keep_first_in_order(std::vector<Diagnostic>& ds) {
  std::stable_sort(ds.begin(), ds.end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return a.begin < b.begin; });
  if (ds.size() <= kMaxDiagnostics) return;
  uint32_t at = ds[kMaxDiagnostics].begin;
  ds.resize(kMaxDiagnostics);
  ds.push_back({Severity::Error, at, at, "too many errors; fix the ones above first", {}});
}

}  // namespace

ParseResult parse(std::string text) {
  ParseResult r;
  if (text.size() >= kMaxTextBytes) {
    r.diagnostics.push_back({Severity::Error, 0, 0,
                             "this file is too large to read (" + std::to_string(text.size() >> 20) +
                                 " MiB; at most " + std::to_string(kMaxTextBytes >> 20) + " MiB)",
                             {}});
    text.clear();
  }
  TokenArrays tokens;
  if (lex_into(text, tokens)) check_tokens(text, tokens.offsets.span(), tokens.kinds.span(), r.diagnostics);
  Parser p(text, tokens, r.diagnostics);
  p.parse_file();
  r.tree = std::make_shared<const SyntaxTree>(p.builder().build(std::move(text), std::move(tokens)));
  keep_first_in_order(r.diagnostics);
  return r;
}

}  // namespace spbd::syntax
