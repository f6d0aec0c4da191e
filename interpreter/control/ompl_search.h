// The search behind Planner::plan: OMPL's RRTConnect over the plane, then OMPL's path
// simplifier, with OMPL's random numbers restarted from the planner's seed.
#pragma once

#include <vector>

#include "control/free_space.h"
#include "spbd/control/planner.h"

namespace spbd::control {

struct SearchResult {
  std::vector<Point2D> path;  // empty when none was found
  unsigned iterations = 0;
  bool timed_out = false;     // the safety-net time cap ended the search
};

// A path through `space` from `from` to `to` (both free in it).
SearchResult search(const FreeSpace& space, Point2D from, Point2D to, const PlannerOptions& options);

}  // namespace spbd::control
