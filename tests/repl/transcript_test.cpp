// Golden transcripts: each tests/repl/NAME.in is read by `spbd repl --echo -e NAME.in`
// in a fresh folder holding a link to the repository's examples/; what it prints and
// its exit status must be NAME.out. SPBD_UPDATE_GOLDENS=1 rewrites the .out files.
#include <unistd.h>

#include "../support/harness.h"

namespace {

using namespace spbd::tests;

fs::path here() { return fs::path(SPBD_SOURCE_DIR) / "tests" / "repl"; }

std::vector<std::string> transcripts() { return stems(here(), ".in"); }

class Transcript : public testing::TestWithParam<std::string> {};

TEST_P(Transcript, OutputMatchesItsGolden) {
  fs::path dir = fs::temp_directory_path() / ("spbd_repl_" + GetParam() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(SPBD_SOURCE_DIR) / "examples", dir / "examples");
  fs::copy_file(here() / (GetParam() + ".in"), dir / (GetParam() + ".in"));
  std::string cmd = "cd '" + dir.string() + "' && '" SPBD_EXE "' repl --quiet --echo --world examples/worlds/patrol.world -e " +
                    GetParam() + ".in >out.txt 2>&1";
  int status = run_shell(cmd);
  std::string transcript = slurp(dir / "out.txt") + "exit: " + std::to_string(status) + "\n";
  fs::remove_all(dir);
  expect_golden(here() / (GetParam() + ".out"), transcript, "spbd repl -e " + GetParam() + ".in");
}

INSTANTIATE_TEST_SUITE_P(Repl, Transcript, testing::ValuesIn(transcripts()), [](const auto& p) { return p.param; });

}  // namespace
