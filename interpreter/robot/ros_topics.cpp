// The names of a ROS robot's topics (spbd/robot/ros_robot.h): the drivers' presets and
// --ros-topics' renamings. No ROS here, so that a build without it reads them alike.
#include "spbd/robot/ros_robot.h"

#include <map>

namespace spbd::robot {

std::optional<RosTopics> RosTopics::preset(const std::string& name) {
  RosTopics t;
  if (name == "stage_ros") return t;
  if (name == "rosaria") {
    t.cmd_vel = "RosAria/cmd_vel", t.odom = "RosAria/pose", t.scan = "scan", t.ground_truth = "", t.fiducials = "";
    t.sonar = "RosAria/sonar", t.bumpers = "";  // its bumper_state is a message of its own
    return t;
  }
  if (name == "p2os") {
    t.cmd_vel = "cmd_vel", t.odom = "pose", t.scan = "scan", t.ground_truth = "", t.fiducials = "";
    t.sonar = "", t.bumpers = "";  // p2os_msgs of its own
    return t;
  }
  return std::nullopt;
}

std::optional<RosTopics> RosTopics::parse(const std::string& text, std::string& error) {
  const std::string takes = "--ros-topics takes a preset (stage_ros, rosaria or p2os), then NAME=TOPIC to rename any "
                            "of cmd_vel, odom, scan, truth, fiducials, sonar, bumpers (e.g. rosaria,scan=front/scan)";
  size_t comma = text.find(',');
  std::string name = text.substr(0, comma);
  std::optional<RosTopics> t = preset(name);
  if (!t) return error = takes + "; '" + name + "' is no preset", std::nullopt;
  std::map<std::string, std::string*> renamed{{"cmd_vel", &t->cmd_vel}, {"odom", &t->odom},   {"scan", &t->scan},
                                              {"truth", &t->ground_truth}, {"fiducials", &t->fiducials},
                                              {"sonar", &t->sonar},     {"bumpers", &t->bumpers}};
  while (comma != std::string::npos) {
    size_t next = text.find(',', comma + 1);
    std::string item = text.substr(comma + 1, next == std::string::npos ? std::string::npos : next - comma - 1);
    size_t eq = item.find('=');
    auto it = eq == std::string::npos ? renamed.end() : renamed.find(item.substr(0, eq));
    if (it == renamed.end()) return error = takes + "; not '" + item + "'", std::nullopt;
    std::string topic = item.substr(eq + 1);
    if (topic.find_first_of(" \t\n") != std::string::npos) return error = takes + "; '" + topic + "' is no topic", std::nullopt;
    *it->second = topic;
    comma = next;
  }
  return t;
}

}  // namespace spbd::robot
