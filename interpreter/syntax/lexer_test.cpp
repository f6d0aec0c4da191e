// Unit tests of the lexer: tokens cover the text, kinds are right.
#include "spbd/syntax/lexer.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "syntax/token_check.h"
#include "syntax/tokens.h"

namespace spbd::syntax {
namespace {

std::vector<TokenKind> kinds(std::string_view text) {
  std::vector<TokenKind> out;
  for (const Token& t : lex(text)) out.push_back(t.kind);
  return out;
}

// The tokens' texts, Eof left out.
std::vector<std::string_view> texts(std::string_view text) {
  std::vector<Token> toks = lex(text);
  std::vector<std::string_view> out;
  for (size_t i = 0; i + 1 < toks.size(); ++i)
    out.push_back(text.substr(toks[i].offset, toks[i + 1].offset - toks[i].offset));
  return out;
}

using Texts = std::vector<std::string_view>;

TEST(Lexer, EndsWithEofAtTheEnd) {
  auto toks = lex("task");
  ASSERT_EQ(toks.size(), 2u);
  EXPECT_EQ(toks[1].kind, TokenKind::Eof);
  EXPECT_EQ(toks[1].offset, 4u);
}

TEST(Lexer, KeywordsAndPunctuation) {
  using K = TokenKind;
  EXPECT_EQ(kinds("task x(a=1){}"),
            (std::vector<K>{K::KwTask, K::Whitespace, K::Ident, K::LParen, K::Ident, K::Equals,
                            K::Number, K::RParen, K::LBrace, K::RBrace, K::Eof}));
  EXPECT_EQ(kinds("on a -> b"), (std::vector<K>{K::KwOn, K::Whitespace, K::Ident, K::Whitespace,
                                                K::Arrow, K::Whitespace, K::Ident, K::Eof}));
}

TEST(Lexer, NegativeNumbersAndArrow) {
  using K = TokenKind;
  EXPECT_EQ(kinds("-0.5"), (std::vector<K>{K::Number, K::Eof}));
  EXPECT_EQ(kinds(".5"), (std::vector<K>{K::Number, K::Eof}));
  EXPECT_EQ(kinds("->"), (std::vector<K>{K::Arrow, K::Eof}));
  EXPECT_EQ(kinds("-x"), (std::vector<K>{K::Error, K::Ident, K::Eof}));
}

TEST(Lexer, CrLfIsOneNewline) {
  using K = TokenKind;
  EXPECT_EQ(kinds("a\r\nb\rc"), (std::vector<K>{K::Ident, K::Newline, K::Ident, K::Whitespace,
                                                 K::Ident, K::Eof}));
}

TEST(Lexer, CommentRunsToTheEndOfTheLine) {
  using K = TokenKind;
  EXPECT_EQ(kinds("a # b { c\r\nd"),
            (std::vector<K>{K::Ident, K::Whitespace, K::Comment, K::Newline, K::Ident, K::Eof}));
}

TEST(Lexer, UnderscoreAloneIsAny) {
  using K = TokenKind;
  EXPECT_EQ(kinds("_ _x"), (std::vector<K>{K::Underscore, K::Whitespace, K::Ident, K::Eof}));
}

TEST(Lexer, BinaryBytesMergeIntoOneErrorToken) {
  using K = TokenKind;
  EXPECT_EQ(kinds("\xff\xfe\x01"), (std::vector<K>{K::Error, K::Eof}));
}

TEST(Lexer, UnterminatedStringStopsAtTheLineEnd) {
  using K = TokenKind;
  EXPECT_EQ(kinds("\"abc\nx"), (std::vector<K>{K::String, K::Newline, K::Ident, K::Eof}));
}

TEST(Lexer, EmptyTextIsJustEof) {
  auto toks = lex("");
  ASSERT_EQ(toks.size(), 1u);
  EXPECT_EQ(toks[0].kind, TokenKind::Eof);
  EXPECT_EQ(toks[0].offset, 0u);
}

TEST(Lexer, EveryKeyword) {
  using K = TokenKind;
  EXPECT_EQ(kinds("task from until achieve and or not loop break when on seen guessed"),
            (std::vector<K>{K::KwTask, K::Whitespace, K::KwFrom, K::Whitespace, K::KwUntil,
                            K::Whitespace, K::KwAchieve, K::Whitespace, K::KwAnd, K::Whitespace,
                            K::KwOr, K::Whitespace, K::KwNot, K::Whitespace, K::KwLoop,
                            K::Whitespace, K::KwBreak, K::Whitespace, K::KwWhen, K::Whitespace,
                            K::KwOn, K::Whitespace, K::KwSeen, K::Whitespace, K::KwGuessed,
                            K::Eof}));
}

TEST(Lexer, KeywordsAreWholeWordsAndCaseMatters) {
  using K = TokenKind;
  EXPECT_EQ(kinds("tasks Task _task on2 forward"),
            (std::vector<K>{K::Ident, K::Whitespace, K::Ident, K::Whitespace, K::Ident,
                            K::Whitespace, K::Ident, K::Whitespace, K::Ident, K::Eof}));
}

TEST(Lexer, NumberForms) {
  EXPECT_EQ(texts("1 1. .5 -2.5 +3 1e3 2.5E-2 1e+4"),
            (Texts{"1", " ", "1.", " ", ".5", " ", "-2.5", " ", "+3", " ", "1e3", " ", "2.5E-2", " ", "1e+4"}));
  EXPECT_EQ(kinds("-.5"), (std::vector<TokenKind>{TokenKind::Number, TokenKind::Eof}));
}

TEST(Lexer, LettersGluedToANumberStayInIt) {
  // So that the parser can say "'0.2m' is not a number".
  EXPECT_EQ(texts("0.2m 1.2.3 1e 90deg"), (Texts{"0.2m", " ", "1.2.3", " ", "1e", " ", "90deg"}));
}

TEST(Lexer, SignsWithoutDigitsAreStray) {
  using K = TokenKind;
  EXPECT_EQ(kinds("+x"), (std::vector<K>{K::Error, K::Ident, K::Eof}));
  EXPECT_EQ(kinds("- 1"), (std::vector<K>{K::Error, K::Whitespace, K::Number, K::Eof}));
  EXPECT_EQ(kinds("."), (std::vector<K>{K::Error, K::Eof}));
}

TEST(Lexer, AStrayPunctuationCharacterIsATokenOfItsOwn) {
  EXPECT_EQ(texts("$$-$"), (Texts{"$$", "-", "$"}));
  EXPECT_EQ(texts("-\x01\xff"), (Texts{"-", "\x01\xff"}));
  EXPECT_EQ(texts("--"), (Texts{"-", "-"}));
}

TEST(Lexer, Strings) {
  EXPECT_EQ(texts("\"a b\" \"\" \"q\\\"q\" \"back\\\\\""),
            (Texts{"\"a b\"", " ", "\"\"", " ", "\"q\\\"q\"", " ", "\"back\\\\\""}));
}

TEST(Lexer, UnterminatedStringStopsBeforeCrLf) {
  EXPECT_EQ(texts("\"abc\r\nx"), (Texts{"\"abc", "\r\n", "x"}));
  EXPECT_EQ(texts("\"abc\\\nx"), (Texts{"\"abc\\", "\n", "x"}));  // a backslash at the line's end
  EXPECT_EQ(texts("\"abc"), (Texts{"\"abc"}));
}

TEST(Lexer, CarriageReturns) {
  using K = TokenKind;
  EXPECT_EQ(kinds("\r\r\n"), (std::vector<K>{K::Whitespace, K::Newline, K::Eof}));
  EXPECT_EQ(texts("a\r"), (Texts{"a", "\r"}));
  EXPECT_EQ(texts("# c\r\n"), (Texts{"# c", "\r\n"}));
  EXPECT_EQ(texts("# c\rd\n"), (Texts{"# c\rd", "\n"}));  // a lone CR does not end a comment
}

TEST(Lexer, WhitespaceRunsAreOneToken) {
  EXPECT_EQ(texts(" \t\f\v x"), (Texts{" \t\f\v ", "x"}));
}

TEST(Lexer, PunctuationAndArrow) {
  EXPECT_EQ(texts("{}(),=@;->"), (Texts{"{", "}", "(", ")", ",", "=", "@", ";", "->"}));
}

TEST(Lexer, MultiByteCharactersStayWhole) {
  EXPECT_EQ(texts("\xC3\xA9x\xE2\x82\xAC"), (Texts{"\xC3\xA9", "x", "\xE2\x82\xAC"}));
}

TEST(Lexer, TokensCoverAnyBytesInOrder) {
  std::mt19937 gen(7);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 200);
  for (int round = 0; round < 300; ++round) {
    std::string text(static_cast<size_t>(length(gen)), '\0');
    for (char& c : text) c = static_cast<char>(byte(gen));
    std::vector<Token> toks = lex(text);
    ASSERT_FALSE(toks.empty());
    EXPECT_EQ(toks.front().offset, 0u);
    EXPECT_EQ(toks.back().kind, TokenKind::Eof);
    EXPECT_EQ(toks.back().offset, text.size());
    for (size_t i = 1; i < toks.size(); ++i) {
      EXPECT_LT(toks[i - 1].offset, toks[i].offset) << "an empty token before the end";
      EXPECT_NE(toks[i - 1].kind, TokenKind::Eof);
    }
  }
}

// parse() skips check_tokens when lex_into says no token needs it: that must lose no
// diagnostic. And lex_into gives the tokens lex() gives.
void expect_check_skipped_only_when_clean(const std::string& text) {
  TokenArrays arrays;
  bool suspect = lex_into(text, arrays);
  std::vector<Token> toks = lex(text);
  ASSERT_EQ(arrays.kinds.size(), toks.size()) << text;
  for (size_t i = 0; i < toks.size(); ++i) {
    ASSERT_EQ(arrays.offsets[i], toks[i].offset) << text;
    ASSERT_EQ(arrays.kinds[i], toks[i].kind) << text;
  }
  std::vector<Diagnostic> diags;
  check_tokens(text, arrays.offsets.span(), arrays.kinds.span(), diags);
  if (!suspect) {
    EXPECT_TRUE(diags.empty()) << "a diagnostic would be lost on: " << text;
  }
}

TEST(Lexer, TokenChecksAreSkippedOnlyForCleanText) {
  for (const char* text : {"task t { forward until movedBy(1.5) @(0.5, -1, 90) seen { at(1, 2) } }",
                           "# plain comment\n", "1e3 2.5E-2 1.", "\"demos/a.json\""}) {
    TokenArrays arrays;
    EXPECT_FALSE(lex_into(text, arrays)) << text;  // the fast path is taken on clean text
  }
  for (const char* text : {"0.2m", "1.2.3", "1e", "90deg", "\"abc", "\"a\\\xC3\xA9\"", "# caf\xE9",
                           "# caf\xC3\xA9", "\"\xFF\"", "$", "\x01", "\xC2\xB0", "-", "+x", ".", "a\rb"}) {
    expect_check_skipped_only_when_clean(text);
  }
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 60);
  const std::string alphabet = "ab1.eE+-\"\\# \n\r{}()";
  std::uniform_int_distribution<size_t> pick(0, alphabet.size() - 1);
  for (int round = 0; round < 3000; ++round) {
    std::string text(static_cast<size_t>(length(gen)), '\0');
    for (char& c : text) c = round % 2 ? static_cast<char>(byte(gen)) : alphabet[pick(gen)];
    expect_check_skipped_only_when_clean(text);
  }
}

TEST(Lexer, DescribeAndSpelling) {
  EXPECT_EQ(describe(TokenKind::LBrace), "'{'");
  EXPECT_EQ(describe(TokenKind::KwUntil), "'until'");
  EXPECT_EQ(describe(TokenKind::Number), "a number");
  EXPECT_EQ(spelling(TokenKind::Arrow), "->");
  EXPECT_EQ(spelling(TokenKind::KwSeen), "seen");
  EXPECT_EQ(spelling(TokenKind::KwGuessed), "guessed");
  EXPECT_EQ(spelling(TokenKind::Ident), "");
  EXPECT_TRUE(is_motor_state("turn_left"));
  EXPECT_FALSE(is_motor_state("goto"));
  ASSERT_NE(find_command("goto"), nullptr);
  EXPECT_EQ(find_command("goto")->arity, 2);
  EXPECT_EQ(find_command("forward"), nullptr);
}

}  // namespace
}  // namespace spbd::syntax
