// Golden traces: each tests/runs/NAME.args holds the arguments of one `spbd run`
// (paths from the repository's top); its trace and exit status must be NAME.trace.
// SPBD_UPDATE_GOLDENS=1 rewrites the .trace files instead; review the diff.
#include "../support/harness.h"

namespace {

using namespace spbd::tests;

fs::path root() { return fs::path(SPBD_SOURCE_DIR); }

std::vector<std::string> runs() { return stems(root() / "tests" / "runs", ".args"); }

class Run : public testing::TestWithParam<std::string> {};

TEST_P(Run, TraceMatchesItsGolden) {
  fs::path args = root() / "tests" / "runs" / (GetParam() + ".args");
  std::string line = slurp(args);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  fs::path out = fs::temp_directory_path() / ("spbd_run_" + GetParam() + ".out");
  std::string cmd = "cd '" + root().string() + "' && '" SPBD_EXE "' run " + line + " >'" + out.string() + "' 2>&1";
  int status = run_shell(cmd);
  std::string trace = slurp(out) + "exit: " + std::to_string(status) + "\n";
  fs::remove(out);
  expect_golden(root() / "tests" / "runs" / (GetParam() + ".trace"), trace, "spbd run " + line);
}

INSTANTIATE_TEST_SUITE_P(Paper, Run, testing::ValuesIn(runs()), [](const auto& p) { return p.param; });

}  // namespace
