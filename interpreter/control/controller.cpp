// What every controller shares: starting, the stall watch, the velocity limits, and
// zero velocity once a command has ended.
#include "spbd/control/controller.h"

#include <algorithm>
#include <cmath>

#include "control/geometry.h"

namespace spbd::control {

Controller::Controller(const robot::MotionLimits& limits, const ControllerOptions& options)
    : limits_(limits), options_(options) {}

void Controller::start(const robot::SensorFrame& frame) {
  started_ = true;
  status_ = Status::Running;
  reason_.clear();
  stalled_since_.reset();
  way_out_direction_.reset();
  const robot::Bumpers& b = frame.bumpers;
  bool in_contact = (b.any() || frame.stalled) && !(b.front && b.back) && !leaves(b);
  if (!in_contact) return begin_command(frame);
  way_out_direction_ = b.back ? 1.0 : -1.0;  // a collision with no bumper to say where: most are ahead
  way_out_from_ = pose_of(frame);
}

void Controller::begin_command(const robot::SensorFrame& frame) {
  stalled_since_.reset();
  if (auto why = begin(pose_of(frame), frame)) status_ = Status::Failed, reason_ = *why;
}

// Straight back (or ahead) out of the contact; the command begins once the robot is
// clear and far enough. Still pressed after the stall timeout: stuck on both sides.
std::optional<TickResult> Controller::way_out(const robot::SensorFrame& frame) {
  Pose2D pose = pose_of(frame);
  bool clear = !frame.bumpers.any() && !frame.stalled;
  if (clear && distance(position(pose), position(way_out_from_)) >= options_.way_out) {
    way_out_direction_.reset();
    begin_command(frame);
    if (status_ != Status::Running) return TickResult{{}, status_, reason_};
    return std::nullopt;
  }
  if (stalled_too_long(frame))
    return finish(failed("the robot is stuck against an obstacle at " + describe_point(position(pose)) + " and cannot back away from it"));
  return TickResult{{*way_out_direction_ * std::min(options_.way_out_speed, limits_.max_linear), 0}, Status::Running, {}};
}

TickResult Controller::tick(const robot::SensorFrame& frame) {
  if (!started_) start(frame);
  if (status_ != Status::Running) return {{}, status_, reason_};
  if (way_out_direction_)
    if (std::optional<TickResult> backing = way_out(frame)) return *backing;
  Pose2D pose = pose_of(frame);
  if (stalled_too_long(frame))
    return finish(failed("the robot is stuck against an obstacle at " + describe_point(position(pose))));
  TickResult result = steer(pose, frame);
  if (result.status == Status::Running) {
    result.velocity = clamp(result.velocity);
    return result;
  }
  return finish(std::move(result));
}

// Done and Failed stop the robot, and stay.
TickResult Controller::finish(TickResult result) {
  result.velocity = {};
  status_ = result.status;
  reason_ = result.reason;
  return result;
}

// A collision stops the robot for one step and presses a bumper; only one that lasts
// means the robot cannot get on.
bool Controller::stalled_too_long(const robot::SensorFrame& frame) {
  if (!frame.stalled && !frame.bumpers.any()) {
    stalled_since_.reset();
    return false;
  }
  if (!stalled_since_) stalled_since_ = frame.time;
  return frame.time - *stalled_since_ > options_.stall_timeout;
}

robot::Velocity Controller::clamp(robot::Velocity v) const {
  auto within = [](double x, double limit) { return std::isfinite(x) ? std::clamp(x, -limit, limit) : 0.0; };
  return {within(v.linear, limits_.max_linear), within(v.angular, limits_.max_angular)};
}

double Controller::approach_speed(double remaining, double accel, double floor, double ceiling) const {
  double v = std::sqrt(2 * options_.braking * accel * std::max(0.0, remaining));
  return std::clamp(v, std::min(floor, ceiling), ceiling);
}

double Controller::turn_rate_toward(double error) const {
  double rate = approach_speed(std::abs(error), limits_.max_angular_accel, options_.min_turn_rate, limits_.max_angular);
  return std::copysign(rate, error);
}

}  // namespace spbd::control
