// Planner::plan: checks that say what is wrong in the user's terms; the disc first, the
// footprint where the disc does not fit; the straight segment when it is free, and the
// search otherwise.
#include "spbd/control/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "control/describe.h"
#include "control/free_space.h"
#include "control/geometry.h"
#include "control/ompl_search.h"
#include "control/pose_lattice.h"
#include "control/pose_space.h"

namespace spbd::control {
namespace {

constexpr size_t kGoalHeadings = 12;  // goal poses the search is given, of the headings that fit there
constexpr int kSearchAttempts = 3;    // searches, each with the next seed, for a path the robot can drive
// A disc's way is given up for the footprint's when that is shorter by this factor.
constexpr double kShorterBy = 1.05;
constexpr double kNearestWithin = 2.0;  // metres around a blocked goal searched for a place that fits
// Metres of clearance a way needs to be a way at all (too narrow for the robot, rather
// than enclosed): not the gaps between the laser's hits on something across the way.
constexpr double kNarrowest = 0.1;

}  // namespace

namespace {

// Two decimals, as a user reads a place or a distance (six figures when huge).
std::string two_decimals(double v) {
  char text[48];
  std::snprintf(text, sizeof text, std::abs(v) >= 1e9 ? "%.6g" : "%.2f", v);
  return text;
}

}  // namespace

std::string describe_point(Point2D p) { return "(" + two_decimals(p.x) + ", " + two_decimals(p.y) + ")"; }

double Plan::length() const { return path_length(path); }

Planner::Planner(world::OccupancyGrid map, Footprint footprint, PlannerOptions options)
    : map_(std::make_shared<const ClearanceMap>(std::move(map))), footprint_(std::move(footprint)), options_(options) {}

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

Plan Planner::plan(Pose2D start, Point2D to, std::optional<double> heading) const {
  const ClearanceMap& map = *map_;
  Point2D from = position(start);
  if (!map.in_bounds(from)) return fail(PlanError::StartOutsideMap, "the robot's position " + describe_point(from) + " is outside the map");
  if (map.clearance(from) <= 0) return fail(PlanError::StartInObstacle, "the robot's position " + describe_point(from) + " is inside an obstacle");
  if (!map.in_bounds(to)) return fail(PlanError::GoalOutsideMap, "the goal " + describe_point(to) + " is outside the map");
  if (!options_.footprint) return plan_for_disc(from, to);
  bool disc_fits = map.clearance(from) >= robot_radius() && map.clearance(to) >= robot_radius();
  Plan disc;
  if (disc_fits) {
    disc = plan_for_disc(from, to);
    if (disc.found() && !disc.straight) return shorter_of(disc, start, to, heading);
    if (disc.found() || (disc.error != PlanError::Enclosed && disc.error != PlanError::NotFound)) return disc;
  }
  PoseSpace poses = pose_space(start, to);
  if (!poses.fits(start)) return disc_fits ? disc : plan_for_disc(from, to);  // the footprint touches something already
  return plan_for_footprint(poses, start, to, heading, Searches::All);
}

// A way around for the disc may be much longer than one the footprint fits through (a
// gap narrower than the disc): the lattice's way is taken when it is that much shorter.
Plan Planner::shorter_of(Plan disc, const Pose2D& start, Point2D to, std::optional<double> heading) const {
  if (disc.length() <= kShorterBy * distance(position(start), to)) return disc;  // no way is shorter by that much
  PoseSpace poses = pose_space(start, to);
  if (!options_.lattice || !poses.fits(start)) return disc;
  Plan tight = plan_for_footprint(poses, start, to, heading, Searches::LatticeOnly);
  return tight.found() && tight.length() * kShorterBy < disc.length() ? tight : disc;
}

// Where the footprint fits on this map, easing the margin near the ends.
PoseSpace Planner::pose_space(const Pose2D& start, Point2D to) const {
  PoseSpace poses(*map_, footprint_, options_.footprint_margin);
  poses.allow_near(position(start));  // no margin right by the start; the start's own farther out
  poses.allow_near(start);
  poses.allow_near(to);
  return poses;
}

bool Planner::fits(Pose2D pose) const { return PoseSpace(*map_, footprint_, options_.footprint_margin).fits(pose); }

// The disc rule: the grid inflated by the robot's radius and the margin (eased near the
// ends), the straight segment, the flood fill, RRTConnect in the plane.
Plan Planner::plan_for_disc(Point2D from, Point2D to) const {
  const ClearanceMap& map = *map_;
  if (map.clearance(to) < robot_radius())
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
  return path_found(search(space, from, to, options_), no_way);
}

// The footprint rule: the headings at which the robot fits at the goal, a flood fill
// over the places where it might fit (no nearer to an obstacle than its inscribed
// circle), the straight leg, the lattice of poses, and (unless `searches` says the
// lattice only) OMPL's searches in SE(2).
Plan Planner::plan_for_footprint(const PoseSpace& poses, Pose2D start, Point2D to, std::optional<double> heading,
                                 Searches searches) const {
  Point2D from = position(start);
  std::vector<double> headings = heading ? std::vector<double>{} : poses.headings_at(to);
  if (heading && poses.fits({to.x, to.y, *heading})) headings.push_back(*heading);
  if (headings.empty()) return blocked_goal(poses, to, heading);

  std::string no_way = "no way to " + describe_point(to) + " was found";
  std::vector<Point2D> corridor;
  if (auto enclosed = enclosed_for_footprint(from, to, no_way, corridor)) return *enclosed;

  double facing = std::atan2(to.y - from.y, to.x - from.x);
  if (poses.turn_fits(from, start.yaw, facing) && poses.drive_fits(from, to, facing) &&
      (!heading || poses.turn_fits(to, facing, *heading))) {
    Plan p;
    p.path = {from, to};
    p.straight = p.tight = true;
    p.via.assign(2, std::numeric_limits<double>::quiet_NaN());
    p.exact.assign(2, false);
    return p;
  }
  // The lattice first: deterministic, near the shortest, and quick where the way is
  // tight; OMPL's searches where the lattice holds no way the robot can drive.
  Plan p;
  if (options_.lattice) {
    p = path_found(search_lattice(poses, start, to, heading, corridor, {.slack = options_.exact_slack}), no_way);
    if (p.found() && drive_corners(poses, start, p)) return p;
  }
  if (searches == Searches::LatticeOnly) return fail(PlanError::NotFound, no_way + ": the way may be too narrow for the robot");
  unsigned lattice_iterations = p.iterations;
  std::vector<Pose2D> goals;
  size_t every = (headings.size() + kGoalHeadings - 1) / kGoalHeadings;  // at most kGoalHeadings, spread round
  for (size_t i = 0; i < headings.size(); i += every) goals.push_back({to.x, to.y, headings[i]});
  // A path the robot cannot drive as found is searched for again with the next seeds.
  PlannerOptions search = options_;
  for (int attempt = 0; attempt < kSearchAttempts; ++attempt, ++search.seed) {
    p = path_found(search_poses(poses, start, goals, corridor, search), no_way);
    p.iterations += lattice_iterations;
    if (!p.found() || drive_corners(poses, start, p)) return p;
  }
  return fail(PlanError::NotFound, no_way + ": the ways found cannot be driven without touching something");
}

// Whether the robot's centre can get from `from` to `to` at all, at the clearance the
// footprint needs at least (its inscribed circle and the margin, less what the clearance
// field understates; no margin near the ends): if not, no search could succeed. Said
// as too narrow when the place is reachable for a point but not for the robot. The
// chain of cells found is the corridor the search samples along.
std::optional<Plan> Planner::enclosed_for_footprint(Point2D from, Point2D to, const std::string& no_way,
                                                   std::vector<Point2D>& corridor) const {
  const ClearanceMap& map = *map_;
  double understated = map.grid().resolution() * std::numbers::sqrt2;  // two half diagonals
  FreeSpace might_fit(map, std::max(0.0, footprint_.inscribed() + options_.footprint_margin - understated));
  for (Point2D end : {from, to}) might_fit.allow_near(end, footprint_.inscribed() - understated, footprint_.circumscribed());
  corridor = might_fit.chain(from, to);
  if (!corridor.empty()) return std::nullopt;
  if (FreeSpace(map, kNarrowest).connected(from, to))
    return fail(PlanError::NotFound, no_way + ": the way is too narrow for the robot (" + two_decimals(2 * footprint_.half_width()) + " m wide)");
  return fail(PlanError::Enclosed, no_way + ": it may be enclosed");
}

// The path as the robot drives it, leg by leg in its own order: the first turn at the
// start, each leg straight at its heading, and at each corner the turn the shorter way to
// the next leg where it fits about the corner (along the leg the robot came by), else by a
// heading there at which both turns fit: the search's own, then the nearest others. A
// corner that allows no turn so far about it must be turned at exactly (within
// exact_slack: the robot comes to it at its least speed). The search's legs were checked
// as its trees grew them, some from the goal backwards, which is not how the robot drives
// them; false when a leg or a corner cannot be driven.
bool Planner::drive_corners(const PoseSpace& poses, const Pose2D& start, Plan& plan) const {
  plan.tight = true;
  plan.via.assign(plan.path.size(), std::numeric_limits<double>::quiet_NaN());
  plan.exact.assign(plan.path.size(), false);
  double in = start.yaw;
  for (size_t i = 0; i + 1 < plan.path.size(); ++i) {
    Point2D at = plan.path[i], next = plan.path[i + 1];
    double out = std::atan2(next.y - at.y, next.x - at.x);
    if (!poses.drive_fits(at, next, out)) return false;
    if (i == 0 && !poses.turn_fits(at, in, out)) return false;  // the robot is at its start: it turns exactly there
    if (i > 0 && !turn_at_corner(poses, plan, i, in, out)) return false;
    in = out;
  }
  return true;
}

// Corner i's turn from `in` to `out`: the shorter way or by the search's own via heading,
// about the corner, else exactly at it; only then by the other headings that fit there.
bool Planner::turn_at_corner(const PoseSpace& poses, Plan& plan, size_t i, double in, double out) const {
  Point2D at = plan.path[i];
  for (bool any_heading : {false, true})
    for (double slack : {options_.turn_slack, options_.exact_slack}) {
      plan.exact[i] = slack < options_.turn_slack;
      if (!any_heading && poses.turn_fits_about(at, in, slack, in, out)) return true;
      if (std::optional<double> via = via_heading(poses, at, in, out, slack, plan.headings[i], any_heading))
        return plan.via[i] = *via, true;
    }
  return false;
}

// A heading at corner `at` by which the robot can turn from `in` to `out` anywhere within
// `slack` of it: `preferred` if it serves, else (when `any`) the one that turns least of
// those that fit.
std::optional<double> Planner::via_heading(const PoseSpace& poses, Point2D at, double in, double out, double slack,
                                           double preferred, bool any) const {
  auto serves = [&](double h) {
    return poses.turn_fits_about(at, in, slack, in, h) && poses.turn_fits_about(at, in, slack, h, out);
  };
  if (!any) return serves(preferred) ? std::optional<double>(preferred) : std::nullopt;
  std::vector<double> headings = poses.headings_at(at);
  auto turning = [&](double h) { return std::abs(wrap_angle(h - in)) + std::abs(wrap_angle(out - h)); };
  std::sort(headings.begin(), headings.end(), [&](double a, double b) { return turning(a) < turning(b); });
  for (double h : headings)
    if (serves(h)) return h;
  return std::nullopt;
}

Plan Planner::blocked_goal(const PoseSpace& poses, Point2D to, std::optional<double> heading) const {
  std::string reason = "the goal " + describe_point(to) + " is inside a wall or too close to one";
  if (heading) reason = "the robot does not fit at the goal " + describe_point(to) + " facing " + format_degrees(*heading) + " degrees";
  Plan p = fail(PlanError::GoalBlocked, reason);
  p.nearest = poses.nearest_fit(to, kNearestWithin);
  if (p.nearest)
    p.reason += ": the robot fits no nearer than " + describe_point(*p.nearest) + ", " + two_decimals(distance(*p.nearest, to)) + " m away";
  return p;
}

Plan Planner::path_found(SearchResult found, const std::string& no_way) const {
  if (found.path.empty()) {
    Plan p = found.timed_out ? fail(PlanError::TimedOut, no_way + " in the time allowed")
                             : fail(PlanError::NotFound, no_way + ": the way may be too narrow for the robot");
    p.iterations = found.iterations;
    return p;
  }
  Plan p;
  p.path = std::move(found.path);
  for (const Pose2D& pose : found.poses) p.headings.push_back(pose.yaw);
  p.iterations = found.iterations;
  return p;
}

}  // namespace spbd::control
