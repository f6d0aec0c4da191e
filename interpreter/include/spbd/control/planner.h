// Path planning for goto(x, y): a way for the robot across an occupancy grid. First for
// the disc that holds the robot, inflated by a margin (where that fits the robot can
// turn anywhere); where it does not, for the robot's footprint itself, heading and all,
// through narrow passages and up to walls. The straight segment when it is free;
// otherwise a search (OMPL's RRTConnect over the plane, or over SE(2)) and a simplified
// path.
//
// Deterministic: the same map, robot, options (seed included) and query give the same
// path, bit for bit, whatever was planned before in the process (see README.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/control/footprint.h"
#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::control {

using robot::Point2D;
using robot::Pose2D;

class ClearanceMap;  // control/free_space.h
class PoseSpace;     // control/pose_space.h
struct SearchResult; // control/ompl_search.h

struct PlannerOptions {
  double margin = 0.05;            // metres of room kept beyond the robot's radius where the disc fits
  double footprint_margin = 0.02;  // metres the footprint keeps from obstacles where only it fits
  // A robot that drives a leg turns at its corner within this much short of it or past it
  // (GotoOptions::leg_end, and the metre or so it coasts meanwhile): each corner's turn is
  // checked there too.
  double turn_slack = 0.02;
  // Where that much does not allow a turn, the robot comes to the corner at its least speed
  // and turns within this much of it (Plan::exact).
  double exact_slack = 0.005;
  bool footprint = true;           // plan for the footprint where the disc does not fit (false: the disc alone)
  // For the footprint, search the lattice of poses first (false: OMPL's searches alone,
  // the planner before the lattice).
  bool lattice = true;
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
  GoalBlocked,       // the goal is in an obstacle, or the robot fits there at no heading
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
  // Planned for the footprint, because the disc does not fit somewhere on the way. Such
  // a path is driven leg by leg, each at its own heading, turning on the spot at every
  // corner, the shorter way, to the next leg: first to via[i] at corner i where that is
  // a number (not NaN), because turning the shorter way there is blocked.
  bool tight = false;
  std::vector<double> via;    // one per corner of the path, when tight
  // Corners to be turned at exactly, within PlannerOptions::exact_slack: one per corner.
  std::vector<bool> exact;
  std::vector<double> headings;  // of the search in SE(2): the robot's heading at each corner as it checked them
  // Where a goal is blocked: the nearest place where the robot fits, if one is near.
  std::optional<Point2D> nearest;

  bool found() const { return error == PlanError::None; }
  double length() const;
};

class Planner {
 public:
  // `map` holds what is known to be occupied; its extent bounds every path.
  Planner(world::OccupancyGrid map, Footprint footprint, PlannerOptions options = {});

  // A path from the robot's pose to `to`, arriving at `heading` when one is given (any
  // heading at which the robot fits otherwise), or a failure with its reason.
  Plan plan(Pose2D from, Point2D to, std::optional<double> heading = std::nullopt) const;

  // Obstacles the robot has seen that the map lacks (laser hits): their cells are
  // occupied for every later plan of this planner and its copies made from now on.
  void add_obstacles(const std::vector<Point2D>& points);

  // Metres from p to the nearest obstacle, never more than the truth; 0 in an obstacle
  // or off the map.
  double clearance(Point2D p) const;
  // Whether the robot's centre could move straight from a to b, keeping inflation() clear.
  bool segment_free(Point2D a, Point2D b) const;
  // Whether the robot fits at `pose` (its footprint clear of obstacles by the footprint
  // margin), as a plan's poses do.
  bool fits(Pose2D pose) const;
  // The clearance a path planned for the disc keeps (the robot's radius plus the
  // margin), except near a start or goal that is itself closer to an obstacle than that:
  // there a path is only kept no closer than the endpoint.
  double inflation() const { return robot_radius() + options_.margin; }
  double robot_radius() const { return footprint_.circumscribed(); }
  const Footprint& footprint() const { return footprint_; }
  const PlannerOptions& options() const { return options_; }
  // The map with the obstacles added.
  const world::OccupancyGrid& map() const;

 private:
  Plan fail(PlanError error, std::string reason) const;
  Plan plan_for_disc(Point2D from, Point2D to) const;
  PoseSpace pose_space(const Pose2D& start, Point2D to) const;
  enum class Searches { LatticeOnly, All };  // of the footprint: the lattice, then (All) OMPL's
  Plan plan_for_footprint(const PoseSpace& poses, Pose2D from, Point2D to, std::optional<double> heading, Searches searches) const;
  Plan shorter_of(Plan disc, const Pose2D& start, Point2D to, std::optional<double> heading) const;
  Plan blocked_goal(const PoseSpace& poses, Point2D to, std::optional<double> heading) const;
  Plan path_found(SearchResult found, const std::string& no_way) const;
  std::optional<Plan> enclosed_for_footprint(Point2D from, Point2D to, const std::string& no_way,
                                             std::vector<Point2D>& corridor) const;
  bool drive_corners(const PoseSpace& poses, const Pose2D& start, Plan& plan) const;
  bool turn_at_corner(const PoseSpace& poses, Plan& plan, size_t i, double in, double out) const;
  std::optional<double> via_heading(const PoseSpace& poses, Point2D at, double in, double out, double slack,
                                    double preferred, bool any) const;

  std::shared_ptr<const ClearanceMap> map_;  // shared by copies until one adds obstacles
  Footprint footprint_;
  PlannerOptions options_;
};

// "(12.00, 3.00)": how plans and controllers name a place to a user.
std::string describe_point(Point2D p);

}  // namespace spbd::control
