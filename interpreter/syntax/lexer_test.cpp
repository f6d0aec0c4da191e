// Unit tests of the lexer: tokens cover the text, kinds are right.
#include "spbd/syntax/lexer.h"

#include <gtest/gtest.h>

namespace spbd::syntax {
namespace {

std::vector<TokenKind> kinds(std::string_view text) {
  std::vector<TokenKind> out;
  for (const Token& t : lex(text)) out.push_back(t.kind);
  return out;
}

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

}  // namespace
}  // namespace spbd::syntax
