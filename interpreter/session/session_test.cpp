// The session: tasks defined exactly as typed, playback that pauses and stops, queries
// whose errors point into the typed line. (Atomic saves: storage's tests.)
#include "spbd/session/session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "spbd/world/loader.h"

namespace spbd::session {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<Session> open_hall() {
  Options o;
  o.world = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";
  Reply r;
  auto s = Session::open(o, r);
  EXPECT_TRUE(s) << r.text;
  return s;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(Session, ADefinitionReplacesItsTaskInPlaceAndNothingElse) {
  auto s = open_hall();
  std::string text = "# my tasks\ntask a {\n  forward until movedBy(1)  # far\n}\n\n# b calls a\ntask b { a }\n";
  ASSERT_TRUE(s->load(write("two.task", text).string()).ok);
  Reply r = s->define("task a { backward until movedBy(0.5) }", {});
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.text, "redefined a\n");
  EXPECT_EQ(s->text(), "# my tasks\ntask a { backward until movedBy(0.5) }\n\n# b calls a\ntask b { a }\n");
  r = s->define("task c {\n  b   # twice the typing\n}", {});
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_EQ(s->text(), "# my tasks\ntask a { backward until movedBy(0.5) }\n\n# b calls a\ntask b { a }\n\n"
                       "task c {\n  b   # twice the typing\n}\n");
}

// Wrong in meaning (an unknown predicate, a call of no task) is as wrong as a syntax
// error: the document stays as it was, and the error is placed in the text given, not
// in the file it would have gone into.
TEST(Session, ADefinitionWrongInMeaningChangesNothingAndSaysWhereInTheTypedText) {
  auto s = open_hall();
  ASSERT_TRUE(s->load(write("one.task", "task a { forward until movedBy(1) }\n").string()).ok);
  std::string before = s->text();
  Reply r = s->define("task a {\n  turn_left until nowhere(1)\n}", {"lua", 4, 1, ""});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.text.substr(0, r.text.find('\n')),
            "lua:5:19: error: unknown predicate 'nowhere'; the predicates are at, orientation, movedBy, turnedBy, "
            "objectSpotted, adjacent, near, clear, obstacle");
  EXPECT_NE(r.text.find("nothing was defined"), std::string::npos) << r.text;
  EXPECT_EQ(s->text(), before);
  EXPECT_FALSE(s->define("task b { missing }", {}).ok);
  EXPECT_EQ(s->text(), before);
}

TEST(Session, ABrokenDefinitionChangesNothingAndSaysWhereInTheTypedLine) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task a { forward until movedBy(1) }", {}).ok);
  std::string before = s->text();
  Reply r = s->define("task a { forward until }", {"repl", 7, 1, ""});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.text.substr(0, r.text.find('\n')),
            "repl:7:24: error: expected a condition after 'until', such as movedBy(0.5) or clear(front); found '}'");
  EXPECT_EQ(s->text(), before);
  r = s->query("at(1, x)", {"repl", 3, 3, "? at(1, x)"});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text.find("repl:3:9: error:"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("\n  ? at(1, x)\n          ^"), std::string::npos) << r.text;
}

TEST(Session, APausedTaskGoesOnAndAStoppedOneIsOver) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task far { forward until movedBy(2) }", {}).ok);
  ASSERT_TRUE(s->begin("far", {}).ok);
  int polls = 0;
  Reply r = s->advance({}, [&] { return ++polls == 5; });  // Ctrl-C at the fifth tick
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.text.rfind("paused 0.5 s", 0), 0u) << r.text;
  EXPECT_TRUE(s->running());
  robot::Pose2D paused = s->pose();
  r = s->advance({Advance::Until::Ticks, 3});
  EXPECT_GT(s->pose().y, paused.y);  // it went on
  r = s->stop();
  EXPECT_FALSE(s->running());
  EXPECT_EQ(r.text.rfind("stopped by the user", 0), 0u) << r.text;
  r = s->advance({});
  EXPECT_FALSE(r.ok);
}


// A caller that ticks on at once (the studio) leaves the robot its command between two
// advances, as a real robot needs (a stop after each tick would stand it still between
// them); halt() and a pause stop it. Time goes on outside playback here as a ROS robot's
// does between the studio's ticks.
TEST(Session, BetweenTicksTheRobotKeepsItsCommandUntilHaltedOrPaused) {
  world::WorldDiagnostics ds;
  std::optional<world::World> w = world::load_world(SPBD_SOURCE_DIR "/examples/worlds/patrol.world", {}, ds);
  ASSERT_TRUE(w) << ds.render();
  std::unique_ptr<Backend> b = simulated_backend(std::move(*w), 1);
  Backend& robot_side = *b;
  Reply r;
  auto s = Session::open(std::move(b), Options{}, r);
  ASSERT_TRUE(s) << r.text;
  ASSERT_TRUE(s->define("task far { forward until movedBy(5) }", {}).ok);
  ASSERT_TRUE(s->begin("far", {}).ok);
  auto speed_after_a_second = [&] {
    robot_side.robot().wait(1.0);
    return robot_side.frame().velocity.linear;
  };
  ASSERT_TRUE(s->advance({Advance::Until::Ticks, 10, false}).ok);
  EXPECT_GT(speed_after_a_second(), 0.25);  // still driving
  s->halt();
  EXPECT_EQ(speed_after_a_second(), 0.0);
  EXPECT_TRUE(s->running());
  ASSERT_TRUE(s->advance({Advance::Until::Ticks, 10}).ok);  // a pause
  EXPECT_EQ(speed_after_a_second(), 0.0);
}

TEST(Session, ReplacedTextIsKeptWithItsErrorsAndUndoTakesItBack) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task a { forward until movedBy(1) }", {}).ok);
  std::string good = s->text();
  uint64_t v = s->version();
  Reply r = s->replace_text("task a { forward until }\n");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text.find("session:1:24: error:"), std::string::npos) << r.text;
  EXPECT_EQ(s->text(), "task a { forward until }\n");
  EXPECT_EQ(s->version(), v + 1);
  auto doc = nlohmann::json::parse(s->document_json());
  EXPECT_FALSE(doc["ok"]);
  ASSERT_FALSE(doc["diagnostics"].empty());
  EXPECT_EQ(doc["diagnostics"][0]["line"], 1);
  EXPECT_EQ(doc["diagnostics"][0]["col"], 24);
  EXPECT_TRUE(s->undo().ok);
  EXPECT_EQ(s->text(), good);
  EXPECT_EQ(s->version(), v + 2);
}

TEST(Session, AnEditInJsonAppliesAndABadOneChangesNothing) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task a {\n  forward until movedBy(1) @(1, 0, 0) seen { clear(front) }  # go\n}", {}).ok);
  std::string before = s->text();
  uint64_t v = s->version();
  Reply r = s->edit_json(R"j({"op": "choose", "task": "a", "step": "1")j");
  EXPECT_FALSE(r.ok);
  r = s->edit_json(R"j({"op": "choose", "task": "a", "step": "7", "atom": "clear(front)"})j");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text.find("there is no step 7"), std::string::npos) << r.text;
  EXPECT_EQ(s->text(), before);
  EXPECT_EQ(s->version(), v);
  r = s->edit_json(R"j({"op": "choose", "task": "a", "step": "1", "atom": "clear(front)"})j");
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_EQ(s->text(), "task a {\n  forward until movedBy(1) and clear(front) @(1, 0, 0)  # go\n}\n");
  EXPECT_EQ(s->version(), v + 1);
}

TEST(Session, TheDocumentInJsonHasEachStepWithItsPoseAndWhatWasSeen) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task a {\n  forward until movedBy(1) @(1.5, -2, 90) guessed seen { at(1.5, -2) clear(front) }\n"
                        "  loop 2 { turn_left until turnedBy(90) }\n}", {}).ok);
  auto doc = nlohmann::json::parse(s->document_json());
  EXPECT_TRUE(doc["ok"]);
  ASSERT_EQ(doc["tasks"].size(), 1u);
  const auto& steps = doc["tasks"][0]["steps"];
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0]["path"], "1");
  EXPECT_EQ(steps[0]["line"], 2);
  EXPECT_EQ(steps[0]["col"], 3);
  EXPECT_EQ(steps[0]["motor"], "forward");
  EXPECT_EQ(steps[0]["guard"], nlohmann::json::array({"movedBy(1)"}));
  EXPECT_EQ(steps[0]["seen"], nlohmann::json::array({"at(1.5, -2)", "clear(front)"}));
  EXPECT_EQ(steps[0]["guessed"], true);
  EXPECT_DOUBLE_EQ(steps[0]["pose"]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(steps[0]["pose"]["y"].get<double>(), -2);
  EXPECT_NEAR(steps[0]["pose"]["a"].get<double>(), 90, 1e-9);
  EXPECT_EQ(steps[1]["path"], "2");
  EXPECT_EQ(steps[1]["kind"], "block");
  EXPECT_EQ(steps[1]["text"], "loop 2 { turn_left until turnedBy(90) }");
  EXPECT_EQ(steps[2]["path"], "2.1");
  EXPECT_EQ(steps[2]["guard"], nlohmann::json::array({"turnedBy(90)"}));
  // Each atom's sentence, from its model, for the page to show beside it.
  EXPECT_EQ(steps[0]["sentences"], nlohmann::json::parse(R"j({"movedBy(1)": "moved 1 m", "at(1.5, -2)": "is at (1.5, -2)",
                                                              "clear(front)": "nothing close in front"})j"));
  EXPECT_EQ(steps[2]["sentences"]["turnedBy(90)"], "turned 90°");
}

TEST(Session, ABlockInTheDocumentInJsonHasItsBreaks) {
  auto s = open_hall();
  ASSERT_TRUE(s->define("task a {\n  loop 2 {\n    forward until movedBy(1)\n    break when adjacent(front)\n  }\n"
                        "  break when not clear(left)\n}", {}).ok);
  auto doc = nlohmann::json::parse(s->document_json());
  const auto& task = doc["tasks"][0];
  EXPECT_EQ(task["breaks"], nlohmann::json::array({"not clear(left)"}));
  EXPECT_EQ(task["steps"][0]["breaks"], nlohmann::json::array({"adjacent(front)"}));
  EXPECT_FALSE(task["steps"][1].contains("breaks"));  // not a block
}

TEST(Session, ThePredicatesInJsonHaveTheirArgumentsAndTheirModelsParametersAsTuned) {
  fs::path tuned = write("tuned_at.lua", "tune(\"at\", { tolerance = 0.25 })\n");
  Options o;
  o.world = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";
  o.model_files = {tuned.string()};
  Reply r;
  auto s = Session::open(o, r);
  ASSERT_TRUE(s) << r.text;
  auto j = nlohmann::json::parse(s->predicates_json());
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& p : j["predicates"]) by_name[p["name"]] = p;
  ASSERT_EQ(by_name.size(), 9u);
  const auto& at = by_name["at"];
  EXPECT_EQ(at["achieve"], "goto");
  ASSERT_EQ(at["args"].size(), 2u);
  EXPECT_EQ(at["args"][0]["name"], "x");
  EXPECT_EQ(at["args"][0]["kind"], "coordinate");
  EXPECT_EQ(at["args"][0]["numeric"], true);
  EXPECT_DOUBLE_EQ(at["params"]["tolerance"].get<double>(), 0.25);
  const auto& obstacle = by_name["obstacle"];
  EXPECT_EQ(obstacle["args"][0]["symbols"], nlohmann::json::array({"front", "back", "left", "right"}));
  EXPECT_EQ(obstacle["args"][1]["symbols"], nlohmann::json::array({"near", "far"}));
  EXPECT_EQ(obstacle["args"][1]["numeric"], false);
  EXPECT_DOUBLE_EQ(obstacle["params"]["far"].get<double>(), 2.0);
  EXPECT_NEAR(obstacle["params"]["sector"].get<double>(), std::numbers::pi / 4, 1e-12);  // radians
  EXPECT_NEAR(j["robot"]["reach"]["front"].get<double>(), 0.2275, 0.05);  // the Pioneer's half length
  EXPECT_DOUBLE_EQ(j["robot"]["fiducial"]["range"].get<double>(), 8);
  EXPECT_NEAR(j["robot"]["fiducial"]["fov"].get<double>(), std::numbers::pi, 1e-9);
}

TEST(Session, TheWorldAndTheRobotInJsonAreWhatTheSimulatorHas) {
  auto s = open_hall();
  auto world = nlohmann::json::parse(s->world_json());
  std::vector<std::string> names;
  for (const auto& o : world["objects"]) names.push_back(o["name"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "crate"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "intruder"), names.end());
  EXPECT_EQ(world["robot"]["name"], "pioneer");
  EXPECT_GE(world["robot"]["footprint"].size(), 3u);
  auto robot = nlohmann::json::parse(s->robot_json(true));
  EXPECT_DOUBLE_EQ(robot["pose"]["x"].get<double>(), 0);
  EXPECT_NEAR(robot["pose"]["a"].get<double>(), 90, 1e-9);
  EXPECT_FALSE(robot["running"]);
  EXPECT_EQ(robot["laser"].size(), 180u);
  std::string error;
  std::string png = s->overhead_png(error);
  EXPECT_EQ(png.substr(1, 3), "PNG") << error;
}

// A fresh folder for a demonstration's files.
fs::path scratch(const std::string& name) {
  fs::path p = fs::path(::testing::TempDir()) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(Session, ADemonstrationDrivenLiveIsRecordedSavedAndCompiledIntoATask) {
  auto s = open_hall();
  fs::path folder = scratch("live_demo");
  ASSERT_TRUE(s->load(write("live_demo/mine.task", "# my tasks\ntask a { forward until movedBy(1) }\n").string()).ok);
  Reply r = s->demo_start();
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_TRUE(s->demonstrating());
  EXPECT_EQ(s->demo_path(), (folder / "demo_1.json").string());
  EXPECT_EQ(s->running_task(), "demo");
  ASSERT_TRUE(s->drive("goto", {2, 0}).ok);
  // The page is told each waypoint ahead with the number it repoints it by.
  auto robot = nlohmann::json::parse(s->robot_json(false));
  EXPECT_EQ(robot["waypoints"], nlohmann::json::parse(R"([{"index": 0, "x": 2.0, "y": 0.0}])")) << robot.dump();
  EXPECT_NE(s->show().text.find("  heading for waypoint 0 at (2, 0)\n"), std::string::npos) << s->show().text;
  // The path bent before it: the robot goes by (1, 0.5) first.
  EXPECT_EQ(s->demo_insert(0, 1, 0.5).text, "a waypoint at (1, 0.5) put in before waypoint 0\n");
  EXPECT_EQ(nlohmann::json::parse(s->robot_json(false))["waypoints"][0]["index"], 1);
  EXPECT_EQ(s->demo_insert(4, 1, 0.5).text, "there is no waypoint 4\n");
  r = s->advance({});
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_NEAR(s->pose().x, 2, 0.1);
  ASSERT_TRUE(s->drive("turn_by", {90}).ok);  // degrees, as typed
  ASSERT_TRUE(s->drive("move_by", {1}).ok);   // queued behind the turn
  r = s->advance({});
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_NEAR(s->pose().y, 1, 0.1);
  EXPECT_FALSE(s->begin("a", {}).ok);  // no playback while demonstrating
  r = s->demo_stop();
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.text.rfind("recorded ", 0), 0u) << r.text;
  EXPECT_FALSE(s->demonstrating());
  EXPECT_TRUE(fs::exists(folder / "demo_1.json"));
  EXPECT_FALSE(fs::exists(folder / "demo_1.json.partial"));

  r = s->demo_compile("hop");
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(s->text().rfind("# my tasks\ntask a { forward until movedBy(1) }\n\ntask hop from \"demo_1.json\" {\n", 0), 0u)
      << s->text();
  EXPECT_NE(s->text().find("  achieve at(1.00, 0.50) @("), std::string::npos) << s->text();
  EXPECT_NE(s->text().find("  achieve at(2.00, 0.00) @("), std::string::npos) << s->text();
  EXPECT_NE(s->text().find("  turn_left until turnedBy(90) @("), std::string::npos) << s->text();
  EXPECT_NE(s->text().find("  forward until movedBy(1.00) @("), std::string::npos) << s->text();
  // Compiled again, it replaces itself; the next demonstration takes the next free file.
  std::string once = s->text();
  ASSERT_TRUE(s->demo_compile("hop").ok);
  EXPECT_EQ(s->text(), once);
  ASSERT_TRUE(s->demo_start().ok);
  EXPECT_EQ(s->demo_path(), (folder / "demo_2.json").string());
  ASSERT_TRUE(s->demo_stop().ok);
  EXPECT_TRUE(s->demo_compile("").ok);  // named after its file
  EXPECT_NE(s->text().find("task demo_2 from \"demo_2.json\" {}"), std::string::npos) << s->text();
}

// A drive button held: the robot drives while it is said to be held, stops when let go
// or when it is no longer said; while demonstrating, the hold is a motor state recorded.
TEST(Session, AHeldDriveButtonDrivesTheRobotUntilLetGoOrNoLongerHeld) {
  auto s = open_hall();
  robot::Pose2D start = s->pose();
  ASSERT_TRUE(s->hold("forward", 0.5).ok);
  for (int i = 0; i < 10; ++i) {  // 2 s, said every 0.2 s
    ASSERT_TRUE(s->advance({Advance::Until::Seconds, 0.2, false}).ok);
    ASSERT_TRUE(s->hold("forward", 0.5).ok);
  }
  EXPECT_TRUE(s->running());
  EXPECT_GT(std::hypot(s->pose().x - start.x, s->pose().y - start.y), 0.3);
  Reply r = s->release();
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_FALSE(s->running());
  EXPECT_EQ(s->release().text, "nothing is held\n");

  ASSERT_TRUE(s->hold("turn_left", 0.5).ok);  // said once: it runs out
  double yaw = s->pose().yaw;
  r = s->advance({Advance::Until::Seconds, 5, false});
  EXPECT_TRUE(s->advance({}).text.find("nothing is running") != std::string::npos);
  EXPECT_FALSE(s->running()) << r.text;
  EXPECT_GT(s->pose().yaw, yaw + 0.05);
  EXPECT_LT(s->pose().yaw, yaw + 0.5 * 0.5 + 0.1) << "no longer than held";
  EXPECT_FALSE(s->hold("neutral", 1).ok);
  EXPECT_FALSE(s->hold("forward", -1).ok);
  double before = s->time();  // held for ever: no longer than a playback may run
  ASSERT_TRUE(s->hold("turn_left", 1e12).ok);
  s->advance({});
  EXPECT_FALSE(s->running());
  EXPECT_NEAR(s->time() - before, 600, 0.11);

  scratch("held_demo");
  ASSERT_TRUE(s->load(write("held_demo/mine.task", "").string()).ok);
  ASSERT_TRUE(s->demo_start().ok);
  ASSERT_TRUE(s->hold("forward", 0.5).ok);
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(s->advance({Advance::Until::Seconds, 0.2, false}).ok);
    ASSERT_TRUE(s->hold("forward", 0.5).ok);
  }
  ASSERT_TRUE(s->release().ok);
  ASSERT_TRUE(s->advance({}).ok);
  ASSERT_TRUE(s->demo_stop().ok);
  ASSERT_TRUE(s->demo_compile("push").ok);
  EXPECT_NE(s->text().find("  forward until movedBy("), std::string::npos) << s->text();
}

// A replay from where it was shown: the robot put where the task's demonstration began.
TEST(Session, TheRobotIsPutWhereATasksDemonstrationBegan) {
  auto s = open_hall();
  scratch("begun_demo");
  ASSERT_TRUE(s->load(write("begun_demo/mine.task", "task plain { forward until movedBy(1) }\n").string()).ok);
  ASSERT_TRUE(s->place({1, 0.5, 0}).ok);
  ASSERT_TRUE(s->demo_start().ok);
  ASSERT_TRUE(s->drive("move_by", {0.5}).ok);
  ASSERT_TRUE(s->advance({}).ok);
  ASSERT_TRUE(s->demo_stop().ok);
  ASSERT_TRUE(s->demo_compile("hop").ok);
  ASSERT_TRUE(s->place({-1, -1, 1}).ok);
  Reply r = s->put_at_demonstration_start("hop");
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.text, "where the demonstration of 'hop' began: placed the robot at (1.00, 0.50, 0)\n");
  EXPECT_NEAR(s->pose().x, 1, 1e-9);
  EXPECT_NEAR(s->pose().y, 0.5, 1e-9);
  EXPECT_EQ(s->put_at_demonstration_start("plain").text,
            "task 'plain' was not compiled from a recording (it has no from \"...\")\n");
  EXPECT_EQ(s->put_at_demonstration_start("nope").text, "there is no task named 'nope'\n");
}

// The world put back as its file starts it: the robot against the crate is at its start
// again, the intruder walks from where it began, the trail starts over; the clock goes on.
TEST(Session, AResetPutsTheWholeWorldBackAsItsFileStartsIt) {
  auto s = open_hall();
  auto intruder = [&] { return nlohmann::json::parse(s->robot_json(false))["objects"].at(0)["pose"]; };
  nlohmann::json at_first = intruder();
  ASSERT_TRUE(s->drive("move_by", {4}).ok);  // into the crate
  s->advance({});
  ASSERT_TRUE(s->hold("turn_left", 50).ok);  // on the spot while the intruder waits 40 s, then walks
  s->advance({Advance::Until::Seconds, 45, true});
  s->release();
  ASSERT_NE(intruder(), at_first);
  double then = s->time();
  Reply r = s->reset_world();
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.text, "the world as its file starts it: the robot at (0.00, 0.00, 90), the moving object at its start\n");
  EXPECT_EQ(intruder(), at_first);
  EXPECT_EQ(s->time(), then);
  ASSERT_TRUE(s->drive("move_by", {0.5}).ok);  // free again
  r = s->advance({});
  EXPECT_EQ(r.text.rfind("completed", 0), 0u) << r.text;
  ASSERT_TRUE(s->demo_start((scratch("reset_demo") / "demo.json").string()).ok);
  EXPECT_FALSE(s->reset_world().ok);
  s->demo_stop();
}

// Trace lines name a file held by its absolute path (the studio's) relative to where
// spbd was started, when it lies there; one elsewhere as it is.
TEST(Session, TraceLinesNameTheFileRelativeToWhereSpbdWasStarted) {
  fs::path folder = fs::canonical(scratch("trace_paths"));
  fs::create_directories(folder / "tasks");
  fs::path file = write("trace_paths/tasks/hop.task", "task hop { forward until movedBy(0.2) }\n");
  fs::path started = fs::current_path();
  fs::current_path(folder);
  auto s = open_hall();
  std::vector<std::string> where;
  s->on_event([&](const runtime::TraceEvent& e) {
    if (!e.where.empty()) where.push_back(e.where);
  });
  ASSERT_TRUE(s->load(fs::canonical(file).string()).ok);
  ASSERT_TRUE(s->begin("hop", {}).ok);
  s->advance({});
  fs::current_path(started);
  ASSERT_FALSE(where.empty());
  EXPECT_EQ(where.front().rfind("tasks/hop.task:1:", 0), 0u) << where.front();
}

TEST(Session, ADiscardedTransitionIsRestoredWhereItBelongsFromTheRecording) {
  auto s = open_hall();
  fs::path folder = scratch("restoring");
  ASSERT_TRUE(s->load(write("restoring/t.task", "").string()).ok);
  ASSERT_TRUE(s->demo_start().ok);
  ASSERT_TRUE(s->drive("move_by", {0.5}).ok);
  ASSERT_TRUE(s->drive("turn_by", {-90}).ok);
  ASSERT_TRUE(s->drive("move_by", {0.5}).ok);
  ASSERT_TRUE(s->advance({}).ok);
  ASSERT_TRUE(s->demo_stop().ok);
  ASSERT_TRUE(s->demo_compile("zig").ok);
  std::string compiled = s->text();
  Transitions ts = s->transitions("zig");
  ASSERT_TRUE(ts.reply.ok) << ts.reply.text;
  ASSERT_EQ(ts.list.size(), 6u);  // out of rest, stop; out of rest, stop; out of rest, stop
  std::vector<std::optional<size_t>> steps;
  for (const TransitionView& v : ts.list) steps.push_back(v.step);
  EXPECT_EQ(steps, (std::vector<std::optional<size_t>>{std::nullopt, 1, std::nullopt, 2, std::nullopt, 3}));
  EXPECT_EQ(ts.list[3].from, "turn_right");
  EXPECT_EQ(ts.list[3].step_text.rfind("turn_right until turnedBy(90) @(", 0), 0u) << ts.list[3].step_text;
  auto js = nlohmann::json::parse(s->transitions_json("zig"));
  ASSERT_EQ(js["transitions"].size(), 6u);
  EXPECT_TRUE(js["ok"].get<bool>());
  EXPECT_TRUE(js["transitions"][0]["step"].is_null());
  EXPECT_EQ(js["transitions"][3]["step"], 2);
  EXPECT_EQ(js["transitions"][3]["from"], "turn_right");
  EXPECT_EQ(js["transitions"][3]["step_text"], ts.list[3].step_text);
  EXPECT_TRUE(js["transitions"][3]["pose"].contains("a"));
  EXPECT_FALSE(nlohmann::json::parse(s->transitions_json("nothing"))["ok"].get<bool>());
  ASSERT_TRUE(s->edit({"discard", "zig", "2"}).ok);
  EXPECT_FALSE(s->transitions("zig").list[3].step);
  EXPECT_EQ(ts.list[3].number, 4u);  // counted from 1, as a person counts
  EXPECT_EQ(js["transitions"][3]["number"], 4);
  Reply r = s->restore("zig", 4);
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(s->text(), compiled);  // back where it was, byte for byte
  EXPECT_EQ(s->restore("zig", 4).text, "transition 4 is step 2 of 'zig' already\n");
  EXPECT_EQ(s->restore("zig", 7).text, "the recording of 'zig' has 6 transitions (1 to 6), not 7\n");
  EXPECT_EQ(s->restore("zig", 0).text, "the recording of 'zig' has 6 transitions (1 to 6), not 0\n");
  // A restored neutral step (left out by compile) goes between the steps around it.
  ASSERT_TRUE(s->restore("zig", 3).ok);
  EXPECT_EQ(s->transitions("zig").list[2].step, std::optional<size_t>(2));
  ASSERT_TRUE(s->undo().ok);
  EXPECT_EQ(s->text(), compiled);
  fs::remove(folder / "demo_1.json");
  EXPECT_FALSE(s->transitions("zig").reply.ok);
  EXPECT_FALSE(s->restore("zig", 3).ok);
}

// The studio draws the planned trajectory: the corners still to go of the goto under way,
// in a playback and in a demonstration; none once the robot is there.
TEST(Session, TheRobotsPlanIsThePathStillToGoOfItsGoto) {
  auto s = open_hall();
  scratch("plan");
  ASSERT_TRUE(s->load(write("plan/round.task", "task round { goto(7, 2) }\n").string()).ok);
  auto plan = [&] { return nlohmann::json::parse(s->robot_json(false))["plan"]; };
  EXPECT_TRUE(plan().empty());
  ASSERT_TRUE(s->begin("round", {}).ok);
  ASSERT_TRUE(s->advance({Advance::Until::Ticks, 5}).ok);
  nlohmann::json ahead = plan();
  ASSERT_GE(ahead.size(), 2u) << "round the pillar at (5, 2): " << ahead;
  EXPECT_EQ(ahead.back(), nlohmann::json::parse("[7.0, 2.0]"));
  ASSERT_TRUE(s->advance({}).ok);
  EXPECT_TRUE(plan().empty());
  ASSERT_TRUE(s->demo_start().ok);
  ASSERT_TRUE(s->drive("goto", {0, 0}).ok);
  ASSERT_TRUE(s->advance({Advance::Until::Ticks, 5}).ok);
  ASSERT_FALSE(plan().empty());
  EXPECT_EQ(plan().back(), nlohmann::json::parse("[0.0, 0.0]"));
  ASSERT_TRUE(s->demo_stop().ok);
}

TEST(Session, ADemonstrationRefusesWhatWouldLoseOrMixThings) {
  auto s = open_hall();
  fs::path folder = scratch("refusals");
  std::string taken = write("refusals/taken.json", "mine\n").string();
  EXPECT_EQ(s->demo_start(taken).text, taken + " is there already: name another file (demo start FILE.json)\n");
  EXPECT_EQ(s->demo_stop().text, "no demonstration is being recorded: demo start first\n");
  EXPECT_EQ(s->demo_compile("x").text, "nothing has been demonstrated yet: demo start, drive, demo stop\n");
  ASSERT_TRUE(s->define("task far { forward until movedBy(2) }", {}).ok);
  ASSERT_TRUE(s->begin("far", {}).ok);
  EXPECT_EQ(s->demo_start((folder / "d.json").string()).text, "a task is running: stop it before demonstrating\n");
  s->stop();
  ASSERT_TRUE(s->demo_start((folder / "d.json").string()).ok);
  EXPECT_FALSE(s->demo_start((folder / "e.json").string()).ok);
  EXPECT_EQ(s->demo_compile("x").text, "a demonstration is being recorded: demo stop first, then compile it\n");
  EXPECT_EQ(s->drive("goto", {1}).text, "goto takes x and y\n");
  // Ctrl-C while the robot moves: it stops, the queue is dropped, the recording goes on.
  ASSERT_TRUE(s->drive("move_by", {3}).ok);
  ASSERT_TRUE(s->drive("turn_by", {90}).ok);
  int polls = 0;
  Reply r = s->advance({}, [&] { return ++polls == 10; });
  EXPECT_EQ(r.text.rfind("stopped 1 s", 0), 0u) << r.text;
  EXPECT_TRUE(s->demonstrating());
  double x = s->pose().x;
  r = s->advance({Advance::Until::Seconds, 2});
  EXPECT_NEAR(s->pose().x, x, 0.05) << "the dropped commands stay dropped";
  EXPECT_TRUE(s->demo_stop().ok);
  EXPECT_FALSE(s->demo_compile("neutral").ok);  // not a name a task can have
  std::string text = s->text();
  EXPECT_TRUE(s->demo_compile("forward_far").ok);
  EXPECT_NE(s->text(), text);
  EXPECT_EQ(s->demo_repoint(0, 1, 1).text, "no demonstration is being recorded: demo start first\n");
  EXPECT_EQ(s->demo_insert(0, 1, 1).text, "no demonstration is being recorded: demo start first\n");
}

}  // namespace
}  // namespace spbd::session
