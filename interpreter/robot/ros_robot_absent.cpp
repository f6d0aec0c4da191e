// RosRobot when spbd is built without ROS (robot/ros/ has the real one): connecting says so.
#include "spbd/robot/ros_robot.h"

#ifndef SPBD_WITH_ROS
#include <cstdlib>

namespace spbd::robot {

class RosRobot::Impl {};

namespace {
constexpr const char* kNoRos =
    "this spbd was built without ROS (configure with -DSPBD_ROS=ON, with Debian's ROS packages: ./setup.sh installs "
    "them)";
}

bool ros_init_once(const std::string&, double, std::string& error, const std::function<bool()>&) {
  error = kNoRos;
  return false;
}

std::unique_ptr<RosRobot> RosRobot::connect(const RosRobotOptions&, std::string& error) {
  error = kNoRos;
  return nullptr;
}

// Never made without ROS: connect() gives none.
RosRobot::RosRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RosRobot::~RosRobot() = default;
const RobotDescription& RosRobot::description() const { std::abort(); }
SensorFrame RosRobot::sense() { std::abort(); }
SensorFrame RosRobot::latest() const { std::abort(); }
void RosRobot::act(Velocity) { std::abort(); }
void RosRobot::wait(double) { std::abort(); }
void RosRobot::stop() {}
double RosRobot::time() const { std::abort(); }
std::string RosRobot::label() const { return "ros"; }

}  // namespace spbd::robot
#endif
