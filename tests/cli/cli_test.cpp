// Tests of the spbd executable: exit statuses, output streams, atomic in-place formatting.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <chrono>

#include "../support/child.h"
#include "../support/harness.h"

namespace {

using namespace spbd::tests;

struct Outcome {
  int status;
  std::string out;
  std::string err;
};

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
    int status = run_shell(cmd);
    return {status, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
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
  for (const char* cmd : {"--help", "check --help", "fmt --help", "sim --help"}) {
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

// A 6 m room (the floorplan is drawn as blocks) with one robot 1 m from its east wall.
const char* kRoom = R"(
define wall model ( color "gray30" )
wall ( name "east" pose [3 0 0 0] size [0.2 6 1] )
wall ( name "west" pose [-3 0 0 0] size [0.2 6 1] )
position ( name "r0" pose [1.5 0 0 0] size [0.44 0.38 0.22]
           velocity_bounds [-0.5 0.5 0 0 0 0 -90 90] acceleration_bounds [-0.5 0.5 0 0 0 0 -90 90] )
)";

TEST_F(Cli, SimReportsTheCollisionAndWhereTheRobotEnds) {
  file("room.world", kRoom);
  Outcome o = spbd("sim room.world --duration 5 --drive 0.5,0");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("r0 collided with east"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("r0 at (2."), std::string::npos) << o.out;
}

TEST_F(Cli, SimTraceIsJsonLinesAndTheSameOnEveryRun) {
  file("room.world", kRoom);
  Outcome a = spbd("sim room.world --duration 1 --drive 0.3,20 --trace jsonl --seed 4");
  Outcome b = spbd("sim room.world --duration 1 --drive 0.3,20 --trace jsonl --seed 4");
  EXPECT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.out.rfind("{\"t\":0.100,\"event\":\"pose\",\"robot\":\"r0\",\"pose\":[1.5", 0), 0u) << a.out;
  EXPECT_EQ(std::count(a.out.begin(), a.out.end(), '\n'), 10);  // one line per step
}

TEST_F(Cli, SimOfABrokenWorldPointsAtTheMistake) {
  file("bad.world", "position ( name \"r0\" pose [1 2 0 0 )\n");
  Outcome o = spbd("sim bad.world");
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.err.rfind("bad.world:1:", 0), 0u) << o.err;
}

TEST_F(Cli, SimRendersTheOverheadView) {
  file("room.world", kRoom);
  Outcome o = spbd("sim room.world --duration 1 --render view.png");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(slurp(dir_ / "view.png").substr(1, 3), "PNG");
  EXPECT_EQ(spbd("sim room.world --duration 1 --render nowhere/view.png").status, 2);
}

}  // namespace

namespace {

const std::string kHall = std::string(SPBD_SOURCE_DIR) + "/examples/worlds/patrol.world";

TEST_F(Cli, RunTakesRepeatedOptionsBeforeTheFile) {
  file("sq.task", "task square(side = 1.0) {\n  loop 4 {\n    forward until movedBy(side)\n"
                  "    turn_left until turnedBy(90)\n  }\n}\n");
  file("a.lua", "tune(\"at\", { tolerance = 0.3 })\n");
  file("b.lua", "tune(\"near\", { max = 2 })\n");
  Outcome o = spbd("run --arg side=0.4 --models a.lua --models b.lua sq.task --world '" + kHall + "' --max-time 60");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("completed"), std::string::npos);
  EXPECT_EQ(spbd("run --arg side=0.4 sq.task --arg nope=1 --world '" + kHall + "'").status, 2);
}

TEST_F(Cli, RunSaysWhichRobotsItTakesAndThatASimulatedOneNeedsAWorld) {
  file("t.task", kClean);
  Outcome o = spbd("run t.task --robot stage --world '" + kHall + "'");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "spbd run: --robot takes sim, ros or ros:NAMESPACE (as ros:robot_0), not 'stage'\n");
  o = spbd("run t.task");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "spbd run: --world is needed to simulate a robot (or --robot ros)\n");
  o = spbd("demo record --waypoints 1,0 -o r.json");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "spbd demo record: --world is needed to simulate a robot (or --robot ros)\n");
  EXPECT_EQ(spbd("run t.task --robot sim --world '" + kHall + "' --max-time 30").status, 0);
}

// SIGINT and SIGTERM end playback as stopped: the trace ends with it, the robot is told
// to stop, and the exit status is the signal's (128 + its number).
TEST_F(Cli, RunEndsAsStoppedOnSigintAndSigterm) {
  file("far.task", "task far { turn_left until turnedBy(36000) }\n");
  for (int signal : {SIGINT, SIGTERM}) {
    fs::path trace = dir_ / "trace.txt";
    fs::remove(trace);
    Child run({SPBD_EXE, "run", (dir_ / "far.task").string(), "--world", kHall, "--realtime", "--trace-file",
               trace.string()},
              dir_ / "run.log");
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (slurp(trace).find("turn_left until") == std::string::npos && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // until it is under way
    ASSERT_NE(slurp(trace).find("turn_left until"), std::string::npos) << slurp(dir_ / "run.log");
    EXPECT_EQ(run.stop(signal), 128 + signal);
    std::vector<std::string> lines = lines_of(slurp(trace));
    ASSERT_FALSE(lines.empty());
    std::string said = std::string("stopped by ") + (signal == SIGINT ? "SIGINT" : "SIGTERM");
    EXPECT_NE(lines.back().find(said), std::string::npos) << slurp(trace);
  }
}

TEST_F(Cli, RunReportsAModelErrorWithItsPlaceAndExitsOne) {
  file("t.task", "task t {\n  forward until objectSpotted(ghost, center)\n}\n");
  Outcome o = spbd("run t.task --world '" + kHall + "'");
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("t.task:2:17"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("no object named 'ghost'"), std::string::npos) << o.out;
}

// The REPL edits one document: a second file would be loaded over the first and lost
// from the session without a word, so it is refused.
TEST_F(Cli, TheReplTakesOneTaskFileAndSaysSoForTwo) {
  file("a.task", kClean);
  file("b.task", kClean);
  Outcome o = spbd("repl --quiet a.task b.task");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("The following argument was not expected: b.task"), std::string::npos) << o.err;
  o = spbd("repl --quiet a.task", "list\n");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("loaded a.task (1 task)"), std::string::npos) << o.out;
}

}  // namespace
