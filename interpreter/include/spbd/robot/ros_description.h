// A ROS robot's description (robot/ros/, built with SPBD_ROS) from ROS parameters: its
// footprint, limits and sensors under NAMESPACE/spbd_robot, as a launch file sets them or
// `rosparam load robot.yaml /spbd_robot` loads them from a small YAML file (ROS's own YAML
// reader; docs/ros.md shows one):
//
//   footprint: [[0.23, 0.19], [-0.23, 0.19], [-0.23, -0.19], [0.23, -0.19]]  # metres, required
//   limits: {max_linear: 0.5, max_angular: 100, max_linear_accel: 1, max_angular_accel: 200}  # degrees
//   laser: {mount: [0.03, 0, 0], range: [0, 8], fov: 180, samples: 181}       # mount: x, y, degrees
//   sonars: {range: [0, 5], fov: 15, mounts: [[0.075, 0.13, 90], [0.115, 0.115, 50]]}
//   fiducial: {mount: [0, 0, 0], range: [0, 8], fov: 180, id_range: 5}
//
// Only the footprint is required; a missing limit keeps spbd's default, a missing sensor
// is one the robot has not. A key of the wrong kind is an error that names the parameter
// and says what it takes.
#pragma once

#include <optional>
#include <string>

#include "spbd/robot/robot.h"

namespace spbd::robot {

// The description under `ns`/spbd_robot of the master at ROS_MASTER_URI (roscpp started:
// ros_init_once). nullopt with `error` empty when there is no such parameter; nullopt
// with `error` saying which parameter is wrong and how, when it cannot be read.
std::optional<RobotDescription> description_from_params(const std::string& ns, std::string& error);

}  // namespace spbd::robot
