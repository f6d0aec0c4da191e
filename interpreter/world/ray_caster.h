// Rays against the occupancy grid, fast: a distance field for each quadrant of directions
// lets a ray leap across free space, and an exact cell walk (Amanatides & Woo) finds
// where it enters a wall.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "spbd/world/occupancy_grid.h"
#include "world/lanes.h"

namespace spbd::world {

// A ray from (x, y) along the unit direction (dx, dy), at most max_range long (metres).
struct RayQuery {
  double x = 0, y = 0, dx = 1, dy = 0, max_range = 0;
};

// Rays from one point (x, y), a fan (a scan's): ray k goes along the unit direction
// (dx[k], dy[k]), at most reach[k] long (metres), and its range goes to ranges[k].
struct RayFan {
  double x = 0, y = 0;
  const double* dx = nullptr;
  const double* dy = nullptr;
  const double* reach = nullptr;
  double* ranges = nullptr;
  size_t n = 0;
};

class RayCaster {
 public:
  RayCaster() = default;
  explicit RayCaster(const OccupancyGrid& grid);

  // Distance from (x, y) along unit direction (dx, dy) to the first occupied cell, or
  // `max_range` if none is nearer. A ray starting inside a wall hits at 0.
  double cast(double x, double y, double dx, double dy, double max_range) const;
  // The same for many rays (ranges.size() == rays.size()), several walked at once.
  void cast(std::span<const RayQuery> rays, std::span<double> ranges) const;
  // How cast() walks many rays: a move of each of eight in turn (Lanes::Scalar), four at
  // a time by AVX2 (Lanes::Vector) or eight by AVX-512 (Lanes::Wide, the default where
  // the CPU has it); lanes the CPU lacks walk the best way it has below them.
  void cast(std::span<const RayQuery> rays, std::span<double> ranges, Lanes lanes) const;
  // The rays of fans (a robot's scans), walked together, each fan's origin worked out
  // once: the ranges cast() gives each of them.
  void cast(std::span<const RayFan> fans, Lanes lanes = best_lanes()) const;
  // A lower bound of the distance from any point of the cell at (x, y) to the nearest
  // occupied cell (metres; large where the grid has no walls, 0 in a wall).
  double clearance(double x, double y) const;

 private:
  struct Walk;
  struct GridRay;
  struct Feed;
  struct FanFeed;
  struct Origin;
  Origin origin_of(double x, double y) const;
  void ask_for_origin(double x, double y) const;
  bool start(const RayQuery& ray, const Origin& from, Walk& walk) const;
  void finish(double* range, double reach, double t, double t_max) const;
  template <class Rays> void cast_scalar(Rays& feed) const;
  template <class Rays> void cast_vector(Rays& feed) const;
  template <class Rays> void cast_wide(Rays& feed) const;
  template <class Rays> void walk(Rays& feed, Lanes lanes) const;
  template <class Walks, class Rays> void fill_lane(Walks& w, Rays& feed, bool& rays_left, int lane) const;
  template <class Walks, class Rays>
  void refill(Walks& w, Rays& feed, bool& rays_left, unsigned ended, unsigned walls) const;
  bool advance(Walk& walk) const;
  // Cell (cx, cy)'s leaps, a byte for each quadrant (leap_field.h).
  uint32_t cell(int cx, int cy) const { return field_[index(cx, cy)]; }
  size_t index(int cx, int cy) const {
    return static_cast<size_t>(cy) * static_cast<size_t>(width_) + static_cast<size_t>(cx);
  }

  const OccupancyGrid* grid_ = nullptr;
  int width_ = 0, height_ = 0;
  double inv_resolution_ = 0;  // 1 / the grid's resolution, divided once
  // Per cell, a byte for each quadrant of directions (quadrant_leaps()): 0 in a wall, else
  // 1 + the whole cells a ray going that way may leap from anywhere in the cell without
  // entering a wall (at most 254). A ray reads its quadrant's byte (its `shift`, 8 times
  // its quadrant): the walls behind it do not shorten its leaps.
  std::vector<uint32_t> field_;
};

}  // namespace spbd::world
