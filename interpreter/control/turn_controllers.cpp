// turn_to(a) and turn_by(a): turning in place, slowing as the target angle nears.
#include <cmath>

#include "control/describe.h"
#include "control/geometry.h"
#include "spbd/control/controller.h"

namespace spbd::control {

TurnToController::TurnToController(double heading, const robot::MotionLimits& limits, const TurnOptions& options)
    : Controller(limits, options.common), heading_(heading), options_(options) {}

std::string TurnToController::describe() const { return "turn_to(" + format_degrees(heading_) + ")"; }

std::optional<std::string> TurnToController::begin(const Pose2D&, const robot::SensorFrame&) { return std::nullopt; }

// The error is wrapped every tick, so the robot always turns the shorter way, and an
// overshoot is turned back.
TickResult TurnToController::steer(const Pose2D& pose, const robot::SensorFrame&) {
  double error = wrap_angle(heading_ - pose.yaw);
  if (std::abs(error) <= options_.tolerance) return done();
  return running({0, turn_rate_toward(error)});
}

TurnByController::TurnByController(double angle, const robot::MotionLimits& limits, const TurnOptions& options)
    : Controller(limits, options.common), angle_(angle), options_(options) {}

std::string TurnByController::describe() const { return "turn_by(" + format_degrees(angle_) + ")"; }

std::optional<std::string> TurnByController::begin(const Pose2D& pose, const robot::SensorFrame&) {
  turned_ = 0;
  last_yaw_ = pose.yaw;
  return std::nullopt;
}

// The angle turned is summed tick by tick (each step is far less than half a turn), so
// that it is not wrapped: 270 degrees is 270 degrees, not -90.
TickResult TurnByController::steer(const Pose2D& pose, const robot::SensorFrame&) {
  turned_ += wrap_angle(pose.yaw - last_yaw_);
  last_yaw_ = pose.yaw;
  double error = angle_ - turned_;
  if (std::abs(error) <= options_.tolerance) return done();
  return running({0, turn_rate_toward(error)});
}

}  // namespace spbd::control
