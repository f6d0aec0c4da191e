// Where the robot's centre may be: an occupancy grid turned into a clearance field (the
// distance from each cell to the nearest occupied one), and the rule that says which
// cells are free for a robot of a given radius. The planner's validity checker, motion
// validator, straight-line check and flood fill all ask this one rule, so they agree.
#pragma once

#include <optional>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::control {

using robot::Point2D;

// The distance from every cell of a grid to the nearest occupied cell (an exact Euclidean
// distance transform, Felzenszwalb and Huttenlocher's), so that inflating the grid by any
// radius is one comparison per cell.
class ClearanceMap {
 public:
  explicit ClearanceMap(world::OccupancyGrid grid);

  const world::OccupancyGrid& grid() const { return grid_; }
  // Marks the cells holding these points occupied, and brings the distances up to date.
  void add_obstacles(const std::vector<Point2D>& points);

  // Metres from anywhere in cell (cx, cy) to the nearest occupied cell, never more than
  // the truth: the distance between cell centres less half a cell's diagonal. 0 in an
  // occupied cell; infinity when nothing is occupied.
  double cell_clearance(int cx, int cy) const { return clearance_[index(cx, cy)]; }
  double clearance(Point2D p) const;  // 0 outside the grid (nothing is known there)
  bool in_bounds(Point2D p) const { return grid_.in_bounds(grid_.cell_x(p.x), grid_.cell_y(p.y)); }
  Point2D cell_centre(int cx, int cy) const;

 private:
  size_t index(int cx, int cy) const { return static_cast<size_t>(cy) * static_cast<size_t>(grid_.width()) + static_cast<size_t>(cx); }
  void compute();

  world::OccupancyGrid grid_;
  std::vector<float> clearance_;
};

// The free space of a robot's centre: cells whose clearance is at least `inflation`
// (the robot's radius plus a margin). Near the start and the goal the rule is eased, so
// that a robot standing close to a wall can leave it, and a goal close to one can be
// reached: within `inflation` of such an endpoint a cell is also free when it is no
// closer to an obstacle than the endpoint itself is.
class FreeSpace {
 public:
  FreeSpace(const ClearanceMap& map, double inflation) : map_(map), inflation_(inflation) {}

  // Eases the rule around `p` (a start or goal), as above.
  void allow_near(Point2D p);
  // Eases it otherwise: within `within` of p, a cell is also free when its clearance is
  // at least `threshold`.
  void allow_near(Point2D p, double threshold, double within);

  bool free_cell(int cx, int cy) const;
  bool free(Point2D p) const;
  // The fraction of segment ab (0..1) that is free from `a` on, every cell it crosses
  // checked: 1 when the whole segment is free, 0 when `a` is not.
  double free_fraction(Point2D a, Point2D b) const;
  bool segment_free(Point2D a, Point2D b) const { return free_fraction(a, b) >= 1; }
  // Whether some chain of free cells, neighbours by an edge or a corner, joins the cells
  // of a and b. Every segment the checks above accept runs along such a chain, so false
  // means that no search can succeed.
  bool connected(Point2D a, Point2D b) const { return !chain(a, b).empty(); }
  // That chain (the centres of its cells, from a's to b's), found best first (straight
  // at b where nothing is in the way), so short but not always the shortest; empty when
  // there is none.
  std::vector<Point2D> chain(Point2D a, Point2D b) const;

  const ClearanceMap& map() const { return map_; }
  double inflation() const { return inflation_; }

 private:
  bool free_on_grid(int cx, int cy) const;  // free_cell for a cell known to be on the grid
  struct Eased {
    Point2D centre;
    double threshold;  // the clearance a cell needs near this endpoint
    double within;     // metres from the endpoint
  };
  const ClearanceMap& map_;
  double inflation_;
  std::vector<Eased> eased_;
};

}  // namespace spbd::control
