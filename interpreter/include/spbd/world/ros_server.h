// The simulator as ROS robots (world/ros/, built with SPBD_ROS): `spbd ros serve`. Each
// robot as stage_ros offers it, so that ROS nodes, RViz and scripts made for Stage work
// unchanged: cmd_vel in; odom, base_pose_ground_truth, base_scan, sonar (a
// sensor_msgs/PointCloud as RosAria's), bumpers (spbd_msgs/Bumpers) and fiducials
// (spbd_msgs/FiducialArray) out; TF odom -> base_footprint -> base_link ->
// base_laser_link, and map -> odom as a perfect localiser would (the robot's true pose
// composed with its odometry's inverse); /clock, with /use_sim_time set; a latched /map as
// map_server publishes it; the /reset_positions service. With several robots, each in robot_N/
// (its frames robot_N/odom, ...), N its order in the world file.
#pragma once

#include <functional>
#include <string>

#include "spbd/world/simulator.h"

namespace spbd::world {

struct RosServeOptions {
  double rate = 1;         // simulated seconds per wall second; 0: as fast as it goes
  // Simulated seconds without cmd_vel before a robot is stopped (stage_ros's 0.2), and at
  // least 0.25 s of wall time, for clients that republish at 10 Hz while it runs faster.
  double watchdog = 0.2;
  double max_time = 0;     // simulated seconds, then it ends; 0: until stopped
  double connect_timeout = 5;  // wall seconds to wait for the master
  // Each step waits until every robot's client allows it (spbd_msgs/Lockstep on
  // robot_N/lockstep; spbd's RosRobot does so when /spbd/lockstep says), so that playback
  // over ROS ticks exactly as in process; cmd_vel and the watchdog are then not used.
  bool lockstep = false;
};

// Serves `sim` on the master at ROS_MASTER_URI until `stopping()` says so (polled every
// step), max_time passes, or the master goes; every robot is stopped at the end. False,
// with `error`, when there is no master or ROS is not built in.
bool serve_over_ros(Simulator& sim, const RosServeOptions& options, const std::function<bool()>& stopping,
                    std::string& error);

}  // namespace spbd::world
