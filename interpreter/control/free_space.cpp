// The clearance field (a squared Euclidean distance transform in two passes) and the
// free-space rule over it.
#include "control/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "control/geometry.h"

namespace spbd::control {
namespace {

constexpr double kFar = 1e20;  // squared distance of a cell with no obstacle in its row or column

// The lower envelope of parabolas (Felzenszwalb and Huttenlocher, "Distance Transforms of
// Sampled Functions"): out[q] = min over p of (q - p)^2 + f[p], in linear time.
void distance_transform_1d(const std::vector<double>& f, std::vector<double>& out, std::vector<size_t>& v,
                           std::vector<double>& z) {
  size_t n = f.size();
  out.resize(n);
  if (n == 0) return;
  v.assign(n, 0);
  z.assign(n + 1, 0);
  size_t k = 0;
  z[0] = -kFar, z[1] = kFar;
  // Where the parabola from q meets the one from p. |s| < kFar always, so the loop below
  // stops at k = 0 at the latest.
  auto meet = [&](size_t q, size_t p) {
    double dq = static_cast<double>(q), dp = static_cast<double>(p);
    return ((f[q] + dq * dq) - (f[p] + dp * dp)) / (2 * dq - 2 * dp);
  };
  for (size_t q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);
    ++k;
    v[k] = q, z[k] = s, z[k + 1] = kFar;
  }
  k = 0;
  for (size_t q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<double>(q)) ++k;
    double d = static_cast<double>(q) - static_cast<double>(v[k]);
    out[q] = d * d + f[v[k]];
  }
}

}  // namespace

ClearanceMap::ClearanceMap(world::OccupancyGrid grid) : grid_(std::move(grid)) { compute(); }

void ClearanceMap::add_obstacles(const std::vector<Point2D>& points) {
  bool changed = false;
  for (Point2D p : points) {
    int cx = grid_.cell_x(p.x), cy = grid_.cell_y(p.y);
    if (grid_.in_bounds(cx, cy) && !grid_.occupied(cx, cy)) grid_.set_occupied(cx, cy, true), changed = true;
  }
  if (changed) compute();
}

// Columns first, then rows: the squared distance in cells to the nearest occupied cell.
void ClearanceMap::compute() {
  int w = grid_.width(), h = grid_.height();
  std::vector<double> squared(static_cast<size_t>(w) * static_cast<size_t>(h));
  std::vector<double> f, out, z;
  std::vector<size_t> v;
  f.resize(static_cast<size_t>(h));
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) f[static_cast<size_t>(y)] = grid_.occupied(x, y) ? 0 : kFar;
    distance_transform_1d(f, out, v, z);
    for (int y = 0; y < h; ++y) squared[index(x, y)] = out[static_cast<size_t>(y)];
  }
  f.resize(static_cast<size_t>(w));
  clearance_.assign(squared.size(), 0);
  const double half_diagonal = grid_.resolution() * std::numbers::sqrt2 / 2;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) f[static_cast<size_t>(x)] = squared[index(x, y)];
    distance_transform_1d(f, out, v, z);
    for (int x = 0; x < w; ++x) {
      double d2 = out[static_cast<size_t>(x)];
      float& c = clearance_[index(x, y)];
      if (d2 >= kFar / 2) c = std::numeric_limits<float>::infinity();
      else if (d2 > 0) c = static_cast<float>(std::max(0.0, std::sqrt(d2) * grid_.resolution() - half_diagonal));
    }
  }
}

double ClearanceMap::clearance(Point2D p) const {
  int cx = grid_.cell_x(p.x), cy = grid_.cell_y(p.y);
  return grid_.in_bounds(cx, cy) ? cell_clearance(cx, cy) : 0;
}

Point2D ClearanceMap::cell_centre(int cx, int cy) const {
  return {grid_.origin_x() + (cx + 0.5) * grid_.resolution(), grid_.origin_y() + (cy + 0.5) * grid_.resolution()};
}

void FreeSpace::allow_near(Point2D p) {
  double c = map_.clearance(p);
  if (c < inflation_) eased_.push_back({p, c, inflation_});
}

void FreeSpace::allow_near(Point2D p, double threshold, double within) { eased_.push_back({p, threshold, within}); }

bool FreeSpace::free_cell(int cx, int cy) const { return map_.grid().in_bounds(cx, cy) && free_on_grid(cx, cy); }

bool FreeSpace::free_on_grid(int cx, int cy) const {
  double c = map_.cell_clearance(cx, cy);
  if (c >= inflation_) return true;
  if (c <= 0) return false;
  for (const Eased& e : eased_)
    if (c >= e.threshold && distance(map_.cell_centre(cx, cy), e.centre) <= e.within) return true;
  return false;
}

bool FreeSpace::free(Point2D p) const { return free_cell(map_.grid().cell_x(p.x), map_.grid().cell_y(p.y)); }

// Walks the cells the segment crosses, in order (Amanatides and Woo's traversal), so that
// not even the corner of a cell is cut. When a cell is not free, the answer is the middle
// of the stretch in the last free cell: a point surely free.
double FreeSpace::free_fraction(Point2D a, Point2D b) const {
  const world::OccupancyGrid& g = map_.grid();
  double ax = (a.x - g.origin_x()) / g.resolution(), ay = (a.y - g.origin_y()) / g.resolution();
  double dx = (b.x - a.x) / g.resolution(), dy = (b.y - a.y) / g.resolution();
  int cx = g.cell_x(a.x), cy = g.cell_y(a.y), ex = g.cell_x(b.x), ey = g.cell_y(b.y);
  if (!free_cell(cx, cy)) return 0;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  // The fraction at which the segment next crosses a vertical (x) or horizontal (y) cell edge.
  double next_x = dx != 0 ? (dx > 0 ? cx + 1 - ax : ax - cx) / std::abs(dx) : kNever;
  double next_y = dy != 0 ? (dy > 0 ? cy + 1 - ay : ay - cy) / std::abs(dy) : kNever;
  double every_x = dx != 0 ? 1 / std::abs(dx) : kNever, every_y = dy != 0 ? 1 / std::abs(dy) : kNever;
  double entered = 0;  // the fraction at which the current cell was entered
  for (int steps = std::abs(ex - cx) + std::abs(ey - cy); steps > 0; --steps) {
    double t;
    if (next_x < next_y) cx += step_x, t = next_x, next_x += every_x;
    else cy += step_y, t = next_y, next_y += every_y;
    if (!free_cell(cx, cy)) return std::clamp((entered + t) / 2, 0.0, 1.0);
    entered = t;
  }
  return free_cell(ex, ey) ? 1 : std::clamp((entered + 1) / 2, 0.0, 1.0);
}

// Best first over the free cells from a's cell until b's is reached, then back along the
// cells each was reached from. A cell's estimate is its steps so far and at least those
// left (the larger of the rows and the columns to b), a whole number that no step lowers:
// so the cells wait in buckets, one per estimate, the latest first, and the search runs
// straight at b until something is in the way. Each cell is taken once, when first seen.
std::vector<Point2D> FreeSpace::chain(Point2D a, Point2D b) const {
  const world::OccupancyGrid& g = map_.grid();
  int ax = g.cell_x(a.x), ay = g.cell_y(a.y), bx = g.cell_x(b.x), by = g.cell_y(b.y);
  if (!free_cell(ax, ay) || !free_cell(bx, by)) return {};
  const int w = g.width(), h = g.height();
  const int32_t start = ay * w + ax, goal = by * w + bx;
  auto left = [&](int x, int y) { return std::max(std::abs(x - bx), std::abs(y - by)); };
  struct Seen {
    int x, y, steps;
  };
  std::vector<int32_t> from(static_cast<size_t>(w) * static_cast<size_t>(h), -1);
  std::vector<std::vector<Seen>> buckets(1);
  const int lowest = left(ax, ay);
  buckets[0].push_back({ax, ay, 0});
  from[static_cast<size_t>(start)] = start;
  for (size_t now = 0; now < buckets.size(); ++now) {
    while (!buckets[now].empty()) {
      Seen c = buckets[now].back();
      buckets[now].pop_back();
      int32_t i = c.y * w + c.x;
      if (i == goal) break;
      bool inside = c.x > 0 && c.y > 0 && c.x + 1 < w && c.y + 1 < h;  // all eight neighbours on the grid
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int nx = c.x + dx, ny = c.y + dy;
          int32_t j = i + dy * w + dx;
          if ((!inside && !g.in_bounds(nx, ny)) || from[static_cast<size_t>(j)] >= 0 || !free_on_grid(nx, ny)) continue;
          from[static_cast<size_t>(j)] = i;
          size_t bucket = static_cast<size_t>(c.steps + 1 + left(nx, ny) - lowest);
          if (bucket >= buckets.size()) buckets.resize(bucket + 1);
          buckets[bucket].push_back({nx, ny, c.steps + 1});
        }
    }
    if (from[static_cast<size_t>(goal)] >= 0) break;
  }
  if (from[static_cast<size_t>(goal)] < 0) return {};
  std::vector<Point2D> cells;
  for (int32_t i = goal;; i = from[static_cast<size_t>(i)]) {
    cells.push_back(map_.cell_centre(i % w, i / w));
    if (i == start) break;
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

}  // namespace spbd::control
