// ROS messages as spbd's sensor data, for RosRobot (live) and BagRobot (a bag's): poses,
// laser scans (REP 117), sonars as RosAria publishes them, bumpers; and a frame's scans in
// the order of the robot's sensors, as the simulator gives them.
#pragma once

#include <geometry_msgs/Pose.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <spbd_msgs/Bumpers.h>

#include <optional>
#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::robot::ros_frames {

Pose2D pose_of(const geometry_msgs::Pose& p);

// The robot's first laser in its description (whose mount a scan's frame is), or null.
const SensorDescription* first_laser(const RobotDescription& d);

// A LaserScan as the laser's RangeScan: -Inf (nearer than range_min) is range_min; +Inf,
// NaN and readings outside [range_min, range_max] are "nothing hit", range_max.
RangeScan laser_scan_of(const sensor_msgs::LaserScan& m, const RobotDescription& d);

// RosAria's sonar: one point per transducer, in their order, in the robot's frame, where
// its echo came from (at its range when there was none). Transducer k's range is the
// point's distance from its mount; points beyond the description's sonars are left out.
std::vector<RangeScan> sonar_scans_of(const sensor_msgs::PointCloud& m, const RobotDescription& d);

Bumpers bumpers_of(const spbd_msgs::Bumpers& m);

// The laser's scan and the sonars' in the order of the description's sensors.
std::vector<RangeScan> scans_in_order(const RobotDescription& d, const std::optional<RangeScan>& laser,
                                      const std::vector<RangeScan>& sonars);

}  // namespace spbd::robot::ros_frames
