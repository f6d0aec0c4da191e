// Planner::plan: checks that say what is wrong in the user's terms, the straight segment
// when it is free, and the search otherwise.
#include "spbd/control/planner.h"

#include <cstdio>

#include "control/free_space.h"
#include "control/geometry.h"
#include "control/ompl_search.h"

namespace spbd::control {

std::string describe_point(Point2D p) {
  auto number = [](double v) {
    char text[48];
    std::snprintf(text, sizeof text, std::abs(v) >= 1e9 ? "%.6g" : "%.2f", v);
    return std::string(text);
  };
  return "(" + number(p.x) + ", " + number(p.y) + ")";
}

double Plan::length() const { return path_length(path); }

Planner::Planner(world::OccupancyGrid map, double robot_radius, PlannerOptions options)
    : map_(std::make_shared<const ClearanceMap>(std::move(map))), robot_radius_(robot_radius), options_(options) {}

const world::OccupancyGrid& Planner::map() const { return map_->grid(); }

double Planner::clearance(Point2D p) const { return map_->clearance(p); }

bool Planner::segment_free(Point2D a, Point2D b) const { return FreeSpace(*map_, inflation()).segment_free(a, b); }

void Planner::add_obstacles(const std::vector<Point2D>& points) {
  auto updated = std::make_shared<ClearanceMap>(*map_);  // copies that share the old map keep it
  updated->add_obstacles(points);
  map_ = std::move(updated);
}

Plan Planner::fail(PlanError error, std::string reason) const {
  Plan p;
  p.error = error;
  p.reason = std::move(reason);
  return p;
}

Plan Planner::plan(Point2D from, Point2D to) const {
  const ClearanceMap& map = *map_;
  if (!map.in_bounds(from)) return fail(PlanError::StartOutsideMap, "the robot's position " + describe_point(from) + " is outside the map");
  if (map.clearance(from) <= 0) return fail(PlanError::StartInObstacle, "the robot's position " + describe_point(from) + " is inside an obstacle");
  if (!map.in_bounds(to)) return fail(PlanError::GoalOutsideMap, "the goal " + describe_point(to) + " is outside the map");
  if (map.clearance(to) < robot_radius_)
    return fail(PlanError::GoalBlocked, "the goal " + describe_point(to) + " is inside a wall or too close to one");

  FreeSpace space(map, inflation());
  space.allow_near(from);
  space.allow_near(to);
  if (space.segment_free(from, to)) {
    Plan p;
    p.path = {from, to};
    p.straight = true;
    return p;
  }
  std::string no_way = "no way to " + describe_point(to) + " was found";
  if (!space.connected(from, to)) return fail(PlanError::Enclosed, no_way + ": it may be enclosed");

  SearchResult found = search(space, from, to, options_);
  if (found.path.empty()) {
    Plan p = found.timed_out ? fail(PlanError::TimedOut, no_way + " in the time allowed")
                             : fail(PlanError::NotFound, no_way + ": the way may be too narrow for the robot");
    p.iterations = found.iterations;
    return p;
  }
  Plan p;
  p.path = std::move(found.path);
  p.iterations = found.iterations;
  return p;
}

}  // namespace spbd::control
