// The planner's first search for the footprint: A* over a lattice of poses (points
// `spacing` apart, sixteen headings, each the direction of one of the moves), moving as
// a differential robot does: a step ahead along its heading, or a turn on the spot to the
// next heading. Every pose, step and turn is checked with the PoseSpace rule, lazily, as
// the search reaches it. Its heuristic is the way's length for a point (a Dijkstra from
// the goal over the places where the robot's inscribed circle fits), so the search goes
// straight for the goal; it is deterministic, and it knows when the lattice holds no way.
// The lattice's path is then shortened in the robot's own order (each corner straight on
// to the farthest later one it can drive to and turn at).
#pragma once

#include <optional>
#include <vector>

#include "control/ompl_search.h"
#include "control/pose_space.h"

namespace spbd::control {

struct LatticeOptions {
  double spacing = 0.04;         // metres between lattice points (at least the grid's cell)
  double slack = 0.005;          // metres about a corner within which its turn is checked (not at the start)
  double reach = 2.0;            // metres beyond the corridor's box that the lattice extends
  unsigned max_expansions = 200000;  // poses the A* expands before it gives up
  // Of the heuristic: above 1 the search goes more greedily for the goal, and its way may
  // be up to this much longer than the lattice's shortest (the shortening takes most of
  // that back).
  double weight = 1.2;
};

// A path of poses from `from` to `to` (arriving at `heading` if one is given), through
// the lattice over `corridor`'s box; empty when the lattice holds none (or the search
// expanded its most). `iterations` counts the poses expanded.
SearchResult search_lattice(const PoseSpace& space, Pose2D from, Point2D to, std::optional<double> heading,
                            const std::vector<Point2D>& corridor, const LatticeOptions& options = {});

}  // namespace spbd::control
