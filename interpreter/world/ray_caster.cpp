// The ray caster: OpenCV's distance transform, then leaps and an exact cell walk.
#include "world/ray_caster.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace spbd::world {

RayCaster::RayCaster(const OccupancyGrid& grid) : grid_(&grid) {
  int w = grid.width(), h = grid.height();
  if (w == 0 || h == 0) return;
  cv::Mat free_cells(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) free_cells.at<uint8_t>(y, x) = grid.occupied(x, y) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free_cells, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  distance_.assign(dist.begin<float>(), dist.end<float>());
  if (grid.occupied_count() == 0) distance_.assign(distance_.size(), std::numeric_limits<float>::max());
}

double RayCaster::clearance(double x, double y) const {
  if (!grid_ || distance_.empty()) return std::numeric_limits<double>::max();
  int cx = grid_->cell_x(x), cy = grid_->cell_y(y);
  if (!grid_->in_bounds(cx, cy)) return std::numeric_limits<double>::max();
  return distance_[static_cast<size_t>(cy) * static_cast<size_t>(grid_->width()) + static_cast<size_t>(cx)] *
         grid_->resolution();
}

// In grid units (one cell = 1): leap while the distance field allows, else walk cell by
// cell (Amanatides & Woo) until it allows again or a wall is entered.
double RayCaster::cast(double x, double y, double dx, double dy, double max_range) const {
  if (!grid_ || distance_.empty()) return max_range;
  const double res = grid_->resolution(), inv = 1.0 / res;
  const double gx = (x - grid_->origin_x()) * inv, gy = (y - grid_->origin_y()) * inv, t_max = max_range * inv;
  const int w = grid_->width(), h = grid_->height();
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double delta_x = dx != 0 ? std::abs(1 / dx) : std::numeric_limits<double>::infinity();
  const double delta_y = dy != 0 ? std::abs(1 / dy) : std::numeric_limits<double>::infinity();
  double t = 0;
  while (t < t_max) {
    double px = gx + dx * t, py = gy + dy * t;
    int cx = static_cast<int>(std::floor(px)), cy = static_cast<int>(std::floor(py));
    // The exact walk from here: the ray's parameter at the next x and y cell boundaries.
    double next_x = dx != 0 ? t + ((dx > 0 ? cx + 1 - px : px - cx) * delta_x) : std::numeric_limits<double>::infinity();
    double next_y = dy != 0 ? t + ((dy > 0 ? cy + 1 - py : py - cy) * delta_y) : std::numeric_limits<double>::infinity();
    while (t < t_max) {
      if (cx < 0 || cy < 0 || cx >= w || cy >= h) {
        // Outside the grid all is free; a ray that leaves it heading away never returns.
        if ((cx < 0 && dx <= 0) || (cy < 0 && dy <= 0) || (cx >= w && dx >= 0) || (cy >= h && dy >= 0)) return max_range;
      } else {
        size_t cell = static_cast<size_t>(cy) * static_cast<size_t>(w) + static_cast<size_t>(cx);
        float clear = distance_[cell];
        if (clear == 0) return std::min(t * res, max_range);
        if (clear > 3) {  // room to leap: leave the walk (the leap is safe by sqrt(2) cells)
          t += clear - std::numbers::sqrt2;
          break;
        }
      }
      if (next_x < next_y) t = next_x, next_x += delta_x, cx += step_x;
      else t = next_y, next_y += delta_y, cy += step_y;
    }
  }
  return max_range;
}

}  // namespace spbd::world
