// Tests of the spbd executable: exit statuses, output streams, atomic in-place formatting.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

class Cli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spbd_cli_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs spbd with `args` (a shell-quoted string) in the test's folder.
  Outcome spbd(const std::string& args, const std::string& input = "") {
    spit(dir_ / "stdin", input);
    std::string cmd = "cd '" + dir_.string() + "' && '" SPBD_EXE "' " + args + " <stdin >stdout 2>stderr";
    int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }
  fs::path file(const std::string& name, const std::string& text) {
    spit(dir_ / name, text);
    return dir_ / name;
  }
  fs::path dir_;
};

const char* kClean = "task t {\n  forward until movedBy(1)\n}\n";
const char* kMessy = "task t {   forward until movedBy( 1 ) }";
const char* kBroken = "task t {\n  forwards until movedBy(1)\n}\n";

TEST_F(Cli, CheckCleanFileExitsZeroAndPrintsNothing) {
  file("a.task", kClean);
  Outcome o = spbd("check a.task");
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "");
}

TEST_F(Cli, CheckReportsFileLineColumnWithCaretAndExitsOne) {
  file("a.task", kBroken);
  Outcome o = spbd("check a.task");
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.err,
            "a.task:2:3: error: unknown motor state 'forwards'; did you mean 'forward'?\n"
            "    forwards until movedBy(1)\n"
            "    ^~~~~~~~\n");
}

TEST_F(Cli, CheckOfAMissingFileExitsTwoAndNamesIt) {
  Outcome o = spbd("check nowhere.task");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "spbd check: cannot read 'nowhere.task': No such file or directory\n");
}

TEST_F(Cli, CheckOfAFolderExitsTwo) {
  fs::create_directories(dir_ / "sub");
  Outcome o = spbd("check sub");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("it is a folder"), std::string::npos);
}

TEST_F(Cli, CheckReadsStandardInput) {
  Outcome o = spbd("check -", kBroken);
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.err.rfind("<stdin>:2:3: error:", 0), 0u) << o.err;
}

TEST_F(Cli, CheckOfBinaryDataExitsOne) {
  file("junk.task", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\xff\xfe", 12));
  Outcome o = spbd("check junk.task");
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.err.find("junk.task:1:1: error:"), std::string::npos) << o.err;
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(spbd("").status, 2);
  EXPECT_EQ(spbd("check").status, 2);
  EXPECT_EQ(spbd("frobnicate").status, 2);
  EXPECT_EQ(spbd("fmt --check -i a.task").status, 2);
}

TEST_F(Cli, HelpOnEverySubcommand) {
  for (const char* cmd : {"--help", "check --help", "fmt --help"}) {
    Outcome o = spbd(cmd);
    EXPECT_EQ(o.status, 0) << cmd;
    EXPECT_NE(o.out.find("Usage"), std::string::npos) << cmd;
  }
}

TEST_F(Cli, FmtPrintsTheCanonicalLayout) {
  file("a.task", kMessy);
  Outcome o = spbd("fmt a.task");
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.out, kClean);
}

TEST_F(Cli, FmtCheckNamesFilesThatWouldChange) {
  file("clean.task", kClean);
  file("messy.task", kMessy);
  EXPECT_EQ(spbd("fmt --check clean.task").status, 0);
  Outcome o = spbd("fmt --check clean.task messy.task");
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.out, "messy.task: would be reformatted\n");
}

TEST_F(Cli, FmtInPlaceRewritesAtomicallyAndKeepsPermissions) {
  fs::path p = file("a.task", kMessy);
  ::chmod(p.c_str(), 0640);
  Outcome o = spbd("fmt -i a.task");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(slurp(p), kClean);
  struct stat st {};
  ::stat(p.c_str(), &st);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary file left behind
    EXPECT_EQ(e.path().filename().string().find(".spbd-"), std::string::npos) << e.path();
}

TEST_F(Cli, FmtRefusesBrokenTextAndLeavesTheFileAlone) {
  fs::path p = file("a.task", kBroken);
  Outcome o = spbd("fmt -i a.task");
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(slurp(p), kBroken);
  EXPECT_NE(o.err.find("a.task:2:3: error:"), std::string::npos);
}

}  // namespace
