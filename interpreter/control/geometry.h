// Small plane geometry for the controllers: angles, poses, distances along a path.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::control {

using robot::Point2D;
using robot::Pose2D;

// An angle in (-pi, pi]: the shortest way to turn by it.
inline double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

inline double distance(Point2D a, Point2D b) { return std::hypot(b.x - a.x, b.y - a.y); }

inline Point2D position(const Pose2D& p) { return {p.x, p.y}; }

// Where the robot is: the true (or tracked) pose when the backend knows it, else dead reckoning.
inline Pose2D pose_of(const robot::SensorFrame& frame) { return frame.true_pose.value_or(frame.odometry); }

// A point given in the robot's frame, in the world.
inline Point2D to_world(const Pose2D& pose, Point2D p) {
  double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}

// A world point in the robot's frame (x ahead, y to the left).
inline Point2D to_robot(const Pose2D& pose, Point2D p) {
  double c = std::cos(pose.yaw), s = std::sin(pose.yaw), dx = p.x - pose.x, dy = p.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  Point2D p = to_world(a, {b.x, b.y});
  return {p.x, p.y, wrap_angle(a.yaw + b.yaw)};
}

// The point of segment ab nearest to p, as the fraction t along it (0 at a, 1 at b).
inline double nearest_fraction(Point2D a, Point2D b, Point2D p) {
  double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  if (len2 == 0) return 0;
  double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2;
  return t < 0 ? 0 : (t > 1 ? 1 : t);
}

inline Point2D lerp(Point2D a, Point2D b, double t) { return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }

inline double distance_to_segment(Point2D a, Point2D b, Point2D p) { return distance(lerp(a, b, nearest_fraction(a, b, p)), p); }

inline double path_length(const std::vector<Point2D>& path) {
  double length = 0;
  for (size_t i = 1; i < path.size(); ++i) length += distance(path[i - 1], path[i]);
  return length;
}

}  // namespace spbd::control
