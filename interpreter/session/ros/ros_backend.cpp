// The ROS backend (built with SPBD_ROS): a RosRobot, and what the room given with --world
// says of its map and its things. The robot's description (footprint, limits, sensor
// mounts) is its ROS parameters' (NAMESPACE/spbd_robot), else that of the world's robot of
// the same number (robot_1: the second), or its first; with neither, a Pioneer 2-DX's.
// With --map-topic, the map is the topic's.
#include <charconv>
#include <cstdio>
#include <type_traits>

#include "session/backend_impl.h"
#include "spbd/perception/world_objects.h"
#include "spbd/robot/ros_bag.h"
#include "spbd/robot/ros_description.h"
#include "spbd/robot/ros_robot.h"
#include "spbd/world/loader.h"
#include "spbd/world/ros_map_topic.h"

namespace spbd::session {

namespace {

// A robot that is not simulated (a ROS robot, a bag's), in a room that a world file
// describes, or none: the map and things are the file's, and a real room's things are
// where the file puts them (moving ones are not tracked). `map`, when given, is the
// planner's instead of the file's.
template <typename RobotKind>
class RoomBackend final : public Backend {
 public:
  RoomBackend(std::unique_ptr<RobotKind> r, std::optional<world::World> w, std::string label,
              std::optional<world::OccupancyGrid> map = std::nullopt)
      : robot_(std::move(r)), world_(std::move(w)), label_(std::move(label)), has_map_(world_ || map) {
    if (map) map_ = std::move(*map);
    if (!world_) return;
    if (!map) map_ = world::map_of(*world_);
    objects_ = perception::objects_of(*world_);
  }

  robot::Robot& robot() override { return *robot_; }
  const world::OccupancyGrid* map() const override { return has_map_ ? &map_ : nullptr; }
  const std::vector<perception::WorldObject>& objects() const override { return objects_; }
  double time() const override { return robot_->time(); }
  bool keeps_time() const override { return std::is_same_v<RobotKind, robot::RosRobot>; }  // a bag's waits for us
  robot::Pose2D pose() const override {
    robot::SensorFrame f = robot_->latest();
    return f.true_pose.value_or(f.odometry);
  }
  robot::SensorFrame frame() const override { return robot_->latest(); }
  const world::World* world() const override { return world_ ? &*world_ : nullptr; }
  robot::Pose2D object_pose(size_t index) const override {
    return world_ && index < world_->objects.size() ? world_->objects[index].pose : robot::Pose2D{};
  }
  std::string label() const override { return label_; }

 private:
  std::unique_ptr<RobotKind> robot_;
  std::optional<world::World> world_;
  world::OccupancyGrid map_;
  std::vector<perception::WorldObject> objects_;
  std::string label_;
  bool has_map_ = false;
};

// "robot_3" -> 3: the stage_ros name of the world's fourth robot.
std::optional<size_t> robot_number(const std::string& ns) {
  size_t slash = ns.find_last_of('/');
  std::string last = slash == std::string::npos ? ns : ns.substr(slash + 1);
  if (last.rfind("robot_", 0) != 0 || last.size() == 6) return std::nullopt;
  size_t n = 0;
  auto [end, error] = std::from_chars(last.data() + 6, last.data() + last.size(), n);
  if (error != std::errc() || end != last.data() + last.size()) return std::nullopt;
  return n;
}

// A Pioneer 2-DX as Stage's pioneer.inc describes it, for a robot of no world.
robot::RobotDescription pioneer() {
  robot::RobotDescription d;
  d.name = "pioneer";
  d.footprint = {{0.23, 0.19}, {-0.23, 0.19}, {-0.23, -0.19}, {0.23, -0.19}};
  d.radius = 0.2987;
  robot::SensorDescription laser;
  laser.name = "laser";
  laser.range_max = 8;
  laser.fov = 3.14159265358979;
  laser.samples = 180;
  d.sensors.push_back(laser);
  return d;
}

// The velocity log of a bag's commands: "t linear angular" lines, as --velocity-log takes.
demo::VelocityLog log_of(const std::vector<robot::BagCommand>& commands) {
  demo::VelocityLog log;
  log.text = "# cmd_vel of a ROS bag: seconds since its first odometry, m/s, rad/s\n";
  char line[96];
  for (const robot::BagCommand& c : commands) {
    log.samples.push_back({c.time, c.velocity});
    std::snprintf(line, sizeof line, "%.3f %.4f %.4f\n", c.time, c.velocity.linear, c.velocity.angular);
    log.text += line;
  }
  return log;
}

// The robot's description: its ROS parameters' (NAMESPACE/spbd_robot), else that of the
// world's robot of its number, else a Pioneer 2-DX's; nullopt, with `error`, when the
// parameters are there but wrong.
std::optional<robot::RobotDescription> description_for(const std::string& ns, const std::optional<world::World>& w,
                                                       std::string& error) {
  if (auto d = robot::description_from_params(ns, error)) return d;
  if (!error.empty()) return std::nullopt;
  if (!w || w->robots.empty()) return pioneer();
  size_t k = robot_number(ns).value_or(0);
  return w->robots.at(k < w->robots.size() ? k : 0).description;
}

}  // namespace

bool has_ros() { return true; }

std::optional<BagDemonstration> open_bag(const std::string& path, const robot::BagTopics& topics,
                                         const std::string& world, std::string& error) {
  std::optional<world::World> w;
  BackendOptions o;
  o.world = world;
  if (!world.empty() && !(w = load_backend_world(o, error))) return std::nullopt;
  robot::RobotDescription d = w && !w->robots.empty() ? w->robots.front().description : pioneer();
  std::string why;
  std::unique_ptr<robot::BagRobot> r = robot::BagRobot::open(path, topics, d, why);
  if (!r) return error += why + "\n", std::nullopt;
  BagDemonstration b;
  b.commands = log_of(r->commands());
  b.duration = r->duration();
  b.backend = std::make_unique<RoomBackend<robot::BagRobot>>(std::move(r), std::move(w), "rosbag");
  return b;
}

std::unique_ptr<Backend> open_ros_backend(const BackendOptions& o, std::string& error) {
  std::optional<world::World> w;
  if (!o.world.empty()) {
    w = load_backend_world(o, error);
    if (!w) return nullptr;
  }
  robot::RosRobotOptions ro;
  ro.ns = o.robot.ros_namespace;
  ro.stale_after = o.sensor_timeout;
  ro.cancelled = o.cancelled;
  std::string why;
  std::optional<robot::RosTopics> topics = robot::RosTopics::parse(o.ros_topics, why);
  if (!topics) return error += why + "\n", nullptr;
  ro.topics = *topics;
  if (!robot::ros_init_once("spbd", ro.connect_timeout, why, o.cancelled))
    return error += "--robot " + o.robot.text() + ": " + why + "\n", nullptr;
  std::optional<robot::RobotDescription> described = description_for(ro.ns, w, why);
  if (!described) return error += "--robot " + o.robot.text() + ": " + why + "\n", nullptr;
  ro.description = std::move(*described);
  std::optional<world::OccupancyGrid> map;
  if (!o.map_topic.empty()) {
    map = world::map_from_topic(o.map_topic, ro.connect_timeout, why, o.cancelled);
    if (!map) return error += "--map-topic " + o.map_topic + ": " + why + "\n", nullptr;
  }
  std::unique_ptr<robot::RosRobot> r = robot::RosRobot::connect(ro, why);
  if (!r) return error += "--robot " + o.robot.text() + ": " + why + "\n", nullptr;
  std::string label = r->label();
  return std::make_unique<RoomBackend<robot::RosRobot>>(std::move(r), std::move(w), label, std::move(map));
}

}  // namespace spbd::session
