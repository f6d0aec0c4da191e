// Rays against the occupancy grid, fast: a distance field lets a ray leap across free
// space, and an exact cell walk (Amanatides & Woo) finds where it enters a wall.
#pragma once

#include <vector>

#include "spbd/world/occupancy_grid.h"

namespace spbd::world {

class RayCaster {
 public:
  RayCaster() = default;
  explicit RayCaster(const OccupancyGrid& grid);

  // Distance from (x, y) along unit direction (dx, dy) to the first occupied cell, or
  // `max_range` if none is nearer. A ray starting inside a wall hits at 0.
  double cast(double x, double y, double dx, double dy, double max_range) const;
  // Distance from the centre of the cell at (x, y) to the nearest occupied cell's centre
  // (metres; large where the grid has no walls).
  double clearance(double x, double y) const;

 private:
  const OccupancyGrid* grid_ = nullptr;
  std::vector<float> distance_;  // per cell, in cells
};

}  // namespace spbd::world
