// Golden tests of `spbd edit`. Each tests/edits/NAME.cmd holds one command a line: the
// arguments after `spbd edit`, as a shell reads them. They run in turn in a fresh folder
// holding copies of the fixtures (tests/edits/*.task); what they print, their exit
// statuses and how each fixture on disk differs afterwards must be NAME.out.
// SPBD_UPDATE_GOLDENS=1 rewrites the .out files instead; review the diff.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/harness.h"

namespace {

using namespace spbd::tests;

fs::path here() { return fs::path(SPBD_SOURCE_DIR) / "tests" / "edits"; }

// "unchanged", or the lines removed and added (a longest-common-subsequence diff, each
// line with its number in the old or the new file).
std::string on_disk(const std::string& before, const std::string& after) {
  if (before == after) return "unchanged\n";
  std::vector<std::string> a = lines_of(before), b = lines_of(after);
  std::vector<std::vector<size_t>> lcs(a.size() + 1, std::vector<size_t>(b.size() + 1, 0));
  for (size_t i = a.size(); i-- > 0;)
    for (size_t j = b.size(); j-- > 0;)
      lcs[i][j] = a[i] == b[j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
  std::string out = "changed:\n";
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i] == b[j]) {
      ++i, ++j;
    } else if (j < b.size() && (i == a.size() || lcs[i][j + 1] >= lcs[i + 1][j])) {
      out += "+" + std::to_string(j + 1) + ": " + b[j] + "\n";
      ++j;
    } else {
      out += "-" + std::to_string(i + 1) + ": " + a[i] + "\n";
      ++i;
    }
  }
  return out;
}

std::vector<std::string> cases() { return stems(here(), ".cmd"); }

std::vector<fs::path> fixtures() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(here()))
    if (e.path().extension() == ".task") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class Edit : public testing::TestWithParam<std::string> {};

TEST_P(Edit, OutputAndFilesMatchTheGolden) {
  fs::path dir = fs::temp_directory_path() / ("spbd_edits_" + std::to_string(::getpid()) + "_" + GetParam());
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const fs::path& f : fixtures()) fs::copy_file(f, dir / f.filename());
  std::string transcript;
  for (const std::string& line : lines_of(slurp(here() / (GetParam() + ".cmd")))) {
    if (line.empty() || line[0] == '#') continue;
    std::string cmd = "cd '" + dir.string() + "' && '" SPBD_EXE "' edit " + line + " >out 2>&1";
    int status = run_shell(cmd);
    transcript += "$ spbd edit " + line + "\n" + slurp(dir / "out") + "exit: " + std::to_string(status) + "\n";
  }
  for (const fs::path& f : fixtures())
    transcript += "--- " + f.filename().string() + " on disk: " + on_disk(slurp(f), slurp(dir / f.filename()));
  fs::remove_all(dir);
  expect_golden(here() / (GetParam() + ".out"), transcript, "spbd edit, " + GetParam() + ".cmd");
}

INSTANTIATE_TEST_SUITE_P(Golden, Edit, testing::ValuesIn(cases()), [](const auto& p) { return p.param; });

}  // namespace
