// The simulated world: a static occupancy grid, objects (some moving), and robots.
// Built from a Stage worldfile or a ROS map (world/loader), or in code for tests.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::world {

using robot::Point2D;
using robot::Pose2D;

// An spbd extension of Stage models: an object that moves along waypoints.
struct Motion {
  std::vector<Point2D> waypoints;  // world coordinates
  double speed = 0.3;              // m/s
  bool repeat = true;              // loop, or stop at the last waypoint
  double start_after = 0;          // seconds of simulated time it stands still first
};

// A model that is not a robot: a box, a table, a target, an intruder.
struct WorldObject {
  std::string name;
  Pose2D pose;                                // of its origin
  std::vector<std::vector<Point2D>> shapes;   // polygons in the object's frame
  int fiducial_return = 0;                    // the id a fiducial finder reads (0: none)
  bool obstacle_return = true;                // robots collide with it
  bool ranger_return = true;                  // rangers see it
  std::string color = "black";
  std::optional<Motion> motion;
};

// Stage's odometry error: the fraction of each motion that dead reckoning gets wrong.
struct OdometryError {
  double x = 0.03, y = 0.03, yaw = 0.05;  // pioneer.inc: odom_error [0.03 0.03 0.00 0.05]
};

struct RobotSpec {
  robot::RobotDescription description;
  Pose2D start;
  OdometryError odometry_error;
  bool ground_truth = true;       // Stage's localization "gps": the true pose is reported
  int fiducial_return = 0;        // robots can carry markers too
  std::string color = "red";
};

struct World {
  std::string name;
  double step = 0.1;              // seconds per simulation step (Stage's interval_sim)
  unsigned threads = 1;           // threads that sense (Stage's `threads`; 1 as in Stage)
  // The widest vector lanes sensing may use, as far as the CPU has them: 8 (AVX-512), 4
  // (AVX2), or 1 (none). The readings are the same, bit for bit, whichever (for tests).
  unsigned max_lanes = 8;
  OccupancyGrid grid;             // floorplans and ROS maps, rasterised
  std::vector<WorldObject> objects;
  std::vector<RobotSpec> robots;
};

// What a map of the room shows, for planning: the floorplan, and every object that does
// not move and that robots bump into (walls built of models, pillars, crates). Moving
// objects are left off; they are for the robot's sensors to find.
OccupancyGrid map_of(const World& world);

// A Pioneer 3-DX as spbd simulates it by default: footprint, limits, a SICK LMS200
// (180 degrees, 180 samples, 8 m) and a fiducial finder.
robot::RobotDescription pioneer3dx(const std::string& name);

}  // namespace spbd::world
