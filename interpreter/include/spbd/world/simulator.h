// The simulator: steps a World at a fixed interval, deterministically from one seed.
// Each simulated robot is a robot::Robot (the fake robot of playback's tests).
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/world.h"

namespace spbd::world {

struct CollisionEvent {
  double time = 0;
  std::string robot;
  std::string with;  // "wall", an object's or another robot's name
  Pose2D pose;       // where the robot stopped
};

class Simulator {
 public:
  Simulator(World world, uint64_t seed);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Advances the world by one step (world().step seconds).
  void step();
  double time() const { return static_cast<double>(steps_) * world_.step; }
  uint64_t steps() const { return steps_; }
  const World& world() const { return world_; }

  size_t robot_count() const;
  robot::Robot& robot(size_t index);
  robot::Robot* find_robot(const std::string& name);
  Pose2D true_pose(size_t robot_index) const;
  // Where each object is now (moving objects move).
  Pose2D object_pose(size_t object_index) const;

  // What robot `index` senses now (the same frame its Robot::sense() gives).
  robot::SensorFrame frame(size_t index) const { return sense(index); }

  // Collisions since the start, in order.
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }

 private:
  class SimRobot;
  struct Body;
  void move_robot(size_t i);
  void move_object(size_t i);
  bool blocked(size_t robot_index, const std::vector<Point2D>& footprint, std::string& with,
               Point2D& contact) const;
  robot::SensorFrame sense(size_t robot_index) const;
  robot::RangeScan scan(size_t robot_index, const robot::SensorDescription& sensor) const;
  std::vector<robot::FiducialDetection> fiducials(size_t robot_index, const robot::SensorDescription& s) const;
  // The nearest hit along a ray: walls, objects, and the robots listed (all if null).
  double cast(size_t robot_index, Point2D from, double dx, double dy, double max_range, int skip_object,
              const std::vector<uint32_t>* robots = nullptr) const;
  std::vector<std::vector<uint32_t>> robots_in_beams(size_t self, Pose2D at, const robot::SensorDescription& s,
                                                     const robot::RangeScan& scan) const;
  double uniform();

  World world_;
  std::unique_ptr<struct RayCasterHolder> rays_;
  std::vector<std::unique_ptr<SimRobot>> robots_;
  std::vector<Body> bodies_;              // robots' moving state
  std::vector<std::vector<Point2D>> robot_shapes_;  // footprints in the world, this step
  std::vector<double> robot_radius_;      // of a circle about each robot's origin holding it
  std::vector<double> object_radius_;     // of a circle about each object's origin holding it
  std::vector<Pose2D> object_poses_;
  std::vector<size_t> object_next_waypoint_;
  std::vector<std::vector<std::vector<Point2D>>> object_shapes_;  // in the world, this step
  std::vector<CollisionEvent> collisions_;
  std::mt19937_64 rng_;
  uint64_t steps_ = 0;
};

}  // namespace spbd::world
