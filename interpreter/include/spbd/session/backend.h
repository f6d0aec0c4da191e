// A backend: the robot a session drives and what is known of its world: the map goto
// plans on, the things predicates may name, the robot's clock, and a world to draw
// when there is one. The simulator is one backend; a ROS robot (robot/ros/) another.
// Every front end (run, demo record, the REPL, the studio, the Lua module, an embedding
// program) opens its robot through open_backend(), so `--robot` means the same everywhere.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/demo/recorder.h"
#include "spbd/perception/perception.h"
#include "spbd/robot/robot.h"
#include "spbd/robot/ros_bag.h"
#include "spbd/world/occupancy_grid.h"
#include "spbd/world/world.h"

namespace spbd::world {
class Simulator;
}

namespace spbd::session {

// Which robot: "sim" (the world's first robot, simulated), "ros" (a ROS robot whose
// topics are cmd_vel, odom, base_scan, ...) or "ros:NAMESPACE" (robot_0/cmd_vel, ...).
struct RobotChoice {
  enum class Kind { Sim, Ros };
  Kind kind = Kind::Sim;
  std::string ros_namespace;  // "" or "robot_0"
  std::string text() const;   // as --robot takes it
};
// `text` as --robot takes it; nullopt, with `error` saying what it takes, when it is none of them.
std::optional<RobotChoice> parse_robot_choice(const std::string& text, std::string& error);

struct BackendOptions {
  RobotChoice robot;
  // The world: the one simulated (sim); the room a ROS robot is in, for its map and the
  // things in it (ros; optional, "": no map, straight lines only, no named things).
  std::string world;
  std::optional<robot::Pose2D> start;  // sim, on a map: where the robot starts
  uint64_t seed = 1;                   // all the simulator's randomness
  // ros: seconds without odometry or laser data before playback stops (and the robot with it)
  double sensor_timeout = 0.5;
  std::string ros_topics = "stage_ros";  // ros: the topics' names, a robot::RosTopics preset
  std::string map_topic;               // ros: the planner's map from this topic ("/map"), not the world's
  std::function<bool()> cancelled;     // polled while connecting to a robot (Ctrl-C): true gives up
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual robot::Robot& robot() = 0;
  const robot::RobotDescription& description() { return robot().description(); }
  // What goto plans on; null: no map, commands go in straight lines.
  virtual const world::OccupancyGrid* map() const = 0;
  // The things predicates may name (perception/world_objects.h).
  virtual const std::vector<perception::WorldObject>& objects() const = 0;
  // The robot's clock, seconds: the simulator's steps, a ROS robot's time since opened.
  virtual double time() const = 0;
  // Whether that clock goes on by itself (a ROS robot's, real or served), so that a front
  // end that keeps robot time to the wall clock must not wait for it: the robot would
  // drive on meanwhile. The simulator's goes on only as it is stepped.
  virtual bool keeps_time() const { return false; }
  // Where the robot is, for the trail, the prompt and the page: its true pose where the
  // backend knows it, else its odometry.
  virtual robot::Pose2D pose() const = 0;
  // What the robot senses now, for display (the page's laser): no side effects.
  virtual robot::SensorFrame frame() const = 0;
  // The world to draw (floorplan, objects); null: none was given.
  virtual const world::World* world() const = 0;
  // Object `index` of world() now (a moving one where it has got to).
  virtual robot::Pose2D object_pose(size_t index) const = 0;
  // Puts the robot at `pose` at once, standing still (a simulated one; its odometry goes
  // on); "" when done, else why not (a real robot cannot be carried by software).
  virtual std::string place(const robot::Pose2D& pose) {
    (void)pose;
    return "the robot is " + label() + ": only a simulated robot can be placed (carry it there)";
  }
  // The whole world back as its file starts it (Simulator::reset_world); "" when done,
  // else why not (a real room cannot be put back by software).
  virtual std::string reset_world() { return "the robot is " + label() + ": only a simulated world can be reset"; }
  // Where the robot starts in its world, if this backend knows.
  virtual std::optional<robot::Pose2D> start() const { return std::nullopt; }
  // The simulator, when this backend is one: the overhead view is drawn from it.
  virtual const world::Simulator* simulator() const { return nullptr; }
  // "sim" or "ros:/robot_0": for messages and recordings.
  virtual std::string label() const = 0;
};

// The simulated first robot of `world` (loaded and checked), with `seed`.
std::unique_ptr<Backend> simulated_backend(world::World world, uint64_t seed);

// The backend `options` ask for; null, with `error` (world diagnostics with
// file:line:col, a ROS master that does not answer, ...), when it cannot be opened.
std::unique_ptr<Backend> open_backend(const BackendOptions& options, std::string& error);

// Whether this build has the ROS backend (CMake's SPBD_ROS).
bool has_ros();

// A demonstration recorded on a ROS robot and kept in a bag (`demo record --rosbag`): the
// bag's robot as a backend (its frames the bag's own sensor data; the room's map and
// things from `world`, optional), and the velocities it was commanded, as a velocity log
// whose text the recording keeps.
struct BagDemonstration {
  std::unique_ptr<Backend> backend;
  demo::VelocityLog commands;
  double duration = 0;  // seconds of the bag from its first odometry
};
std::optional<BagDemonstration> open_bag(const std::string& path, const robot::BagTopics& topics,
                                         const std::string& world, std::string& error);

}  // namespace spbd::session
