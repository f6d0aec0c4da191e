// A robot for the semantics tests: exact kinematics (it goes at the velocity commanded,
// no acceleration limits, no noise) in a room with one wall, x = 3, and a target
// carrying fiducial 3 at (2, 2). Its laser has three beams (straight ahead and 30
// degrees either side); its fiducial finder sees 180 degrees, 5 m. Its front bumper
// presses when its front touches the wall, and it cannot go through. Small enough that
// a trace is easy to check by hand.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "spbd/robot/robot.h"

namespace spbd::runtime::testing {

class FakeRobot : public robot::Robot {
 public:
  static constexpr double kWall = 3.0;
  static constexpr double kReach = 0.25;  // the box robot's front and back; 0.2 to the sides

  explicit FakeRobot(robot::Pose2D start = {0, 0, 0}) : pose_(start) {
    description_.name = "fake";
    description_.footprint = {{0.25, 0.2}, {-0.25, 0.2}, {-0.25, -0.2}, {0.25, -0.2}};
    description_.radius = std::hypot(0.25, 0.2);
    description_.limits = {0.5, 1.0, 10.0, 10.0};
  }

  const robot::RobotDescription& description() const override { return description_; }
  robot::SensorFrame sense() override {
    robot::SensorFrame f;
    f.time = time_;
    f.odometry = pose_;
    f.true_pose = pose_;
    f.velocity = velocity_;
    f.stalled = stalled_;
    f.bumpers.front = pose_.x + kReach >= kWall - 1e-6;
    f.scans.push_back(laser());
    double dx = kTarget.x - pose_.x, dy = kTarget.y - pose_.y;
    double bearing = std::remainder(std::atan2(dy, dx) - pose_.yaw, 2 * std::numbers::pi);
    if (std::abs(bearing) <= std::numbers::pi / 2 && std::hypot(dx, dy) <= 5) f.fiducials.push_back({3, std::hypot(dx, dy), bearing});
    return f;
  }
  void act(robot::Velocity v) override {
    velocity_ = v;
    ++commands_;
    if (v.linear == 0 && v.angular == 0) ++stops_;
  }
  void wait(double seconds) override {
    double yaw = pose_.yaw + velocity_.angular * seconds;
    double x = pose_.x + velocity_.linear * seconds * std::cos(pose_.yaw);
    stalled_ = x + kReach > kWall;
    pose_.x = stalled_ ? kWall - kReach : x;  // it stops where it touches the wall
    pose_.y += stalled_ ? 0 : velocity_.linear * seconds * std::sin(pose_.yaw);
    pose_.yaw = yaw;
    time_ += seconds;
  }

  void set_motor_speeds(robot::MotorSpeeds speeds) { description_.motor_speeds = speeds; }
  robot::Pose2D pose() const { return pose_; }
  robot::Velocity velocity() const { return velocity_; }
  int stops() const { return stops_; }

 private:
  static constexpr robot::Point2D kTarget{2, 2};

  robot::RangeScan laser() const {
    robot::RangeScan s;
    s.sensor = "laser";
    s.angle_min = -std::numbers::pi / 6;
    s.angle_increment = std::numbers::pi / 6;
    s.range_max = 8;
    for (int i = 0; i < 3; ++i) {
      double a = pose_.yaw + s.angle_min + i * s.angle_increment;
      double r = std::cos(a) > 1e-9 ? (kWall - pose_.x) / std::cos(a) : 8.0;
      s.ranges.push_back(static_cast<float>(std::clamp(r, 0.0, 8.0)));
    }
    return s;
  }

  robot::RobotDescription description_;
  robot::Pose2D pose_;
  robot::Velocity velocity_;
  double time_ = 0;
  bool stalled_ = false;
  int commands_ = 0, stops_ = 0;
};

}  // namespace spbd::runtime::testing
