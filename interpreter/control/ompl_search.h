// The searches behind Planner::plan: OMPL's RRTConnect over the plane (for the disc that
// holds the robot) or over SE(2) (for its footprint, heading and all), then OMPL's path
// simplifier, with OMPL's random numbers restarted from the planner's seed.
#pragma once

#include <vector>

#include "control/free_space.h"
#include "control/pose_space.h"
#include "spbd/control/planner.h"

namespace spbd::control {

struct SearchResult {
  std::vector<Point2D> path;  // empty when none was found
  std::vector<Pose2D> poses;  // of a search in SE(2): the heading the robot has at each corner
  unsigned iterations = 0;
  bool timed_out = false;     // the safety-net time cap ended the search
};

// A path through `space` from `from` to `to` (both free in it).
SearchResult search(const FreeSpace& space, Point2D from, Point2D to, const PlannerOptions& options);

// A path of poses through `space` from `from` to any of `goals` (all of which fit). Each
// leg between two poses is driven as the robot would: a turn on the spot to face the
// next pose, the straight leg, and a turn to that pose's heading. Most of the poses
// tried are drawn near `corridor` (a chain of places from the start to the goal where
// the robot might fit), facing along it, so that narrow passages are found.
SearchResult search_poses(const PoseSpace& space, Pose2D from, const std::vector<Pose2D>& goals,
                          const std::vector<Point2D>& corridor, const PlannerOptions& options);

}  // namespace spbd::control
