// Small 2D geometry for the simulator: frames, polygons, rays.
#pragma once

#include <cmath>
#include <numbers>
#include <optional>
#include <span>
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

// A pose and its heading's cosine and sine, for composing many poses onto it (a robot's
// sensors): compose()'s arithmetic, in the same order, without a cosine and sine each;
// a heading already in [-pi, pi) is kept as it is (normalize_angle's fmod may move its
// last bit).
struct Frame {
  Pose2D pose;
  double c, s;
  explicit Frame(const Pose2D& p) : pose(p), c(std::cos(p.yaw)), s(std::sin(p.yaw)) {}
  Pose2D compose(const Pose2D& b) const {
    double yaw = pose.yaw + b.yaw;
    return {pose.x + c * b.x - s * b.y, pose.y + s * b.x + c * b.y,
            yaw >= -std::numbers::pi && yaw < std::numbers::pi ? yaw : normalize_angle(yaw)};
  }
};

inline std::vector<Point2D> transform(const Pose2D& pose, const std::vector<Point2D>& shape) {
  std::vector<Point2D> out;
  out.reserve(shape.size());
  for (Point2D p : shape) out.push_back(to_world(pose, p));
  return out;
}

inline double cross(Point2D o, Point2D a, Point2D b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Even-odd rule; points on an edge may go either way.
inline bool inside(std::span<const Point2D> poly, Point2D p) {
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

inline bool polygons_overlap(std::span<const Point2D> p, std::span<const Point2D> q) {
  if (p.empty() || q.empty()) return false;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < q.size(); ++j)
      if (segments_cross(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()])) return true;
  return inside(p, q[0]) || inside(q, p[0]);
}

// Can a ray from o along unit (dx, dy), at most `range` long, come within `radius` of c?
// Without a branch but the caller's: which robots a beam passes near is as good as random
// (in a crowd, half of them are behind a sonar), so a branch on each test mispredicts.
inline bool ray_near_circle(Point2D o, double dx, double dy, double range, Point2D c, double radius) {
  double vx = c.x - o.x, vy = c.y - o.y;
  double along = vx * dx + vy * dy, across = vx * dy - vy * dx;
  return (along >= -radius) & (along <= range + radius) & (std::abs(across) <= radius);
}

// A segment ab as a ray from `o` sees it, whatever the ray's direction: all that the
// ray-segment test below computes from o, a and b alone. The beams of a scan share their
// origin, so this is worked out once per segment and scan instead of once per beam; the
// test then does the same operations on the same operands, so gives the same bits.
struct SegmentSeen {
  double ax, ay;  // a - o
  double ex, ey;  // b - a
  double t_num;   // the distance along the ray, times the ray's `den` with the segment
};

inline SegmentSeen segment_seen(Point2D o, Point2D a, Point2D b) {
  double ex = b.x - a.x, ey = b.y - a.y, ax = a.x - o.x, ay = a.y - o.y;
  return {ax, ay, ex, ey, ax * ey - ay * ex};
}

// Distance along the ray from the segment's `o` in direction (dx, dy) (a unit vector)
// to the segment: t = t_num / den along the ray and u = u_num / den along the segment,
// a hit for t >= 0 and u in [0, 1]. Those are told from the numerators with den's sign
// taken off them (a product by +-1, exact) against |den|, so only t is divided.
inline std::optional<double> ray_hits(const SegmentSeen& s, double dx, double dy) {
  double den = dx * s.ey - dy * s.ex;
  if (std::abs(den) < 1e-15) return std::nullopt;
  double sign = den < 0 ? -1.0 : 1.0, u_num = s.ax * dy - s.ay * dx;
  if (s.t_num * sign < 0 || u_num * sign < 0 || u_num * sign > std::abs(den)) return std::nullopt;
  return s.t_num / den;
}

// Distance along the ray from `o` in direction (dx, dy) (a unit vector) to segment ab.
inline std::optional<double> ray_hits_segment(Point2D o, double dx, double dy, Point2D a, Point2D b) {
  return ray_hits(segment_seen(o, a, b), dx, dy);
}

// The nearest hit of a ray on segments, the first of equal ones (as ray_hits_polygon).
inline std::optional<double> ray_hits_segments(const SegmentSeen* segments, size_t count, double dx, double dy) {
  std::optional<double> best;
  for (size_t i = 0; i < count; ++i)
    if (auto t = ray_hits(segments[i], dx, dy); t && (!best || *t < *best)) best = t;
  return best;
}

// Its edges in order (from each vertex to the next, the last to the first), as seen from o.
inline size_t polygon_seen(Point2D o, const std::vector<Point2D>& poly, SegmentSeen* out) {
  for (size_t i = 0; i < poly.size(); ++i) out[i] = segment_seen(o, poly[i], poly[i + 1 == poly.size() ? 0 : i + 1]);
  return poly.size();
}

// +1 if the polygon is convex and counter-clockwise, -1 if convex and clockwise, 0 if it
// is not convex (or has no area). Only the turns are looked at: a star that winds twice,
// all its turns one way, would pass (robots' footprints are boxes).
inline double convex_orientation(const std::vector<Point2D>& poly) {
  size_t n = poly.size();
  if (n < 3) return 0;
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    double turn = cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
    int s = (turn > 0) - (turn < 0);
    if (s != 0 && sign != 0 && s != sign) return 0;
    if (s != 0) sign = s;
  }
  return sign;
}

// The edges of a convex polygon (orientation +-1, as convex_orientation gives it) by
// which a ray from o may enter it, as seen from o: those with o on the outer side of
// their line, or within rounding of it. A ray from outside enters before it leaves, so
// its nearest hit is on one of these. From inside or on the polygon's edge, and for a
// polygon that is not convex (orientation 0), every edge. out holds poly.size() edges.
inline size_t polygon_faces(Point2D o, const std::vector<Point2D>& poly, double orientation, SegmentSeen* out) {
  if (orientation == 0) return polygon_seen(o, poly, out);
  size_t facing = 0, n = poly.size();
  bool outside = false;
  for (size_t i = 0; i < n; ++i) {
    SegmentSeen seen = segment_seen(o, poly[i], poly[i + 1 == n ? 0 : i + 1]);
    // t_num is the cross product of the edge with o - a: positive (counter-clockwise)
    // when o is on the edge's inner side.
    double side = orientation * seen.t_num;
    double margin = 1e-9 * (std::abs(seen.ax) + std::abs(seen.ay)) * (std::abs(seen.ex) + std::abs(seen.ey));
    if (side <= margin) out[facing++] = seen;
    outside = outside || side < -margin;
  }
  return outside ? facing : polygon_seen(o, poly, out);
}

inline std::optional<double> ray_hits_polygon(Point2D o, double dx, double dy, const std::vector<Point2D>& poly) {
  std::optional<double> best;
  for (size_t i = 0; i < poly.size(); ++i)
    if (auto t = ray_hits_segment(o, dx, dy, poly[i], poly[i + 1 == poly.size() ? 0 : i + 1]); t && (!best || *t < *best))
      best = t;
  return best;
}

}  // namespace spbd::world
