// goto(x, y): a planned path followed by pure pursuit (or leg by leg, where it was
// planned for the footprint), replanned when the laser shows something across the way
// ahead that the map does not have.
#include <algorithm>
#include <cmath>

#include "control/describe.h"
#include "control/geometry.h"
#include "spbd/control/controller.h"

namespace spbd::control {

GotoController::GotoController(Planner planner, Point2D goal, const robot::MotionLimits& limits,
                               const GotoOptions& options)
    : Controller(limits, options.common), planner_(std::move(planner)), goal_(goal), options_(options) {}

std::vector<Point2D> GotoController::path_ahead() const {
  if (path_.size() < 2) return {};
  return {path_.begin() + static_cast<std::ptrdiff_t>(segment_ + 1), path_.end()};
}

std::string GotoController::describe() const {
  std::string facing = options_.heading ? " facing " + format_degrees(*options_.heading) : "";
  return "goto(" + format_number(goal_.x) + ", " + format_number(goal_.y) + ")" + facing;
}

std::optional<std::string> GotoController::begin(const Pose2D& pose, const robot::SensorFrame&) {
  replans_ = 0;
  arrived_ = false;
  return replan(pose);
}

std::optional<std::string> GotoController::replan(const Pose2D& from) {
  Plan plan = planner_.plan(from, goal_, options_.heading);
  if (!plan.found()) return plan.reason;
  path_ = std::move(plan.path);
  via_ = std::move(plan.via);
  exact_ = std::move(plan.exact);
  tight_ = plan.tight;
  if (tight_ && options_.heading) exact_.back() = true;  // the robot turns there to the heading
  segment_ = 0;
  turning_in_place_ = squared_ = via_turned_ = false;
  return std::nullopt;
}

TickResult GotoController::steer(const Pose2D& pose, const robot::SensorFrame& frame) {
  Point2D at = position(pose);
  if (arrived_ || at_goal(at)) {
    if (!options_.heading) return done();
    arrived_ = true;
    double error = wrap_angle(*options_.heading - pose.yaw);
    if (std::abs(error) <= options_.heading_tolerance) return done();
    return running({0, turn_rate_toward(error)});
  }
  if (!tight_) advance(at);
  std::vector<Point2D> hits = unknown_hits(pose, frame);
  if (blocks_the_way(hits, at)) {
    if (replans_ >= options_.max_replans) return failed(still_blocked());
    ++replans_;
    planner_.add_obstacles(hits);
    if (auto why = replan(pose)) return failed(*why);
  }
  return running(tight_ ? drive_leg(pose) : pursue(pose));
}

// Within the tolerance of the goal; on a tight path with a heading to turn to there, as
// at a corner turned at exactly: within exact_end of it, or just past it along the last leg.
bool GotoController::at_goal(Point2D at) const {
  if (distance(at, goal_) > options_.tolerance) return false;
  if (!tight_ || !options_.heading) return true;
  bool last_leg = segment_ + 2 == path_.size();
  return distance(at, goal_) <= options_.exact_end || (last_leg && nearest_fraction(path_[segment_], goal_, at) >= 1);
}

std::string GotoController::still_blocked() const {
  std::string reason = "the way to " + describe_point(goal_) + " is blocked by something that is not on the map";
  if (replans_ > 0) reason += ", even after " + std::to_string(replans_) + (replans_ == 1 ? " new plan" : " new plans");
  return reason;
}

// The segment nearest the robot, looking only ahead and only as far as twice the
// lookahead, so that a path doubling back behind a wall is never cut short.
void GotoController::advance(Point2D at) {
  size_t best = segment_;
  double best_distance = distance_to_segment(path_[segment_], path_[segment_ + 1], at);
  double along = distance(lerp(path_[segment_], path_[segment_ + 1], nearest_fraction(path_[segment_], path_[segment_ + 1], at)),
                          path_[segment_ + 1]);
  for (size_t i = segment_ + 1; i + 1 < path_.size() && along <= 2 * options_.lookahead; ++i) {
    double d = distance_to_segment(path_[i], path_[i + 1], at);
    if (d <= best_distance) best = i, best_distance = d;  // at a corner, the later segment
    along += distance(path_[i], path_[i + 1]);
  }
  segment_ = best;
}

// The point `lookahead` metres along the path from the robot's nearest point on it (the
// goal when the path ends sooner).
Point2D GotoController::lookahead_point(Point2D at) const {
  Point2D from = lerp(path_[segment_], path_[segment_ + 1], nearest_fraction(path_[segment_], path_[segment_ + 1], at));
  double left = options_.lookahead;
  for (size_t i = segment_ + 1; i < path_.size(); ++i) {
    double d = distance(from, path_[i]);
    if (d >= left) return lerp(from, path_[i], left / d);
    left -= d;
    from = path_[i];
  }
  return path_.back();
}

double GotoController::remaining(Point2D at) const {
  Point2D from = lerp(path_[segment_], path_[segment_ + 1], nearest_fraction(path_[segment_], path_[segment_ + 1], at));
  double length = distance(from, path_[segment_ + 1]);
  for (size_t i = segment_ + 2; i < path_.size(); ++i) length += distance(path_[i - 1], path_[i]);
  return length;
}

// Laser hits on things the map does not have (farther than map_tolerance from anything
// on it, obstacles added since included): hits of nothing are range_max.
std::vector<Point2D> GotoController::unknown_hits(const Pose2D& pose, const robot::SensorFrame& frame) const {
  std::vector<Point2D> hits;
  for (const robot::RangeScan& scan : frame.scans) {
    Pose2D sensor = compose(pose, scan.mount);
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      double range = scan.ranges[i];
      if (!(range >= scan.range_min && range < scan.range_max)) continue;
      double bearing = sensor.yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      Point2D hit{sensor.x + range * std::cos(bearing), sensor.y + range * std::sin(bearing)};
      if (planner_.clearance(hit) >= options_.map_tolerance) hits.push_back(hit);
    }
  }
  return hits;
}

// Whether a hit lies closer to the path within `horizon` ahead than the planner keeps
// the robot from obstacles: following the path would then run into it.
bool GotoController::blocks_the_way(const std::vector<Point2D>& hits, Point2D at) const {
  if (hits.empty()) return false;
  Point2D from = lerp(path_[segment_], path_[segment_ + 1], nearest_fraction(path_[segment_], path_[segment_ + 1], at));
  double watched = 0;
  // The footprint swept along a tight path reaches its half width to either side.
  double reach = tight_ ? planner_.footprint().half_width() + planner_.options().footprint_margin : planner_.inflation();
  for (size_t i = segment_ + 1; i < path_.size() && watched < options_.horizon; ++i) {
    for (Point2D hit : hits)
      if (distance_to_segment(from, path_[i], hit) < reach) return true;
    watched += distance(from, path_[i]);
    from = path_[i];
  }
  return false;
}

// Pure pursuit: the arc through the lookahead point, at the speed from which the robot
// can still stop at the goal, slower when the arc is tighter than the turn rate allows.
// A lookahead point far off the nose is turned to on the spot first.
robot::Velocity GotoController::pursue(const Pose2D& pose) {
  Point2D at = position(pose);
  Point2D target = to_robot(pose, lookahead_point(at));
  double bearing = std::atan2(target.y, target.x);
  double aligned = options_.turn_in_place / 4;  // hysteresis, so that it does not dither at the threshold
  turning_in_place_ = std::abs(bearing) > (turning_in_place_ ? aligned : options_.turn_in_place);
  if (turning_in_place_) return {0, turn_rate_toward(bearing)};

  double d2 = target.x * target.x + target.y * target.y;
  double curvature = d2 > 0 ? 2 * target.y / d2 : 0;
  const ControllerOptions& c = options_.common;
  double cruise = options_.speed * limits().max_linear;
  double v = approach_speed(remaining(at), limits().max_linear_accel, c.min_speed, cruise);
  double w = curvature * v;
  if (std::abs(w) > limits().max_angular) v *= limits().max_angular / std::abs(w), w = std::copysign(limits().max_angular, w);
  return {v, w};
}

// A tight path, leg by leg: at the corner a leg starts from, turn on the spot to its
// heading (by the corner's via heading first, where the plan has one), then drive along
// it, steering for a point on the leg itself so that no corner is cut, and slowing to
// stop at its end.
robot::Velocity GotoController::drive_leg(const Pose2D& pose) {
  Point2D at = position(pose);
  if (next_leg(at)) squared_ = via_turned_ = false;
  Point2D a = path_[segment_], b = path_[segment_ + 1];
  double via = segment_ < via_.size() ? via_[segment_] : std::nan("");
  if (!via_turned_ && !squared_ && !std::isnan(via)) {
    double error = wrap_angle(via - pose.yaw);
    if (std::abs(error) > options_.align) return {0, turn_rate_toward(error)};
    via_turned_ = true;
  }
  double length = distance(a, b), t = nearest_fraction(a, b, at);
  double ahead = std::min(1.0, t + std::min(options_.lookahead, 0.25) / std::max(length, 1e-9));
  Point2D aim = segment_ + 2 == path_.size() && ahead >= 1 ? goal_ : lerp(a, b, ahead);
  Point2D target = to_robot(pose, aim);
  double bearing = std::atan2(target.y, target.x);
  if (!squared_) {
    double error = wrap_angle(std::atan2(b.y - a.y, b.x - a.x) - pose.yaw);
    if (std::abs(error) > options_.align) return {0, turn_rate_toward(error)};
    squared_ = true;
  }
  if (std::abs(bearing) > options_.turn_in_place / 2) return {0, turn_rate_toward(bearing)};  // knocked off the leg
  const ControllerOptions& c = options_.common;
  double left = segment_ + 2 == path_.size() ? distance(at, goal_) : (1 - t) * length;
  double cruise = std::min(options_.speed * limits().max_linear, clearance_speed(at));
  if (exact_corner(segment_ + 1) && left < options_.exact_approach) cruise = c.min_speed;
  double v = approach_speed(left, limits().max_linear_accel, c.min_speed, cruise);
  double d2 = target.x * target.x + target.y * target.y;
  double w = d2 > 0 ? 2 * target.y / d2 * v : 0;
  if (std::abs(w) > limits().max_angular) v *= limits().max_angular / std::abs(w), w = std::copysign(limits().max_angular, w);
  return {v, w};
}

// Moves on to the next leg when the robot has come to the end of this one.
bool GotoController::next_leg(Point2D at) {
  if (segment_ + 2 >= path_.size()) return false;
  Point2D a = path_[segment_], b = path_[segment_ + 1];
  double end = exact_corner(segment_ + 1) ? options_.exact_end : options_.leg_end;
  if (distance(at, b) > end && nearest_fraction(a, b, at) < 1) return false;
  ++segment_;
  return true;
}

bool GotoController::exact_corner(size_t corner) const { return corner < exact_.size() && exact_[corner]; }

// The top speed at this clearance: the cruise far from obstacles, down to `slowest` of it
// as the nearest one comes to the footprint's inscribed circle.
double GotoController::clearance_speed(Point2D at) const {
  double room = planner_.clearance(at) - planner_.footprint().inscribed();
  double fraction = std::clamp(room / options_.slow_clearance, options_.slowest, 1.0);
  return fraction * options_.speed * limits().max_linear;
}

}  // namespace spbd::control
