// RosRobot: a Robot over roscpp. Messages arrive on a callback queue of the robot's own,
// taken in by sense() and wait() (so a frame is one consistent set); a thread of its own
// republishes the held command at 10 Hz, so that a playback busy planning does not let the
// driver's watchdog stop the robot, and a playback killed outright lets it.
#include "spbd/robot/ros_robot.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <spbd_msgs/FiducialArray.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace spbd::robot {

namespace {

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

Pose2D pose_of(const geometry_msgs::Pose& p) { return {p.position.x, p.position.y, yaw_of(p.orientation)}; }

// The mount of the robot's first laser in its description (the scan's frame on the robot).
Pose2D laser_mount(const RobotDescription& d) {
  for (const SensorDescription& s : d.sensors)
    if (s.kind == SensorDescription::Kind::Laser) return s.mount;
  return {};
}


}  // namespace

std::optional<RosTopics> RosTopics::preset(const std::string& name) {
  RosTopics t;
  if (name == "stage_ros") return t;
  if (name == "rosaria") {
    t.cmd_vel = "RosAria/cmd_vel", t.odom = "RosAria/pose", t.scan = "scan", t.ground_truth = "", t.fiducials = "";
    return t;
  }
  if (name == "p2os") {
    t.cmd_vel = "cmd_vel", t.odom = "pose", t.scan = "scan", t.ground_truth = "", t.fiducials = "";
    return t;
  }
  return std::nullopt;
}

bool ros_init_once(const std::string& name, double timeout, std::string& error) {
  static std::once_flag once;
  std::call_once(once, [&] {
    int argc = 0;
    ros::init(argc, nullptr, name,
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName | ros::init_options::NoRosout);
  });
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() > until) {
      error = "no ROS master answers at " + ros::master::getURI() + " (is roscore running? ROS_MASTER_URI says where)";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!ros::isStarted()) ros::start();
  return true;
}

class RosRobot::Impl {
 public:
  explicit Impl(const RosRobotOptions& o) : options(o), node(o.ns) {
    node.setCallbackQueue(&queue);
    ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    const RosTopics& t = o.topics;
    cmd_vel = node.advertise<geometry_msgs::Twist>(t.cmd_vel, 1);
    odom = node.subscribe(t.odom, 5, &Impl::on_odom, this, fast);
    if (!t.scan.empty()) scan = node.subscribe(t.scan, 2, &Impl::on_scan, this, fast);
    if (!t.ground_truth.empty()) truth = node.subscribe(t.ground_truth, 5, &Impl::on_truth, this, fast);
    if (!t.fiducials.empty()) fiducials = node.subscribe(t.fiducials, 2, &Impl::on_fiducials, this, fast);
    clock = node.subscribe("/clock", 10, &Impl::on_clock, this, fast);
    frame.scans.clear();
  }

  // ROS time: /clock's when one is published (a simulator's), else the wall clock's. Kept
  // here rather than by roscpp, which reads /use_sim_time once, at start, and so would keep
  // the wall clock's if spbd started before the simulator set it.
  ros::Time now() const {
    std::lock_guard lock(frame_mutex);
    return heard_clock ? clock_at : ros::Time::now();
  }
  void on_clock(const rosgraph_msgs::Clock::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    clock_at = m->clock;
    heard_clock = true;
  }

  void on_odom(const nav_msgs::Odometry::ConstPtr& m) {
    ros::Time at = m->header.stamp.isZero() ? now() : m->header.stamp;
    std::lock_guard lock(frame_mutex);
    odom_at = at;
    odom_wall = std::chrono::steady_clock::now();
    frame.odometry = pose_of(m->pose.pose);
    frame.velocity = {m->twist.twist.linear.x, m->twist.twist.angular.z};
    heard_odom = true;
  }
  void on_truth(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    frame.true_pose = pose_of(m->pose.pose);
  }

  // The first frame has odometry, and the true pose and the laser if they come within a
  // second of it: a frame without the true pose, then one with, would look like a jump.
  bool first_frame_whole() {
    std::lock_guard lock(frame_mutex);
    if (!heard_odom) return false;
    bool truth_due = !options.topics.ground_truth.empty() && !frame.true_pose;
    bool scan_due = !options.topics.scan.empty() && !heard_scan;
    return !(truth_due || scan_due) || std::chrono::steady_clock::now() - odom_wall > std::chrono::seconds(1);
  }
  void on_scan(const sensor_msgs::LaserScan::ConstPtr& m) {
    RangeScan s;
    s.sensor = "laser";
    s.mount = laser_mount(options.description);
    s.angle_min = m->angle_min;
    s.angle_increment = m->angle_increment;
    s.range_min = m->range_min;
    s.range_max = m->range_max;
    s.ranges.reserve(m->ranges.size());
    for (float r : m->ranges) s.ranges.push_back(std::isfinite(r) && r <= m->range_max ? r : m->range_max);
    ros::Time at = m->header.stamp.isZero() ? now() : m->header.stamp;
    std::lock_guard lock(frame_mutex);
    scan_at = at;
    heard_scan = true;
    frame.scans.assign(1, std::move(s));
  }
  void on_fiducials(const spbd_msgs::FiducialArray::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    frame.fiducials.clear();
    for (const auto& f : m->fiducials) frame.fiducials.push_back({f.id, f.range, f.bearing});
  }

  // The messages that have come, then the frame they make.
  SensorFrame take_in() {
    queue.callAvailable();
    std::string fault = fault_now();
    std::lock_guard lock(frame_mutex);
    frame.time = heard_odom ? (odom_at - begun).toSec() : 0;
    frame.fault = fault;
    return frame;
  }

  std::string fault_now() const {
    if (!ros::ok()) return "the ROS connection is down (the master is gone, or ROS was shut down)";
    ros::Time t = now();
    std::lock_guard lock(frame_mutex);
    auto stale = [&](const ros::Time& at) { return (t - at).toSec() > options.stale_after; };
    // A /clock that stopped stops ROS time too: odometry silent for a second of wall time
    // more than the limit is stale whatever the clock says.
    auto wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - odom_wall).count();
    if (!heard_odom || stale(odom_at) || wall > options.stale_after + 1)
      return "sensor data stale: no " + odom.getTopic() + " for " +
             number(options.stale_after) + " s";
    if (heard_scan && stale(scan_at))
      return "sensor data stale: no " + scan.getTopic() + " for " +
             number(options.stale_after) + " s";
    return "";
  }

  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }

  void publish(Velocity v) {
    geometry_msgs::Twist t;
    t.linear.x = v.linear;
    t.angular.z = v.angular;
    cmd_vel.publish(t);
  }

  // Republishes the held command until told to end (wall time: a paused /clock must not
  // silence it, nor must a playback that is thinking).
  void republish() {
    std::unique_lock lock(mutex);
    auto period = std::chrono::duration<double>(1.0 / options.republish_hz);
    while (!ending) {
      woken.wait_for(lock, period, [this] { return ending.load(); });
      if (!ending) publish(held);
    }
  }

  RosRobotOptions options;
  ros::NodeHandle node;
  ros::CallbackQueue queue;
  ros::Publisher cmd_vel;
  ros::Subscriber odom, scan, truth, fiducials, clock;
  ros::Time begun, odom_at, scan_at, clock_at;
  bool heard_clock = false;
  std::chrono::steady_clock::time_point odom_wall;
  bool heard_odom = false, heard_scan = false;
  SensorFrame frame;

  mutable std::mutex frame_mutex;  // the frame: written by callbacks, read for display
  std::mutex mutex;                // the held command
  std::condition_variable woken;
  std::atomic<bool> ending{false};
  Velocity held;
  std::thread republisher;
};

std::unique_ptr<RosRobot> RosRobot::connect(const RosRobotOptions& options, std::string& error) {
  if (!ros_init_once("spbd", options.connect_timeout, error)) return nullptr;
  auto impl = std::make_unique<Impl>(options);
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.connect_timeout);
  while (!impl->first_frame_whole()) {
    impl->queue.callAvailable(ros::WallDuration(0.01));
    if (std::chrono::steady_clock::now() > until || !ros::ok()) {
      error = "no odometry on " + impl->odom.getTopic() + " within " + Impl::number(options.connect_timeout) +
              " s: is the robot's driver running, and are its topics named so (--robot ros:NAMESPACE)?";
      return nullptr;
    }
  }
  impl->begun = impl->odom_at;
  impl->republisher = std::thread([p = impl.get()] { p->republish(); });
  return std::unique_ptr<RosRobot>(new RosRobot(std::move(impl)));
}

RosRobot::RosRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RosRobot::~RosRobot() {
  stop();
  impl_->ending = true;
  impl_->woken.notify_all();
  if (impl_->republisher.joinable()) impl_->republisher.join();
  impl_->publish({0, 0});
}

const RobotDescription& RosRobot::description() const { return impl_->options.description; }

SensorFrame RosRobot::sense() { return impl_->take_in(); }

SensorFrame RosRobot::latest() const {
  std::lock_guard lock(impl_->frame_mutex);
  return impl_->frame;
}

// Within the robot's limits, as a simulator's commands are.
void RosRobot::act(Velocity v) {
  const MotionLimits& l = impl_->options.description.limits;
  v.linear = std::clamp(v.linear, -l.max_linear, l.max_linear);
  v.angular = std::clamp(v.angular, -l.max_angular, l.max_angular);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->held = v;
  }
  impl_->publish(v);
}

void RosRobot::stop() { act({0, 0}); }

// Sleeps `seconds` of ROS time, taking messages in as they come; bounded in wall time
// too, so that a /clock that stops cannot hang playback (sense() then says it is stale).
void RosRobot::wait(double seconds) {
  ros::Time until = impl_->now() + ros::Duration(seconds);
  auto wall_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds + impl_->options.stale_after);
  while (ros::ok() && impl_->now() < until && std::chrono::steady_clock::now() < wall_until)
    impl_->queue.callAvailable(ros::WallDuration(0.001));
}

double RosRobot::time() const { return (impl_->now() - impl_->begun).toSec(); }

std::string RosRobot::label() const { return "ros:" + impl_->node.getNamespace(); }

}  // namespace spbd::robot
