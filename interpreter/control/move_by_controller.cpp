// move_by(d): straight ahead or back along the starting heading, slowing for the end.
#include <cmath>

#include "control/describe.h"
#include "control/geometry.h"
#include "spbd/control/controller.h"

namespace spbd::control {

MoveByController::MoveByController(double distance, const robot::MotionLimits& limits, const MoveOptions& options)
    : Controller(limits, options.common), distance_(distance), options_(options) {}

std::string MoveByController::describe() const { return "move_by(" + format_number(distance_) + ")"; }

std::optional<std::string> MoveByController::begin(const Pose2D& pose, const robot::SensorFrame&) {
  origin_ = pose;
  moved_ = 0;
  return std::nullopt;
}

// Backing away from anything but a contact behind (or driving on from one behind) is
// the way out itself.
bool MoveByController::leaves(const robot::Bumpers& contact) const {
  return distance_ < 0 ? !contact.back : contact.back && !contact.front;
}

// Progress is measured along the starting heading, so that a sideways drift is not
// counted as distance; the heading is held by turning against any drift from it.
TickResult MoveByController::steer(const Pose2D& pose, const robot::SensorFrame&) {
  moved_ = (pose.x - origin_.x) * std::cos(origin_.yaw) + (pose.y - origin_.y) * std::sin(origin_.yaw);
  double error = distance_ - moved_;
  if (std::abs(error) <= options_.tolerance) return done();
  const ControllerOptions& c = options_.common;
  double speed = approach_speed(std::abs(error), limits().max_linear_accel, c.min_speed, limits().max_linear);
  double drift = wrap_angle(origin_.yaw - pose.yaw);
  return running({std::copysign(speed, error), options_.heading_gain * drift});
}

}  // namespace spbd::control
