// A robot over ROS 1 (robot/ros/, built with SPBD_ROS): act() publishes
// geometry_msgs/Twist on cmd_vel, republished at 10 Hz while the command holds (drivers
// stop a robot whose commands go quiet); sense() gives the latest nav_msgs/Odometry,
// sensor_msgs/LaserScan, ground-truth pose and fiducials received; wait() sleeps in ROS
// time (/clock's when the robot is simulated). A command is republished only while its
// caller keeps commanding (act() within the last half second of wall time): a caller that
// hangs falls silent, and the driver's watchdog stops the robot. Zero velocity is
// published on stop(), on every end of playback and in the destructor. No ROS header is
// needed to use it; in a build without ROS, connect() says so.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "spbd/robot/robot.h"

namespace spbd::robot {

// The topics, relative to the robot's namespace. The defaults are stage_ros's (and
// `spbd ros serve`'s); presets name RosAria's and p2os's.
struct RosTopics {
  std::string cmd_vel = "cmd_vel";
  std::string odom = "odom";
  std::string scan = "base_scan";
  std::string ground_truth = "base_pose_ground_truth";  // "": none
  std::string fiducials = "fiducials";                  // spbd_msgs/FiducialArray; "": none
  // sensor_msgs/PointCloud as RosAria's: one point per transducer, in their order, in the
  // robot's frame (read when the description has sonars); "": none
  std::string sonar = "sonar";
  std::string bumpers = "bumpers";                      // spbd_msgs/Bumpers; "": none
  // "stage_ros" (the defaults, and spbd ros serve's sonar and bumpers), "rosaria"
  // (RosAria/cmd_vel, RosAria/pose, RosAria/sonar, scan) or "p2os" (cmd_vel, pose, scan);
  // nullopt for another name.
  static std::optional<RosTopics> preset(const std::string& name);
  // --ros-topics: a preset, then any topic renamed, "PRESET[,NAME=TOPIC...]" (NAME one of
  // cmd_vel, odom, scan, truth, fiducials, sonar, bumpers; an empty TOPIC: none), e.g.
  // "rosaria,scan=front/scan". nullopt, with `error` saying what it takes, when it is not.
  static std::optional<RosTopics> parse(const std::string& text, std::string& error);
};

struct RosRobotOptions {
  std::string ns;                 // "robot_0": its topics are robot_0/cmd_vel, ...; "": the node's own
  RosTopics topics;
  RobotDescription description;   // footprint, limits and sensors (a world's robot, or a Pioneer's)
  // Seconds of ROS time without odometry, laser (when the description has one) or a true
  // pose (once heard) before sense() says the data are stale.
  double stale_after = 0.5;
  double republish_hz = 10;       // cmd_vel while a command holds
  double connect_timeout = 5;     // wall seconds to wait for the master, then for the first data
  std::function<bool()> cancelled;  // polled while connecting (Ctrl-C); true: give up
};

class RosRobot final : public Robot {
 public:
  // Connects to the master at ROS_MASTER_URI; null, with `error` saying why (no master, no
  // odometry within the timeout), when it cannot.
  static std::unique_ptr<RosRobot> connect(const RosRobotOptions& options, std::string& error);
  ~RosRobot() override;

  const RobotDescription& description() const override;
  SensorFrame sense() override;
  void act(Velocity command) override;
  void wait(double seconds) override;
  void stop() override;

  // The latest frame, without taking new messages in (for display).
  SensorFrame latest() const;
  // ROS time now, seconds since the robot was connected.
  double time() const;
  std::string label() const;  // "ros:/robot_0"

  class Impl;

 private:
  explicit RosRobot(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Initialises roscpp in this process once (node `name`, anonymous, no SIGINT handler:
// spbd handles its signals itself); later calls do nothing. False, with `error`, when
// the master does not answer within `timeout` wall seconds.
bool ros_init_once(const std::string& name, double timeout, std::string& error,
                   const std::function<bool()>& cancelled = {});

}  // namespace spbd::robot
