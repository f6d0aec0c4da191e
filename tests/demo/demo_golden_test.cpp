// Golden demonstrations: each tests/demo/NAME.args holds the arguments of one `spbd demo
// record` (paths from the repository's top, -o left out). The recording is compiled;
// the task must be NAME.task, must check and be in the canonical layout, and must play
// back in the world it was shown in to completion, with the trace of NAME.trace.
// SPBD_UPDATE_GOLDENS=1 rewrites NAME.task and NAME.trace instead; review the diff.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path root() { return fs::path(SPBD_SOURCE_DIR); }
fs::path here() { return root() / "tests" / "demo"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Ran {
  int status = -1;
  std::string output;  // standard output and error
};

Ran run_in(const fs::path& folder, const std::string& args) {
  fs::path out = fs::temp_directory_path() / ("spbd_demo_" + std::to_string(::getpid()) + ".out");
  std::string cmd = "cd '" + folder.string() + "' && '" SPBD_EXE "' " + args + " >'" + out.string() + "' 2>&1";
  int raw = std::system(cmd.c_str());
  Ran r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out)};
  fs::remove(out);
  return r;
}

std::vector<std::string> demos() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(here()))
    if (e.path().extension() == ".args") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string world_of(const std::string& args) {
  size_t at = args.find("--world ");
  if (at == std::string::npos) return "";
  at += 8;
  return args.substr(at, args.find(' ', at) - at);
}

bool updating() {
  const char* update = std::getenv("SPBD_UPDATE_GOLDENS");
  return update && *update && std::string(update) != "0";
}

void expect_golden(const fs::path& golden, const std::string& actual, const std::string& what) {
  if (updating()) {
    std::ofstream(golden, std::ios::binary) << actual;
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with SPBD_UPDATE_GOLDENS=1 to create it";
  EXPECT_EQ(actual, slurp(golden)) << what;
}

class Demo : public testing::TestWithParam<std::string> {};

TEST_P(Demo, CompilesToItsGoldenAndPlaysBack) {
  const std::string name = GetParam();
  std::string args = slurp(here() / (name + ".args"));
  while (!args.empty() && (args.back() == '\n' || args.back() == '\r')) args.pop_back();
  fs::path dir = fs::temp_directory_path() / ("spbd_demo_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path recording = dir / (name + ".json");

  Ran recorded = run_in(root(), "demo record " + args + " -o '" + recording.string() + "'");
  ASSERT_EQ(recorded.status, 0) << recorded.output;
  Ran compiled = run_in(dir, "demo compile " + name + ".json -o " + name + ".task");
  ASSERT_EQ(compiled.status, 0) << compiled.output;
  std::string task = slurp(dir / (name + ".task"));
  expect_golden(here() / (name + ".task"), task, "spbd demo record " + args);

  Ran checked = run_in(dir, "check " + name + ".task");
  EXPECT_EQ(checked.status, 0) << checked.output;
  Ran formatted = run_in(dir, "fmt --check " + name + ".task");
  EXPECT_EQ(formatted.status, 0) << formatted.output;
  Ran played = run_in(dir, "run " + name + ".task --world '" + (root() / world_of(args)).string() + "' --max-time 300");
  EXPECT_NE(played.output.find("  completed\n"), std::string::npos) << played.output;
  expect_golden(here() / (name + ".trace"), played.output + "exit: " + std::to_string(played.status) + "\n",
                "spbd run " + name + ".task");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Recorded, Demo, testing::ValuesIn(demos()), [](const auto& p) { return p.param; });

}  // namespace
