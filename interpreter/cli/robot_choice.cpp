// The --robot option, and the models and robot opened through the session's backends.
#include "cli/robot_choice.h"

#include "cli/signals.h"
#include "spbd/robot/ros_robot.h"

#include <iostream>
#include <numbers>

namespace spbd::cli {

std::optional<session::BackendOptions> backend_options(const std::string& command, const RobotWanted& w) {
  std::string error;
  std::optional<session::RobotChoice> choice = session::parse_robot_choice(w.robot, error);
  if (!choice) return std::cerr << "spbd " << command << ": " << error << "\n", std::nullopt;
  if (choice->kind == session::RobotChoice::Kind::Sim && w.world.empty())
    return std::cerr << "spbd " << command << ": --world is needed to simulate a robot (or --robot ros)\n", std::nullopt;
  session::BackendOptions o;
  o.robot = *choice;
  o.world = w.world;
  o.seed = w.seed;
  o.ros_topics = w.ros_topics;
  o.map_topic = w.map_topic;
  if (!o.map_topic.empty() && o.robot.kind == session::RobotChoice::Kind::Sim)
    return std::cerr << "spbd " << command << ": --map-topic is for a ROS robot (--robot ros); a simulated robot's map is its world's\n", std::nullopt;
  o.cancelled = [] { return stop_signal() != 0; };
  if (w.start.size() == 3) o.start = robot::Pose2D{w.start[0], w.start[1], w.start[2] * std::numbers::pi / 180};
  return o;
}

void add_robot_option(CLI::App* cmd, std::string& robot, std::string& topics, std::string& map_topic) {
  cmd->add_option("--robot", robot,
                  "sim (default: the world's first robot, simulated), ros (a ROS robot: cmd_vel, odom, base_scan "
                  "of the master at ROS_MASTER_URI) or ros:NAMESPACE (robot_0/cmd_vel, ...)");
  cmd->add_option("--ros-topics", topics,
                  "a ROS robot's topic names: stage_ros (default, as spbd ros serve: cmd_vel, odom, base_scan, ...), "
                  "rosaria (RosAria/cmd_vel, RosAria/pose, RosAria/sonar, scan) or p2os (cmd_vel, pose, scan), "
                  "then NAME=TOPIC to rename any (cmd_vel, odom, scan, truth, fiducials, sonar, bumpers): "
                  "rosaria,scan=front/scan")
      ->check([](const std::string& text) {
        std::string error;
        return robot::RosTopics::parse(text, error) ? std::string() : error;
      });
  cmd->add_option("--map-topic", map_topic,
                  "a ROS robot's map for goto from this topic (nav_msgs/OccupancyGrid, e.g. /map from map_server), "
                  "instead of --world's");
}

std::optional<perception::Perception> load_perception(const std::vector<std::string>& model_files) {
  perception::Options po;
  po.model_files = model_files;
  auto created = perception::Perception::create(po);
  for (const perception::ModelError& e : created.errors) std::cerr << e.text() << "\n";
  return std::move(created.perception);
}

std::unique_ptr<session::Backend> open_robot(const session::BackendOptions& o) {
  std::string said;
  std::unique_ptr<session::Backend> backend = session::open_backend(o, said);
  std::cerr << said;
  return backend;
}

std::unique_ptr<session::Session> open_session(const session::BackendOptions& o,
                                               const std::vector<std::string>& model_files) {
  session::Options so;
  so.robot = o.robot;
  so.ros_topics = o.ros_topics;
  so.map_topic = o.map_topic;
  so.world = o.world;
  so.start = o.start;
  so.model_files = model_files;
  so.seed = o.seed;
  session::Reply opened;
  std::unique_ptr<session::Session> s = session::Session::open(so, opened);
  std::cerr << opened.text;
  return s;
}

}  // namespace spbd::cli
