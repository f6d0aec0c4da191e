// BagRobot: a bag read once, whole, into time-ordered frames of each kind; sense() gives
// the latest of each at or before the time reached.
#include "spbd/robot/ros_bag.h"

#include "robot/ros/ros_frames.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <spbd_msgs/Bumpers.h>
#include <spbd_msgs/FiducialArray.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

namespace spbd::robot {

namespace {

using ros_frames::pose_of;

std::string rooted(const std::string& topic) { return topic.empty() || topic[0] == '/' ? topic : "/" + topic; }

template <typename T>
struct Timed {
  double time = 0;  // record time, seconds (made relative once the first odometry is known)
  T value;
};

// The latest of `series` at or before `t`.
template <typename T>
const T* latest(const std::vector<Timed<T>>& series, double t) {
  auto after = std::upper_bound(series.begin(), series.end(), t + 1e-9,
                                [](double at, const Timed<T>& e) { return at < e.time; });
  return after == series.begin() ? nullptr : &std::prev(after)->value;
}

}  // namespace

class BagRobot::Impl {
 public:
  RobotDescription description;
  std::vector<Timed<nav_msgs::Odometry>> odom, truth;
  std::vector<Timed<RangeScan>> scans;
  std::vector<Timed<std::vector<RangeScan>>> sonars;
  std::vector<Timed<spbd_msgs::Bumpers>> bumpers;
  std::vector<Timed<std::vector<FiducialDetection>>> fiducials;
  std::vector<BagCommand> commands;
  double end = 0, now = 0;

  // Reads the bag's messages of the topics; what a topic holds of another type is an error.
  std::optional<std::string> read(rosbag::Bag& bag, const BagTopics& t) {
    std::map<std::string, int> kinds{{rooted(t.cmd_vel), 0}, {rooted(t.odom), 1}, {rooted(t.scan), 2},
                                     {rooted(t.ground_truth), 3}, {rooted(t.fiducials), 4}, {rooted(t.sonar), 5},
                                     {rooted(t.bumpers), 6}};
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) {
      auto kind = kinds.find(rooted(m.getTopic()));
      if (kind == kinds.end() || kind->first.empty()) continue;
      double at = m.getTime().toSec();
      end = std::max(end, at);
      if (auto bad = take(kind->second, m, at)) return *bad;
    }
    return std::nullopt;
  }

  std::optional<std::string> take(int kind, const rosbag::MessageInstance& m, double at) {
    std::string wrong = m.getTopic() + " holds " + m.getDataType() + ", not ";
    switch (kind) {
      case 0:
        if (auto v = m.instantiate<geometry_msgs::Twist>()) return commands.push_back({at, {v->linear.x, v->angular.z}}), std::nullopt;
        return wrong + "geometry_msgs/Twist";
      case 1:
      case 3:
        if (auto o = m.instantiate<nav_msgs::Odometry>()) return (kind == 1 ? odom : truth).push_back({at, *o}), std::nullopt;
        return wrong + "nav_msgs/Odometry";
      case 2:
        if (auto s = m.instantiate<sensor_msgs::LaserScan>())
          return scans.push_back({at, ros_frames::laser_scan_of(*s, description)}), std::nullopt;
        return wrong + "sensor_msgs/LaserScan";
      case 5:
        if (auto p = m.instantiate<sensor_msgs::PointCloud>())
          return sonars.push_back({at, ros_frames::sonar_scans_of(*p, description)}), std::nullopt;
        return wrong + "sensor_msgs/PointCloud";
      case 6:
        if (auto b = m.instantiate<spbd_msgs::Bumpers>()) return bumpers.push_back({at, *b}), std::nullopt;
        return wrong + "spbd_msgs/Bumpers";
      default:
        if (auto f = m.instantiate<spbd_msgs::FiducialArray>()) {
          std::vector<FiducialDetection> seen;
          for (const auto& d : f->fiducials) seen.push_back({d.id, d.range, d.bearing});
          return fiducials.push_back({at, std::move(seen)}), std::nullopt;
        }
        return wrong + "spbd_msgs/FiducialArray";
    }
  }

  // Times from the first odometry on; commands before it are dropped.
  void rebase() {
    double t0 = odom.front().time;
    auto shift = [t0](auto& series) {
      for (auto& e : series) e.time -= t0;
    };
    shift(odom), shift(truth), shift(scans), shift(sonars), shift(bumpers), shift(fiducials), shift(commands);
    std::erase_if(commands, [](const BagCommand& c) { return c.time < 0; });
    end -= t0;
  }
};

std::unique_ptr<BagRobot> BagRobot::open(const std::string& path, const BagTopics& topics, RobotDescription description,
                                         std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->description = std::move(description);
  std::set<std::string> present;
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    for (const rosbag::ConnectionInfo* c : rosbag::View(bag).getConnections()) present.insert(c->topic);
    if (auto bad = impl->read(bag, topics)) return error = path + ": " + *bad, nullptr;
  } catch (const std::exception& e) {
    return error = path + ": not a ROS bag that can be read (" + e.what() + ")", nullptr;
  }
  std::string there;
  for (const std::string& t : present) there += (there.empty() ? "" : ", ") + t;
  auto none = [&](const std::string& what, const std::string& topic) {
    return path + ": no " + what + " on " + rooted(topic) + " (the bag has " + (there.empty() ? "no topics" : there) +
           "; --" + (what == "odometry" ? "odom" : "cmd-vel") + " names another)";
  };
  if (impl->odom.empty()) return error = none("odometry", topics.odom), nullptr;
  if (impl->commands.empty()) return error = none("velocity commands", topics.cmd_vel), nullptr;
  impl->rebase();
  return std::unique_ptr<BagRobot>(new BagRobot(std::move(impl)));
}

BagRobot::BagRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BagRobot::~BagRobot() = default;

const RobotDescription& BagRobot::description() const { return impl_->description; }

SensorFrame BagRobot::sense() { return latest(); }

SensorFrame BagRobot::latest() const {
  const Impl& b = *impl_;
  SensorFrame f;
  f.time = b.now;
  if (const auto* o = robot::latest(b.odom, b.now)) {
    f.odometry = pose_of(o->pose.pose);
    f.velocity = {o->twist.twist.linear.x, o->twist.twist.angular.z};
  }
  if (const auto* t = robot::latest(b.truth, b.now)) f.true_pose = pose_of(t->pose.pose);
  const RangeScan* laser = robot::latest(b.scans, b.now);
  const std::vector<RangeScan>* sonars = robot::latest(b.sonars, b.now);
  f.scans = ros_frames::scans_in_order(b.description, laser ? std::optional<RangeScan>(*laser) : std::nullopt,
                                       sonars ? *sonars : std::vector<RangeScan>{});
  if (const auto* m = robot::latest(b.bumpers, b.now)) f.bumpers = ros_frames::bumpers_of(*m), f.stalled = m->stalled != 0;
  if (const auto* d = robot::latest(b.fiducials, b.now)) f.fiducials = *d;
  return f;
}

void BagRobot::act(Velocity) {}
void BagRobot::wait(double seconds) { impl_->now += seconds; }
const std::vector<BagCommand>& BagRobot::commands() const { return impl_->commands; }
double BagRobot::duration() const { return impl_->end; }
double BagRobot::time() const { return impl_->now; }

}  // namespace spbd::robot
