// The ray caster: OpenCV's distance transform, then leaps and an exact cell walk.
#include "world/ray_caster.h"

#include <cmath>
#include <limits>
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

namespace {

// One step of the exact walk: the distance along the ray to the next cell boundary.
double next_boundary(double pos, double dir, int cell, double origin, double res) {
  if (dir > 0) return ((cell + 1) * res + origin - pos) / dir;
  if (dir < 0) return (cell * res + origin - pos) / dir;
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double RayCaster::cast(double x, double y, double dx, double dy, double max_range) const {
  if (!grid_ || distance_.empty()) return max_range;
  const double res = grid_->resolution(), slack = res * std::numbers::sqrt2;
  double t = 0;
  while (t < max_range) {
    double px = x + dx * t, py = y + dy * t;
    int cx = grid_->cell_x(px), cy = grid_->cell_y(py);
    if (!grid_->in_bounds(cx, cy)) {
      // Outside the grid all is free; a ray that leaves it heading away never returns.
      bool away = (cx < 0 && dx <= 0) || (cy < 0 && dy <= 0) || (cx >= grid_->width() && dx >= 0) ||
                  (cy >= grid_->height() && dy >= 0);
      if (away) return max_range;
    } else {
      if (grid_->occupied(cx, cy)) return t;
      double leap = distance_[static_cast<size_t>(cy) * static_cast<size_t>(grid_->width()) + static_cast<size_t>(cx)] *
                        res - slack;
      if (leap > res) {
        t += leap;
        continue;
      }
    }
    // Walk to the next cell exactly.
    double tx = next_boundary(px, dx, cx, grid_->origin_x(), res);
    double ty = next_boundary(py, dy, cy, grid_->origin_y(), res);
    t += std::min(tx, ty) + 1e-9;
  }
  return max_range;
}

}  // namespace spbd::world
