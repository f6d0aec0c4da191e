// Synthetic frames for the perception tests: a robot, its laser and sonars, fiducials.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "spbd/perception/perception.h"

namespace spbd::perception::testing {

inline double deg(double d) { return d * (std::numbers::pi / 180); }

// A box 0.5 m long and 0.4 m wide about its centre: it reaches 0.25 m to the front and
// back, 0.2 m to the sides.
inline const robot::RobotDescription& box_robot() {
  static const robot::RobotDescription robot = [] {
    robot::RobotDescription r;
    r.name = "box";
    r.footprint = {{0.25, 0.2}, {-0.25, 0.2}, {-0.25, -0.2}, {0.25, -0.2}};
    r.radius = std::hypot(0.25, 0.2);
    return r;
  }();
  return robot;
}

// A scan with one beam from the robot's centre, pointing at `bearing`, hitting at `range`.
inline robot::RangeScan beam(double bearing, double range, double range_max = 8.0) {
  robot::RangeScan s;
  s.sensor = "beam";
  s.mount = {0, 0, bearing};
  s.range_max = range_max;
  s.ranges = {static_cast<float>(range)};
  return s;
}

// A 180-beam laser over the front half, nothing in range.
inline robot::RangeScan empty_laser() {
  robot::RangeScan s;
  s.sensor = "laser";
  s.mount = {0.03, 0, 0};
  s.angle_min = -std::numbers::pi / 2;
  s.angle_increment = std::numbers::pi / 179;
  s.range_max = 8.0;
  s.ranges.assign(180, 8.0f);
  return s;
}

inline robot::SensorFrame frame_at(double x, double y, double yaw) {
  robot::SensorFrame f;
  f.odometry = {x, y, yaw};
  f.true_pose = robot::Pose2D{x, y, yaw};
  return f;
}

inline Context context_with(std::vector<WorldObject> objects = {}) {
  Context c;
  c.robot = &box_robot();
  c.objects = std::move(objects);
  return c;
}

inline Atom atom(std::string predicate, std::vector<Arg> args) { return {std::move(predicate), std::move(args)}; }
inline Arg n(double v) { return Arg::of(v); }
inline Arg w(const char* word) { return Arg::of(std::string(word)); }
inline Arg any() { return Arg::any(); }

}  // namespace spbd::perception::testing
