// The example hall (examples/worlds/patrol.world) and the changed copies of it that the
// playback tests play the paper's tasks in: the target moved, the intruder coming from
// the other side, the robot starting elsewhere. Each change is a text edit of the
// worldfile, so that the same changed world is a World in memory (changed_world_test)
// and a worldfile on disk (tests/demo/acceptance, where `spbd run --world` reads it).
// With the outcome checks both share. Header-only: each harness is one source file.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"
#include "spbd/world/worldfile.h"

namespace spbd::hall {

inline std::filesystem::path file() {
  return std::filesystem::path(SPBD_SOURCE_DIR) / "examples" / "worlds" / "patrol.world";
}

inline std::string text() {
  std::ifstream in(file(), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline double distance(robot::Point2D a, robot::Point2D b) { return std::hypot(a.x - b.x, a.y - b.y); }
inline double deg(double d) { return d * std::numbers::pi / 180; }

// A changed hall: `name` (its worldfile is NAME.world) and the text replacements that
// make it from patrol.world, each of a text found there exactly once.
struct Change {
  std::string name;
  std::vector<std::pair<std::string, std::string>> replace;
};

inline std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The target (a fiducial, 0.3 m square) stands at `to` instead of (-1.5, 3).
inline Change target_moved(const std::string& name, robot::Point2D to) {
  return {name, {{"pose [ -1.5 3 0 0 ]", "pose [ " + format_number(to.x) + " " + format_number(to.y) + " 0 0 ]"}}};
}

// The target moved by a metre and more, three ways (east, south-west, north-west).
inline std::vector<Change> targets_moved() {
  return {target_moved("target_east", {1.5, 3.0}), target_moved("target_southwest", {-2.5, 2.0}),
          target_moved("target_northwest", {-2.5, 4.0})};
}

// The intruder walks its beat the other way round: (10, 4) -> (1, 4) -> (1, 7) -> (10, 7).
inline Change intruder_from_the_other_side() {
  return {"intruder_reversed",
          {{"pose [ 10 7 0 180 ]", "pose [ 10 4 0 180 ]"},
           {"waypoints [ 10 7  1 7  1 4  10 4 ]", "waypoints [ 10 4  1 4  1 7  10 7 ]"}}};
}

// The robot starts at (x, y) facing `degrees` instead of at the origin facing north.
inline Change start_moved(const std::string& name, double x, double y, double degrees) {
  return {name,
          {{"pose [ 0 0 0 90 ]", "pose [ " + format_number(x) + " " + format_number(y) + " 0 " + format_number(degrees) + " ]"}}};
}

// 1.5 m up and a metre to the right, the same heading.
inline Change start_shifted() { return start_moved("start_shifted", 1.0, 1.5, 90); }

// Two metres to the west, facing east: a relative shape comes out turned a quarter.
inline Change start_turned() { return start_moved("start_turned", -2.0, 0.0, 0); }

// patrol.world with the change made; throws when a text to replace is not there once.
inline std::string changed_text(const Change& c) {
  std::string t = text();
  for (const auto& [old_text, new_text] : c.replace) {
    size_t at = t.find(old_text);
    if (at == std::string::npos || t.find(old_text, at + 1) != std::string::npos)
      throw std::runtime_error(c.name + ": '" + old_text + "' is not in patrol.world exactly once");
    t.replace(at, old_text.size(), new_text);
  }
  return t;
}

inline world::World load_text(const std::string& name, const std::string& text) {
  world::WorldDiagnostics ds;
  world::Worldfile wf = world::read_worldfile_text(name, text, file().parent_path().string(), ds);
  world::World w = world::build_world(wf, ds);
  EXPECT_FALSE(ds.has_errors()) << ds.render();
  return w;
}

inline world::World hall() { return load_text("patrol.world", text()); }
inline world::World changed(const Change& c) { return load_text(c.name + ".world", changed_text(c)); }

inline const world::WorldObject& object(const world::World& w, const std::string& name) {
  for (const auto& o : w.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}
inline world::WorldObject& object(world::World& w, const std::string& name) {
  return const_cast<world::WorldObject&>(object(static_cast<const world::World&>(w), name));
}

inline size_t index_of(const world::World& w, const std::string& name) {
  for (size_t k = 0; k < w.objects.size(); ++k)
    if (w.objects[k].name == name) return k;
  throw std::runtime_error("no object " + name);
}

// Where object `name` of `w` is at `time`: objects walk their beats whatever the robot
// does, so a simulator of the same world, stepped that long, has it where playback had it.
inline robot::Point2D object_at(const world::World& w, const std::string& name, double time) {
  world::Simulator sim(w, 1);
  while (sim.time() + 1e-9 < time) sim.step();
  robot::Pose2D p = sim.object_pose(index_of(w, name));
  return {p.x, p.y};
}

// Adjacent: the robot's front (0.23 m from its centre) within a hand of the object's side.
inline testing::AssertionResult adjacent(robot::Pose2D robot_at, robot::Point2D object_at, double half_size) {
  double d = distance({robot_at.x, robot_at.y}, object_at);
  if (d < 0.23 + half_size + 0.25) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "the robot ended at (" << robot_at.x << ", " << robot_at.y << "), "
                                     << d << " m from the object at (" << object_at.x << ", " << object_at.y << ")";
}

// A pose seen from `origin`: where it is ahead of and to the left of `origin`'s nose.
inline robot::Point2D relative_to(robot::Pose2D origin, robot::Point2D p) {
  double dx = p.x - origin.x, dy = p.y - origin.y, c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace spbd::hall
