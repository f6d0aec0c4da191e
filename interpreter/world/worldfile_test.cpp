// Tests of the worldfile reader: syntax, defines, includes, bad input, the real Stage worlds.
#include "spbd/world/worldfile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace spbd::world {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Helpers

// interpreter/world, found from this file, since the unit tests get no SPBD_SOURCE_DIR.
fs::path source_dir() { return fs::path(__FILE__).parent_path(); }
fs::path shared_worlds() { return (source_dir() / "../../../shared/stage-worlds").lexically_normal(); }
fs::path golden_dir() { return (source_dir() / "../../tests/worlds").lexically_normal(); }

struct Loaded {
  Worldfile world;
  WorldDiagnostics diagnostics;
  std::string rendered() const { return diagnostics.render(); }
  bool clean() const { return diagnostics.all().empty(); }
};

Loaded load(const std::string& text, const std::string& folder = "") {
  Loaded l;
  l.world = read_worldfile_text("test.world", text, folder, l.diagnostics);
  return l;
}

Loaded load_file(const fs::path& path) {
  Loaded l;
  l.world = read_worldfile(path.string(), l.diagnostics);
  return l;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A folder of files for include tests, removed afterwards.
class TempFolder {
 public:
  TempFolder() {
    std::random_device rd;
    path_ =
        fs::temp_directory_path() / ("spbd_worldfile_test_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  fs::path path_;
};

std::vector<std::string> lineage_of(const WfEntity& e) { return e.lineage; }

const WfEntity& only_model(const Loaded& l) {
  EXPECT_EQ(l.world.models.size(), 1u) << l.rendered();
  static const WfEntity none{"", {"model"}, {}, {}, "", 0};
  return l.world.models.empty() ? none : l.world.models.front();
}

std::string texts(const WfProperty* p) {
  if (!p) return "(none)";
  std::string out;
  for (const auto& v : p->values) out += (out.empty() ? "" : " ") + v.text;
  return out;
}

// ---------------------------------------------------------------------------------------
// Syntax

// A file given as the world that is not one (a task, a README) is said to be so once,
// with the first error, not in an error per line; its models are not read. (Binary data
// is one error already: WorldfileRobustness.BinaryDataIsOneError.)
TEST(WorldfileSyntax, AFileThatIsNotAWorldfileIsSaidToBeSoOnce) {
  Loaded task = load("task square(side = 1.0) {\n  loop 4 {\n    forward until movedBy(side)\n"
                     "    turn_left until turnedBy(90)\n  }\n}\n");
  ASSERT_EQ(task.diagnostics.all().size(), 1u) << task.rendered();
  EXPECT_EQ(task.rendered().rfind("test.world: error: not a Stage worldfile: ", 0), 0u) << task.rendered();
  EXPECT_NE(task.rendered().find("the first at line 1: "), std::string::npos) << task.rendered();
  EXPECT_TRUE(task.world.models.empty());
  Loaded typo = load("resolution 0.02\nwindow( size [ 700 700 ]\n");  // a worldfile with one mistake
  EXPECT_EQ(typo.rendered().find("not a Stage worldfile"), std::string::npos) << typo.rendered();
}

TEST(WorldfileSyntax, GlobalPropertiesOfEveryValueKind) {
  Loaded l = load(
      "resolution 0.02\n"
      "interval_sim 100  # milliseconds\n"
      "name \"my world\"\n"
      "speeds [ 1 -2 +3 .5 -.25 5. ]\n"
      "colors [ \"red\" \"blue\" ]\n"
      "mixed [1 \"a\"]\n"
      "empty [ ]\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  ASSERT_EQ(l.world.globals.size(), 7u);
  const WfProperty* r = l.world.global("resolution");
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->tuple);
  ASSERT_EQ(r->values.size(), 1u);
  EXPECT_EQ(r->values[0].kind, WfValue::Kind::Number);
  EXPECT_DOUBLE_EQ(r->values[0].number, 0.02);
  EXPECT_EQ(r->values[0].text, "0.02");
  const WfProperty* name = l.world.global("name");
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->values[0].kind, WfValue::Kind::String);
  EXPECT_EQ(name->values[0].text, "my world");
  const WfProperty* speeds = l.world.global("speeds");
  ASSERT_NE(speeds, nullptr);
  EXPECT_TRUE(speeds->tuple);
  std::vector<double> numbers;
  for (const auto& v : speeds->values) numbers.push_back(v.number);
  EXPECT_EQ(numbers, (std::vector<double>{1, -2, 3, 0.5, -0.25, 5}));
  EXPECT_EQ(texts(speeds), "1 -2 +3 .5 -.25 5.");
  EXPECT_EQ(texts(l.world.global("colors")), "red blue");
  EXPECT_EQ(l.world.global("mixed")->values[1].kind, WfValue::Kind::String);
  EXPECT_TRUE(l.world.global("empty")->tuple);
  EXPECT_TRUE(l.world.global("empty")->values.empty());
  EXPECT_EQ(l.world.global("nothing"), nullptr);
  EXPECT_EQ(l.world.files, (std::vector<std::string>{"test.world"}));
}

TEST(WorldfileSyntax, ModelsNestAndTheirParenMayFollowOnALaterLine) {
  Loaded l = load(
      "model\n"
      "# a comment between the type and its '('\n"
      "(\n"
      "  name \"outer\"\n"
      "  model( name \"inner\" block ( points 1 point[0] [0 0] ) )\n"
      "  position ( )\n"
      ")\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity& outer = only_model(l);
  EXPECT_EQ(outer.type, "model");
  EXPECT_EQ(lineage_of(outer), (std::vector<std::string>{"model"}));
  EXPECT_EQ(texts(outer.find("name")), "outer");
  ASSERT_EQ(outer.children.size(), 2u);
  const WfEntity& inner = outer.children[0];
  EXPECT_EQ(texts(inner.find("name")), "inner");
  ASSERT_EQ(inner.children.size(), 1u);
  EXPECT_EQ(inner.children[0].base(), "block");
  EXPECT_EQ(outer.children[1].base(), "position");
  EXPECT_TRUE(outer.children[1].properties.empty());
}

TEST(WorldfileSyntax, IndexedPropertiesInAModel) {
  Loaded l = load(
      "model( block( points 3 point[0] [0 0] point[12] [1 0] point[2] [0 1] ) )\n"
      "model( polygons 1 polygon[0].points 4 polygon[0].point[2] [1 1] )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  ASSERT_EQ(l.world.models.size(), 2u);
  const WfEntity& block = l.world.models[0].children.at(0);
  const WfProperty* p12 = block.find("point", 12);
  ASSERT_NE(p12, nullptr);
  EXPECT_EQ(p12->name, "point");
  EXPECT_EQ(p12->index, 12);
  EXPECT_EQ(texts(p12), "1 0");
  EXPECT_EQ(block.find("point"), nullptr);  // point[i] is not point
  EXPECT_EQ(texts(block.find("points")), "3");
  const WfEntity& old = l.world.models[1];  // Stage 2's polygons
  EXPECT_EQ(texts(old.find("polygon[0].point", 2)), "1 1");
  EXPECT_EQ(texts(old.find("polygon[0].points")), "4");
}

TEST(WorldfileSyntax, LineEndingsOfEveryKind) {
  std::string lf = "model(\n  name \"a\"\n  pose [1 2 0 90]\n)\nresolution 0.02\n";
  for (std::string ending : {"\r\n", "\r"}) {
    std::string text;
    for (char c : lf) text += c == '\n' ? ending : std::string(1, c);
    Loaded l = load(text);
    ASSERT_TRUE(l.clean()) << l.rendered();
    ASSERT_EQ(l.world.models.size(), 1u);
    EXPECT_EQ(texts(l.world.models[0].find("pose")), "1 2 0 90");
    EXPECT_EQ(texts(l.world.global("resolution")), "0.02");
  }
}

TEST(WorldfileSyntax, OffsetsPointAtWhatWasWritten) {
  std::string text = "resolution 0.02\nmodel( name \"a\" pose [1 2] )\n";
  Loaded l = load(text);
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity& m = only_model(l);
  EXPECT_EQ(m.file, "test.world");
  EXPECT_EQ(m.offset, text.find("model"));
  const WfProperty* pose = m.find("pose");
  ASSERT_NE(pose, nullptr);
  EXPECT_EQ(pose->offset, text.find("pose"));
  EXPECT_EQ(pose->values[1].offset, text.find("2]"));
  EXPECT_EQ(m.find("name")->values[0].offset, text.find("\"a\""));
  EXPECT_EQ(l.world.line_of("test.world", pose->offset), 2u);
  EXPECT_EQ(l.world.line_of("elsewhere.inc", 0), 0u);
}

TEST(WorldfileSyntax, WindowIsASection) {
  Loaded l = load("window( size [635 666] scale 36.995 show_data 1 )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(only_model(l).base(), "window");
  EXPECT_TRUE(only_model(l).is_a("window"));
}

// ---------------------------------------------------------------------------------------
// Diagnostics, pinned as render() shows them: file:line:col, the line and a caret.

struct Pinned {
  const char* name;
  const char* text;
  const char* rendered;
};

const Pinned kPinned[] = {
    {"UnterminatedString", "name \"cave\nresolution 1\n",
     "test.world:1:6: error: unterminated string: the closing '\"' is missing on this line\n"
     "  name \"cave\n"
     "       ^\n"},
    {"UnclosedModel", "model(\n  name \"a\"\n",
     "test.world:1:1: error: 'model' is not closed: ')' is missing\n"
     "  model(\n"
     "  ^\n"},
    {"UnmatchedClose", "model( )\n)\n",
     "test.world:2:1: error: unmatched ')'\n"
     "  )\n"
     "  ^\n"},
    {"ValueOnTheNextLine", "model(\n  size\n    [1 1]\n)\n",
     "test.world:2:3: error: the value of 'size' must be on the same line as its name\n"
     "    size\n"
     "    ^\n"},
    {"NoValue", "model( gui_nose )\n",
     "test.world:1:8: error: 'gui_nose' has no value (or, for a model, no '(')\n"
     "  model( gui_nose )\n"
     "         ^\n"},
    {"WordAsValue", "model( drive diff )\n",
     "test.world:1:14: error: 'diff' is not a value: Stage reads numbers, \"strings\" and [ tuples ]; write "
     "\"diff\"\n"
     "  model( drive diff )\n"
     "               ^\n"},
    {"TupleOverTwoLines", "size [1\n 2]\n",
     "test.world:1:6: error: Stage needs a tuple on one line: no line breaks inside [ ]\n"
     "  size [1\n"
     "       ^\n"},
    {"TupleNotClosed", "model( size [1 2 )\n",
     "test.world:1:13: error: ']' is missing\n"
     "  model( size [1 2 )\n"
     "              ^\n"},
    {"WordInTuple", "colors [ red ]\n",
     "test.world:1:10: error: unexpected 'red' in a tuple: it holds numbers and \"strings\"\n"
     "  colors [ red ]\n"
     "           ^\n"},
    {"Exponent", "resolution 2e-2\n",
     "test.world:1:12: error: Stage cannot read the exponent in '2e-2': write the number out in full\n"
     "  resolution 2e-2\n"
     "             ^\n"},
    {"MalformedNumber", "pose [1.2.3 0.5m]\n",
     "test.world:1:7: error: malformed number '1.2.3'\n"
     "  pose [1.2.3 0.5m]\n"
     "        ^\n"
     "test.world:1:13: error: malformed number '0.5m'\n"
     "  pose [1.2.3 0.5m]\n"
     "              ^\n"},
    {"StrayCharacter", "size [1, 2]\n",
     "test.world:1:8: error: unexpected character ','\n"
     "  size [1, 2]\n"
     "         ^\n"},
    {"StrayBraces", "model { }\n",
     "test.world:1:7: error: unexpected character '{'\n"
     "  model { }\n"
     "        ^\n"
     "test.world:1:9: error: unexpected character '}'\n"
     "  model { }\n"
     "          ^\n"
     "test.world:1:1: error: 'model' has no value (or, for a model, no '(')\n"
     "  model { }\n"
     "  ^\n"},
    {"NumberAtTopLevel", "42\n",
     "test.world:1:1: error: unexpected number '42' at the top level of the file\n"
     "  42\n"
     "  ^\n"},
    {"NumberInModel", "model( 42 )\n",
     "test.world:1:8: error: unexpected number '42' inside 'model': it holds properties (name value) and "
     "models (type ( ... ))\n"
     "  model( 42 )\n"
     "         ^\n"},
    {"MalformedName", "model( size[0.1 0.2] )\n",
     "test.world:1:8: error: malformed name 'size[0.1' (an index is written point[3]; a tuple needs a space "
     "before its '[')\n"
     "  model( size[0.1 0.2] )\n"
     "         ^\n"},
    {"IndexedType", "model[1]( )\n",
     "test.world:1:1: error: a model type cannot have [ ]: 'model[1]'\n"
     "  model[1]( )\n"
     "  ^\n"},
    {"DefineWithoutParent", "define robot ( size [1 1] )\n",
     "test.world:1:8: error: define 'robot' needs a parent type: define robot model ( ... )\n"
     "  define robot ( size [1 1] )\n"
     "         ^\n"},
    {"DefineWithTwoParents", "define robot position model ( )\n",
     "test.world:1:23: error: define 'robot' takes one parent type, then ( ... ): define robot position ( "
     "... )\n"
     "  define robot position model ( )\n"
     "                        ^\n"},
    {"DefineInsideModel", "model( define x model ( ) )\n",
     "test.world:1:8: error: 'define' belongs at the top level of a file: is the ')' of 'model' (line 1) "
     "missing?\n"
     "  model( define x model ( ) )\n"
     "         ^\n"
     "test.world:1:27: error: unmatched ')'\n"
     "  model( define x model ( ) )\n"
     "                            ^\n"},
    {"ParenForgottenBeforeADefine", "define a model (\n  size [1 1]\n\ndefine b a ( )\nb( )\n",
     "test.world:4:1: error: 'define' belongs at the top level of a file: is the ')' of define 'a' (line 1) "
     "missing?\n"
     "  define b a ( )\n"
     "  ^\n"},
    {"IncludeInsideModel", "model(\n  include \"x.inc\"\n)\n",
     "test.world:2:3: error: 'include' belongs at the top level of a file: is the ')' of 'model' (line 1) "
     "missing?\n"
     "    include \"x.inc\"\n"
     "    ^\n"
     "test.world:3:1: error: unmatched ')'\n"
     "  )\n"
     "  ^\n"
     "test.world:2:11: error: cannot open include file 'x.inc': tried x.inc\n"
     "    include \"x.inc\"\n"
     "            ^\n"},
    {"NestedModelsUnclosed", "model( model( position(\n",
     "test.world:1:15: error: 'position' is not closed: ')' is missing\n"
     "  model( model( position(\n"
     "                ^\n"},
    {"IncludeWithoutName", "include pioneer.inc\n",
     "test.world:1:1: error: include needs a file name in double quotes on its line: include "
     "\"pioneer.inc\"\n"
     "  include pioneer.inc\n"
     "  ^\n"},
    {"UnknownTypeWithSuggestion", "define pioneer2dx position ( )\npioneer2x( name \"r0\" )\n",
     "test.world:2:1: error: unknown model type 'pioneer2x'; did you mean 'pioneer2dx'?\n"
     "  pioneer2x( name \"r0\" )\n"
     "  ^\n"},
    {"UnknownBuiltinMisspelt", "model( rangr( ) )\n",
     "test.world:1:8: error: unknown model type 'rangr'; did you mean 'ranger'?\n"
     "  model( rangr( ) )\n"
     "         ^\n"},
    {"UnknownParentOfDefine", "define red_puck puck ( color \"red\" )\nred_puck( )\n",
     "test.world:1:17: error: unknown model type 'puck' (the parent of define 'red_puck')\n"
     "  define red_puck puck ( color \"red\" )\n"
     "                  ^\n"},
    {"DefinedAfterItsUse", "robot( )\ndefine robot position ( )\n",
     "test.world:1:1: error: unknown model type 'robot': its define comes later (test.world:2), and Stage "
     "needs a define before its use\n"
     "  robot( )\n"
     "  ^\n"},
    {"DefineInheritsFromItself", "define robot robot ( )\nrobot( )\n",
     "test.world:1:14: error: define 'robot' inherits from itself: robot -> robot\n"
     "  define robot robot ( )\n"
     "               ^\n"},
    {"DefineCycle", "define a b ( )\ndefine b a ( )\na( )\n",
     "test.world:2:10: error: define 'b' inherits from itself: b -> a -> b\n"
     "  define b a ( )\n"
     "           ^\n"},
    {"DefineHoldsItself", "define a model ( a( ) )\na( )\n",
     "test.world:1:18: error: define 'a' holds a model of its own type, which would expand for ever\n"
     "  define a model ( a( ) )\n"
     "                   ^\n"},
    {"SensorOutsideARanger", "position( sensor( range [0 5] ) )\n",
     "test.world:1:11: error: a sensor belongs inside a ranger, not inside 'position' (a position)\n"
     "  position( sensor( range [0 5] ) )\n"
     "            ^\n"},
    {"BlockAtTopLevel", "block( points 0 )\n",
     "test.world:1:1: error: a block belongs inside a model, not at the top level\n"
     "  block( points 0 )\n"
     "  ^\n"},
    {"WindowInsideAModel", "model( window( ) )\n",
     "test.world:1:8: error: 'window' belongs at the top level, not inside a model\n"
     "  model( window( ) )\n"
     "         ^\n"},
    {"ModelInsideABlock", "model( block( model( ) ) )\n",
     "test.world:1:15: error: a block holds no models: 'model' cannot be inside 'block'\n"
     "  model( block( model( ) ) )\n"
     "                ^\n"},
    {"DefineAgainKeepsTheFirst", "define r position ( )\ndefine r ranger ( )\nr( )\n",
     "test.world:2:8: warning: 'r' is defined again; Stage keeps the first define (test.world:1)\n"
     "  define r ranger ( )\n"
     "         ^\n"},
    {"DefineHidesABuiltinType", "define ranger model ( )\n",
     "test.world:1:8: warning: define 'ranger' hides Stage's own type 'ranger'\n"
     "  define ranger model ( )\n"
     "         ^\n"},
    {"PropertySetTwice", "model( color \"red\" color \"blue\" )\n",
     "test.world:1:20: warning: 'color' is set twice here; the last value counts, as in Stage\n"
     "  model( color \"red\" color \"blue\" )\n"
     "                     ^\n"},
    {"GlobalSetTwice", "resolution 0.02\nresolution 0.05\n",
     "test.world:2:1: warning: 'resolution' is set again; the last value counts, as in Stage (first set at "
     "test.world:1)\n"
     "  resolution 0.05\n"
     "  ^\n"},
    {"TextAfterInclude", "include \"x.inc\" extra 1\n",
     "test.world:1:17: warning: Stage ignores the rest of an include line\n"
     "  include \"x.inc\" extra 1\n"
     "                  ^\n"
     "test.world:1:9: error: cannot open include file 'x.inc': tried x.inc\n"
     "  include \"x.inc\" extra 1\n"
     "          ^\n"},
    {"ByteOrderMark", "\xEF\xBB\xBFresolution 0.02\n",
     "test.world:1:1: error: the file starts with a UTF-8 byte-order mark, which Stage cannot read\n"
     "  \xEF\xBB\xBFresolution 0.02\n"
     "  ^\n"},
};

void PrintTo(const Pinned& p, std::ostream* os) { *os << p.name; }

class WorldfileDiagnostics : public ::testing::TestWithParam<Pinned> {};

TEST_P(WorldfileDiagnostics, RendersAsPinned) {
  Loaded l = load(GetParam().text);
  EXPECT_EQ(l.rendered(), GetParam().rendered);
}

INSTANTIATE_TEST_SUITE_P(Worldfile, WorldfileDiagnostics, ::testing::ValuesIn(kPinned),
                         [](const ::testing::TestParamInfo<Pinned>& p) { return std::string(p.param.name); });

TEST(WorldfileRecovery, OneMistakeLeavesTheRestReadable) {
  Loaded l = load(
      "resolution 0.02\n"
      "model( size [1 2 3 4] color red name \"m\" )\n"
      "position( name \"p\" )\n");
  EXPECT_TRUE(l.diagnostics.has_errors());
  ASSERT_EQ(l.world.models.size(), 2u) << l.rendered();
  EXPECT_EQ(texts(l.world.models[0].find("name")), "m");
  EXPECT_EQ(l.world.models[0].find("color")->values[0].kind, WfValue::Kind::Word);
  EXPECT_EQ(texts(l.world.models[1].find("name")), "p");
  EXPECT_EQ(texts(l.world.global("resolution")), "0.02");
}

TEST(WorldfileRecovery, AModelOfUnknownTypeIsLeftOutWithItsModels) {
  Loaded l = load("model( name \"a\" widget( model( ) ) )\nwidget( )\nmodel( name \"b\" )\n");
  EXPECT_TRUE(l.diagnostics.has_errors());
  ASSERT_EQ(l.world.models.size(), 2u);
  EXPECT_TRUE(l.world.models[0].children.empty());
  for (const auto& m : l.world.models) EXPECT_EQ(m.base(), "model");
}

// ---------------------------------------------------------------------------------------
// Defines

TEST(WorldfileDefines, OwnPropertiesFirstThenEachDefineNearestFirst) {
  Loaded l = load(
      "define base model ( color \"red\" size [1 1] )\n"
      "define mid base ( color \"green\" mass 2 )\n"
      "mid ( color \"blue\" name \"m\" )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity& m = only_model(l);
  EXPECT_EQ(m.type, "mid");
  EXPECT_EQ(lineage_of(m), (std::vector<std::string>{"mid", "base", "model"}));
  EXPECT_EQ(m.base(), "model");
  EXPECT_TRUE(m.is_a("mid"));
  EXPECT_TRUE(m.is_a("base"));
  EXPECT_TRUE(m.is_a("model"));
  EXPECT_FALSE(m.is_a("position"));
  std::vector<std::string> order;
  for (const auto& p : m.properties) order.push_back(p.name + "=" + p.values.at(0).text);
  EXPECT_EQ(order, (std::vector<std::string>{"color=blue", "name=m", "color=green", "mass=2", "color=red",
                                             "size=1"}));
  EXPECT_EQ(texts(m.find("color")), "blue");
  EXPECT_EQ(texts(m.find("mass")), "2");
  EXPECT_EQ(texts(m.find("size")), "1 1");
}

TEST(WorldfileDefines, InheritedModelsComeFirstTheBaseMostDefinesFirst) {
  Loaded l = load(
      "define a model ( block( points 0 ) )\n"
      "define b a ( ranger( ) )\n"
      "b ( gripper( ) )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  std::vector<std::string> kinds;
  for (const auto& c : only_model(l).children) kinds.push_back(c.base());
  EXPECT_EQ(kinds, (std::vector<std::string>{"block", "ranger", "gripper"}));
}

TEST(WorldfileDefines, NestedDefinesResolveAtEachUse) {
  Loaded l = load(
      "define sonar sensor ( range [0 5] fov 15 )\n"
      "define ring ranger ( sonar( pose [1 0 0 0] ) sonar( fov 30 ) )\n"
      "define bot position ( ring( ) )\n"
      "bot( name \"r0\" )\n"
      "bot( name \"r1\" )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  ASSERT_EQ(l.world.models.size(), 2u);
  for (const auto& bot : l.world.models) {
    ASSERT_EQ(bot.children.size(), 1u);
    const WfEntity& ring = bot.children[0];
    EXPECT_EQ(lineage_of(ring), (std::vector<std::string>{"ring", "ranger"}));
    ASSERT_EQ(ring.children.size(), 2u);
    EXPECT_EQ(lineage_of(ring.children[0]), (std::vector<std::string>{"sonar", "sensor"}));
    EXPECT_EQ(texts(ring.children[0].find("pose")), "1 0 0 0");
    EXPECT_EQ(texts(ring.children[0].find("fov")), "15");
    EXPECT_EQ(texts(ring.children[1].find("fov")), "30");
    EXPECT_EQ(texts(ring.children[1].find("range")), "0 5");
  }
}

TEST(WorldfileDefines, ADefineMayNameDefinesMadeAfterIt) {
  // Stage resolves the types inside a define when the define is used, not when it is made.
  Loaded l = load(
      "define bot position ( ring( ) )\n"
      "define ring ranger ( )\n"
      "bot( )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(only_model(l).children.at(0).base(), "ranger");
}

TEST(WorldfileDefines, AModelsPropertiesStayOffTheModelsInsideIt) {
  // As in Stage: fancysicklaser( samples 32 ) sets samples on the ranger, not on its sensor.
  Loaded l = load(
      "define laser_sensor sensor ( samples 180 )\n"
      "define sick ranger ( laser_sensor( ) )\n"
      "position( sick( samples 32 ) )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity& ranger = only_model(l).children.at(0);
  EXPECT_EQ(texts(ranger.find("samples")), "32");
  EXPECT_EQ(texts(ranger.children.at(0).find("samples")), "180");
}

TEST(WorldfileDefines, AnEmptyDefineIsItsParent) {
  Loaded l = load("define t model ( )\nt( pose [1 2 0 0] )\n");
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(lineage_of(only_model(l)), (std::vector<std::string>{"t", "model"}));
}

TEST(WorldfileDefines, TheFirstDefineOfANameIsKept) {
  Loaded l = load("define r position ( mass 1 )\ndefine r ranger ( mass 2 )\nr( )\n");
  EXPECT_FALSE(l.diagnostics.has_errors());
  EXPECT_EQ(only_model(l).base(), "position");
  EXPECT_EQ(texts(only_model(l).find("mass")), "1");
}

TEST(WorldfileDefines, LongChainsStop) {
  std::string text = "define d0 model ( )\n";
  for (int i = 1; i <= 100; ++i)
    text += "define d" + std::to_string(i) + " d" + std::to_string(i - 1) + " ( )\n";
  text += "d60( )\nd100( )\n";
  Loaded l = load(text);
  ASSERT_EQ(l.world.models.size(), 1u) << l.rendered();
  EXPECT_EQ(l.world.models[0].lineage.size(), 62u);
  EXPECT_NE(l.rendered().find("'d100' is more than 64 defines from a Stage type"), std::string::npos)
      << l.rendered();
}

TEST(WorldfileDefines, DefinesThatMultiplyStopAtAHundredThousandModels) {
  // Each level holds two of the one below: 2^40 models if nothing stopped it.
  std::string text = "define m0 model ( )\n";
  for (int i = 1; i <= 40; ++i)
    text += "define m" + std::to_string(i) + " model ( m" + std::to_string(i - 1) + "( ) m" +
            std::to_string(i - 1) + "( ) )\n";
  text += "m40( )\n";
  Loaded l = load(text);
  EXPECT_NE(l.rendered().find("more than 100000 models, defines expanded"), std::string::npos)
      << l.rendered();
  EXPECT_LE(l.diagnostics.all().size(), 2u);
}

TEST(WorldfileDefines, DefinesExpandingTooDeepStop) {
  std::string text = "define n0 model ( )\n";
  for (int i = 1; i <= 80; ++i)
    text += "define n" + std::to_string(i) + " model ( n" + std::to_string(i - 1) + "( ) )\n";
  text += "n80( )\n";
  Loaded l = load(text);
  EXPECT_NE(l.rendered().find("models nested more than 64 deep, defines expanded"), std::string::npos)
      << l.rendered();
}

TEST(WorldfileDefines, PioneerFromStagesPioneerInc) {
  if (!fs::exists(shared_worlds() / "pioneer.inc")) FAIL() << "no pioneer.inc in " << shared_worlds();
  Loaded l =
      load("include \"pioneer.inc\"\npioneer2dx( name \"r0\" color \"blue\" )\n", shared_worlds().string());
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity& r = only_model(l);
  EXPECT_EQ(lineage_of(r),
            (std::vector<std::string>{"pioneer2dx", "pioneer2dx_base", "pioneer2dx_base_no_sonar",
                                      "pioneer_base", "position"}));
  EXPECT_EQ(texts(r.find("color")), "blue");  // own, over pioneer_base's "red"
  EXPECT_EQ(texts(r.find("size")), "0.44 0.38 0.22");
  EXPECT_EQ(texts(r.find("drive")), "diff");
  EXPECT_EQ(r.find("size")->file, (shared_worlds() / "pioneer.inc").string());
  ASSERT_EQ(r.children.size(), 2u);
  const WfEntity& sonar = r.children[0];
  EXPECT_EQ(lineage_of(sonar), (std::vector<std::string>{"p2dx_sonar", "ranger"}));
  EXPECT_EQ(texts(sonar.find("pose")), "0 0 -0.03 0");
  ASSERT_EQ(sonar.children.size(), 16u);
  for (const auto& s : sonar.children) {
    EXPECT_EQ(lineage_of(s), (std::vector<std::string>{"p2dxsonar", "sensor"}));
    EXPECT_EQ(texts(s.find("range")), "0 5.0");
    EXPECT_EQ(texts(s.find("fov")), "15");
  }
  EXPECT_EQ(texts(sonar.children[0].find("pose")), "0.075 0.130 0 90");
  EXPECT_EQ(texts(sonar.children[15].find("pose")), "-0.155 0.130 0 90");
  const WfEntity& body = r.children[1];
  EXPECT_EQ(body.base(), "block");
  EXPECT_EQ(texts(body.find("points")), "8");
  for (int i = 0; i < 8; ++i) EXPECT_NE(body.find("point", i), nullptr) << i;
  EXPECT_EQ(texts(body.find("point", 2)), "-0.12 -0.2555");
}

// ---------------------------------------------------------------------------------------
// Includes

TEST(WorldfileIncludes, PathsAreRelativeToTheIncludingFile) {
  TempFolder dir;
  dir.write("lib/robots.inc", "include \"parts.inc\"\ndefine bot position ( part( ) )\n");
  dir.write("lib/parts.inc", "define part ranger ( )\n");
  fs::path main = dir.write("main.world", "include \"lib/robots.inc\"\nbot( name \"b\" )\n");
  Loaded l = load_file(main);
  ASSERT_TRUE(l.clean()) << l.rendered();
  std::vector<std::string> files;
  for (const auto& f : l.world.files)
    files.push_back(fs::path(f).lexically_relative(dir.path()).generic_string());
  EXPECT_EQ(files, (std::vector<std::string>{"main.world", "lib/robots.inc", "lib/parts.inc"}));
  EXPECT_EQ(only_model(l).children.at(0).type, "part");
  EXPECT_TRUE(dump(l.world).starts_with(
      "world main.world\nfile main.world\nfile lib/robots.inc\nfile lib/parts.inc\n"))
      << dump(l.world);
}

TEST(WorldfileIncludes, AMissingIncludeNamesThePathItTried) {
  TempFolder dir;
  fs::path main = dir.write("main.world", "include \"robots.inc\"\nresolution 0.02\n");
  Loaded l = load_file(main);
  std::string tried = (dir.path() / "robots.inc").string();
  EXPECT_EQ(l.rendered(), main.string() + ":1:9: error: cannot open include file 'robots.inc': tried " +
                              tried + "\n  include \"robots.inc\"\n          ^\n");
  EXPECT_EQ(texts(l.world.global("resolution")), "0.02");  // the rest is read
}

TEST(WorldfileIncludes, ACycleIsReported) {
  TempFolder dir;
  dir.write("b.inc", "define b model ( )\ninclude \"a.world\"\n");
  fs::path a = dir.write("a.world", "include \"b.inc\"\nb( )\n");
  Loaded l = load_file(a);
  std::string b = (dir.path() / "b.inc").string();
  EXPECT_EQ(l.rendered(), b + ":2:9: error: include cycle: a.world -> b.inc -> a.world\n"
                              "  include \"a.world\"\n          ^\n");
  EXPECT_EQ(l.world.models.size(), 1u);
}

TEST(WorldfileIncludes, AFileIncludingItself) {
  TempFolder dir;
  fs::path a = dir.write("a.world", "include \"./a.world\"\n");
  Loaded l = load_file(a);
  EXPECT_NE(l.rendered().find("error: include cycle: a.world -> a.world"), std::string::npos) << l.rendered();
}

TEST(WorldfileIncludes, AFileIncludedTwiceIsReadOnce) {
  TempFolder dir;
  dir.write("defs.inc", "define bot position ( )\n");
  dir.write("sub/more.inc", "include \"../defs.inc\"\n");
  fs::path main = dir.write("main.world",
                            "include \"defs.inc\"\ninclude \"sub/more.inc\"\ninclude \"defs.inc\"\nbot( )\n");
  Loaded l = load_file(main);
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(l.world.files.size(), 3u);
  EXPECT_EQ(l.world.models.size(), 1u);
}

TEST(WorldfileIncludes, AFileWithModelsIncludedTwiceIsWarnedOf) {
  TempFolder dir;
  dir.write("boxes.inc", "model( name \"box\" )\n");
  fs::path main = dir.write("main.world", "include \"boxes.inc\"\ninclude \"boxes.inc\"\n");
  Loaded l = load_file(main);
  EXPECT_FALSE(l.diagnostics.has_errors());
  EXPECT_EQ(l.world.models.size(), 1u);
  EXPECT_NE(
      l.rendered().find(":2:9: warning: 'boxes.inc' is read already, and only once; Stage would read it "
                        "again and make its 1 model twice"),
      std::string::npos)
      << l.rendered();
}

TEST(WorldfileIncludes, StagePathIsSearchedAsStageDoes) {
  TempFolder dir;
  dir.write("stage/hokuyo.inc", "define hokuyolaser ranger ( )\n");
  fs::path main = dir.write("w/main.world", "include \"hokuyo.inc\"\nhokuyolaser( )\n");
  const char* old = std::getenv("STAGEPATH");
  std::string saved = old ? old : "";
  ::setenv("STAGEPATH", ("/nonexistent:" + (dir.path() / "stage").string()).c_str(), 1);
  Loaded l = load_file(main);
  if (old)
    ::setenv("STAGEPATH", saved.c_str(), 1);
  else
    ::unsetenv("STAGEPATH");
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(only_model(l).base(), "ranger");
}

TEST(WorldfileIncludes, IncludesNestTooDeep) {
  TempFolder dir;
  for (int i = 0; i < 40; ++i)
    dir.write("f" + std::to_string(i) + ".inc", "include \"f" + std::to_string(i + 1) + ".inc\"\n");
  dir.write("f40.inc", "resolution 1\n");
  Loaded l = load_file(dir.path() / "f0.inc");
  EXPECT_NE(l.rendered().find("includes nested more than 32 deep"), std::string::npos) << l.rendered();
}

TEST(WorldfileIncludes, AMissingWorldFile) {
  Loaded l = load_file("/nonexistent/spbd/x.world");
  EXPECT_EQ(l.rendered(), "/nonexistent/spbd/x.world: error: cannot open world file: no such file\n");
  EXPECT_TRUE(l.world.models.empty());
}

TEST(WorldfileIncludes, AFolderOrADeviceIsNoWorldfile) {
  TempFolder dir;
  fs::create_directories(dir.path() / "folder.inc");
  fs::path main = dir.write("main.world", "include \"folder.inc\"\n");
  Loaded l = load_file(main);
  EXPECT_NE(l.rendered().find("error: cannot read include file '" + (dir.path() / "folder.inc").string() +
                              "': it is a folder"),
            std::string::npos)
      << l.rendered();
  Loaded folder = load_file(dir.path());
  EXPECT_EQ(folder.rendered(), dir.path().string() + ": error: cannot open world file: it is a folder\n");
  if (fs::exists("/dev/zero")) {
    fs::path z = dir.write("z.world", "include \"/dev/zero\"\n");
    Loaded zl = load_file(z);
    EXPECT_NE(zl.rendered().find("error: cannot read include file '/dev/zero': it is not a regular file"),
              std::string::npos)
        << zl.rendered();
  }
}

TEST(WorldfileIncludes, AHugeFileIsRefusedUnread) {
  TempFolder dir;
  fs::path big = dir.write("big.inc", "");
  fs::resize_file(big, (uintmax_t{64} << 20) + 1);  // sparse: costs no disk
  fs::path main = dir.write("main.world", "include \"big.inc\"\n");
  Loaded l = load_file(main);
  EXPECT_NE(l.rendered().find("error: cannot read include file '" + big.string() +
                              "': 67108865 bytes, more than the 64 MiB a worldfile may have"),
            std::string::npos)
      << l.rendered();
}

// ---------------------------------------------------------------------------------------
// Bad input: never a crash or a hang, errors that point into the file, and not too many.

void expect_sane(const Loaded& l, size_t text_size) {
  EXPECT_LE(l.diagnostics.all().size(), 210u);
  for (const auto& d : l.diagnostics.all()) {
    if (d.offset == WorldDiagnostic::kWholeFile) continue;
    EXPECT_LE(d.offset, text_size) << d.message;
  }
  (void)l.rendered();
  (void)dump(l.world);
}

TEST(WorldfileRobustness, BinaryDataIsOneError) {
  std::string text = "resolution 1\n";
  text += std::string(
      "\x7F"
      "ELF\x02\x01\x01\x00\x00\x00",
      10);
  for (int i = 0; i < 5000; ++i) text += static_cast<char>(i * 37 % 256);
  Loaded l = load(text);
  ASSERT_EQ(l.diagnostics.all().size(), 1u) << l.rendered();
  EXPECT_TRUE(
      l.rendered().starts_with("test.world:2:8: error: binary data (a NUL byte): a worldfile is text\n"))
      << l.rendered();
  expect_sane(l, text.size());
}

TEST(WorldfileRobustness, RandomBytesGiveBoundedErrors) {
  std::mt19937 rng(7);
  for (int round = 0; round < 20; ++round) {
    std::string text(20000, ' ');
    for (auto& c : text) c = static_cast<char>(1 + rng() % 255);
    Loaded l = load(text);
    EXPECT_TRUE(l.diagnostics.has_errors());
    EXPECT_LE(l.diagnostics.all().size(), 30u);
    expect_sane(l, text.size());
  }
}

TEST(WorldfileRobustness, TextThatIsNotUtf8) {
  Loaded in_string = load("name \"caf\xE9\"\n");
  EXPECT_EQ(in_string.rendered(),
            "test.world:1:10: error: this string is not UTF-8 text (byte 0xE9)\n"
            "  name \"caf?\"\n"
            "           ^\n");
  Loaded in_comment = load("# Jos\xE9 wrote this\nresolution 0.02\n");
  EXPECT_FALSE(in_comment.diagnostics.has_errors());
  EXPECT_EQ(in_comment.diagnostics.all().size(), 1u);
  EXPECT_EQ(texts(in_comment.world.global("resolution")), "0.02");
  Loaded outside = load("resolution\xE9 0.02\n");
  EXPECT_NE(outside.rendered().find("error: byte 0xE9 is not UTF-8 text: is this a worldfile?"),
            std::string::npos)
      << outside.rendered();
  Loaded utf8 = load("# Jos\xC3\xA9 wrote this\nname \"caf\xC3\xA9\"\n");
  EXPECT_TRUE(utf8.clean()) << utf8.rendered();
}

TEST(WorldfileRobustness, DeepNestingStops) {
  for (std::string unit : {"model(", "model(\n", "[", "(", ")", "\"", "define a ", "x "}) {
    std::string text;
    for (int i = 0; i < 100000; ++i) text += unit;
    Loaded l = load(text);
    EXPECT_TRUE(l.diagnostics.has_errors()) << unit;
    expect_sane(l, text.size());
  }
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "model(";
  Loaded l = load(deep + std::string(100, ')'));
  EXPECT_NE(l.rendered().find("error: models nested more than 64 deep"), std::string::npos) << l.rendered();
  ASSERT_EQ(l.world.models.size(), 1u);
}

TEST(WorldfileRobustness, ABigValidFileIsRead) {
  std::string text;
  for (int i = 0; i < 20000; ++i)
    text += "model( name \"m" + std::to_string(i) + "\" pose [1 2 0 45] size [0.5 0.5 0.5] )\n";
  Loaded l = load(text);
  ASSERT_TRUE(l.clean()) << l.rendered().substr(0, 500);
  EXPECT_EQ(l.world.models.size(), 20000u);
}

TEST(WorldfileRobustness, MutatedStageWorldsNeverCrash) {
  fs::path dir = shared_worlds();
  if (!fs::exists(dir)) FAIL() << "no Stage worlds at " << dir;
  std::vector<std::string> sources;
  for (const char* name : {"simple.world", "pioneer.inc", "everything.world", "chatterbox.inc"})
    sources.push_back(read_text(dir / name));
  std::mt19937 rng(2024);
  const std::string specials = "()[]\"#\n\r \t+-.0123456789azAZ_\xC3\xE9\x80";
  for (int round = 0; round < 400; ++round) {
    std::string text = sources[static_cast<size_t>(round) % sources.size()];
    int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text.erase(at, 1 + rng() % 20); break;
        case 1: text.insert(at, 1, specials[rng() % specials.size()]); break;
        case 2: text[at] = specials[rng() % specials.size()]; break;
        default: text.insert(at, text.substr(rng() % text.size(), rng() % 200)); break;
      }
    }
    Loaded l = load(text, dir.string());
    expect_sane(l, std::max(text.size(), size_t{1} << 20));
  }
}

// ---------------------------------------------------------------------------------------
// The Stage worlds of ../shared/stage-worlds

std::vector<fs::path> stage_worlds() {
  std::vector<fs::path> worlds;
  for (const auto& entry : fs::directory_iterator(shared_worlds()))
    if (entry.path().extension() == ".world") worlds.push_back(entry.path());
  std::sort(worlds.begin(), worlds.end());
  return worlds;
}

TEST(WorldfileCorpus, TheStageWorldsAreThere) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "the Stage worlds should be at " << shared_worlds()
                                                 << " (../shared/stage-worlds beside the project)";
  EXPECT_GE(stage_worlds().size(), 4u);
}

TEST(WorldfileCorpus, EveryStageWorldLoadsWithoutErrors) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  for (const fs::path& world : stage_worlds()) {
    Loaded l = load_file(world);
    EXPECT_TRUE(l.clean()) << world << ":\n" << l.rendered();
    EXPECT_FALSE(l.world.models.empty()) << world;
  }
}

TEST(WorldfileCorpus, AutolabWorld) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  Loaded l = load_file(shared_worlds() / "autolab.world");
  ASSERT_TRUE(l.clean()) << l.rendered();
  size_t hokuyos = 0;
  for (const auto& m : l.world.models)
    for (const auto& c : m.children) hokuyos += c.is_a("hokuyolaser");
  EXPECT_GT(hokuyos, 0u) << "no robot of autolab.world has its hokuyolaser";
}

const WfEntity* model_named(const Worldfile& w, const std::string& name) {
  for (const auto& m : w.models)
    if (const WfProperty* n = m.find("name"); n && !n->values.empty() && n->values[0].text == name) return &m;
  return nullptr;
}

TEST(WorldfileCorpus, SimpleWorld) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  Loaded l = load_file(shared_worlds() / "simple.world");
  ASSERT_TRUE(l.clean()) << l.rendered();
  EXPECT_EQ(texts(l.world.global("resolution")), "0.02");
  EXPECT_EQ(texts(l.world.global("quit_time")), "3600");
  ASSERT_EQ(l.world.models.size(), 4u);
  EXPECT_EQ(l.world.models[0].base(), "window");
  const WfEntity* cave = model_named(l.world, "cave");
  ASSERT_NE(cave, nullptr);
  EXPECT_TRUE(cave->is_a("floorplan"));
  EXPECT_EQ(texts(cave->find("bitmap")), "bitmaps/cave.png");
  EXPECT_EQ(texts(cave->find("size")), "16.000 16.000 0.800");
  EXPECT_EQ(texts(cave->find("pose")), "0 0 0 0");
  EXPECT_EQ(texts(cave->find("obstacle_return")), "0");  // from map.inc
  for (std::string name : {"r0", "r1"}) {
    const WfEntity* r = model_named(l.world, name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->base(), "position");
    EXPECT_TRUE(r->is_a("pioneer2dx"));
    ASSERT_EQ(r->children.size(), 3u);  // sonar ring, body block, laser
    EXPECT_EQ(r->children[0].type, "p2dx_sonar");
    EXPECT_EQ(r->children[0].children.size(), 16u);
    EXPECT_EQ(r->children[1].base(), "block");
    const WfEntity& laser = r->children[2];
    EXPECT_EQ(lineage_of(laser), (std::vector<std::string>{"sicklaser", "sickbase", "sickcommon", "ranger"}));
    EXPECT_EQ(texts(laser.find("pose")), "0 0 0 0");
    ASSERT_EQ(laser.children.size(), 2u);  // sickbase's block, then sicklaser's sensor
    EXPECT_EQ(laser.children[0].base(), "block");
    EXPECT_EQ(lineage_of(laser.children[1]), (std::vector<std::string>{"sicksensor", "sensor"}));
    EXPECT_EQ(texts(laser.children[1].find("samples")), "180");
  }
  EXPECT_EQ(texts(model_named(l.world, "r0")->find("trail_length")), "400");
  EXPECT_EQ(model_named(l.world, "r1")->find("trail_length"), nullptr);
}

TEST(WorldfileCorpus, EverythingWorld) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  Loaded l = load_file(shared_worlds() / "everything.world");
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity* robot1 = model_named(l.world, "robot1");
  ASSERT_NE(robot1, nullptr);
  std::vector<std::string> kinds;
  for (const auto& c : robot1->children) kinds.push_back(c.type);
  EXPECT_EQ(kinds, (std::vector<std::string>{"p2dx_sonar", "block", "ranger", "sicklaser", "fiducial",
                                             "gripper", "blobfinder"}));
  EXPECT_EQ(texts(robot1->find("fiducial_return")), "17");  // trickedoutpioneer over pioneer_base
  EXPECT_EQ(texts(robot1->children[4].find("range_max")), "8");
  EXPECT_EQ(texts(model_named(l.world, "p1")->find("fiducial_return")), "18");
  EXPECT_EQ(texts(robot1->children[6].find("colors")), "red blue green cyan yellow magenta");
  const WfEntity* create = model_named(l.world, "create0");
  ASSERT_NE(create, nullptr);
  EXPECT_EQ(lineage_of(*create), (std::vector<std::string>{"create", "roomba", "position"}));
  EXPECT_EQ(texts(create->find("color")), "gray90");
  EXPECT_EQ(texts(create->children.at(1).find("bpose", 1)), "0.12 -0.12 .02 -45");
  EXPECT_EQ(texts(model_named(l.world, "invader")->find("bitmap")), "bitmaps/space_invader.png");
  size_t pucks =
      std::count_if(l.world.models.begin(), l.world.models.end(), [](auto& m) { return m.type == "puck"; });
  EXPECT_EQ(pucks, 3u);
}

TEST(WorldfileCorpus, UoaRoboticsLab) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  Loaded l = load_file(shared_worlds() / "uoa_robotics_lab.world");
  ASSERT_TRUE(l.clean()) << l.rendered();
  const WfEntity* r0 = model_named(l.world, "r0");
  ASSERT_NE(r0, nullptr);
  EXPECT_EQ(r0->lineage.front(), "autorob");
  EXPECT_EQ(r0->base(), "position");
  size_t tables = 0, chairs = 0;
  for (const auto& m : l.world.models) {
    tables += m.is_a("table");
    chairs += m.is_a("chair1") || m.is_a("chair2");
  }
  EXPECT_EQ(tables, 10u);
  EXPECT_EQ(chairs, 11u);
}

// Golden dumps: tests/worlds/NAME.dump for each world; SPBD_UPDATE_GOLDENS=1 rewrites them.
TEST(WorldfileCorpus, GoldenDumps) {
  ASSERT_TRUE(fs::is_directory(shared_worlds())) << "no Stage worlds at " << shared_worlds();
  const char* env = std::getenv("SPBD_UPDATE_GOLDENS");
  bool update = env && *env && std::string(env) != "0";
  for (const char* name : {"simple", "everything", "uoa_robotics_lab", "autolab"}) {
    Loaded l = load_file(shared_worlds() / (std::string(name) + ".world"));
    std::string got = dump(l.world);
    EXPECT_EQ(got.find(shared_worlds().string()), std::string::npos)
        << name << ": a path in the dump is absolute";
    fs::path golden = golden_dir() / (std::string(name) + ".dump");
    if (update) {
      fs::create_directories(golden_dir());
      std::ofstream(golden, std::ios::binary) << got;
      continue;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run with SPBD_UPDATE_GOLDENS=1 and review it";
    EXPECT_TRUE(got == read_text(golden)) << name << ": dump differs from " << golden
                                          << " (SPBD_UPDATE_GOLDENS=1 rewrites it; review the diff)";
  }
}

}  // namespace
}  // namespace spbd::world
