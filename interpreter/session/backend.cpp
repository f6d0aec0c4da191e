// The backends: the simulated robot of a world, and the choice among backends that every
// front end's --robot makes (the ROS one is in ros_backend.cpp, built with SPBD_ROS).
#include "spbd/session/backend.h"

#include <cctype>

#include "session/backend_impl.h"
#include "spbd/perception/world_objects.h"
#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace spbd::session {

namespace {

class SimulatedBackend final : public Backend {
 public:
  SimulatedBackend(world::World w, uint64_t seed)
      : sim_(std::move(w), seed), map_(world::map_of(sim_.world())), objects_(perception::objects_of(sim_.world())) {}

  robot::Robot& robot() override { return sim_.robot(0); }
  const world::OccupancyGrid* map() const override { return &map_; }
  const std::vector<perception::WorldObject>& objects() const override { return objects_; }
  double time() const override { return sim_.time(); }
  robot::Pose2D pose() const override { return sim_.true_pose(0); }
  robot::SensorFrame frame() const override { return sim_.frame(0); }
  const world::World* world() const override { return &sim_.world(); }
  robot::Pose2D object_pose(size_t index) const override { return sim_.object_pose(index); }
  const world::Simulator* simulator() const override { return &sim_; }
  std::string label() const override { return "sim"; }
  std::string place(const robot::Pose2D& pose) override {
    sim_.place_robot(0, pose);
    return "";
  }
  std::string reset_world() override {
    sim_.reset_world();
    return "";
  }
  std::optional<robot::Pose2D> start() const override { return sim_.world().robots.at(0).start; }

 private:
  world::Simulator sim_;
  world::OccupancyGrid map_;
  std::vector<perception::WorldObject> objects_;
};

}  // namespace

std::string RobotChoice::text() const {
  if (kind == Kind::Sim) return "sim";
  return ros_namespace.empty() ? "ros" : "ros:" + ros_namespace;
}

std::optional<RobotChoice> parse_robot_choice(const std::string& text, std::string& error) {
  RobotChoice c;
  if (text == "sim") return c;
  if (text == "ros" || text.rfind("ros:", 0) == 0) {
    c.kind = RobotChoice::Kind::Ros;
    c.ros_namespace = text.size() > 4 ? text.substr(4) : "";
    while (!c.ros_namespace.empty() && c.ros_namespace.back() == '/') c.ros_namespace.pop_back();
    if (auto bad = bad_ros_namespace(c.ros_namespace)) return error = *bad, std::nullopt;
    return c;
  }
  error = "--robot takes sim, ros or ros:NAMESPACE (as ros:robot_0), not '" + text + "'";
  return std::nullopt;
}

std::optional<std::string> bad_ros_namespace(const std::string& ns) {
  // ROS names (ros::names::validate): each part begins with a letter, then letters,
  // digits and '_'; parts are joined by '/'.
  bool part_begins = true;
  for (char c : ns) {
    bool letter = std::isalpha(static_cast<unsigned char>(c));
    bool ok = c == '/' || letter || (!part_begins && (c == '_' || std::isdigit(static_cast<unsigned char>(c))));
    if (!ok) return "'" + ns + "' is not a ROS namespace: letters, digits, _ and /, each part beginning with a letter";
    part_begins = c == '/';
  }
  return std::nullopt;
}

std::unique_ptr<Backend> simulated_backend(world::World w, uint64_t seed) {
  return std::make_unique<SimulatedBackend>(std::move(w), seed);
}

std::optional<world::World> load_backend_world(const BackendOptions& o, std::string& error) {
  world::WorldDiagnostics ds;
  world::LoadOptions load;
  load.start = o.start;
  std::optional<world::World> w = world::load_world(o.world, load, ds);
  error = ds.render();
  return w;
}

std::unique_ptr<Backend> open_backend(const BackendOptions& o, std::string& error) {
  if (o.robot.kind == RobotChoice::Kind::Ros) return open_ros_backend(o, error);
  std::optional<world::World> w = load_backend_world(o, error);
  if (!w) return nullptr;
  if (w->robots.empty()) return error += o.world + ": the world has no robot\n", nullptr;
  return simulated_backend(std::move(*w), o.seed);
}

#ifndef SPBD_WITH_ROS
bool has_ros() { return false; }

std::optional<BagDemonstration> open_bag(const std::string&, const robot::BagTopics&, const std::string&,
                                         std::string& error) {
  error = "--rosbag: this spbd was built without ROS (configure with -DSPBD_ROS=ON, with Debian's ROS packages: "
          "./setup.sh installs them)\n";
  return std::nullopt;
}

std::unique_ptr<Backend> open_ros_backend(const BackendOptions&, std::string& error) {
  error = "--robot " + std::string("ros") +
          ": this spbd was built without ROS (configure with -DSPBD_ROS=ON, with Debian's ROS packages: ./setup.sh "
          "installs them)\n";
  return nullptr;
}
#endif

}  // namespace spbd::session
