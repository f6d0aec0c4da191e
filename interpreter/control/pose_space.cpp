// The footprint at a pose, rasterised row by row against the occupied cells; turns and
// legs as poses a half cell apart on the footprint's rim.
#include "control/pose_space.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "control/geometry.h"

namespace spbd::control {
namespace {

// The x extent of convex polygon `q` between the lines y = y0 and y = y1; empty (lo > hi)
// when it does not reach that band.
std::pair<double, double> extent_in_band(const std::vector<Point2D>& q, double y0, double y1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < q.size(); ++i) {
    Point2D a = q[i], b = q[(i + 1) % q.size()];
    if (std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1) continue;
    if (a.y == b.y) {
      lo = std::min({lo, a.x, b.x}), hi = std::max({hi, a.x, b.x});
      continue;
    }
    double t0 = std::clamp((y0 - a.y) / (b.y - a.y), 0.0, 1.0), t1 = std::clamp((y1 - a.y) / (b.y - a.y), 0.0, 1.0);
    for (double t : {t0, t1}) {
      double x = a.x + (b.x - a.x) * t;
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
  }
  return {lo, hi};
}

}  // namespace

PoseSpace::PoseSpace(const ClearanceMap& map, Footprint footprint, double margin)
    : map_(map), footprint_(std::move(footprint)), margin_(margin),
      half_diagonal_(map.grid().resolution() * std::numbers::sqrt2 / 2) {}

void PoseSpace::allow_near(Point2D p) { eased_.push_back({p, 0, footprint_.circumscribed()}); }

void PoseSpace::allow_near(const Pose2D& pose) {
  double room = margin_;
  while (room > kLeastRoom && !fits_with(pose, room)) room /= 2;
  if (room < margin_) eased_.push_back({position(pose), room > kLeastRoom ? room : 0, 2 * footprint_.circumscribed()});
}

double PoseSpace::margin_at(Point2D p) const {
  double m = margin_;
  for (const Eased& e : eased_)
    if (distance(p, e.centre) <= e.within) m = std::min(m, e.margin);
  return m;
}

bool PoseSpace::fits(Pose2D pose) const { return map_.in_bounds(position(pose)) && fits_with(pose, margin_at(position(pose))); }

// The clearance field is a lower bound: an occupied cell is no nearer to p than
// clearance - half a diagonal, and one is within clearance + a diagonal.
bool PoseSpace::fits_with(Pose2D pose, double m) const {
  Point2D at = position(pose);
  if (!map_.in_bounds(at)) return false;
  double c = map_.clearance(at);
  if (c + 2 * half_diagonal_ < footprint_.inscribed() + m) return false;
  const world::OccupancyGrid& g = map_.grid();
  double reach = footprint_.circumscribed() + m;
  bool inside_map = at.x - reach >= g.origin_x() && at.y - reach >= g.origin_y() &&
                    at.x + reach <= g.origin_x() + g.width() * g.resolution() &&
                    at.y + reach <= g.origin_y() + g.height() * g.resolution();
  if (inside_map && c - half_diagonal_ >= reach) return true;
  return !touches(pose, m, c - half_diagonal_);
}

// Whether the footprint at `pose`, grown by `margin` (by a square of that half side,
// which holds the disc), overlaps an occupied cell or leaves the map. Cells within
// `free_radius` of the pose's centre are known to be free and are not looked at.
bool PoseSpace::touches(Pose2D pose, double margin, double free_radius) const {
  const world::OccupancyGrid& g = map_.grid();
  const double res = g.resolution();
  std::vector<Point2D> q;
  q.reserve(footprint_.polygon().size());
  double y_low = std::numeric_limits<double>::infinity(), y_high = -y_low;
  for (Point2D p : footprint_.polygon()) {
    q.push_back(to_world(pose, p));
    y_low = std::min(y_low, q.back().y), y_high = std::max(y_high, q.back().y);
  }
  int row_low = g.cell_y(y_low - margin), row_high = g.cell_y(y_high + margin);
  if (row_low < 0 || row_high >= g.height()) return true;
  for (int cy = row_low; cy <= row_high; ++cy) {
    double y0 = g.origin_y() + cy * res, y1 = y0 + res;
    auto [x_low, x_high] = extent_in_band(q, y0 - margin, y1 + margin);
    if (x_low > x_high) continue;
    int col_low = g.cell_x(x_low - margin), col_high = g.cell_x(x_high + margin);
    if (col_low < 0 || col_high >= g.width()) return true;
    // The cells of this row wholly within free_radius of the centre: [free_low, free_high].
    int free_low = 1, free_high = 0;
    double dy = std::max(std::abs(y0 - pose.y), std::abs(y1 - pose.y));
    if (free_radius > dy) {
      double half = std::sqrt(free_radius * free_radius - dy * dy);
      free_low = static_cast<int>(std::ceil((pose.x - half - g.origin_x()) / res));
      free_high = static_cast<int>(std::floor((pose.x + half - g.origin_x()) / res)) - 1;
    }
    for (int cx = col_low; cx <= col_high; ++cx) {
      if (cx >= free_low && cx <= free_high) {
        cx = free_high;
        continue;
      }
      if (g.occupied(cx, cy)) return true;
    }
  }
  return false;
}

bool PoseSpace::turn_fits(Point2D at, double from, double to) const { return turn_fits_within(at, 0, from, to); }

bool PoseSpace::turn_fits_about(Point2D at, double along, double slack, double from, double to) const {
  Point2D step_along{slack * std::cos(along), slack * std::sin(along)};
  for (Point2D p : {at, Point2D{at.x - step_along.x, at.y - step_along.y}, Point2D{at.x + step_along.x, at.y + step_along.y}})
    if (!turn_fits(p, from, to)) return false;
  return true;
}

// The footprint grown by `slack` holds it moved by as much any way: one turn, with that
// much more margin, checked at headings where the rim moves half a cell.
bool PoseSpace::turn_fits_within(Point2D at, double slack, double from, double to) const {
  if (!map_.in_bounds(at)) return false;
  double m = margin_at(at) + slack, turn = wrap_angle(to - from);
  double per_check = step() / std::max(footprint_.circumscribed(), step());
  int checks = static_cast<int>(std::ceil(std::abs(turn) / per_check));
  for (int i = 0; i <= checks; ++i)
    if (!fits_with({at.x, at.y, from + (checks ? turn * i / checks : 0)}, m)) return false;
  return true;
}

// Poses a step apart, or farther where the clearance field shows that every pose in
// between is surely free.
double PoseSpace::drive_fraction(Point2D a, Point2D b, double heading) const {
  double length = distance(a, b);
  if (!fits({a.x, a.y, heading})) return 0;
  if (length == 0) return 1;
  double reach = footprint_.circumscribed() + margin_, done = 0, last_fit = 0;
  while (done < length) {
    Point2D at = lerp(a, b, done / length);
    double sure = map_.clearance(at) - half_diagonal_ - reach;  // metres every way that surely fit
    done = std::min(length, done + std::max(step(), sure));
    Point2D next = lerp(a, b, done / length);
    if (!fits({next.x, next.y, heading})) return last_fit / length;
    last_fit = done;
  }
  return 1;
}

std::vector<double> PoseSpace::headings_at(Point2D p, int count) const {
  std::vector<double> out;
  for (int i = 0; i < count; ++i) {
    double heading = wrap_angle(2 * std::numbers::pi * i / count);
    if (fits({p.x, p.y, heading})) out.push_back(heading);
  }
  return out;
}

// Cells in rings of growing distance from p; the first ring with a cell that fits at
// some heading holds the answer (the nearest of that ring).
std::optional<Point2D> PoseSpace::nearest_fit(Point2D p, double within) const {
  const world::OccupancyGrid& g = map_.grid();
  int reach = static_cast<int>(std::ceil(within / g.resolution()));
  int px = g.cell_x(std::clamp(p.x, g.origin_x() - within, g.origin_x() + g.width() * g.resolution() + within));
  int py = g.cell_y(std::clamp(p.y, g.origin_y() - within, g.origin_y() + g.height() * g.resolution() + within));
  std::vector<std::pair<double, Point2D>> candidates;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      int cx = px + dx, cy = py + dy;
      if (!g.in_bounds(cx, cy) || map_.cell_clearance(cx, cy) + 2 * half_diagonal_ < footprint_.inscribed()) continue;
      Point2D c = map_.cell_centre(cx, cy);
      double d = distance(c, p);
      if (d <= within) candidates.emplace_back(d, c);
    }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && (a.second.y < b.second.y || (a.second.y == b.second.y && a.second.x < b.second.x)));
  });
  for (const auto& [d, c] : candidates)
    if (!headings_at(c, 36).empty()) return c;
  return std::nullopt;
}

}  // namespace spbd::control
