// Unit tests of diagnostics: line:col in characters, the caret under the right place,
// long lines windowed, unprintable bytes shown as '?', and near-word suggestions.
#include "spbd/syntax/diagnostic.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace spbd::syntax {
namespace {

Diagnostic error_at(uint32_t begin, uint32_t end, std::string message) {
  return {Severity::Error, begin, end, std::move(message), {}};
}

std::string render_in(std::string_view text, const Diagnostic& d) {
  return render(d, SourceText("input.task", text));
}

TEST(Diagnostic, LineAndColumnAreOneBased) {
  SourceText s("f", "ab\ncd\n");
  EXPECT_EQ(s.locate(0).line, 1u);
  EXPECT_EQ(s.locate(0).column, 1u);
  EXPECT_EQ(s.locate(4).line, 2u);
  EXPECT_EQ(s.locate(4).column, 2u);
  EXPECT_EQ(s.locate(6).line, 3u);  // the empty line after the last line end
  EXPECT_EQ(s.locate(6).column, 1u);
  EXPECT_EQ(s.locate(999).line, 3u);  // past the end: the end
}

TEST(Diagnostic, LineTextLeavesOutTheLineEnd) {
  SourceText s("f", "a\r\nbc\nd");
  EXPECT_EQ(s.line_text(1), "a");
  EXPECT_EQ(s.line_text(2), "bc");
  EXPECT_EQ(s.line_text(3), "d");
  EXPECT_EQ(s.line_text(0), "");
  EXPECT_EQ(s.line_text(4), "");
}

TEST(Diagnostic, CrLfCountsAsOneLineEnd) {
  EXPECT_EQ(render_in("a\r\nbc\r\n", error_at(4, 5, "here")),
            "input.task:2:2: error: here\n"
            "  bc\n"
            "   ^\n");
}

TEST(Diagnostic, ATabIsOneColumnAndTheCaretLineKeepsIt) {
  EXPECT_EQ(render_in("\t\tfoo bar", error_at(6, 9, "here")),
            "input.task:1:7: error: here\n"
            "  \t\tfoo bar\n"
            "  \t\t    ^~~\n");
}

TEST(Diagnostic, MultiByteCharactersAreOneColumnEach) {
  // e-acute (2 bytes), euro (3), an emoji (4), then the word.
  std::string text = "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80 word";
  EXPECT_EQ(render_in(text, error_at(10, 14, "here")),
            "input.task:1:5: error: here\n"
            "  \xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80 word\n"
            "      ^~~~\n");
}

TEST(Diagnostic, ControlBytesArePrintedAsQuestionMarks) {
  EXPECT_EQ(render_in("a\x01" "b\x7F\x1B c", error_at(6, 7, "here")),
            "input.task:1:7: error: here\n"
            "  a?b?? c\n"
            "        ^\n");
}

TEST(Diagnostic, EveryBadByteIsOneColumnShownAsAQuestionMark) {
  // Stray continuation bytes, an overlong sequence, a surrogate, a truncated sequence.
  EXPECT_EQ(render_in("\x80\x80 x", error_at(3, 4, "here")),
            "input.task:1:4: error: here\n"
            "  ?? x\n"
            "     ^\n");
  EXPECT_EQ(render_in("\xE0\x80\x80 x", error_at(4, 5, "here")),
            "input.task:1:5: error: here\n"
            "  ??? x\n"
            "      ^\n");
  EXPECT_EQ(render_in("\xED\xA0\x80x", error_at(3, 4, "here")),
            "input.task:1:4: error: here\n"
            "  ???x\n"
            "     ^\n");
  EXPECT_EQ(render_in("ab\xE2\x82", error_at(4, 4, "here")),
            "input.task:1:5: error: here\n"
            "  ab??\n"
            "      ^\n");
}

TEST(Diagnostic, LongLinesAreWindowedAroundTheCaret) {
  std::string text = std::string(300, 'x') + "$" + std::string(100, 'y');
  EXPECT_EQ(render_in(text, error_at(300, 301, "here")),
            "input.task:1:301: error: here\n"
            "  ..." + std::string(50, 'x') + "$" + std::string(49, 'y') + "...\n"
            "     " + std::string(50, ' ') + "^\n");
}

TEST(Diagnostic, ALongLineIsCutOnTheRightOnly) {
  std::string text = "$" + std::string(200, 'y');
  EXPECT_EQ(render_in(text, error_at(0, 1, "here")),
            "input.task:1:1: error: here\n"
            "  $" + std::string(99, 'y') + "...\n"
            "  ^\n");
}

TEST(Diagnostic, TheUnderlineStopsWithTheShownLine) {
  std::string text = std::string(300, 'x') + std::string(200, 'y');
  std::string out = render_in(text, error_at(300, 500, "here"));
  // The window shows columns 251 to 350: the underline runs from 301 to 350.
  EXPECT_EQ(out.substr(out.rfind('\n', out.size() - 2) + 1),
            "     " + std::string(50, ' ') + "^" + std::string(49, '~') + "\n");
}

TEST(Diagnostic, AWideRangeOnOneLineIsUnderlined) {
  EXPECT_EQ(render_in("abc def", error_at(4, 7, "here")),
            "input.task:1:5: error: here\n"
            "  abc def\n"
            "      ^~~\n");
}

TEST(Diagnostic, ARangeOverSeveralLinesGetsOneCaret) {
  EXPECT_EQ(render_in("abc\ndef", error_at(1, 6, "here")),
            "input.task:1:2: error: here\n"
            "  abc\n"
            "   ^\n");
}

TEST(Diagnostic, AtTheEndOfTheText) {
  EXPECT_EQ(render_in("task t {", error_at(8, 8, "here")),
            "input.task:1:9: error: here\n"
            "  task t {\n"
            "          ^\n");
  EXPECT_EQ(render_in("", error_at(0, 0, "empty")),
            "input.task:1:1: error: empty\n"
            "  \n"
            "  ^\n");
}

TEST(Diagnostic, NotesFollowWithTheirPlace) {
  Diagnostic d = error_at(8, 8, "'}' expected");
  d.notes.push_back({0, "the task begins here"});
  EXPECT_EQ(render_in("task t {\n", d),
            "input.task:1:9: error: '}' expected\n"
            "  task t {\n"
            "          ^\n"
            "input.task:1:1: note: the task begins here\n");
}

TEST(Diagnostic, SeverityNames) {
  Diagnostic w{Severity::Warning, 0, 1, "careful", {}};
  EXPECT_EQ(render_in("a", w).substr(0, 29), "input.task:1:1: warning: care");
  EXPECT_FALSE(has_errors({w}));
  EXPECT_TRUE(has_errors({w, error_at(0, 1, "x")}));
}

TEST(Diagnostic, RenderAllKeepsTheOrderGiven) {
  std::string text = "ab";
  std::string out = render_all({error_at(1, 2, "second"), error_at(0, 1, "first")},
                               SourceText("input.task", text));
  EXPECT_LT(out.find("second"), out.find("first"));
}

TEST(ClosestWord, SuggestsTheNearestCandidate) {
  std::vector<std::string_view> states = {"neutral", "forward", "backward", "turn_left", "turn_right"};
  EXPECT_EQ(closest_word("forwad", states), "forward");
  EXPECT_EQ(closest_word("Forward", states), "forward");  // case does not count
  EXPECT_EQ(closest_word("trun_left", states), "turn_left");
  EXPECT_EQ(closest_word("turn_rigth", states), "turn_right");
  EXPECT_EQ(closest_word("bakward", states), "backward");
}

TEST(ClosestWord, SaysNothingWhenNothingIsClose) {
  std::vector<std::string_view> states = {"neutral", "forward", "backward", "turn_left", "turn_right"};
  EXPECT_EQ(closest_word("jump", states), "");
  EXPECT_EQ(closest_word("", states), "");
  EXPECT_EQ(closest_word("forward", {}), "");
  EXPECT_EQ(closest_word(std::string(100, 'f'), states), "");
}

TEST(ClosestWord, ShortWordsNeedACloseMatch) {
  EXPECT_EQ(closest_word("ot", {"at", "or"}), "at");  // one edit is allowed even for short words
  EXPECT_EQ(closest_word("xy", {"at"}), "");
}

}  // namespace
}  // namespace spbd::syntax
