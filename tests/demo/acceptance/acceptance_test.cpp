// The acceptance sessions of the paper's three experiments (Section VII): each
// tests/demo/acceptance/NAME.session is what a user types, one `spbd` command line a
// line (a shell reads it, so quotes and `>>` work; $REPO is the repository's top, $HERE
// this folder). It runs in a scratch folder holding patrol.world and its changed copies
// (tests/support/changed_worlds.h), written as NAME.world: record, compile, edit, run.
//
// Goldens: NAME.compiled.task (what each `demo compile` wrote, before any edit),
// NAME.task (the program the runs play) and NAME.out (each line, its output and exit
// status; of a run, its outcome lines only: the guards that held, the breaks, the end).
// SPBD_UPDATE_GOLDENS=1 rewrites them instead; review the diff. Each test then asserts
// the outcome in every world, and that the session made as many edits as
// docs/demonstration.md counts for its experiment.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "../../support/changed_worlds.h"
#include "../../support/harness.h"

namespace spbd {
namespace {

namespace fs = std::filesystem;
using tests::lines_of;
using tests::run_shell;
using tests::slurp;
using tests::spit;

fs::path root() { return fs::path(SPBD_SOURCE_DIR); }
fs::path here() { return root() / "tests" / "demo" / "acceptance"; }

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Every changed hall a session may name, by its worldfile's name.
std::vector<hall::Change> changes() {
  std::vector<hall::Change> all = hall::targets_moved();
  all.push_back(hall::intruder_from_the_other_side());
  all.push_back(hall::start_shifted());
  all.push_back(hall::start_turned());
  return all;
}

world::World world_named(const std::string& file) {
  if (file == "patrol.world") return hall::hall();
  for (const hall::Change& c : changes())
    if (c.name + ".world" == file) return hall::changed(c);
  throw std::runtime_error("no world " + file);
}

// One line of `spbd run`'s text trace: "  12.3  (x, y, degrees)   FILE:L:C  text".
struct TraceLine {
  double time = 0;
  robot::Pose2D pose;
  std::string text;  // after the place in the file
  std::string line;  // as printed
};

std::optional<TraceLine> parse_trace_line(const std::string& line) {
  double time, x, y, degrees;
  int used = 0;
  if (std::sscanf(line.c_str(), " %lf (%lf, %lf, %lf)%n", &time, &x, &y, &degrees, &used) != 4 || used == 0)
    return std::nullopt;
  std::string rest = line.substr(static_cast<size_t>(used));
  rest.erase(0, rest.find_first_not_of(' '));
  // The place in the file (FILE.task:L:C), when there is one, ends at two spaces.
  size_t gap = rest.find("  ");
  if (gap != std::string::npos && rest.substr(0, gap).find(".task:") != std::string::npos &&
      rest.substr(0, gap).find(' ') == std::string::npos)
    rest.erase(0, gap + 2);
  return TraceLine{time, {x, y, hall::deg(degrees)}, rest, line};
}

struct PlayedRun {
  std::string world;  // the worldfile's name
  int status = -1;
  std::vector<TraceLine> trace;
  const TraceLine& end() const { return trace.back(); }
  // The lines whose text is `text`, in order.
  std::vector<const TraceLine*> lines(const std::string& text) const {
    std::vector<const TraceLine*> out;
    for (const TraceLine& t : trace)
      if (t.text == text) out.push_back(&t);
    return out;
  }
};

// What a run shows in the transcript: the guards that held, the breaks, and the end.
bool is_outcome_line(const TraceLine& t) { return ends_with(t.text, " holds") || starts_with(t.text, "break when "); }

struct Session {
  int edits = 0;
  std::vector<PlayedRun> runs;
};

struct Ran {
  int status = -1;
  std::string output;  // standard output and error, the scratch folder's path as "."
};

Ran run_line(const fs::path& dir, const std::string& line) {
  // The harness's redirections come first, so that a line's own `>> FILE` wins for its
  // standard output.
  std::string cmd = "cd '" + dir.string() + "' && export REPO='" + root().string() + "' HERE='" + here().string() +
                    "' && '" SPBD_EXE "' >.out 2>&1 " + line + " </dev/null";
  int status = run_shell(cmd);
  std::string out = slurp(dir / ".out");
  for (size_t at; (at = out.find(dir.string())) != std::string::npos;) out.replace(at, dir.string().size(), ".");
  return {status, out};
}

std::map<std::string, std::string> task_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".task") out[e.path().filename().string()] = slurp(e.path());
  return out;
}

// What a `demo compile` line wrote: each task file it made, or the text it appended.
std::string written(const std::map<std::string, std::string>& before, const std::map<std::string, std::string>& after) {
  std::string out;
  for (const auto& [name, text] : after) {
    auto was = before.find(name);
    if (was == before.end()) out += text;
    else if (was->second != text && starts_with(text, was->second)) out += text.substr(was->second.size());
    else if (was->second != text) ADD_FAILURE() << "demo compile changed " << name << " other than by appending";
  }
  return out;
}

std::string option(const std::string& line, const std::string& name) {
  size_t at = line.find(name + " ");
  if (at == std::string::npos) return "";
  at += name.size() + 1;
  return line.substr(at, line.find(' ', at) - at);
}

void expect_golden(const std::string& file, const std::string& actual) {
  tests::expect_golden(here() / file, actual, "tests/demo/acceptance/" + file);
}

// Plays tests/demo/acceptance/NAME.session and checks its goldens. Every line but a
// run must succeed; the runs' outcomes are for the test to judge.
Session play(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("spbd_acceptance_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  spit(dir / "patrol.world", hall::text());
  for (const hall::Change& c : changes()) spit(dir / (c.name + ".world"), hall::changed_text(c));

  Session s;
  std::string transcript, compiled, played;
  for (const std::string& line : lines_of(slurp(here() / (name + ".session")))) {
    if (line.empty() || line[0] == '#') continue;
    auto before = task_files(dir);
    Ran ran = run_line(dir, line);
    transcript += "$ spbd " + line + "\n";
    if (starts_with(line, "run ")) {
      PlayedRun run{option(line, "--world"), ran.status, {}};
      for (const std::string& l : lines_of(ran.output))
        if (auto t = parse_trace_line(l)) run.trace.push_back(*t);
        else ADD_FAILURE() << "not a trace line: " << l;
      if (run.trace.empty()) ADD_FAILURE() << line << ": no trace";
      for (size_t k = 0; k < run.trace.size(); ++k)
        if (k + 1 == run.trace.size() || is_outcome_line(run.trace[k])) transcript += run.trace[k].line + "\n";
      played = slurp(dir / line.substr(4, line.find(' ', 4) - 4));
      s.runs.push_back(std::move(run));
    } else {
      transcript += ran.output;
      EXPECT_EQ(ran.status, 0) << "spbd " << line << "\n" << ran.output;
      if (starts_with(line, "demo compile ")) compiled += (compiled.empty() ? "" : "\n") + written(before, task_files(dir));
      if (starts_with(line, "edit ")) ++s.edits;
    }
    transcript += "exit: " + std::to_string(ran.status) + "\n";
  }
  expect_golden(name + ".compiled.task", compiled);
  expect_golden(name + ".task", played);
  expect_golden(name + ".out", transcript);
  if (testing::Test::HasFailure()) std::cerr << "the session's files are kept in " << dir.string() << "\n";
  else fs::remove_all(dir);
  return s;
}

// The edits docs/demonstration.md says an experiment still needs: the number that
// begins the last cell of its row in the yardstick table ("| naive tracking (t03) | ...").
int edits_counted_in_the_docs(const std::string& experiment) {
  for (const std::string& line : lines_of(slurp(root() / "docs" / "demonstration.md"))) {
    if (!starts_with(line, "| " + experiment + " (")) continue;
    std::string cell = line.substr(0, line.find_last_not_of(" |") + 1);
    cell = cell.substr(cell.rfind('|') + 1);
    return std::atoi(cell.c_str());
  }
  ADD_FAILURE() << "docs/demonstration.md has no row for " << experiment;
  return -1;
}

TEST(Acceptance, TrajectoryFollowing) {
  Session s = play("trajectory_following");
  EXPECT_EQ(s.edits, edits_counted_in_the_docs("trajectory following"));
  ASSERT_EQ(s.runs.size(), 3u);
  const std::vector<std::string> strokes = {"movedBy(2.00) holds", "turnedBy(150) holds", "movedBy(1.60) holds",
                                            "turnedBy(150) holds", "movedBy(1.20) holds"};
  // The "4" as drawn where it was shown, each stroke's end seen from the start.
  std::vector<robot::Point2D> shape;
  for (const PlayedRun& run : s.runs) {
    SCOPED_TRACE(run.world);
    ASSERT_FALSE(run.trace.empty());
    robot::Pose2D start = world_named(run.world).robots[0].start;
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.end().text, "completed");
    std::vector<robot::Point2D> drawn;
    for (const std::string& stroke : strokes) {
      auto held = run.lines(stroke);
      ASSERT_FALSE(held.empty()) << stroke;
      drawn.push_back(hall::relative_to(start, {held[0]->pose.x, held[0]->pose.y}));
    }
    // The first stroke: 2 m straight ahead of wherever it started.
    EXPECT_LT(hall::distance(drawn[0], {2.0, 0.0}), 0.1);
    if (shape.empty()) shape = drawn;
    for (size_t k = 0; k < drawn.size(); ++k)
      EXPECT_LT(hall::distance(drawn[k], shape[k]), 0.15) << strokes[k] << " is not where it was where shown";
    // Then home, absolutely.
    EXPECT_EQ(run.lines("at(0, 0) holds").size(), 1u);
    EXPECT_LT(hall::distance({run.end().pose.x, run.end().pose.y}, {0, 0}), 0.2);
  }
}

TEST(Acceptance, NaiveTracking) {
  Session s = play("naive_tracking");
  EXPECT_EQ(s.edits, edits_counted_in_the_docs("naive tracking"));
  ASSERT_EQ(s.runs.size(), 5u);
  for (const PlayedRun& run : s.runs) {
    SCOPED_TRACE(run.world);
    ASSERT_FALSE(run.trace.empty());
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.end().text, "broken: break when adjacent(front)");
    EXPECT_FALSE(run.lines("objectSpotted(target, center) holds").empty());
    robot::Pose2D target = hall::object(world_named(run.world), "target").pose;  // a copy: the world is a temporary
    EXPECT_TRUE(hall::adjacent(run.end().pose, {target.x, target.y}, 0.15)) << "the target";
  }
}

TEST(Acceptance, BravePatrolling) {
  Session s = play("brave_patrolling");
  // Its own three, and naive tracking's two for the tracking step it chases with.
  EXPECT_EQ(s.edits, edits_counted_in_the_docs("brave patrolling") + edits_counted_in_the_docs("naive tracking"));
  ASSERT_EQ(s.runs.size(), 3u);
  for (const PlayedRun& run : s.runs) {
    SCOPED_TRACE(run.world);
    ASSERT_FALSE(run.trace.empty());
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.end().text, "completed");
    // It patrolled, corner after corner, until it saw the intruder; then it chased it
    // until it touched it.
    auto spotted = run.lines("break when objectSpotted(intruder, center): ends patrol_step");
    ASSERT_EQ(spotted.size(), 1u);
    int corners = 0;
    for (const TraceLine& t : run.trace) {
      if (&t == spotted[0]) break;
      double x, y;
      if (std::sscanf(t.text.c_str(), "at(%lf, %lf) holds", &x, &y) == 2) {
        EXPECT_LT(hall::distance({t.pose.x, t.pose.y}, {x, y}), 0.3) << t.text;
        ++corners;
      }
    }
    EXPECT_GE(corners, 1);  // in the changed world it meets the intruder on its first leg
    EXPECT_EQ(run.lines("break when adjacent(front): ends naive_tracking").size(), 1u);
    robot::Point2D intruder = hall::object_at(world_named(run.world), "intruder", run.end().time);
    EXPECT_TRUE(hall::adjacent(run.end().pose, intruder, 0.2)) << "the intruder";
  }
}

}  // namespace
}  // namespace spbd
