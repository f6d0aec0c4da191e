// An occupancy grid: the static part of a world (floorplans, ROS maps), in metres.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace spbd::world {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // A grid of width x height cells of `resolution` metres, all free; cell (0, 0) is the
  // lower-left one and its lower-left corner is at (origin_x, origin_y) in the world.
  OccupancyGrid(int width, int height, double resolution, double origin_x, double origin_y);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }

  bool in_bounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  // Cells outside the grid are free.
  bool occupied(int cx, int cy) const { return in_bounds(cx, cy) && cells_[index(cx, cy)] != 0; }
  void set_occupied(int cx, int cy, bool value);
  // The cell holding world point (x, y) (possibly outside the grid).
  int cell_x(double x) const { return static_cast<int>(std::floor((x - origin_x_) / resolution_)); }
  int cell_y(double y) const { return static_cast<int>(std::floor((y - origin_y_) / resolution_)); }
  bool occupied_at(double x, double y) const { return occupied(cell_x(x), cell_y(y)); }
  size_t occupied_count() const;

 private:
  size_t index(int cx, int cy) const { return static_cast<size_t>(cy) * static_cast<size_t>(width_) + static_cast<size_t>(cx); }
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0, origin_y_ = 0;
  std::vector<uint8_t> cells_;  // row-major from the bottom row; 1 = occupied
};

}  // namespace spbd::world
