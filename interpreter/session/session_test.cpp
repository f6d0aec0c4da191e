// The session: tasks defined exactly as typed, playback that pauses and stops, queries
// whose errors point into the typed line. (Atomic saves: storage's tests.)
#include "spbd/session/session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace spbd::session
