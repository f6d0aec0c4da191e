// Bad input of every kind: binary data, text that is not UTF-8, NUL bytes, CRLF, huge
// lines, deep nesting. None may crash, lose a byte, flood diagnostics or blow up memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/views.h"

namespace spbd::syntax {
namespace {

enum class Expect { Clean, Diagnostics };

std::string repeat(std::string_view s, size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

// Formatting a broken tree may be refused; whatever it gives must be a fixed point.
void expect_format_refused_or_idempotent(const SyntaxTree& tree) {
  std::optional<std::string> once = format(tree);
  if (!once) return;
  ParseResult again = parse(*once);
  std::optional<std::string> twice = format(*again.tree);
  ASSERT_TRUE(twice.has_value()) << "formatted text is refused when formatted again";
  EXPECT_TRUE(*twice == *once) << "formatting is not idempotent";
}

// A tree costs at most this many bytes per byte of text. Junk with a node every two or
// three bytes (a stray '}' after another) costs more: a node alone is 17 bytes (tree.h).
constexpr size_t kMemoryPerByte = 20;
constexpr size_t kMemoryPerByteOfDenseJunk = 48;

// What holds for any input: the tree gives back every byte, diagnostics are where the
// text is bad and capped, they render, formatting is safe, and memory stays in proportion.
ParseResult expect_robust(const std::string& text, Expect expect,
                          size_t memory_per_byte = kMemoryPerByte) {
  ParseResult r = parse(text);
  EXPECT_TRUE(print(*r.tree) == text) << "the tree lost or changed bytes";
  if (expect == Expect::Clean) EXPECT_TRUE(r.diagnostics.empty());
  else EXPECT_FALSE(r.diagnostics.empty());
  EXPECT_LE(r.diagnostics.size(), kMaxDiagnostics + 1);
  for (const Diagnostic& d : r.diagnostics) {
    EXPECT_LE(d.begin, d.end);
    EXPECT_LE(d.end, text.size());
  }
  std::string shown = render_all(r.diagnostics, SourceText("input.task", text));
  EXPECT_EQ(shown.empty(), r.diagnostics.empty());
  expect_format_refused_or_idempotent(*r.tree);
  EXPECT_LE(r.tree->memory_bytes(), memory_per_byte * std::max<size_t>(text.size(), 4096));
  return r;
}

std::string random_bytes(size_t n, uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string out(n, '\0');
  for (char& c : out) c = static_cast<char>(byte(gen));
  return out;
}

TEST(BadInput, RandomBytes) {
  for (uint32_t seed : {1u, 2u, 3u}) expect_robust(random_bytes(1 << 20, seed), Expect::Diagnostics);
}

TEST(BadInput, ManySmallRandomInputs) {
  for (uint32_t seed = 0; seed < 500; ++seed) {
    std::string text = random_bytes(seed % 64, seed);
    ParseResult r = parse(text);
    ASSERT_TRUE(print(*r.tree) == text) << "seed " << seed;
    expect_format_refused_or_idempotent(*r.tree);
  }
}

// Random sequences of the language's own words: mostly broken, sometimes clean, and
// then formatting must give text that parses clean and formats to itself.
TEST(BadInput, RandomTokenSoup) {
  const std::vector<std::string_view> words = {
      "task", "t", "(", ")", "{", "}", ",", "=", "1", "-2.5", "_", "forward", "turn_left",
      "until", "a", "b(1)", "and", "or", "not", "loop", "loop 3", "break", "when", "on", "->",
      "achieve", "goto", "seen", "@", ";", "\n", "\n\n", " # c\n", "\"f\"", "from", "x = 1"};
  std::mt19937 gen(42);
  std::uniform_int_distribution<size_t> pick(0, words.size() - 1), length(1, 40);
  for (int i = 0; i < 2000; ++i) {
    std::string text;
    for (size_t n = length(gen); n > 0; --n) (text += words[pick(gen)]) += ' ';
    ParseResult r = parse(text);
    ASSERT_TRUE(print(*r.tree) == text) << text;
    ASSERT_LE(r.diagnostics.size(), kMaxDiagnostics + 1);
    expect_format_refused_or_idempotent(*r.tree);
    if (!r.ok()) continue;
    std::optional<std::string> f = format(*r.tree);
    ASSERT_TRUE(f.has_value()) << text;
    EXPECT_TRUE(parse(*f).ok()) << text << "\nformats to\n" << *f;
  }
}

TEST(BadInput, InvalidUtf8InCode) {
  auto r = expect_robust("task t { forw\xE9rd until movedBy(1) }\n", Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics[0].message, "this file is not UTF-8 text: byte 0xE9 cannot start a character");
  expect_robust("task \xC0\xAF { }", Expect::Diagnostics);     // overlong '/'
  expect_robust("task t { \xED\xA0\x80 }", Expect::Diagnostics);  // a surrogate
  expect_robust("task t { forward }\xF0\x9F", Expect::Diagnostics);  // cut short at the end
}

TEST(BadInput, InvalidUtf8InAComment) {
  auto r = expect_robust("task t { forward } # caf\xE9\n", Expect::Diagnostics);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "this comment is not UTF-8 text (byte 0xE9)");
  EXPECT_EQ(r.diagnostics[0].begin, 24u);
}

TEST(BadInput, InvalidUtf8InAString) {
  auto r = expect_robust("task t from \"demos/\xC3\x28.json\" { forward }\n", Expect::Diagnostics);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "quoted text that is not UTF-8 (byte 0xC3)");
  EXPECT_EQ(r.diagnostics[0].begin, 19u);
}

TEST(BadInput, ValidUtf8OutsideNamesIsReportedAsACharacter) {
  auto r = expect_robust("task caf\xC3\xA9 { }", Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics[0].message,
            "unexpected character '\xC3\xA9'; names use only the letters a-z, A-Z, digits and '_'");
}

TEST(BadInput, NulBytes) {
  std::string text("task t\0 { forward\0 }\n\0", 23);
  auto r = expect_robust(text, Expect::Diagnostics);
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].message, "unexpected control character 0x00");
  EXPECT_EQ(r.diagnostics[0].begin, 6u);
  std::string shown = render_all(r.diagnostics, SourceText("input.task", text));
  EXPECT_EQ(shown.find('\0'), std::string::npos) << "a NUL byte reached the rendered text";
}

TEST(BadInput, CrLfLineEnds) {
  expect_robust("task t {\r\n  forward until movedBy(1)\r\n  # c\r\n}\r\n", Expect::Clean);
  std::string text = "task t {\r\n  forward\r\n  forward until\r\n}\r\n";
  auto r = expect_robust(text, Expect::Diagnostics);
  EXPECT_EQ(render_all(r.diagnostics, SourceText("input.task", text)),
            "input.task:3:16: error: expected a condition after 'until', such as movedBy(0.5) or "
            "clear(front); found the end of the line\n"
            "    forward until\n"
            "                 ^\n");
  EXPECT_EQ(format(*parse("task t {\r\n  forward\r\n}\r\n").tree), "task t {\n  forward\n}\n");
}

TEST(BadInput, LoneCarriageReturnsAreNotLineEnds) {
  expect_robust("task t {\r  forward\r  backward\r}", Expect::Diagnostics);
}

TEST(BadInput, EmptyFile) {
  auto r = expect_robust("", Expect::Clean);
  EXPECT_EQ(format(*r.tree), "");
}

TEST(BadInput, OnlyComments) {
  auto r = expect_robust("# one\n\n\n# two\r\n#\n", Expect::Clean);
  EXPECT_EQ(format(*r.tree), "# one\n\n# two\n#\n");
}

TEST(BadInput, A50MegabyteComment) {
  std::string text = "task t {\n  forward # " + std::string(50 << 20, 'c') + "\n}\n";
  expect_robust(text, Expect::Clean);
}

TEST(BadInput, A50MegabyteIdentifier) {
  expect_robust("task t { " + std::string(50 << 20, 'x') + " }\n", Expect::Clean);
}

TEST(BadInput, A50MegabyteNameInAMessage) {
  // "unknown motor state 'xxx...'": the message quotes only the start of the name.
  auto r = expect_robust("task t { " + std::string(50 << 20, 'x') + " until a }\n", Expect::Diagnostics);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "unknown motor state '" + std::string(40, 'x') +
                                          "...'; the motor states are neutral, forward, backward, "
                                          "turn_left and turn_right");
}

TEST(BadInput, LongNamesAndNumbersAreQuotedShort) {
  std::string name(1000, 'n');
  for (std::string text : {"task " + name + " { forward until }", "task t { " + name + "(1) }",
                           "task t(" + name + " = ) {}", "task t { goto(1" + name + ", 2) }"}) {
    auto r = expect_robust(text, Expect::Diagnostics);
    for (const Diagnostic& d : r.diagnostics) EXPECT_LT(d.message.size(), 200u) << d.message;
  }
}

TEST(BadInput, ALongLineOfBrokenSteps) {
  // Each broken step names where its '(' was opened; that must not cost a pass over the
  // line per step (it once took half a minute for this line).
  std::string text = "task t { " + repeat("x(;", 200000) + " }\n";
  auto r = expect_robust(text, Expect::Diagnostics, kMemoryPerByteOfDenseJunk);
  EXPECT_EQ(r.diagnostics.size(), kMaxDiagnostics + 1);
  EXPECT_EQ(r.diagnostics[1].message, "expected ')' to close the arguments of 'x', opened at 1:14; found ';'");
}

TEST(BadInput, DeeplyNestedBlocksClosed) {
  const size_t n = 100000;
  auto r = expect_robust("task t { " + repeat("loop { ", n) + repeat("} ", n) + "}\n", Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics.size(), 1u);
}

TEST(BadInput, DeeplyNestedBlocksNeverClosed) {
  expect_robust("task t { " + repeat("loop { ", 100000), Expect::Diagnostics);
  expect_robust("task t {\n" + repeat("loop {\n", 100000), Expect::Diagnostics);
}

TEST(BadInput, DeeplyNestedBranches) {
  expect_robust("task t { " + repeat("on a -> loop { ", 50000) + repeat("} ", 50000) + "}",
                Expect::Diagnostics);
}

TEST(BadInput, DeeplyNestedParentheses) {
  const size_t n = 100000;
  auto r = expect_robust("task t { forward until " + repeat("(", n) + "a" + repeat(")", n) + " }",
                         Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics.size(), 1u);
  expect_robust("task t { forward until " + repeat("(", n) + "a }", Expect::Diagnostics);
  expect_robust("task t { forward until a" + repeat(")", n) + " }", Expect::Diagnostics);
}

TEST(BadInput, ManyNots) {
  auto r = expect_robust("task t { forward until " + repeat("not ", 100000) + "a }", Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics.size(), 1u);
}

TEST(BadInput, LongAndOrChains) {
  // The tree nests a chain to the left, so a long one is as deep as many parentheses;
  // the formatter and the program model walk it recursively.
  for (std::string_view op : {" and a", " or a", " and not a"}) {
    auto r = expect_robust("task t { forward until a" + repeat(op, 100000) + " }", Expect::Diagnostics);
    EXPECT_EQ(r.diagnostics.size(), 1u);
  }
}

TEST(BadInput, ManyTasksAndSteps) {
  expect_robust(repeat("task t { forward; backward until a(1) or b }\n", 20000), Expect::Clean);
  expect_robust(repeat("}", 100000), Expect::Diagnostics, kMemoryPerByteOfDenseJunk);
  expect_robust(repeat("task ", 100000), Expect::Diagnostics);
  expect_robust("task t {" + repeat(" forward until", 100000) + " }", Expect::Diagnostics);
}

TEST(BadInput, UnterminatedStringDoesNotSwallowTheFile) {
  std::string text = "task t from \"demos/x.json {\n  forward\n}\ntask u { backward }\n";
  auto r = expect_robust(text, Expect::Diagnostics);
  EXPECT_EQ(r.diagnostics[0].message, "this quoted text is not closed: add '\"' before the end of the line");
  EXPECT_EQ(FileView(*r.tree).tasks().size(), 2u);
}

}  // namespace
}  // namespace spbd::syntax
