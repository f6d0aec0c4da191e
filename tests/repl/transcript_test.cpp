// Golden transcripts: each tests/repl/NAME.in is read by `spbd repl --echo -e NAME.in`
// in a fresh folder holding a link to the repository's examples/; what it prints and
// its exit status must be NAME.out. SPBD_UPDATE_GOLDENS=1 rewrites the .out files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path here() { return fs::path(SPBD_SOURCE_DIR) / "tests" / "repl"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> transcripts() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(here()))
    if (e.path().extension() == ".in") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Transcript : public testing::TestWithParam<std::string> {};

TEST_P(Transcript, OutputMatchesItsGolden) {
  fs::path dir = fs::temp_directory_path() / ("spbd_repl_" + GetParam() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(SPBD_SOURCE_DIR) / "examples", dir / "examples");
  fs::copy_file(here() / (GetParam() + ".in"), dir / (GetParam() + ".in"));
  std::string cmd = "cd '" + dir.string() + "' && '" SPBD_EXE "' repl --quiet --echo --world examples/worlds/patrol.world -e " +
                    GetParam() + ".in >out.txt 2>&1";
  int raw = std::system(cmd.c_str());
  std::string transcript = slurp(dir / "out.txt") + "exit: " + std::to_string(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1) + "\n";
  fs::remove_all(dir);
  fs::path golden = here() / (GetParam() + ".out");
  const char* update = std::getenv("SPBD_UPDATE_GOLDENS");
  if (update && *update && std::string(update) != "0") {
    std::ofstream(golden, std::ios::binary) << transcript;
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with SPBD_UPDATE_GOLDENS=1 to create it";
  EXPECT_EQ(transcript, slurp(golden)) << "spbd repl -e " << GetParam() << ".in";
}

INSTANTIATE_TEST_SUITE_P(Repl, Transcript, testing::ValuesIn(transcripts()), [](const auto& p) { return p.param; });

}  // namespace
