// Small 2D geometry for the simulator: frames, polygons, rays.
#pragma once

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::world {

using robot::Point2D;
using robot::Pose2D;

inline double normalize_angle(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

// A point given in the frame of `pose`, in the frame `pose` is given in.
inline Point2D to_world(const Pose2D& pose, Point2D p) {
  double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}

inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  Point2D p = to_world(a, {b.x, b.y});
  return {p.x, p.y, normalize_angle(a.yaw + b.yaw)};
}

inline std::vector<Point2D> transform(const Pose2D& pose, const std::vector<Point2D>& shape) {
  std::vector<Point2D> out;
  out.reserve(shape.size());
  for (Point2D p : shape) out.push_back(to_world(pose, p));
  return out;
}

inline double cross(Point2D o, Point2D a, Point2D b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Even-odd rule; points on an edge may go either way.
inline bool inside(const std::vector<Point2D>& poly, Point2D p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2D &a = poly[i], &b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

inline bool segments_cross(Point2D a, Point2D b, Point2D c, Point2D d) {
  double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

inline bool polygons_overlap(const std::vector<Point2D>& p, const std::vector<Point2D>& q) {
  if (p.empty() || q.empty()) return false;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < q.size(); ++j)
      if (segments_cross(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()])) return true;
  return inside(p, q[0]) || inside(q, p[0]);
}

// Distance along the ray from `o` in direction (dx, dy) (a unit vector) to segment ab.
// Segments the ray surely misses are told by the signs and sizes of the numerators,
// before dividing; the quotients are as they always were for the rest, so that a hit
// is the same to the last bit.
inline std::optional<double> ray_hits_segment(Point2D o, double dx, double dy, Point2D a, Point2D b) {
  double ex = b.x - a.x, ey = b.y - a.y;
  double den = dx * ey - dy * ex;
  if (std::abs(den) < 1e-15) return std::nullopt;
  double t_num = (a.x - o.x) * ey - (a.y - o.y) * ex, u_num = (a.x - o.x) * dy - (a.y - o.y) * dx;
  // Surely negative (far from underflowing to -0), or surely above 1 once divided.
  auto below_0 = [den](double num) { return (num < 0) != (den < 0) && std::abs(num) > 1e-280; };
  if (below_0(t_num) || below_0(u_num) || ((u_num < 0) == (den < 0) && std::abs(u_num) > std::abs(den) * (1 + 1e-12)))
    return std::nullopt;
  double t = t_num / den;  // along the ray
  double u = u_num / den;  // along the segment
  if (t < 0 || u < 0 || u > 1) return std::nullopt;
  return t;
}

inline std::optional<double> ray_hits_polygon(Point2D o, double dx, double dy, const std::vector<Point2D>& poly) {
  std::optional<double> best;
  for (size_t i = 0; i < poly.size(); ++i)
    if (auto t = ray_hits_segment(o, dx, dy, poly[i], poly[(i + 1) % poly.size()]); t && (!best || *t < *best)) best = t;
  return best;
}

}  // namespace spbd::world
