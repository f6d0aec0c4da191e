// The ray caster: a distance field of whole cells (OpenCV's distance transform), then
// leaps and an exact cell walk whose crossings are computed from the ray's origin.
#include "world/ray_caster.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace spbd::world {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The distance from cell c (a unit square) to wall cell o is the distance between their
// centres less one cell along each axis; so the distance from anywhere in c to the
// nearest wall is the centre distance from c to the walls grown by one cell all round.
cv::Mat distance_to_walls(const OccupancyGrid& grid) {
  int w = grid.width(), h = grid.height();
  cv::Mat walls(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) walls.at<uint8_t>(y, x) = grid.occupied(x, y) ? 255 : 0;
  cv::Mat grown, free_cells, distance;
  cv::dilate(walls, grown, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  cv::bitwise_not(grown, free_cells);
  cv::distanceTransform(free_cells, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance;
}

// floor() for the cell coordinates of points near the grid, without a library call.
int floor_to_int(double v) {
  int i = static_cast<int>(v);
  return i - (v < i);
}

}  // namespace

// A ray being walked, in grid units (one cell = 1), its origin at (gx, gy).
struct RayCaster::Walk {
  double gx, gy, dx, dy, t_max;
  double inv_dx, inv_dy;  // infinite along an axis the ray does not move on
  double t;               // how far it has come: where it entered cell (cx, cy) or leapt to
  int cx, cy;
  int step_x, step_y;     // +1 along an axis it does not move on, so that crossings are +infinite
  int ahead_x, ahead_y;   // 1 if the next boundary is the cell's upper one, else 0
  bool stepped;           // entered (cx, cy) across a boundary (not by a leap) ...
  bool crossed_x;         // ... an x boundary
  size_t index;           // of the ray
};

RayCaster::RayCaster(const OccupancyGrid& grid)
    : grid_(&grid), width_(grid.width()), height_(grid.height()), inv_resolution_(1.0 / grid.resolution()) {
  if (width_ == 0 || height_ == 0) return;
  cv::Mat distance = distance_to_walls(grid);
  field_.resize(static_cast<size_t>(width_) * static_cast<size_t>(height_));
  bool any_wall = grid.occupied_count() > 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      // floor() keeps the leap within the field; the field is exact to far better than
      // the 1 / (2 * 254) by which a distance below an integer can approach it.
      float leap = any_wall ? std::min(254.0f, std::floor(distance.at<float>(y, x))) : 254.0f;
      field_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)] =
          grid.occupied(x, y) ? 0 : static_cast<uint8_t>(1 + leap);
    }
}

double RayCaster::clearance(double x, double y) const {
  if (!grid_ || field_.empty()) return std::numeric_limits<double>::max();
  int cx = grid_->cell_x(x), cy = grid_->cell_y(y);
  if (!grid_->in_bounds(cx, cy)) return std::numeric_limits<double>::max();
  uint8_t c = cell(cx, cy);
  return c == 0 ? 0.0 : (c - 1) * grid_->resolution();
}

// The cells a ray from (x, y) surely leaps at its first move (advance()'s c - 1 where it
// leaps), or -infinity if it does not leap (in or beside a wall, or off the grid).
double RayCaster::leap_from(double x, double y) const {
  double gx = (x - grid_->origin_x()) * inv_resolution_, gy = (y - grid_->origin_y()) * inv_resolution_;
  if (!(gx >= 0 && gy >= 0 && gx < width_ && gy < height_)) return -kInfinity;
  uint8_t c = cell(floor_to_int(gx), floor_to_int(gy));
  return c > 1 ? c - 1 : -kInfinity;
}

double RayCaster::cast(double x, double y, double dx, double dy, double max_range) const {
  RayQuery ray{x, y, dx, dy, max_range};
  double range = max_range;
  cast({&ray, 1}, {&range, 1});
  return range;
}

// Sets up the walk of a ray, and takes its first leap; false if it misses the grid
// (or leaves it by that leap). Rays shorter than that leap are not started (cast()
// tells them).
// Outside the grid all is free: a ray from outside starts where it enters the grid.
// (Not forced inline into cast(), nor advance(): that took a sixth of the instructions
// of a move away but made the walk slower by CPU time, Dec 15 2026.)
bool RayCaster::start(const RayQuery& ray, Walk& w) const {
  // Worked in locals and stored once (the walk and the ray might alias, for the compiler).
  const double inv = inv_resolution_, dx = ray.dx, dy = ray.dy;
  const double gx = (ray.x - grid_->origin_x()) * inv, gy = (ray.y - grid_->origin_y()) * inv;
  const double t_max = ray.max_range * inv;
  const bool inside = gx >= 0 && gy >= 0 && gx < width_ && gy < height_;
  double t = 0;
  int cx, cy;
  if (inside) {
    cx = floor_to_int(gx), cy = floor_to_int(gy);
    // advance()'s first move, here: the leap out of the origin's cell (the caller has
    // made sure it ends short of t_max), unless that is a wall or beside one.
    uint8_t c = cell(cx, cy);
    if (c > 1) {
      t = c - 1;
      cx = floor_to_int(gx + dx * t), cy = floor_to_int(gy + dy * t);
      // The grid is convex: a ray that leaves it never returns, and hits nothing.
      if (static_cast<unsigned>(cx) >= static_cast<unsigned>(width_) ||
          static_cast<unsigned>(cy) >= static_cast<unsigned>(height_))
        return false;
    }
  } else {
    double enter = 0, leave = t_max;
    auto slab = [&](double g, double d, double size) {
      if (d == 0) {
        if (g < 0 || g >= size) enter = kInfinity;
        return;
      }
      double t0 = (0 - g) / d, t1 = (size - g) / d;
      enter = std::max(enter, std::min(t0, t1)), leave = std::min(leave, std::max(t0, t1));
    };
    slab(gx, dx, width_);
    slab(gy, dy, height_);
    if (enter > leave) return false;
    t = enter;
    // Clamped: a ray entering from outside starts on the grid's edge.
    cx = std::clamp(floor_to_int(gx + dx * t), 0, width_ - 1);
    cy = std::clamp(floor_to_int(gy + dy * t), 0, height_ - 1);
  }
  w.gx = gx, w.gy = gy, w.dx = dx, w.dy = dy, w.t_max = t_max;
  w.inv_dx = dx != 0 ? 1 / dx : kInfinity, w.inv_dy = dy != 0 ? 1 / dy : kInfinity;
  w.step_x = dx < 0 ? -1 : 1, w.step_y = dy < 0 ? -1 : 1;
  w.ahead_x = dx >= 0, w.ahead_y = dy >= 0;
  w.t = t, w.cx = cx, w.cy = cy, w.stepped = false, w.crossed_x = false;
  return true;
}

// One move of a walk: a leap while the field allows, else a step into the cell beyond
// the nearer of the next x and y boundaries, each crossing computed afresh from the
// origin (no sum of steps to drift). False when the walk is over: w.t is then where
// the ray enters a wall, or infinite. Four moves in five are leaps: a branch between
// leap and step does less than computing both and choosing by masks (as the walk did
// until Dec 15 2026), and measured faster (bench/README.md).
bool RayCaster::advance(Walk& w) const {
  uint8_t c = cell(w.cx, w.cy);
  if (c == 0) {
    // The exact crossing into the wall: one division from the origin.
    if (w.stepped) w.t = w.crossed_x ? (w.cx + 1 - w.ahead_x - w.gx) / w.dx : (w.cy + 1 - w.ahead_y - w.gy) / w.dy;
    return false;
  }
  if (c > 1) {
    w.t += c - 1;
    w.cx = floor_to_int(w.gx + w.dx * w.t), w.cy = floor_to_int(w.gy + w.dy * w.t);
    w.stepped = false;
  } else {
    double tx = (w.cx + w.ahead_x - w.gx) * w.inv_dx;
    double ty = (w.cy + w.ahead_y - w.gy) * w.inv_dy;
    int along_x = tx < ty;  // a tie steps along y, as the walk always has
    w.t = std::min(tx, ty);
    w.cx += along_x * w.step_x, w.cy += (1 - along_x) * w.step_y;
    w.stepped = true, w.crossed_x = along_x;
  }
  // The grid is convex: a ray that leaves it never returns.
  bool outside = static_cast<unsigned>(w.cx) >= static_cast<unsigned>(width_) ||
                 static_cast<unsigned>(w.cy) >= static_cast<unsigned>(height_);
  if (w.t >= w.t_max || outside) {
    w.t = kInfinity;
    return false;
  }
  // The next move of this walk comes after a move of every other lane: its cell is in
  // cache by then, instead of the walk waiting on it.
  __builtin_prefetch(&field_[static_cast<size_t>(w.cy) * static_cast<size_t>(width_) + static_cast<size_t>(w.cx)]);
  return true;
}

// Walks kLanes rays at a time, a move of each in turn: their memory reads and
// arithmetic overlap instead of waiting on each other.
void RayCaster::cast(std::span<const RayQuery> rays, std::span<double> ranges) const {
  if (!grid_ || field_.empty()) {
    for (size_t i = 0; i < rays.size(); ++i) ranges[i] = rays[i].max_range;
    return;
  }
  constexpr int kLanes = 8;
  Walk lanes[kLanes];
  int active = 0;
  size_t next = 0;
  auto finish = [&](const Walk& w) {
    double t = w.t;
    ranges[w.index] = t < w.t_max ? std::min(t * grid_->resolution(), rays[w.index].max_range) : rays[w.index].max_range;
  };
  // A ray shorter than the free space all round its origin hits nothing (advance()'s
  // first move would leap past its end, by the same comparison), so it is not walked.
  // The rays of a scan share their origin: its leap is looked up once.
  double from_x = std::numeric_limits<double>::quiet_NaN(), from_y = from_x, free_leap = -kInfinity;
  auto short_of_walls = [&](const RayQuery& ray) {
    if (ray.x != from_x || ray.y != from_y) from_x = ray.x, from_y = ray.y, free_leap = leap_from(ray.x, ray.y);
    return free_leap >= ray.max_range * inv_resolution_;
  };
  // The next ray that enters the grid into lane l, true if there was one.
  auto refill = [&](int l) {
    for (; next < rays.size(); ++next) {
      if (!short_of_walls(rays[next]) && start(rays[next], lanes[l])) {
        lanes[l].index = next++;
        return true;
      }
      ranges[next] = rays[next].max_range;
    }
    return false;
  };
  while (active < kLanes && refill(active)) ++active;
  while (active > 0)
    for (int l = 0; l < active;) {
      if (advance(lanes[l])) {
        ++l;
        continue;
      }
      finish(lanes[l]);
      if (!refill(l)) lanes[l] = lanes[--active];
    }
}

}  // namespace spbd::world
