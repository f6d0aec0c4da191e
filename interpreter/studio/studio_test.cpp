// The studio's API, spoken to by an httplib client over a real socket: every endpoint,
// its errors, who is let in, which files may be touched, and what reaches the disk.
#include "spbd/studio/studio.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace spbd::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kTasks =
    "# the studio's test file\n"
    "task far { forward until movedBy(3) }\n"
    "\n"
    "task hop {\n"
    "  forward until movedBy(0.5) @(0, 0.5, 90) seen { clear(front) }  # a hop\n"
    "  turn_left until turnedBy(90)\n"
    "}\n";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A studio on a free port over a copy of kTasks in a folder of its own.
class StudioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder = fs::path(::testing::TempDir()) / ("studio_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(folder);
    fs::create_directories(folder);
    file = folder / "tasks.task";
    std::ofstream(file, std::ios::binary) << kTasks;
    session::Options so;
    so.world = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";
    session::Reply r;
    auto s = session::Session::open(so, r);
    ASSERT_TRUE(s) << r.text;
    Options o;
    o.file = file.string();
    o.port = 0;
    o.editor_dir = SPBD_SOURCE_DIR "/editor";
    o.max_request_bytes = 64 * 1024;
    studio = Studio::open(std::move(s), o, r);
    ASSERT_TRUE(studio) << r.text;
    std::string error;
    ASSERT_TRUE(studio->bind(error)) << error;
    server = std::thread([this] { studio->serve(); });
  }
  void TearDown() override {
    if (studio) studio->stop();
    if (server.joinable()) server.join();
  }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", studio->port());
    c.set_read_timeout(5, 0);
    return c;
  }
  json get(const std::string& path) {
    auto res = client().Get(path.c_str());
    EXPECT_TRUE(res);
    if (!res) return {};
    EXPECT_EQ(res->status, 200) << path << ": " << res->body;
    return json::parse(res->body, nullptr, false);
  }
  // POSTs `body`; the status and the JSON answer.
  std::pair<int, json> post(const std::string& path, const std::string& body) {
    auto res = client().Post(path.c_str(), body, "application/json");
    EXPECT_TRUE(res);
    if (!res) return {0, {}};
    return {res->status, json::parse(res->body, nullptr, false)};
  }
  json state() { return get("/api/state"); }
  // Polls the state until `ready` holds (at most `seconds`).
  json wait_for(const std::function<bool(const json&)>& ready, double seconds = 10) {
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    json s = state();
    while (!ready(s) && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      s = state();
    }
    return s;
  }

  fs::path folder, file;
  std::unique_ptr<Studio> studio;
  std::thread server;
};

TEST_F(StudioTest, TheStateHasTheTextItsTasksAndTheRobot) {
  json s = state();
  EXPECT_EQ(s["text"], kTasks);
  EXPECT_EQ(s["file"], "tasks.task");
  EXPECT_EQ(s["mode"], "idle");
  EXPECT_TRUE(s["document"]["ok"]);
  ASSERT_EQ(s["document"]["tasks"].size(), 2u);
  EXPECT_EQ(s["document"]["tasks"][1]["name"], "hop");
  EXPECT_EQ(s["document"]["tasks"][1]["steps"][0]["seen"], json::array({"clear(front)"}));
  EXPECT_EQ(s["document"]["tasks"][1]["steps"][0]["pose"]["y"], 0.5);
  EXPECT_DOUBLE_EQ(s["robot"]["pose"]["x"].get<double>(), 0);
}

TEST_F(StudioTest, ATextIsSavedBeforeItIsAcknowledgedEvenWithErrors) {
  uint64_t v = state()["document"]["version"];
  std::string broken = "task far { forward until }\n";
  auto [status, answer] = post("/api/text", json{{"text", broken}, {"version", v}}.dump());
  EXPECT_EQ(status, 200) << answer;
  EXPECT_FALSE(answer["ok"]);
  EXPECT_EQ(read(file), broken);
  const json& d = answer["state"]["document"]["diagnostics"].at(0);
  EXPECT_EQ(d["line"], 1);
  EXPECT_EQ(d["col"], 26);
  EXPECT_EQ(answer["state"]["document"]["version"], v + 1);
  // A page that read an older version is told, and changes nothing.
  auto [stale, why] = post("/api/text", json{{"text", "task x { neutral }\n"}, {"version", v}}.dump());
  EXPECT_EQ(stale, 409);
  EXPECT_NE(why["error"].get<std::string>().find("has changed"), std::string::npos);
  EXPECT_EQ(read(file), broken);
  // No temporary file is left beside it.
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(StudioTest, MalformedRequestsAreRefusedWithAClearErrorAndChangeNothing) {
  for (const auto& [path, body] : std::vector<std::pair<std::string, std::string>>{
           {"/api/text", "{\"text\": "},
           {"/api/text", "[1, 2]"},
           {"/api/text", "{\"text\": 42}"},
           {"/api/edit", "{\"op\": \"fly\", \"task\": \"hop\"}"},
           {"/api/edit", "not json"},
           {"/api/run", "{}"},
           {"/api/drive", "{\"command\": \"goto\", \"values\": [1, \"x\"]}"},
           {"/api/drive", "{\"command\": \"teleport\", \"values\": [1, 2]}"}}) {
    auto [status, answer] = post(path, body);
    EXPECT_EQ(status, 400) << path << " " << body;
    EXPECT_TRUE(answer.contains("error")) << answer;
  }
  auto [status, answer] = post("/api/edit", R"j({"op": "choose", "task": "hop", "step": "9", "atom": "clear(front)"})j");
  EXPECT_EQ(status, 422);
  EXPECT_NE(answer["error"].get<std::string>().find("there is no step 9"), std::string::npos) << answer;
  auto [no_task, why] = post("/api/run", R"j({"task": "nowhere"})j");
  EXPECT_EQ(no_task, 422);
  EXPECT_NE(why["error"].get<std::string>().find("no task named 'nowhere'"), std::string::npos);
  EXPECT_EQ(read(file), kTasks);
  EXPECT_EQ(state()["text"], kTasks);
}

TEST_F(StudioTest, AnEditIsSavedAndUndoTakesItBack) {
  auto [status, answer] = post("/api/edit", R"j({"op": "choose", "task": "hop", "step": "1", "atom": "clear(front)"})j");
  EXPECT_EQ(status, 200) << answer;
  std::string chosen = read(file);
  EXPECT_NE(chosen.find("forward until movedBy(0.5) and clear(front) @(0, 0.5, 90)  # a hop\n"), std::string::npos)
      << chosen;
  EXPECT_EQ(answer["state"]["text"], chosen);
  auto [undone, after] = post("/api/undo", "");
  EXPECT_EQ(undone, 200) << after;
  EXPECT_EQ(read(file), kTasks);
  auto [nothing, why] = post("/api/undo", "");
  EXPECT_EQ(nothing, 409);
  EXPECT_EQ(why["error"], "nothing to undo");
}

TEST_F(StudioTest, RequestsFromOtherHostsAndSitesAreRefused) {
  auto c = client();
  auto res = c.Get("/api/state", httplib::Headers{{"Host", "evil.example:8080"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
  EXPECT_NE(res->body.find("--allow-remote"), std::string::npos);
  res = c.Post("/api/text", httplib::Headers{{"Origin", "http://evil.example"}}, "{\"text\": \"\"}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
  EXPECT_EQ(read(file), kTasks);
  std::string own = "http://localhost:" + std::to_string(studio->port());
  res = c.Get("/api/state", httplib::Headers{{"Origin", own}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  res = c.Get("/api/state", httplib::Headers{{"Origin", "http://localhost:1"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
}

TEST_F(StudioTest, ARequestLargerThanTheLimitIsRefused) {
  std::string big = json{{"text", std::string(100 * 1024, '#')}}.dump();
  auto res = client().Post("/api/text", big, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_EQ(read(file), kTasks);
}

TEST_F(StudioTest, FilesOutsideTheFolderCannotBeOpened) {
  fs::path outside = folder.parent_path() / "outside_the_studio.task";
  std::ofstream(outside) << "task secret { neutral }\n";
  fs::create_symlink(outside, folder / "link.task");
  for (const std::string& p : std::vector<std::string>{"../outside_the_studio.task", outside.string(), "link.task", "sub/../../x.task",
                               "tasks.txt"}) {
    auto [status, answer] = post("/api/open", json{{"path", p}}.dump());
    EXPECT_EQ(status, 403) << p << ": " << answer;
  }
  EXPECT_EQ(state()["text"], kTasks);
  std::ofstream(folder / "other.task") << "task other { neutral }\n";
  auto [status, answer] = post("/api/open", R"j({"path": "other.task"})j");
  EXPECT_EQ(status, 200) << answer;
  EXPECT_EQ(answer["state"]["file"], "other.task");
  json files = get("/api/files")["files"];
  EXPECT_EQ(files, json::array({"link.task", "other.task", "tasks.task"}));
}

// New and save-as from the page: a new file is made (empty) and opened, the document is
// saved under another name and then is that file; neither over a file that exists, nor
// outside the folder.
TEST_F(StudioTest, ANewFileAndSaveAsStayInTheFolderAndOverwriteNothing) {
  auto [made, fresh] = post("/api/open", R"j({"path": "fresh.task", "create": true})j");
  ASSERT_EQ(made, 200) << fresh;
  EXPECT_EQ(fresh["state"]["file"], "fresh.task");
  EXPECT_EQ(fresh["state"]["text"], "");
  EXPECT_TRUE(fs::exists(folder / "fresh.task"));
  EXPECT_EQ(post("/api/open", R"j({"path": "fresh.task", "create": true})j").first, 409);
  ASSERT_EQ(post("/api/text", R"j({"text": "task mine { neutral }\n"})j").first, 200);
  auto [saved_as, copy] = post("/api/save_as", R"j({"path": "copy.task"})j");
  ASSERT_EQ(saved_as, 200) << copy;
  EXPECT_EQ(copy["state"]["file"], "copy.task");
  EXPECT_EQ(read(folder / "copy.task"), "task mine { neutral }\n");
  EXPECT_EQ(read(folder / "tasks.task"), kTasks) << "the first file is as it was";
  EXPECT_EQ(post("/api/save_as", R"j({"path": "tasks.task"})j").first, 409);
  EXPECT_EQ(post("/api/save_as", R"j({"path": "../away.task"})j").first, 403);
  EXPECT_EQ(post("/api/open", R"j({"path": "../away.task", "create": true})j").first, 403);
  EXPECT_EQ(post("/api/save_as", R"j({"path": 3})j").first, 400);
}

TEST_F(StudioTest, RunPauseStepContinueAndStop) {
  auto [status, answer] = post("/api/run", R"j({"task": "far"})j");
  ASSERT_EQ(status, 200) << answer;
  json s = wait_for([](const json& j) { return j["robot"]["pose"]["y"].get<double>() > 0.1; });
  EXPECT_EQ(s["mode"], "running");
  EXPECT_EQ(s["robot"]["task"].get<std::string>().rfind("far", 0), 0u) << s["robot"]["task"];
  EXPECT_EQ(post("/api/pause", "").first, 200);
  double paused_at = state()["robot"]["time"];
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  s = state();
  EXPECT_EQ(s["mode"], "paused");
  EXPECT_EQ(s["robot"]["time"], paused_at);
  EXPECT_EQ(post("/api/continue", "").first, 200);
  s = wait_for([&](const json& j) { return j["robot"]["time"].get<double>() > paused_at; });
  EXPECT_GT(s["robot"]["time"].get<double>(), paused_at);
  auto [stopped, after] = post("/api/stop", "");
  EXPECT_EQ(stopped, 200);
  EXPECT_EQ(after["state"]["mode"], "idle");
  EXPECT_EQ(after["state"]["outcome"].get<std::string>().rfind("stopped by the user", 0), 0u) << after;
  EXPECT_EQ(post("/api/step", "").first, 409);  // nothing runs
  // Step: to the next transition, then paused there.
  ASSERT_EQ(post("/api/run", R"j({"task": "hop"})j").first, 200);
  ASSERT_EQ(post("/api/pause", "").first, 200);
  ASSERT_EQ(post("/api/step", "").first, 200);
  s = wait_for([](const json& j) { return j["mode"] != "stepping"; });
  EXPECT_EQ(s["mode"], "paused") << s;
  EXPECT_EQ(s["robot"]["where"].back().get<std::string>().find("turn_left") != std::string::npos, true) << s["robot"];
  ASSERT_EQ(post("/api/continue", "").first, 200);
  s = wait_for([](const json& j) { return j["mode"] == "idle"; });
  EXPECT_EQ(s["outcome"].get<std::string>().rfind("completed", 0), 0u) << s["outcome"];
}

TEST_F(StudioTest, DriveTakesTheRobotToATappedPoint) {
  auto [status, answer] = post("/api/drive", R"j({"command": "goto", "values": [0, 0.6]})j");
  ASSERT_EQ(status, 200) << answer;
  json s = wait_for([](const json& j) { return j["mode"] == "idle"; }, 20);
  EXPECT_NEAR(s["robot"]["pose"]["x"].get<double>(), 0, 0.15);
  EXPECT_NEAR(s["robot"]["pose"]["y"].get<double>(), 0.6, 0.15);
  EXPECT_EQ(s["outcome"].get<std::string>().rfind("completed", 0), 0u) << s["outcome"];
}

// A drive button: held, the robot drives ahead until let go; said once and not again, it
// stops by itself when the hold runs out.
TEST_F(StudioTest, AHeldDriveButtonDrivesUntilLetGoOrNoLongerHeld) {
  auto [status, answer] = post("/api/hold", R"j({"state": "forward", "seconds": 30})j");
  ASSERT_EQ(status, 200) << answer;
  EXPECT_EQ(answer["state"]["mode"], "running") << answer;
  wait_for([](const json& j) { return j["robot"]["pose"]["y"].get<double>() > 0.2; }, 20);
  auto [let_go, state] = post("/api/release", "{}");
  ASSERT_EQ(let_go, 200) << state;
  EXPECT_EQ(state["state"]["mode"], "idle") << state;
  EXPECT_EQ(state["message"].get<std::string>().rfind("let go of forward at ", 0), 0u) << state;
  double y = state["state"]["robot"]["pose"]["y"].get<double>();

  // 2 s backward at 0.2 m/s, once the robot has come to rest from going ahead
  ASSERT_EQ(post("/api/hold", R"j({"state": "backward", "seconds": 2})j").first, 200);
  json s = wait_for([](const json& j) { return j["mode"] == "idle"; }, 20);
  EXPECT_LT(s["robot"]["pose"]["y"].get<double>(), y);
  EXPECT_GT(s["robot"]["pose"]["y"].get<double>(), y - 0.4) << "no farther than 2 s backward";
  EXPECT_EQ(post("/api/hold", R"j({"state": "sideways", "seconds": 1})j").first, 422);
  EXPECT_EQ(post("/api/hold", R"j({"state": "forward"})j").first, 400);
}

// Playback's pace: real time, faster, or as fast as possible; nothing else.
TEST_F(StudioTest, ThePaceOfPlaybackIsChosen) {
  EXPECT_EQ(state()["speed"], 1.0);
  auto [status, answer] = post("/api/speed", R"j({"speed": 5})j");
  ASSERT_EQ(status, 200) << answer;
  EXPECT_EQ(answer["state"]["speed"], 5.0);
  for (const char* bad : {R"j({"speed": -1})j", R"j({"speed": "fast"})j", R"j({"speed": 1000})j", R"j({})j"})
    EXPECT_EQ(post("/api/speed", bad).first, 400) << bad;
  ASSERT_EQ(post("/api/speed", R"j({"speed": 0})j").first, 200);
  ASSERT_EQ(post("/api/drive", R"j({"command": "move_by", "values": [0.3]})j").first, 200);
  json s = wait_for([](const json& j) { return j["mode"] == "idle"; }, 20);
  EXPECT_EQ(s["outcome"].get<std::string>().rfind("completed", 0), 0u) << s["outcome"];
  EXPECT_EQ(state()["speed"], 0.0);
}

// The robot carried on the map, and put back where the hall starts it; not into the
// pillar, nor by a body that is not a place.
TEST_F(StudioTest, TheRobotIsPlacedAndPutBack) {
  auto [status, answer] = post("/api/place", R"j({"x": 2, "y": 1, "a": 0})j");
  ASSERT_EQ(status, 200) << answer;
  EXPECT_EQ(answer["state"]["robot"]["pose"], json({{"x", 2.0}, {"y", 1.0}, {"a", 0.0}})) << answer;
  auto [into, why] = post("/api/place", R"j({"x": 5, "y": 2})j");
  EXPECT_EQ(into, 422);
  EXPECT_NE(why["error"].get<std::string>().find("does not fit"), std::string::npos) << why;
  EXPECT_EQ(post("/api/place", R"j({"x": "two", "y": 1})j").first, 400);
  auto [back, state] = post("/api/place", R"j({"start": true})j");
  ASSERT_EQ(back, 200) << state;
  EXPECT_EQ(state["state"]["robot"]["pose"], json({{"x", 0.0}, {"y", 0.0}, {"a", 90.0}})) << state;
  ASSERT_EQ(post("/api/place", R"j({"x": 2, "y": 1, "a": 0})j").first, 200);
  auto [reset, world] = post("/api/reset", "{}");
  ASSERT_EQ(reset, 200) << world;
  EXPECT_EQ(world["state"]["robot"]["pose"], json({{"x", 0.0}, {"y", 0.0}, {"a", 90.0}})) << world;
  EXPECT_EQ(world["message"].get<std::string>().rfind("the world as its file starts it", 0), 0u) << world;
}

TEST_F(StudioTest, TheEventStreamCarriesThePoseAndTheTraceTwentyTimesASecond) {
  std::string got;
  auto begun = std::chrono::steady_clock::now();
  size_t events = 0;
  bool ran = false;
  auto res = client().Get("/api/events?laser=1", [&](const char* data, size_t n) {
    got.append(data, n);
    events = 0;
    for (size_t at = got.find("data: "); at != std::string::npos; at = got.find("data: ", at + 1)) ++events;
    if (!ran) {  // the run's start is streamed
      ran = true;
      EXPECT_EQ(post("/api/run", R"j({"task": "hop"})j").first, 200);
    }
    return events < 21;
  });
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
  EXPECT_GE(events, 21u);
  EXPECT_LT(seconds, 1.6);  // 20 periods of 50 ms, and some slack
  std::string first = got.substr(6, got.find("\n\n") - 6);
  json e = json::parse(first, nullptr, false);
  ASSERT_FALSE(e.is_discarded()) << first;
  EXPECT_TRUE(e["robot"].contains("pose"));
  EXPECT_EQ(e["robot"]["laser"].size(), 180u);
  bool traced = false;
  for (size_t at = got.find("data: "); at != std::string::npos; at = got.find("data: ", at + 1)) {
    json ev = json::parse(got.substr(at + 6, got.find("\n\n", at) - at - 6), nullptr, false);
    if (!ev.is_discarded() && !ev["trace"].empty()) traced = true;
  }
  EXPECT_TRUE(traced);
}

// The predicate entry's list comes from the models the session loaded, not the page.
TEST_F(StudioTest, ThePredicatesAGuardMayNameAreListedWithTheirArguments) {
  json p = get("/api/predicates");
  ASSERT_TRUE(p["predicates"].is_array()) << p;
  const json* adjacent = nullptr;
  for (const json& one : p["predicates"])
    if (one["name"] == "adjacent") adjacent = &one;
  ASSERT_NE(adjacent, nullptr) << p;
  EXPECT_EQ((*adjacent)["args"][0]["name"], "side");
  EXPECT_EQ((*adjacent)["args"][0]["kind"], "direction");
  EXPECT_EQ((*adjacent)["args"][0]["symbols"], json::array({"front", "back", "left", "right"}));
  EXPECT_FALSE((*adjacent)["summary"].get<std::string>().empty());
  bool at = false;
  for (const json& one : p["predicates"]) at = at || (one["name"] == "at" && one["achieve"] == "goto");
  EXPECT_TRUE(at) << p;
}

// Composition by touch: combine, then a break and a branch on the new task's loop and
// body, each shown in the document as the page lists them, and taken off again.
TEST_F(StudioTest, TasksAreCombinedAndWatchedOverThroughEdits) {
  auto [combined, c] = post("/api/edit", R"j({"op": "combine", "how": "loop", "name": "again", "tasks": ["hop"]})j");
  ASSERT_EQ(combined, 200) << c;
  auto [taken, refusal] = post("/api/edit", R"j({"op": "combine", "how": "and", "name": "again", "tasks": ["hop", "far"]})j");
  EXPECT_EQ(taken, 422) << refusal;
  EXPECT_NE(refusal["error"].get<std::string>().find("there is already a task 'again'"), std::string::npos) << refusal;
  ASSERT_EQ(post("/api/edit", R"j({"op": "break", "task": "again", "step": "1", "guard": "adjacent(front)"})j").first, 200);
  ASSERT_EQ(post("/api/edit", R"j({"op": "break", "task": "again", "guard": "clear(front)", "negate": true})j").first, 200);
  auto [branched, b] = post("/api/edit", R"j({"op": "branch", "task": "again", "guard": "adjacent(back)", "handler": "far"})j");
  ASSERT_EQ(branched, 200) << b;
  json again = b["state"]["document"]["tasks"].back();
  EXPECT_EQ(again["name"], "again");
  EXPECT_EQ(again["breaks"], json::array({"not clear(front)"}));
  EXPECT_EQ(again["branches"], json::array({{{"guard", "adjacent(back)"}, {"handler", "far"}}}));
  ASSERT_EQ(again["steps"].size(), 2u) << again;
  EXPECT_EQ(again["steps"][0]["block"], "loop");
  EXPECT_EQ(again["steps"][0]["breaks"], json::array({"adjacent(front)"}));
  EXPECT_EQ(again["steps"][0]["branches"], json::array());
  EXPECT_NE(read(file).find("task again {\n  loop {\n    hop\n    break when adjacent(front)\n  }\n  break when not clear(front)\n"
                            "  on adjacent(back) -> far\n}"),
            std::string::npos)
      << read(file);
  ASSERT_EQ(post("/api/edit", R"j({"op": "unbranch", "task": "again"})j").first, 200);
  ASSERT_EQ(post("/api/edit", R"j({"op": "unbreak", "task": "again", "step": "1", "guard": "adjacent(front)"})j").first, 200);
  json after = state()["document"]["tasks"].back();
  EXPECT_EQ(after["branches"], json::array());
  EXPECT_EQ(after["steps"][0]["breaks"], json::array());
}

TEST_F(StudioTest, ThePageTheWorldAndThePicture) {
  auto c = client();
  auto res = c.Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->body.find("<title>spbd studio</title>"), std::string::npos);
  res = c.Get("/nothing.js");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  res = c.Get("/..%2Fsetup.sh");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  json w = get("/api/world");
  EXPECT_EQ(w["robot"]["name"], "pioneer");
  EXPECT_GT(w["objects"].size(), 3u);
  res = c.Get("/api/render");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(res->body.substr(1, 3), "PNG");
}

TEST_F(StudioTest, ThePredicatesForThePicker) {
  json p = get("/api/predicates");
  ASSERT_TRUE(p["predicates"].is_array());
  std::vector<std::string> names;
  for (const json& x : p["predicates"]) names.push_back(x["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"at", "orientation", "movedBy", "turnedBy", "objectSpotted", "adjacent",
                                             "near", "clear", "obstacle"}));
  EXPECT_EQ(p["predicates"][0]["args"][1]["name"], "y");
  EXPECT_DOUBLE_EQ(p["predicates"][0]["params"]["tolerance"].get<double>(), 0.1);
  EXPECT_GT(p["robot"]["reach"]["left"].get<double>(), 0.1);
}

TEST_F(StudioTest, ADemonstrationByTapsIsRecordedAndCompiledIntoTheText) {
  auto [outside, why] = post("/api/demo/start", R"j({"path": "../elsewhere.json"})j");
  EXPECT_EQ(outside, 403) << why;
  auto [status, answer] = post("/api/demo/start", "");
  ASSERT_EQ(status, 200) << answer;
  EXPECT_EQ(answer["state"]["mode"], "demonstrating");
  EXPECT_EQ(post("/api/run", R"j({"task": "far"})j").first, 422);  // not while recording
  // Two taps: a path of two waypoints.
  ASSERT_EQ(post("/api/drive", R"j({"command": "goto", "values": [0, 0.8]})j").first, 200);
  auto [queued, after] = post("/api/drive", R"j({"command": "goto", "values": [0.6, 0.8]})j");
  ASSERT_EQ(queued, 200) << after;
  EXPECT_EQ(after["state"]["robot"]["demonstrating"], true);
  EXPECT_GE(after["state"]["robot"]["waypoints"].size(), 1u);
  json s = wait_for([](const json& j) { return j["robot"]["waypoints"].empty() && j["robot"]["time"] > 1; }, 40);
  EXPECT_NEAR(s["robot"]["pose"]["x"].get<double>(), 0.6, 0.2) << s["robot"];
  EXPECT_NEAR(s["robot"]["pose"]["y"].get<double>(), 0.8, 0.2) << s["robot"];
  auto [stopped, said] = post("/api/demo/stop", "");
  ASSERT_EQ(stopped, 200) << said;
  EXPECT_EQ(said["state"]["mode"], "idle");
  EXPECT_TRUE(fs::exists(folder / "demo_1.json"));
  auto [compiled, text] = post("/api/demo/compile", R"j({"name": "taught"})j");
  ASSERT_EQ(compiled, 200) << text;
  std::string saved = read(file);
  EXPECT_NE(saved.find("task taught from \"demo_1.json\" {"), std::string::npos) << saved;
  EXPECT_EQ(saved.rfind(kTasks, 0), 0u) << "the tasks before it stay as they were";
  json taught = text["state"]["document"]["tasks"].back();
  EXPECT_EQ(taught["name"], "taught");
  bool posed = false;
  for (const json& step : taught["steps"]) posed = posed || step.contains("pose");
  EXPECT_TRUE(posed) << taught;
  EXPECT_EQ(post("/api/demo/stop", "").first, 409);  // nothing is recorded now
  // Its transitions, and one left out (the start from rest) restored by touch.
  json ts = get("/api/transitions?task=taught");
  ASSERT_GE(ts["transitions"].size(), 2u) << ts;
  EXPECT_TRUE(ts["transitions"][0]["step"].is_null()) << ts;
  EXPECT_EQ(client().Get("/api/transitions?task=nothing")->status, 422);
  EXPECT_EQ(client().Get("/api/transitions")->status, 400);
  EXPECT_EQ(post("/api/restore", R"j({"task": "taught"})j").first, 400);
  EXPECT_EQ(post("/api/restore", R"j({"task": "taught", "transition": 99})j").first, 422);
  EXPECT_EQ(read(file), saved) << "a refused restore changes nothing";
  EXPECT_EQ(post("/api/restore", R"j({"task": "taught", "transition": 0})j").first, 422) << "counted from 1";
  EXPECT_EQ(ts["transitions"][0]["number"], 1) << ts;
  auto [restored, put_back] = post("/api/restore", R"j({"task": "taught", "transition": 1})j");
  ASSERT_EQ(restored, 200) << put_back;
  EXPECT_EQ(read(file), put_back["state"]["text"].get<std::string>()) << "saved before it is answered";
  EXPECT_EQ(get("/api/transitions?task=taught")["transitions"][0]["step"], 1);
  ASSERT_EQ(post("/api/undo", "").first, 200);
  EXPECT_EQ(read(file), saved);
}

// The page's drags: a waypoint ahead moved, and the path bent by a new one put in before.
TEST_F(StudioTest, ADemonstrationsPathIsDraggedAndBent) {
  ASSERT_EQ(post("/api/demo/insert", R"j({"before": 0, "x": 1, "y": 1})j").first, 409);  // not recording
  ASSERT_EQ(post("/api/demo/start", "").first, 200);
  ASSERT_EQ(post("/api/drive", R"j({"command": "goto", "values": [1.5, 0]})j").first, 200);
  EXPECT_EQ(post("/api/demo/insert", R"j({"before": "0", "x": 1, "y": 1})j").first, 400);
  EXPECT_EQ(post("/api/demo/insert", R"j({"before": 3, "x": 1, "y": 1})j").first, 409);
  auto [bent, answer] = post("/api/demo/insert", R"j({"before": 0, "x": 0.5, "y": 0.5})j");
  ASSERT_EQ(bent, 200) << answer;
  EXPECT_EQ(answer["state"]["robot"]["waypoints"],
            json::parse(R"([{"index": 1, "x": 0.5, "y": 0.5}, {"index": 0, "x": 1.5, "y": 0.0}])"));
  auto [moved, after] = post("/api/demo/repoint", R"j({"index": 1, "x": 0.6, "y": 0.4})j");
  ASSERT_EQ(moved, 200) << after;
  EXPECT_EQ(after["state"]["robot"]["waypoints"][0], json::parse(R"({"index": 1, "x": 0.6, "y": 0.4})"));
  EXPECT_EQ(post("/api/demo/repoint", R"j({"index": 1, "x": "far"})j").first, 400);
  json s = wait_for([](const json& j) { return j["robot"]["waypoints"].empty() && j["robot"]["time"] > 1; }, 40);
  EXPECT_NEAR(s["robot"]["pose"]["x"].get<double>(), 1.5, 0.2) << s["robot"];
  ASSERT_EQ(post("/api/demo/stop", "").first, 200);
  auto [compiled, text] = post("/api/demo/compile", R"j({"name": "bent"})j");
  ASSERT_EQ(compiled, 200) << text;
  std::string saved = read(file);
  size_t first = saved.find("achieve at(0.60, 0.40)"), second = saved.find("achieve at(1.50, 0.00)");
  EXPECT_TRUE(first != std::string::npos && second != std::string::npos && first < second) << saved;
}

TEST(StudioSafety, LocalHostsAndOrigins) {
  EXPECT_TRUE(local_host("127.0.0.1:8080"));
  EXPECT_TRUE(local_host("localhost"));
  EXPECT_TRUE(local_host("LOCALHOST:1"));
  EXPECT_TRUE(local_host("[::1]:8080"));
  EXPECT_FALSE(local_host(""));
  EXPECT_FALSE(local_host("127.0.0.1.evil.example"));
  EXPECT_FALSE(local_host("localhost.evil.example:8080"));
  EXPECT_FALSE(local_host("192.168.1.2:8080"));
  EXPECT_TRUE(local_origin("http://127.0.0.1:8080", 8080));
  EXPECT_TRUE(local_origin("http://[::1]:8080", 8080));
  EXPECT_FALSE(local_origin("http://127.0.0.1:8081", 8080));
  EXPECT_FALSE(local_origin("null", 8080));
  EXPECT_FALSE(local_origin("https://localhost:8080", 8080));
  EXPECT_FALSE(local_origin("http://localhost.evil.example:8080", 8080));
}

TEST(StudioSafety, PathsStayInsideTheFolder) {
  fs::path folder = fs::weakly_canonical(fs::path(::testing::TempDir()) / "studio_paths");
  fs::create_directories(folder / "sub");
  std::string error;
  EXPECT_EQ(path_inside(folder.string(), "a.task", error), (folder / "a.task").string()) << error;
  EXPECT_EQ(path_inside(folder.string(), "sub/b.task", error), (folder / "sub/b.task").string()) << error;
  for (const char* bad : {"", "/etc/x.task", "../a.task", "sub/../../a.task", "a.txt", "a"}) {
    error.clear();
    EXPECT_EQ(path_inside(folder.string(), bad, error), "") << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

}  // namespace
}  // namespace spbd::studio
