// The robot's outline as the planner sees it: a convex polygon in the robot's frame,
// with the two circles about its origin that make most collision checks one comparison
// (the inscribed one, inside which an obstacle surely touches the robot, and the
// circumscribed one, outside which it surely does not).
#pragma once

#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::control {

using robot::Point2D;

class Footprint {
 public:
  // The convex hull of `outline` (robot frame, x ahead); a point or less is no outline.
  explicit Footprint(std::vector<Point2D> outline);
  // A robot's own footprint; a disc of its radius when its description has no polygon.
  static Footprint of(const robot::RobotDescription& robot);
  // A disc of `radius` about the origin, as a 32-gon inscribed in it.
  static Footprint disc(double radius);

  const std::vector<Point2D>& polygon() const { return polygon_; }  // counter-clockwise
  double circumscribed() const { return circumscribed_; }  // the farthest point from the origin
  double inscribed() const { return inscribed_; }          // the nearest edge (0: the origin is outside)
  double half_width() const { return half_width_; }        // the farthest point to either side

 private:
  std::vector<Point2D> polygon_;
  double circumscribed_ = 0, inscribed_ = 0, half_width_ = 0;
};

}  // namespace spbd::control
