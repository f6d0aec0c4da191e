// The user's own Lua files: new predicates, redefined and tuned models, and every way
// they can go wrong, each an error with its file and line and never a crash or a hang.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "perception/perception_test_support.h"
#include "spbd/perception/perception.h"

namespace spbd::perception {
namespace {

using namespace testing;

std::string write(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

Perception::Created load(const std::string& name, const std::string& text, Limits limits = {}) {
  Options o;
  o.model_files = {write(name, text)};
  o.limits = limits;
  return Perception::create(o);
}

// Loads a file that must load, looks at a plain frame.
struct Loaded {
  Loaded(const std::string& name, const std::string& text, Limits limits = {}) {
    auto created = load(name, text, limits);
    if (!created.errors.empty()) ADD_FAILURE() << created.errors[0].text();
    p.emplace(std::move(*created.perception));
    p->look(frame, ctx);
  }
  robot::SensorFrame frame = frame_at(1, 2, 0);
  Context ctx = context_with();
  std::optional<Perception> p;
};

TEST(UserModels, AddANewPredicate) {
  Loaded l("facing_north.lua", R"lua(
-- facingNorth(): the robot faces +y, within `slack`.
model "facingNorth" {
  signature = "facingNorth()",
  params = { slack = deg(20) },
  test = function(args, frame, ctx, p) return math.abs(wrap(frame.pose.yaw - math.pi / 2)) <= p.slack end,
  observe = function(frame, ctx, p)
    if math.abs(wrap(frame.pose.yaw - math.pi / 2)) <= p.slack then return { {} } end
    return {}
  end,
}
)lua");
  EXPECT_FALSE(l.p->test(atom("facingNorth", {})).holds);
  l.frame = frame_at(0, 0, deg(100));
  l.p->look(l.frame, l.ctx);
  EXPECT_TRUE(l.p->test(atom("facingNorth", {})).holds);
  const ModelInfo* m = l.p->find("facingNorth");
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->native);
  EXPECT_EQ(m->line, 3);
  EXPECT_NE(l.p->catalog_text().find("facingNorth()\n"), std::string::npos);
  Observation o = l.p->observe();
  EXPECT_EQ(o.atoms.back(), atom("facingNorth", {}));
}

// A user's own model gives its own sentence; one without describe() gives none, and a
// describe() that answers no string is an error with its file and line.
TEST(UserModels, AModelSaysItsAtomAsItsOwnSentence) {
  Loaded l("charging.lua", R"lua(
model "charging" {
  signature = "charging(level: distance)",
  test = function(args, frame, ctx, p) return false end,
  describe = function(args, p) return "charging to " .. words_number(args[1] * 100) .. " %" end,
}
model "silent" {
  signature = "silent()",
  test = function(args, frame, ctx, p) return false end,
}
model "wrong" {
  signature = "wrong()",
  test = function(args, frame, ctx, p) return false end,
  describe = function(args, p) return 42 end,
}
)lua");
  EXPECT_EQ(l.p->describe(atom("charging", {n(0.8)})), "charging to 80 %");
  std::vector<ModelError> errors;
  EXPECT_EQ(l.p->describe(atom("silent", {}), &errors), "");
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(l.p->describe(atom("wrong", {}), &errors), "");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "describe() gave number, not a string") << errors[0].text();
  EXPECT_EQ(errors[0].line, 11) << errors[0].text();
}

TEST(UserModels, RedefiningAStandardModelReplacesItsNativeTwin) {
  Loaded l("at_exact.lua", R"lua(model "at" {
  signature = "at(x: coordinate, y: coordinate)",
  achieve = "goto",
  test = function(args, frame) return frame.pose.x == args[1] and frame.pose.y == args[2] end,
})lua");
  const ModelInfo* m = l.p->find("at");
  EXPECT_FALSE(m->native);
  EXPECT_NE(m->file.find("at_exact.lua"), std::string::npos);
  EXPECT_TRUE(l.p->test(atom("at", {n(1), n(2)})).holds);
  EXPECT_FALSE(l.p->test(atom("at", {n(1.01), n(2)})).holds);
  EXPECT_EQ(l.p->models().front().name, "adjacent");  // it keeps its place among the models
}

TEST(UserModels, AnErrorInAModelSaysItsFileAndLine) {
  Loaded l("broken.lua", R"lua(model "broken" {
  signature = "broken()",
  test = function(args, frame, ctx, p)
    local t = nil
    return t.field > 1
  end,
})lua");
  Verdict v = l.p->test(atom("broken", {}));
  EXPECT_FALSE(v.holds);
  ASSERT_TRUE(v.error);
  EXPECT_EQ(v.error->line, 5);
  EXPECT_NE(v.error->file.find("broken.lua"), std::string::npos);
  EXPECT_NE(v.error->text().find("broken.lua:5: error: in the model of broken: "), std::string::npos) << v.error->text();
  // It fails every time, and the others go on working.
  EXPECT_TRUE(l.p->test(atom("broken", {})).error);
  EXPECT_TRUE(l.p->test(atom("at", {n(1), n(2)})).holds);
  Observation o = l.p->observe();
  EXPECT_TRUE(o.errors.empty());  // broken has no observe
}

TEST(UserModels, AModelMustAnswerTrueOrFalse) {
  Loaded l("vague.lua", "model \"vague\" {\n  signature = \"vague()\",\n  test = function() return 1 end,\n}\n");
  Verdict v = l.p->test(atom("vague", {}));
  ASSERT_TRUE(v.error);
  EXPECT_NE(v.error->message.find("not true or false"), std::string::npos);
  EXPECT_EQ(v.error->line, 1);  // placed at the model's declaration
}

TEST(UserModels, ObservationsOfTheWrongShapeAreErrors) {
  Loaded l("bad_observe.lua", R"lua(model "pair" {
  signature = "pair(a: distance, b: distance)",
  test = function() return false end,
  observe = function() return { { 1 } } end,
})lua");
  Observation o = l.p->observe();
  ASSERT_EQ(o.errors.size(), 1u);
  EXPECT_NE(o.errors[0].message.find("list of its 2 arguments"), std::string::npos) << o.errors[0].message;
  EXPECT_FALSE(o.atoms.empty());  // the standard models' atoms are all there
}

TEST(UserModels, ARunawayLoopIsStoppedByTheBudget) {
  Limits limits;
  limits.instructions = 100'000;
  Loaded l("runaway.lua", R"lua(model "forever" {
  signature = "forever()",
  test = function()
    while true do end
  end,
})lua", limits);
  Verdict v = l.p->test(atom("forever", {}));
  EXPECT_FALSE(v.holds);
  ASSERT_TRUE(v.error);
  EXPECT_NE(v.error->message.find("budget"), std::string::npos) << v.error->message;
  EXPECT_EQ(v.error->line, 4);
  EXPECT_TRUE(l.p->test(atom("at", {n(1), n(2)})).holds);  // the state is still usable
}

TEST(UserModels, AMemoryBombIsStopped) {
  Loaded l("bomb.lua", R"lua(model "bomb" {
  signature = "bomb()",
  test = function()
    local t = {}
    for i = 1, 1e9 do t[i] = string.rep("x", 1000) .. i end
    return true
  end,
})lua");
  Verdict v = l.p->test(atom("bomb", {}));
  EXPECT_FALSE(v.holds);
  ASSERT_TRUE(v.error);
  EXPECT_TRUE(l.p->test(atom("at", {n(1), n(2)})).holds);
}

TEST(UserModels, EscapesFromTheSandboxAreRefused) {
  const char* escapes[] = {
      "io.open('/etc/passwd')",   "os.execute('true')",        "os.exit(1)",
      "require('os')",            "package.loadlib('x', 'y')", "dofile('/etc/passwd')",
      "loadfile('/etc/passwd')",  "debug.getregistry()",       "load('\\27Lua')()",
      "string.dump(print)",
  };
  for (const char* escape : escapes) {
    auto created = load("escape.lua", std::string(escape) + "\n");
    EXPECT_FALSE(created.perception) << escape;
    ASSERT_EQ(created.errors.size(), 1u) << escape;
    EXPECT_EQ(created.errors[0].line, 1) << escape;
  }
}

TEST(UserModels, BadDeclarationsSayWhatIsWrongAndWhere) {
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {"model \"x\" { signature = \"x()\", tset = function() end }", "unknown field 'tset'"},
      {"model \"x\" { test = function() end }", "needs a signature"},
      {"model \"x\" { signature = \"y()\", test = function() end }", "the signature of 'y'"},
      {"model \"x\" { signature = \"x(a: size)\", test = function() end }", "unknown kind 'size'"},
      {"model \"x\" { signature = \"x()\" }", "needs `test = function"},
      {"model \"x\" { signature = \"x()\", test = 3 }", "not a number"},
      {"model \"x\" { signature = \"x()\", achieve = \"fly\", test = function() end }", "achieve must be one of"},
      {"model \"x\" { signature = \"x()\", params = { a = \"b\" }, test = function() end }", "a name with a number"},
      {"model \"2x\" { signature = \"x()\", test = function() end }", "a model's name is a word"},
      {"tune(\"at\", { tolerence = 1 })", "no parameter 'tolerence' (its parameters: tolerance)"},
      {"tune(\"at\", { tolerance = \"wide\" })", "takes a number"},
      {"tune(\"att\", { tolerance = 1 })", "no model named 'att'"},
      {"model \"x\" {", "expected"},
  };
  for (const Case& c : cases) {
    auto created = load("declare.lua", std::string("\n\n") + c.text + "\n");
    ASSERT_EQ(created.errors.size(), 1u) << c.text;
    const ModelError& e = created.errors[0];
    EXPECT_NE(e.message.find(c.says), std::string::npos) << c.text << "\n  gave: " << e.text();
    EXPECT_NE(e.file.find("declare.lua"), std::string::npos) << c.text;
    EXPECT_EQ(e.line, c.says == std::string("expected") ? 4 : 3) << c.text << "\n  gave: " << e.text();
  }
}

TEST(UserModels, AMissingFileIsAnError) {
  Options o;
  o.model_files = {"/nonexistent/models.lua"};
  auto created = Perception::create(o);
  ASSERT_EQ(created.errors.size(), 1u);
  EXPECT_NE(created.errors[0].text().find("/nonexistent/models.lua"), std::string::npos);
}

TEST(UserModels, AModelMayReadTheMap) {
  Loaded l("facing_wall.lua", R"lua(model "wallAhead" {
  signature = "wallAhead(d: distance)",
  test = function(args, frame, ctx)
    local pose = frame.pose
    return ctx.occupied ~= nil and ctx.occupied(pose.x + args[1] * math.cos(pose.yaw), pose.y + args[1] * math.sin(pose.yaw))
  end,
})lua");
  world::OccupancyGrid map(100, 100, 0.1, 0, 0);  // 10 m square; a wall along x = 5
  for (int y = 0; y < 100; ++y) map.set_occupied(50, y, true);
  EXPECT_FALSE(l.p->test(atom("wallAhead", {n(4)})).holds);  // no map yet
  l.ctx.map = &map;
  l.p->look(l.frame, l.ctx);  // at (1, 2) facing +x
  EXPECT_TRUE(l.p->test(atom("wallAhead", {n(4.05)})).holds);
  EXPECT_FALSE(l.p->test(atom("wallAhead", {n(3)})).holds);
}

TEST(UserModels, PrintGoesToTheLog) {
  Loaded l("chatty.lua", "print('tuning', 3)\n");
  EXPECT_EQ(l.p->take_printed(), std::vector<std::string>{"tuning\t3"});
  EXPECT_TRUE(l.p->take_printed().empty());
}

}  // namespace
}  // namespace spbd::perception

namespace spbd::perception {
namespace {

using namespace testing;

// Guards and the break conditions of nested tasks repeat atoms: each is tested once a
// tick, and tested again after a new look(), a new motion origin or a tuning.
TEST(UserModels, AnAtomIsTestedOnceATickUnlessTheOriginOrATuningChanges) {
  Loaded l("counted.lua", R"lua(
model "counted" {
  signature = "counted(d: distance)",
  params = { scale = 1 },
  test = function(args, frame, ctx, p)
    print("tested")
    return math.abs(frame.pose.x - ctx.start.x) * p.scale >= args[1]
  end,
}
)lua");
  auto tested = [&] { return l.p->take_printed().size(); };
  Atom far = atom("counted", {Arg::of(0.5)});
  l.ctx.origin.begin({0, 2, 0});
  EXPECT_TRUE(l.p->test(far).holds);
  EXPECT_TRUE(l.p->test(far).holds);
  EXPECT_EQ(tested(), 1u);
  EXPECT_TRUE(l.p->test(atom("counted", {Arg::of(0.25)})).holds);  // another atom
  EXPECT_EQ(tested(), 1u);
  l.ctx.origin.begin(l.frame.true_pose.value_or(l.frame.odometry));  // a motor state begins in this tick
  EXPECT_FALSE(l.p->test(far).holds);
  EXPECT_EQ(tested(), 1u);
  ASSERT_TRUE(l.p->tune("counted", "scale", 1000));
  EXPECT_FALSE(l.p->test(far).holds);
  EXPECT_EQ(tested(), 1u);
  l.p->look(l.frame, l.ctx);
  EXPECT_FALSE(l.p->test(far).holds);
  EXPECT_FALSE(l.p->test(far).holds);
  EXPECT_EQ(tested(), 1u);
}

}  // namespace
}  // namespace spbd::perception
