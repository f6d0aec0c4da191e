// Golden tests of the language: diagnostics, formatter output, and the examples.
// Run with --update (or SPBD_UPDATE_GOLDENS=1) to rewrite the golden files; review the diff.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spbd/program/program.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"

namespace fs = std::filesystem;
using namespace spbd;

namespace {

bool g_update = false;
const fs::path kRoot = SPBD_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Goldens hold on any machine: LF line endings on both sides of a comparison.
std::string normalise(std::string s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i)
    if (!(s[i] == '\r' && i + 1 < s.size() && s[i + 1] == '\n')) out += s[i];
  return out;
}

void expect_golden(const fs::path& golden, const std::string& actual) {
  if (g_update) {
    std::ofstream(golden, std::ios::binary) << actual;
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with --update to create it";
  EXPECT_EQ(normalise(read(golden)), normalise(actual)) << "golden: " << golden;
}

std::vector<fs::path> files_in(const char* folder, const char* ext) {
  std::vector<fs::path> out;
  fs::path dir = kRoot / folder;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string test_name(const testing::TestParamInfo<fs::path>& info) {
  std::string n = info.param.stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

// Every file the tests touch round-trips through the lossless tree, byte for byte.
syntax::ParseResult parse_lossless(const std::string& text) {
  syntax::ParseResult r = syntax::parse(text);
  EXPECT_EQ(syntax::print(*r.tree), text) << "the tree lost or changed bytes";
  return r;
}

std::string relative_to_root(const fs::path& p) { return fs::relative(p, kRoot).generic_string(); }

std::string rendered_diagnostics(const fs::path& file) {
  std::string text = read(file);
  parse_lossless(text);
  program::CheckResult r = program::check_text(text);
  return syntax::render_all(r.diagnostics, syntax::SourceText(relative_to_root(file), r.program.tree->text()));
}

// The formatter's output parses cleanly, keeps its meaning and is a fixed point.
void expect_idempotent(const std::string& formatted) {
  syntax::ParseResult again = parse_lossless(formatted);
  ASSERT_TRUE(again.ok()) << "formatted text does not parse:\n" << formatted;
  EXPECT_EQ(syntax::format(*again.tree).value_or("<refused>"), formatted) << "format is not idempotent";
}

// ---- examples/ and tests/syntax/ok/: clean, canonical, lossless ----
class CleanFile : public testing::TestWithParam<fs::path> {};

TEST_P(CleanFile, ChecksCleanAndIsFormatted) {
  std::string text = read(GetParam());
  syntax::ParseResult parsed = parse_lossless(text);
  EXPECT_EQ(rendered_diagnostics(GetParam()), "");
  auto formatted = syntax::format(*parsed.tree);
  ASSERT_TRUE(formatted.has_value());
  EXPECT_EQ(*formatted, text) << relative_to_root(GetParam()) << " is not in the canonical layout (spbd fmt -i)";
  expect_idempotent(*formatted);
}

INSTANTIATE_TEST_SUITE_P(Examples, CleanFile, testing::ValuesIn(files_in("examples", ".task")), test_name);
INSTANTIATE_TEST_SUITE_P(SyntaxOk, CleanFile, testing::ValuesIn(files_in("tests/syntax/ok", ".task")), test_name);

// ---- tests/syntax/err/ and tests/check/: NAME.task -> NAME.diag ----
class DiagnosticFile : public testing::TestWithParam<fs::path> {};

TEST_P(DiagnosticFile, MatchesItsGolden) {
  std::string diags = rendered_diagnostics(GetParam());
  EXPECT_NE(diags, "") << "a file in this folder must produce diagnostics";
  fs::path golden = GetParam();
  expect_golden(golden.replace_extension(".diag"), diags);
}

INSTANTIATE_TEST_SUITE_P(SyntaxErr, DiagnosticFile, testing::ValuesIn(files_in("tests/syntax/err", ".task")),
                         test_name);
INSTANTIATE_TEST_SUITE_P(Check, DiagnosticFile, testing::ValuesIn(files_in("tests/check", ".task")), test_name);

// ---- tests/format/: NAME.input -> NAME.golden ----
class FormatFile : public testing::TestWithParam<fs::path> {};

TEST_P(FormatFile, MatchesItsGoldenAndIsIdempotent) {
  std::string text = read(GetParam());
  syntax::ParseResult parsed = parse_lossless(text);
  ASSERT_TRUE(parsed.ok()) << "a formatter input must parse cleanly";
  auto formatted = syntax::format(*parsed.tree);
  ASSERT_TRUE(formatted.has_value());
  fs::path golden = GetParam();
  expect_golden(golden.replace_extension(".golden"), *formatted);
  expect_idempotent(*formatted);
}

INSTANTIATE_TEST_SUITE_P(Format, FormatFile, testing::ValuesIn(files_in("tests/format", ".input")), test_name);

// No golden may be left without its input.
TEST(Goldens, EveryGoldenHasItsInput) {
  for (const char* dir : {"tests/syntax/err", "tests/check"})
    for (const auto& d : files_in(dir, ".diag"))
      EXPECT_TRUE(fs::exists(fs::path(d).replace_extension(".task"))) << d;
  for (const auto& g : files_in("tests/format", ".golden"))
    EXPECT_TRUE(fs::exists(fs::path(g).replace_extension(".input"))) << g;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--update") g_update = true;
  if (const char* env = std::getenv("SPBD_UPDATE_GOLDENS"); env && *env && std::string(env) != "0") g_update = true;
  return RUN_ALL_TESTS();
}
