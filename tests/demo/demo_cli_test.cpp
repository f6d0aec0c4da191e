// spbd demo record | compile as a user runs them: exit statuses, messages, files kept.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

const std::string kWorld = std::string(SPBD_SOURCE_DIR) + "/examples/worlds/patrol.world";

class DemoCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spbd_demo_cli_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome spbd(const std::string& args) {
    std::string cmd = "cd '" + dir_.string() + "' && '" SPBD_EXE "' " + args + " </dev/null >stdout 2>stderr";
    int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }
  Outcome record(const std::string& how, const std::string& out = "rec.json") {
    return spbd("demo record --world '" + kWorld + "' " + how + " -o " + out);
  }
  fs::path dir_;
};

TEST_F(DemoCli, RecordTakesExactlyOneWayToDrive) {
  Outcome none = record("");
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(none.err, "spbd demo record: give one of --waypoints, --drive, --velocity-log or --rosbag\n");
  spit(dir_ / "d.txt", "forward 1\n");
  Outcome two = record("--waypoints 1,1 --drive d.txt");
  EXPECT_EQ(two.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "rec.json"));
}

TEST_F(DemoCli, BadWaypointsAndScriptsAreNamedWhereTheyAre) {
  Outcome w = record("--waypoints '0,1 2;3'");
  EXPECT_EQ(w.status, 2);
  EXPECT_EQ(w.err,
            "--waypoints:1:5: error: a waypoint is x,y in metres with no space: 1.5,-2; not '2;3'\n"
            "  0,1 2;3\n"
            "      ^~~\n");
  spit(dir_ / "d.txt", "forward 1\nturn_lef 2\n");
  Outcome d = record("--drive d.txt");
  EXPECT_EQ(d.status, 2);
  EXPECT_EQ(d.err.substr(0, d.err.find('\n')), "d.txt:2:1: error: 'turn_lef' is not a motor state; did you mean 'turn_left'?");
  Outcome missing = record("--velocity-log nowhere.log");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nowhere.log"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir_ / "rec.json"));
  EXPECT_FALSE(fs::exists(dir_ / "rec.json.partial"));
}

TEST_F(DemoCli, RecordThenCompileWithoutOverwriting) {
  spit(dir_ / "d.txt", "forward 2\nturn_left 3\n");
  Outcome r = record("--drive d.txt");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "recorded 3 transitions in 5 s (the drive script ended): rec.json\n");
  EXPECT_FALSE(fs::exists(dir_ / "rec.json.partial"));
  Outcome c = spbd("demo compile rec.json --name turn -o t.task");
  ASSERT_EQ(c.status, 0) << c.err;
  std::string task = slurp(dir_ / "t.task");
  EXPECT_EQ(task.rfind("task turn from \"rec.json\" {\n  forward until movedBy(0.55) @(", 0), 0u) << task;
  spit(dir_ / "t.task", "# mine\n");
  Outcome again = spbd("demo compile rec.json -o t.task");
  EXPECT_EQ(again.status, 2);
  EXPECT_EQ(again.err, "spbd demo compile: 't.task' exists; give --force to overwrite it\n");
  EXPECT_EQ(slurp(dir_ / "t.task"), "# mine\n");
  EXPECT_EQ(spbd("demo compile rec.json --force -o t.task").status, 0);
  EXPECT_EQ(slurp(dir_ / "t.task").rfind("task rec from \"rec.json\" {", 0), 0u);
}

TEST_F(DemoCli, ForeignAndCutShortRecordings) {
  spit(dir_ / "a.task", "task a {\n}\n");
  Outcome foreign = spbd("demo compile a.task -o b.task");
  EXPECT_EQ(foreign.status, 1);
  EXPECT_EQ(foreign.err.substr(0, foreign.err.find('\n')),
            "a.task:1:1: error: not an spbd recording (its first line is not {\"format\": \"spbd-recording\", ...})");
  EXPECT_FALSE(fs::exists(dir_ / "b.task"));

  // The crash case: what a recording left when it stopped half-way through a line.
  spit(dir_ / "d.txt", "forward 2\nturn_left 3\n");
  ASSERT_EQ(record("--drive d.txt").status, 0);
  std::string whole = slurp(dir_ / "rec.json");
  spit(dir_ / "rec.json.partial", whole.substr(0, whole.rfind("\"type\":\"transition\"")));
  Outcome cut = spbd("demo compile rec.json.partial -o cut.task");
  EXPECT_EQ(cut.status, 0) << cut.err;
  EXPECT_NE(cut.err.find("warning: the recording was cut short: line "), std::string::npos) << cut.err;
  EXPECT_NE(slurp(dir_ / "cut.task").find("forward until movedBy(0.55)"), std::string::npos);
}

// Restoring a transition compile left out: its step, and where it goes, for spbd edit.
TEST_F(DemoCli, AStepLeftOutIsRestoredWhereItBelongs) {
  ASSERT_EQ(record("--waypoints '0,1 -1,1'").status, 0);
  ASSERT_EQ(spbd("demo compile rec.json -o t.task").status, 0);
  Outcome plain = spbd("demo step rec.json 4");  // counted from 1
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.rfind("turn_left until turnedBy(", 0), 0u) << plain.out;
  Outcome placed = spbd("demo step rec.json 4 --in t.task --task rec");
  ASSERT_EQ(placed.status, 0) << placed.err;
  EXPECT_EQ(placed.out, "2\t" + plain.out);
  std::string text = plain.out.substr(0, plain.out.size() - 1);
  Outcome inserted = spbd("edit t.task insert rec 2 '" + text + "'");
  ASSERT_EQ(inserted.status, 0) << inserted.err;
  EXPECT_EQ(spbd("check t.task").status, 0);
  EXPECT_EQ(spbd("fmt --check t.task").status, 0);
  std::string task = slurp(dir_ / "t.task");
  size_t turn = task.find("  turn_left until"), second = task.find("  achieve at(-1.00, 1.00)");
  EXPECT_LT(task.find("  achieve at(0.00, 1.00)"), turn);
  EXPECT_LT(turn, second);
  Outcome missing = spbd("demo step rec.json 99");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err.rfind("spbd demo step: the recording has ", 0), 0u) << missing.err;
  EXPECT_EQ(spbd("demo step rec.json 0").status, 2) << "the first is 1";
}

TEST_F(DemoCli, ABadNameIsRefused) {
  spit(dir_ / "d.txt", "forward 1\n");
  ASSERT_EQ(record("--drive d.txt").status, 0);
  Outcome c = spbd("demo compile rec.json --name goto -o t.task");
  EXPECT_EQ(c.status, 2);
  EXPECT_EQ(c.err, "spbd demo compile: 'goto' is a word of the language (a motor state, a command or a keyword), not a task name\n");
}

TEST_F(DemoCli, AFailedGotoEndsTheRecordingWhichIsKept) {
  Outcome r = record("--waypoints '0,1 5,2'");  // (5, 2) is inside the pillar
  EXPECT_EQ(r.status, 4) << r.err;
  std::string rec = slurp(dir_ / "rec.json");
  EXPECT_NE(rec.find("\"reason\":\"goto(5, 2) failed: the goal (5.00, 2.00) is inside a wall or too close to one: "
                     "the robot fits no nearer than (4.49, 1.99), 0.51 m away\""),
            std::string::npos) << rec;
  EXPECT_NE(rec.find("\"waypoint\":0"), std::string::npos);
}

TEST_F(DemoCli, TheTimeLimitEndsTheRecording) {
  spit(dir_ / "d.txt", "forward 100\n");
  Outcome r = spbd("demo record --world '" + kWorld + "' --drive d.txt --max-time 2 -o rec.json");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(r.out, "recorded 2 transitions in 2 s (the recording reached its time limit (2 s)): rec.json\n");
}

// The classifier's thresholds (docs/demonstration.md), set for one recording.
TEST_F(DemoCli, TheClassifierThresholdsAreFlags) {
  // A joystick let go for a tenth of a second: a blip the dwell drops, unless it is 0.
  spit(dir_ / "blip.log", "0 0.3 0\n1.0 0 0\n1.1 0.3 0\n2.0 0 0\n2.5 0 0\n");
  Outcome plain = record("--velocity-log blip.log");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out, "recorded 2 transitions in 2.5 s (the velocity log ended): rec.json\n");
  Outcome at_once = record("--velocity-log blip.log --dwell 0", "at_once.json");
  ASSERT_EQ(at_once.status, 0) << at_once.err;
  EXPECT_EQ(at_once.out, "recorded 4 transitions in 2.5 s (the velocity log ended): at_once.json\n");
  // 0.3 m/s is not going when going starts at 0.5 m/s.
  Outcome slow = record("--velocity-log blip.log --going 0.5,0.4", "slow.json");
  ASSERT_EQ(slow.status, 0) << slow.err;
  EXPECT_EQ(slow.out, "recorded 0 transitions in 2.5 s (the velocity log ended): slow.json\n");
  // A slow turn, 5.7 degrees/s: below the default 8.6, a turn from 3 on.
  spit(dir_ / "turn.log", "0 0 0.1\n2.0 0 0\n2.5 0 0\n");
  Outcome no_turn = record("--velocity-log turn.log", "no_turn.json");
  EXPECT_EQ(no_turn.out, "recorded 0 transitions in 2.5 s (the velocity log ended): no_turn.json\n");
  Outcome turn = record("--velocity-log turn.log --turning 3,1", "turn.json");
  EXPECT_EQ(turn.out, "recorded 2 transitions in 2.5 s (the velocity log ended): turn.json\n");
  ASSERT_EQ(spbd("demo compile turn.json -o turn.task").status, 0);
  EXPECT_NE(slurp(dir_ / "turn.task").find("turn_left until turnedBy("), std::string::npos) << slurp(dir_ / "turn.task");
}

TEST_F(DemoCli, ThresholdsThatWouldFlipEachTickAreRefused) {
  spit(dir_ / "d.txt", "forward 1\n");
  Outcome going = record("--drive d.txt --going 0.02,0.05");
  EXPECT_EQ(going.status, 2);
  EXPECT_EQ(going.err, "spbd demo record: --going takes ENTER,EXIT (m/s) with ENTER above EXIT, not 0.02,0.05\n");
  Outcome turning = record("--drive d.txt --turning 5,5");
  EXPECT_EQ(turning.status, 2);
  EXPECT_EQ(turning.err, "spbd demo record: --turning takes ENTER,EXIT (degrees/s) with ENTER above EXIT, not 5,5\n");
  EXPECT_EQ(record("--drive d.txt --dwell -1").status, 2);
  EXPECT_EQ(record("--drive d.txt --going 0.1").status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "rec.json"));
  EXPECT_FALSE(fs::exists(dir_ / "rec.json.partial"));
}

TEST_F(DemoCli, AWorldThatCannotBeLoaded) {
  Outcome r = spbd("demo record --world nowhere.world --waypoints 1,1 -o rec.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("nowhere.world"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "rec.json"));
}

}  // namespace
