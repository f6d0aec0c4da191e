// A scan's beams from one point against a robot's convex footprint: the inner loop of
// the simulator's lasers, four beams at a time by AVX2 where the CPU has it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "world/geometry.h"
#include "world/lanes.h"

namespace spbd::world {

// The beams of a scan from one point (x, y), one value a beam in each array: their unit
// directions, their nearest hits so far, and the robots those are on (-1: none).
struct Fan {
  double x = 0, y = 0;
  const double* dx = nullptr;
  const double* dy = nullptr;
  double* best = nullptr;
  int32_t* robots = nullptr;
};

// A robot's footprint in the world (`shape`, `orientation` as convex_orientation gives
// it), within the circle about `centre` of `radius`, the circle `nearest` from the fan's
// point at its nearest. Each of beams [from, to] whose best is no nearer than `nearest`
// and that passes within the circle no farther than its best (ray_near_circle) is tried
// against the footprint, by the faces it turns to the fan's point (found at the first
// such beam; every edge for a shape of more than kFaces vertices); a hit nearer than
// its best is its best, on `robot`; true if any was. The same bits with either lanes.
bool hit_footprint(const Fan& fan, size_t from, size_t to, Point2D centre, double radius, double nearest,
                   const std::vector<Point2D>& shape, double orientation, int32_t robot, Lanes lanes = best_lanes());

constexpr size_t kFaces = 8;  // footprints of up to this many vertices are tried by their faces

}  // namespace spbd::world
