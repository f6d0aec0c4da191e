// Golden traces: each tests/runs/NAME.args holds the arguments of one `spbd run`
// (paths from the repository's top); its trace and exit status must be NAME.trace.
// SPBD_UPDATE_GOLDENS=1 rewrites the .trace files instead; review the diff.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path root() { return fs::path(SPBD_SOURCE_DIR); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> runs() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(root() / "tests" / "runs"))
    if (e.path().extension() == ".args") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Run : public testing::TestWithParam<std::string> {};

TEST_P(Run, TraceMatchesItsGolden) {
  fs::path args = root() / "tests" / "runs" / (GetParam() + ".args");
  std::string line = slurp(args);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  fs::path out = fs::temp_directory_path() / ("spbd_run_" + GetParam() + ".out");
  std::string cmd = "cd '" + root().string() + "' && '" SPBD_EXE "' run " + line + " >'" + out.string() + "' 2>&1";
  int raw = std::system(cmd.c_str());
  std::string trace = slurp(out) + "exit: " + std::to_string(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1) + "\n";
  fs::remove(out);
  fs::path golden = root() / "tests" / "runs" / (GetParam() + ".trace");
  const char* update = std::getenv("SPBD_UPDATE_GOLDENS");
  if (update && *update && std::string(update) != "0") {
    std::ofstream(golden, std::ios::binary) << trace;
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with SPBD_UPDATE_GOLDENS=1 to create it";
  EXPECT_EQ(trace, slurp(golden)) << "spbd run " << line;
}

INSTANTIATE_TEST_SUITE_P(Paper, Run, testing::ValuesIn(runs()), [](const auto& p) { return p.param; });

}  // namespace
