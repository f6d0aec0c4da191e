// The occupancy grid's cell arithmetic.
#include "spbd/world/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace spbd::world {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, double origin_x, double origin_y)
    : width_(std::max(0, width)),
      height_(std::max(0, height)),
      resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      cells_(static_cast<size_t>(width_) * static_cast<size_t>(height_), 0) {}

void OccupancyGrid::set_occupied(int cx, int cy, bool value) {
  if (in_bounds(cx, cy)) cells_[index(cx, cy)] = value ? 1 : 0;
}

size_t OccupancyGrid::occupied_count() const {
  return static_cast<size_t>(std::count(cells_.begin(), cells_.end(), uint8_t{1}));
}

}  // namespace spbd::world
