// The recording file: written and read back; foreign, newer, bad and cut-short files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spbd/demo/recording.h"

namespace spbd::demo {
namespace {

Recording sample() {
  Recording r;
  r.header.world = "examples/worlds/patrol.world";
  r.header.seed = 7;
  r.header.robot = "pioneer";
  r.header.start = {0, 0, 1.570796};
  r.header.waypoints = {{0, 1}, {-1, 1}};
  Transition t;
  t.time = 0.2;
  t.pose = {0, 0.01, 1.570796};
  t.from = MotorState::Neutral;
  t.to = MotorState::Forward;
  t.observed = {{{"at", {perception::Arg::of(0.0), perception::Arg::of(0.01)}}, "at(0, 0.01)"},
                {{"near", {perception::Arg::of(std::string("robot")), perception::Arg::of(std::string("crate"))}},
                 "near(robot, crate)"}};
  r.transitions.push_back(t);
  t.time = 3.5;
  t.pose = {0, 1, 1.570796};
  t.from = MotorState::Forward;
  t.to = MotorState::Neutral;
  t.waypoint = 0;
  t.observed = {{{"clear", {perception::Arg::any()}}, "clear(_)"}};
  r.transitions.push_back(t);
  r.path = {{0, {0, 0, 1.570796}}, {0.5, {0, 0.1, 1.570796}}};
  r.end = RecordingEnd{3.6, {0, 1, 1.570796}, "the last waypoint was reached"};
  return r;
}

// The diagnostics of reading `text`, rendered as spbd prints them.
std::string diagnostics_of(const std::string& text) {
  ReadRecording rr = read_recording(text);
  return syntax::render_all(rr.diagnostics, syntax::SourceText("rec.json", text));
}

TEST(Recording, TheFileIsOneJsonObjectALine) {
  std::string text = recording_text(sample());
  std::istringstream in(text);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(first,
            R"({"driven_by":"waypoints","format":"spbd-recording","robot":"pioneer","seed":7,"source":"",)"
            R"("start":[0.0,0.0,1.570796],"tick":0.1,"version":1,"waypoints":[[0.0,1.0],[-1.0,1.0]],)"
            R"("world":"examples/worlds/patrol.world"})");
  EXPECT_EQ(second, R"({"pose":[0.0,0.0,1.570796],"t":0.0,"type":"path"})");
  EXPECT_NE(text.find(R"x({"from":"neutral","index":0,"observed":[{"args":[0.0,0.01],"predicate":"at","text":"at(0, 0.01)"},)x"),
            std::string::npos);
}

TEST(Recording, ReadsBackWhatWasWritten) {
  Recording r = sample();
  ReadRecording rr = read_recording(recording_text(r));
  ASSERT_TRUE(rr.recording) << diagnostics_of(recording_text(r));
  EXPECT_TRUE(rr.diagnostics.empty());
  const Recording& back = *rr.recording;
  EXPECT_EQ(back.header.world, r.header.world);
  EXPECT_EQ(back.header.seed, 7u);
  EXPECT_EQ(back.header.waypoints.size(), 2u);
  ASSERT_EQ(back.transitions.size(), 2u);
  EXPECT_EQ(back.transitions[0].observed[1].atom, r.transitions[0].observed[1].atom);
  EXPECT_EQ(back.transitions[1].observed[0].atom.args[0].kind, perception::Arg::Kind::Any);
  EXPECT_EQ(back.transitions[1].waypoint, std::optional<size_t>(0));
  EXPECT_EQ(back.transitions[1].from, MotorState::Forward);
  EXPECT_DOUBLE_EQ(back.transitions[1].time, 3.5);
  EXPECT_EQ(back.path.size(), 2u);
  ASSERT_TRUE(back.end);
  EXPECT_EQ(back.end->reason, "the last waypoint was reached");
  EXPECT_EQ(recording_text(back), recording_text(r));
}

TEST(Recording, AForeignFileIsNotARecording) {
  EXPECT_EQ(diagnostics_of("task square {\n}\n"),
            "rec.json:1:1: error: not an spbd recording (its first line is not {\"format\": \"spbd-recording\", ...})\n"
            "  task square {\n"
            "  ^\n");
  EXPECT_EQ(diagnostics_of("{\"format\": \"geojson\"}\n"),
            "rec.json:1:1: error: not an spbd recording (its first line is not {\"format\": \"spbd-recording\", ...})\n"
            "  {\"format\": \"geojson\"}\n"
            "  ^\n");
  EXPECT_EQ(diagnostics_of(""), "rec.json:1:1: error: not an spbd recording (the file is empty)\n  \n  ^\n");
}

TEST(Recording, ANewerVersionSaysSo) {
  EXPECT_EQ(diagnostics_of("{\"format\": \"spbd-recording\", \"version\": 3}\n"),
            "rec.json:1:30: error: the recording has format version 3, newer than this spbd reads (2): use a newer spbd\n"
            "  {\"format\": \"spbd-recording\", \"version\": 3}\n"
            "                               ^\n");
}

// A live recording (version 2): its waypoints come with its goto command lines.
std::string live_text(const std::string& commands) {
  return R"({"driven_by":"commands","format":"spbd-recording","robot":"pioneer","seed":1,"source":"",)"
         R"("start":[0,0,0],"tick":0.1,"version":2,"waypoints":[],"world":"w.world"})"
         "\n" + commands;
}

TEST(Recording, ALiveRecordingTakesItsWaypointsFromItsGotos) {
  ReadRecording rr = read_recording(live_text(
      R"({"type":"command","index":0,"t":0,"command":"goto","args":[1,2],"waypoint":0})" "\n"
      R"({"type":"command","index":1,"t":1,"command":"goto","args":[3,2],"waypoint":0})" "\n"
      R"({"type":"command","index":2,"t":1,"command":"turn_by","args":[1.5]})" "\n"
      R"({"type":"transition","index":0,"t":1.5,"pose":[3,2,0],"from":"forward","to":"neutral","waypoint":0,"command":1,"observed":[]})" "\n"
      R"({"type":"end","t":2,"pose":[3,2,0],"reason":"stopped by the user"})" "\n"));
  ASSERT_TRUE(rr.recording);
  EXPECT_TRUE(rr.diagnostics.empty());
  const Recording& r = *rr.recording;
  ASSERT_EQ(r.header.waypoints.size(), 1u);
  EXPECT_EQ(r.header.waypoints[0].x, 3);  // moved by the second goto
  ASSERT_EQ(r.commands.size(), 3u);
  EXPECT_EQ(r.commands[2].name, "turn_by");
  EXPECT_EQ(r.transitions[0].command, std::optional<size_t>(1));
}

TEST(Recording, ABadCommandLineIsNamedWhereItIs) {
  EXPECT_EQ(diagnostics_of(live_text(R"({"type":"command","index":1,"t":0,"command":"goto","args":[1,2]})" "\n")),
            "rec.json:2:19: error: command 1 is out of order: 0 was due\n"
            "  {\"type\":\"command\",\"index\":1,\"t\":0,\"command\":\"goto\",\"args\":[1,2]}\n"
            "                    ^\n");
  std::string skip = diagnostics_of(live_text(R"({"type":"command","index":0,"t":0,"command":"goto","args":[1,2],"waypoint":1})" "\n"));
  EXPECT_NE(skip.find("rec.json:2:65: error: waypoint 1 is not the next one (0) nor one given before"), std::string::npos) << skip;
  std::string fly = diagnostics_of(live_text(R"({"type":"command","index":0,"t":0,"command":"fly","args":[]})" "\n"));
  EXPECT_NE(fly.find("error: 'fly' is not a command a demonstration is driven by"), std::string::npos) << fly;
  std::string unknown = diagnostics_of(live_text(
      R"({"type":"transition","index":0,"t":1,"pose":[0,0,0],"from":"neutral","to":"forward","command":0,"observed":[]})" "\n"));
  EXPECT_NE(unknown.find("error: 'command' must be the index of a command given before it"), std::string::npos) << unknown;
  // Command lines belong to live recordings, and live recordings to version 2.
  std::string text = recording_text(sample());
  text.insert(text.find('\n') + 1, R"({"type":"command","index":0,"t":0,"command":"stop","args":[]})" "\n");
  EXPECT_NE(diagnostics_of(text).find("error: a command record belongs to a recording driven by commands"), std::string::npos);
  std::string old = live_text("");
  old.replace(old.find("\"version\":2"), 11, "\"version\":1");
  EXPECT_NE(diagnostics_of(old).find("error: a recording driven by commands has version 2 or more"), std::string::npos);
}

TEST(Recording, ABadFieldIsNamedWhereItIs) {
  std::string text = recording_text(sample());
  size_t at = text.find("\"from\":\"neutral\"");
  text.replace(at, 16, "\"from\":\"sideways\"");
  ReadRecording rr = read_recording(text);
  EXPECT_FALSE(rr.recording);
  ASSERT_EQ(rr.diagnostics.size(), 1u);
  syntax::SourceText source("rec.json", text);
  syntax::LineCol lc = source.locate(rr.diagnostics[0].begin);
  EXPECT_EQ(lc.line, 3u);
  EXPECT_EQ(lc.column, 2u);
  EXPECT_EQ(rr.diagnostics[0].message,
            "'sideways' is not a motor state (neutral, forward, backward, turn_left, turn_right)");
}

// Whatever is wrong with a line, the reader says where and returns no recording.
TEST(Recording, EveryKindOfBadFieldIsAnErrorNotACrash) {
  const std::string header =
      R"({"driven_by":"waypoints","format":"spbd-recording","robot":"pioneer","seed":7,"source":"",)"
      R"("start":[0.0,0.0,1.5],"tick":0.1,"version":1,"waypoints":[[0.0,1.0]],"world":"w"})";
  ASSERT_TRUE(read_recording(header + "\n").recording);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"("seed":7)", R"("seed":-5)"},
      {R"("seed":7)", R"("seed":1.5)"},
      {R"("tick":0.1)", R"("tick":"fast")"},
      {R"("start":[0.0,0.0,1.5])", R"("start":[1,2])"},
      {R"("start":[0.0,0.0,1.5])", R"("start":null)"},
      {R"("driven_by":"waypoints")", R"("driven_by":"joystick")"},
      {R"("waypoints":[[0.0,1.0]])", R"("waypoints":[[1]])"},
      {R"("version":1)", R"("version":"1")"},
      {R"("world":"w")", R"("world":7)"},
      {R"("robot":"pioneer",)", ""},
  };
  for (const auto& [from, to] : bad) {
    std::string h = header;
    ASSERT_NE(h.find(from), std::string::npos) << from;
    h.replace(h.find(from), from.size(), to);
    ReadRecording rr = read_recording(h + "\n");
    EXPECT_FALSE(rr.recording) << h;
    ASSERT_EQ(rr.diagnostics.size(), 1u) << h;
    EXPECT_EQ(rr.diagnostics[0].severity, syntax::Severity::Error);
  }
  const std::vector<std::string> bad_records = {
      R"({"type":"path"})", R"({"type":"path","t":1,"pose":"here"})", R"({"type":7})", R"([1,2,3])",
      R"({"type":"transition","index":0,"t":0,"pose":[0,0,0],"from":"neutral","to":"forward","observed":[{"predicate":"at"}]})",
      R"({"type":"transition","index":0,"t":0,"pose":[0,0,0],"from":"neutral","to":"forward","observed":[{"predicate":"at","args":[[1]],"text":"at"}]})",
      R"({"type":"transition","index":3,"t":0,"pose":[0,0,0],"from":"neutral","to":"forward","observed":[]})",
      R"({"type":"transition","index":0,"t":0,"pose":[0,0,0],"from":"neutral","to":"forward","waypoint":9,"observed":[]})",
      R"({"type":"transition","index":0,"t":0,"pose":[0,0,0],"from":"neutral","to":"forward"})",
      R"({"type":"teleport","t":0})", R"({"type":"end","t":0,"pose":[0,0,0]})",
  };
  for (const std::string& record : bad_records) {
    ReadRecording rr = read_recording(header + "\n" + record + "\n" + path_line({}) + "\n");
    EXPECT_FALSE(rr.recording) << record;
    EXPECT_GE(rr.diagnostics.size(), 1u) << record;  // each field missing is named
  }
  // After the end record, nothing.
  std::string ended = recording_text(sample()) + path_line({}) + "\n";
  ReadRecording after = read_recording(ended);
  EXPECT_FALSE(after.recording);
  ASSERT_EQ(after.diagnostics.size(), 1u);
  EXPECT_EQ(after.diagnostics[0].message, "there is more after the recording's end record");
}

TEST(Recording, ABrokenLineInTheMiddleIsAnError) {
  std::string text = recording_text(sample());
  text.insert(text.find('\n') + 1, "{\"type\": \"path\", \"t\": }\n");
  ReadRecording rr = read_recording(text);
  EXPECT_FALSE(rr.recording);
  ASSERT_EQ(rr.diagnostics.size(), 1u);
  EXPECT_EQ(syntax::SourceText("rec.json", text).locate(rr.diagnostics[0].begin).line, 2u);
  EXPECT_EQ(rr.diagnostics[0].message.rfind("not a JSON record: ", 0), 0u) << rr.diagnostics[0].message;
}

TEST(Recording, ACutShortRecordingIsReadUpToItsLastWholeLine) {
  std::string text = recording_text(sample());
  std::string cut = text.substr(0, text.find("\"type\":\"end\"") - 20);  // mid-way through the end line
  ReadRecording rr = read_recording(cut);
  ASSERT_TRUE(rr.recording);
  EXPECT_EQ(rr.recording->transitions.size(), 2u);
  EXPECT_FALSE(rr.recording->end);
  ASSERT_EQ(rr.diagnostics.size(), 1u);
  EXPECT_EQ(rr.diagnostics[0].severity, syntax::Severity::Warning);
  EXPECT_EQ(rr.diagnostics[0].message, "the recording was cut short: line 6 is incomplete; read up to line 5");

  std::string no_end = text.substr(0, text.find("{\"pose\":[0.0,1.0,1.570796],\"reason\""));
  rr = read_recording(no_end);
  ASSERT_TRUE(rr.recording);
  ASSERT_EQ(rr.diagnostics.size(), 1u);
  EXPECT_EQ(rr.diagnostics[0].message, "the recording was cut short: it has no end record; read up to line 5");
}

TEST(Recording, TheWriterKeepsAPartialFileUntilItFinishes) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "spbd_recording_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rec.json").string();
  std::filesystem::remove(path);
  {
    RecordingWriter w(path);
    ASSERT_EQ(w.error(), "");
    w.add(header_line(sample().header));
    // While it runs, what was added is on disk already (a crash keeps it).
    std::ifstream partial(w.partial_path());
    std::string line;
    std::getline(partial, line);
    EXPECT_EQ(line, header_line(sample().header));
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_EQ(w.finish(), "");
    EXPECT_FALSE(std::filesystem::exists(w.partial_path()));
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), header_line(sample().header) + "\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace spbd::demo
