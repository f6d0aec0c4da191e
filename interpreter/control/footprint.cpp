// The footprint's convex hull (Andrew's monotone chain) and its circles.
#include "spbd/control/footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "control/geometry.h"

namespace spbd::control {
namespace {

double cross(Point2D o, Point2D a, Point2D b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

std::vector<Point2D> convex_hull(std::vector<Point2D> points) {
  std::sort(points.begin(), points.end(), [](Point2D a, Point2D b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (points.size() < 3) return points;
  std::vector<Point2D> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // the lower chain, then the upper
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

Footprint::Footprint(std::vector<Point2D> outline) : polygon_(convex_hull(std::move(outline))) {
  if (polygon_.size() < 3) throw std::invalid_argument("a footprint needs three corners that are not on one line");
  bool inside = true;
  inscribed_ = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon_.size(); ++i) {
    Point2D a = polygon_[i], b = polygon_[(i + 1) % polygon_.size()];
    circumscribed_ = std::max(circumscribed_, std::hypot(a.x, a.y));
    half_width_ = std::max(half_width_, std::abs(a.y));
    inside = inside && cross(a, b, {0, 0}) > 0;
    inscribed_ = std::min(inscribed_, distance_to_segment(a, b, {0, 0}));
  }
  if (!inside) inscribed_ = 0;
}

Footprint Footprint::of(const robot::RobotDescription& robot) {
  if (robot.footprint.size() >= 3) return Footprint(robot.footprint);
  return disc(robot.radius);
}

Footprint Footprint::disc(double radius) {
  std::vector<Point2D> outline;
  for (int i = 0; i < 32; ++i) {
    double a = 2 * std::numbers::pi * i / 32;
    outline.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return Footprint(std::move(outline));
}

}  // namespace spbd::control
