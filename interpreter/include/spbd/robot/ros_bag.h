// A demonstration recorded on a ROS robot, read back from its bag (robot/ros/, built with
// SPBD_ROS; rosbag's storage API, no master needed): a BagRobot whose frames are the bag's
// own sensor data at the time it has got to (odometry, laser, sonars, bumpers, true pose, fiducials: real
// data, not simulated again), and the velocities the robot was commanded (cmd_vel), which
// drive the recorder as a velocity log would. Times are the bag's record times, in seconds
// since its first odometry.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::robot {

// The bag's topics, with or without their leading '/'; "" for one the bag has not.
struct BagTopics {
  std::string cmd_vel = "/cmd_vel";
  std::string odom = "/odom";
  std::string scan = "/base_scan";
  std::string ground_truth = "/base_pose_ground_truth";
  std::string fiducials = "/fiducials";
  std::string sonar = "/sonar";      // sensor_msgs/PointCloud, as RosAria's
  std::string bumpers = "/bumpers";  // spbd_msgs/Bumpers
};

struct BagCommand {
  double time = 0;  // seconds since the bag's first odometry
  Velocity velocity;
};

class BagRobot final : public Robot {
 public:
  // Reads `path`; null, with `error` naming the file and what is wrong (not a bag, no
  // messages on the odometry or cmd_vel topic: the topics it has are listed), if it cannot.
  static std::unique_ptr<BagRobot> open(const std::string& path, const BagTopics& topics, RobotDescription description,
                                        std::string& error);
  ~BagRobot() override;

  const RobotDescription& description() const override;
  SensorFrame sense() override;
  void act(Velocity command) override;  // the bag's robot went as it was commanded then: nothing to do
  void wait(double seconds) override;   // the bag's time goes on

  SensorFrame latest() const;  // what sense() gives, without a caller that may change it
  const std::vector<BagCommand>& commands() const;
  double duration() const;  // seconds from the first odometry to the bag's last message
  double time() const;

  class Impl;

 private:
  explicit BagRobot(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace spbd::robot
