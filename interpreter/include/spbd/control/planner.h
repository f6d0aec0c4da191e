// Path planning for goto(x, y): a way for the robot's centre across an occupancy grid
// inflated by the robot's radius and a margin. The straight segment when it is free;
// otherwise a search (OMPL's RRTConnect over the plane) and a simplified path.
//
// Deterministic: the same map, robot, options (seed included) and query give the same
// path, bit for bit, whatever was planned before in the process (see README.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::control {

using robot::Point2D;

class ClearanceMap;  // control/free_space.h

struct PlannerOptions {
  double margin = 0.05;            // metres of room kept beyond the robot's radius
  uint32_t seed = 1;               // of OMPL's random numbers (OMPL takes 0 as 1)
  unsigned max_iterations = 20000; // of the search: it ends on this count, never on the clock alone
  double time_cap = 10.0;          // seconds: a safety net only; a plan it stops says so
  double range = 2.0;              // metres: the longest step the search takes
  unsigned simplify_steps = 200;   // attempts of each simplification (reduceVertices, shortcutPath)
};

enum class PlanError {
  None,
  StartOutsideMap,   // the robot is not on the map
  StartInObstacle,   // the robot's centre is in an occupied cell
  GoalOutsideMap,
  GoalBlocked,       // the goal is in an obstacle, or the robot would not fit there
  Enclosed,          // no chain of free cells joins the robot and the goal
  NotFound,          // the search ran all its iterations without finding a way
  TimedOut,          // the safety-net time cap stopped the search (never on a healthy machine)
};

struct Plan {
  std::vector<Point2D> path;  // from the start to the goal; empty when there is none
  PlanError error = PlanError::None;
  std::string reason;         // for a user, naming the goal: "the goal (12.00, 3.00) is inside a wall or too close to one"
  bool straight = false;      // the straight segment was free, so there was no search
  unsigned iterations = 0;    // that the search used

  bool found() const { return error == PlanError::None; }
  double length() const;
};

class Planner {
 public:
  // `map` holds what is known to be occupied; its extent bounds every path.
  Planner(world::OccupancyGrid map, double robot_radius, PlannerOptions options = {});

  // A path from `from` to `to`, or a failure with its reason.
  Plan plan(Point2D from, Point2D to) const;

  // Obstacles the robot has seen that the map lacks (laser hits): their cells are
  // occupied for every later plan of this planner and its copies made from now on.
  void add_obstacles(const std::vector<Point2D>& points);

  // Metres from p to the nearest obstacle, never more than the truth; 0 in an obstacle
  // or off the map.
  double clearance(Point2D p) const;
  // Whether the robot's centre could move straight from a to b, keeping inflation() clear.
  bool segment_free(Point2D a, Point2D b) const;
  // The clearance every path keeps (the robot's radius plus the margin), except near a
  // start or goal that is itself closer to an obstacle than that: there a path is only
  // kept no closer than the endpoint.
  double inflation() const { return robot_radius_ + options_.margin; }
  double robot_radius() const { return robot_radius_; }
  const PlannerOptions& options() const { return options_; }
  // The map with the obstacles added.
  const world::OccupancyGrid& map() const;

 private:
  Plan fail(PlanError error, std::string reason) const;

  std::shared_ptr<const ClearanceMap> map_;  // shared by copies until one adds obstacles
  double robot_radius_;
  PlannerOptions options_;
};

// "(12.00, 3.00)": how plans and controllers name a place to a user.
std::string describe_point(Point2D p);

}  // namespace spbd::control
