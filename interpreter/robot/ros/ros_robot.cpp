// RosRobot: a Robot over roscpp. Messages arrive on a callback queue of the robot's own,
// taken in by sense() and wait() on the caller's thread (so a frame is one consistent
// set); a thread of its own republishes a moving command at 10 Hz while the caller keeps
// commanding, so that a playback busy planning does not let the driver's watchdog stop the
// robot, and a playback that hangs or is killed outright does.
//
// Against `spbd ros serve --lockstep` (it says so in /spbd/lockstep), the simulator steps
// only as far as its clients allow: each act() and wait() sends the command and the time
// it may advance to (spbd_msgs/Lockstep), and wait() returns once the whole frame of that
// time has come. ROS time is then the frame's own, so that playback over ROS ticks as it
// does in process.
#include "spbd/robot/ros_robot.h"

#include "robot/ros/ros_frames.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <spbd_msgs/Bumpers.h>
#include <spbd_msgs/FiducialArray.h>
#include <spbd_msgs/Lockstep.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

namespace spbd::robot {

namespace {

using ros_frames::first_laser;
using ros_frames::pose_of;

using Wall = std::chrono::steady_clock;

// A caller silent this long (wall seconds) is taken to have stopped commanding.
constexpr double kCallerSilence = 0.5;
// After stop(), zero is sent this many times more (a publish is only queued: one alone
// may be lost when the publisher goes at once).
constexpr int kZerosAfterStop = 3;

std::string seconds_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

double since(Wall::time_point t) { return std::chrono::duration<double>(Wall::now() - t).count(); }

bool has_sonars(const RobotDescription& d) {
  return std::any_of(d.sensors.begin(), d.sensors.end(),
                     [](const SensorDescription& s) { return s.kind == SensorDescription::Kind::Sonar; });
}

}  // namespace

bool ros_init_once(const std::string& name, double timeout, std::string& error, const std::function<bool()>& cancelled) {
  static std::once_flag once;
  std::call_once(once, [&] {
    int argc = 0;
    ros::init(argc, nullptr, name,
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName | ros::init_options::NoRosout);
  });
  auto until = Wall::now() + std::chrono::duration<double>(timeout);
  // Before any NodeHandle: without a master, advertise() would retry for ever.
  while (!ros::master::check()) {
    if (Wall::now() > until || (cancelled && cancelled())) {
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
    clock = node.subscribe("/clock", 10, &Impl::on_clock, this, fast);
    cmd_vel = node.advertise<geometry_msgs::Twist>(t.cmd_vel, 1);
    odom = node.subscribe(t.odom, 5, &Impl::on_odom, this, fast);
    if (wants_scan()) scan = node.subscribe(t.scan, 2, &Impl::on_scan, this, fast);
    if (!t.ground_truth.empty()) truth = node.subscribe(t.ground_truth, 5, &Impl::on_truth, this, fast);
    if (!t.fiducials.empty()) fiducials = node.subscribe(t.fiducials, 2, &Impl::on_fiducials, this, fast);
    if (!t.sonar.empty() && has_sonars(options.description)) sonar = node.subscribe(t.sonar, 2, &Impl::on_sonar, this, fast);
    if (!t.bumpers.empty()) bumpers = node.subscribe(t.bumpers, 2, &Impl::on_bumpers, this, fast);
  }

  bool wants_scan() const { return !options.topics.scan.empty() && first_laser(options.description); }

  // ROS time: /clock's for a simulated robot, the wall clock's for a real one; which is
  // settled once, when connecting, and never mixed (roscpp reads /use_sim_time only when
  // it starts, and spbd may start before the simulator sets it).
  ros::Time now() const {
    std::lock_guard lock(frame_mutex);
    if (lockstep) return odom_at;  // the simulator waits: its time is that of the last frame
    return simulated ? clock_at : ros::Time(ros::WallTime::now().toSec());
  }

  void on_clock(const rosgraph_msgs::Clock::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    clock_at = m->clock;
    heard_clock = true;
  }
  void on_odom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    odom_at = m->header.stamp;
    odom_wall = Wall::now();
    frame.odometry = pose_of(m->pose.pose);
    frame.velocity = {m->twist.twist.linear.x, m->twist.twist.angular.z};
    heard_odom = true;
  }
  void on_truth(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    truth_at = m->header.stamp;
    frame.true_pose = pose_of(m->pose.pose);
  }
  void on_scan(const sensor_msgs::LaserScan::ConstPtr& m) {
    RangeScan s = ros_frames::laser_scan_of(*m, options.description);
    std::lock_guard lock(frame_mutex);
    scan_at = m->header.stamp;
    heard_scan = true;
    laser = std::move(s);
    frame.scans = ros_frames::scans_in_order(options.description, laser, sonars);
  }
  void on_sonar(const sensor_msgs::PointCloud::ConstPtr& m) {
    std::vector<RangeScan> s = ros_frames::sonar_scans_of(*m, options.description);
    std::lock_guard lock(frame_mutex);
    sonar_at = m->header.stamp;
    heard_sonar = true;
    sonars = std::move(s);
    frame.scans = ros_frames::scans_in_order(options.description, laser, sonars);
  }
  void on_bumpers(const spbd_msgs::Bumpers::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    bumpers_at = m->header.stamp;
    heard_bumpers = true;
    frame.bumpers = ros_frames::bumpers_of(*m);
    frame.stalled = m->stalled != 0;
  }
  void on_fiducials(const spbd_msgs::FiducialArray::ConstPtr& m) {
    std::lock_guard lock(frame_mutex);
    fiducials_at = m->header.stamp;
    heard_fiducials = true;
    frame.fiducials.clear();
    for (const auto& f : m->fiducials) frame.fiducials.push_back({f.id, f.range, f.bearing});
  }

  // The messages that have come, then the frame they make.
  SensorFrame take_in() {
    queue.callAvailable();
    ros::Time t = now();
    std::lock_guard lock(frame_mutex);
    frame.time = heard_odom ? (odom_at - begun).toSec() : 0;
    frame.fault = fault_at(t);
    if (!frame.fiducials.empty() && (t - fiducials_at).toSec() > options.stale_after) frame.fiducials.clear();
    return frame;
  }

  // Why the data cannot be trusted at ROS time `t`, if they cannot (frame_mutex held).
  std::string fault_at(const ros::Time& t) const {
    auto stale = [&](const ros::Time& at) { return (t - at).toSec() > options.stale_after; };
    // A /clock that stopped stops ROS time too: odometry silent for a second of wall time
    // more than the limit is stale whatever the clock says.
    double silent = since(odom_wall);
    if (stale(odom_at) || silent > options.stale_after + 1) {
      if (!ros::master::check()) return "the ROS master at " + ros::master::getURI() + " does not answer";
      double quiet = std::max(stale(odom_at) ? (t - odom_at).toSec() : 0.0, silent);
      return "sensor data stale: no " + odom.getTopic() + " for " + seconds_text(quiet) + " s";
    }
    if (wants_scan() && stale(scan_at)) return "sensor data stale: no " + scan.getTopic() + " for " + seconds_text((t - scan_at).toSec()) + " s";
    if (frame.true_pose && stale(truth_at))
      return "sensor data stale: no " + truth.getTopic() + " for " + seconds_text((t - truth_at).toSec()) + " s";
    if (heard_sonar && stale(sonar_at))
      return "sensor data stale: no " + sonar.getTopic() + " for " + seconds_text((t - sonar_at).toSec()) + " s";
    return "";
  }

  // Whether the first frame is whole: odometry (and /clock for a simulated robot), the
  // laser when the robot has one, and the true pose if it comes within a second of the
  // odometry (a frame without it, then one with, would look like a jump).
  bool first_frame_whole() {
    std::lock_guard lock(frame_mutex);
    if (!heard_odom || (simulated && !heard_clock) || (wants_scan() && !heard_scan)) return false;
    return frame.true_pose || options.topics.ground_truth.empty() || since(odom_wall) > 1;
  }

  // What is still missing after the time allowed for connecting.
  std::string missing() const {
    std::lock_guard lock(frame_mutex);
    std::string hint = ": is the robot's driver running, and are its topics named so (--robot ros:NAMESPACE, --ros-topics)?";
    std::string within = " within " + seconds_text(options.connect_timeout) + " s";
    if (!heard_odom) return "no odometry on " + odom.getTopic() + within + hint;
    if (simulated && !heard_clock) return "its odometry is in simulated time, but nothing publishes /clock" + within;
    return "no laser scan on " + scan.getTopic() + within + hint;
  }

  // A robot whose odometry is stamped far from the wall clock (or whose master says
  // /use_sim_time) is simulated: its time is /clock's.
  void settle_clock() {
    bool sim_time = false, in_lockstep = false;
    ros::param::get("/use_sim_time", sim_time);
    ros::param::get("/spbd/lockstep", in_lockstep);
    std::lock_guard lock(frame_mutex);
    simulated = sim_time || std::abs(odom_at.toSec() - ros::WallTime::now().toSec()) > 86400;
    lockstep = simulated && in_lockstep;
    // Latched: the simulator may connect to it after the first request, and needs only the last.
    if (lockstep) lockstep_topic = node.advertise<spbd_msgs::Lockstep>("lockstep", 10, true);
  }

  // Lets the simulator advance to `until` with the robot's command `v` (mutex held).
  void allow(ros::Time until, Velocity v) {
    granted = std::max(granted, until);
    spbd_msgs::Lockstep m;
    m.until = granted;
    m.linear = v.linear;
    m.angular = v.angular;
    lockstep_topic.publish(m);
  }

  // Whether every topic of the frame has come from time `at` (the simulator publishes each
  // step's on several connections, which need not arrive in order).
  bool frame_at(const ros::Time& at) const {
    std::lock_guard lock(frame_mutex);
    auto reached = [&](const ros::Time& t) { return (at - t).toSec() < 1e-6; };
    return reached(odom_at) && (!wants_scan() || reached(scan_at)) && (!frame.true_pose || reached(truth_at)) &&
           (!heard_fiducials || reached(fiducials_at)) && (!heard_sonar || reached(sonar_at)) &&
           (!heard_bumpers || reached(bumpers_at));
  }

  // Lockstep's wait: until the frame of `seconds` on has come, the simulator has gone
  // silent (then sense() says why), or the caller gives up.
  void wait_in_lockstep(double seconds) {
    ros::Time until = now() + ros::Duration(seconds);
    {
      std::lock_guard lock(mutex);
      allow(until, lockstep_held);
    }
    while (ros::ok() && !frame_at(until) && since(odom_wall_locked()) < options.stale_after + 1 &&
           !(options.cancelled && options.cancelled()))
      queue.callAvailable(ros::WallDuration(0.001));
  }

  Wall::time_point odom_wall_locked() const {
    std::lock_guard lock(frame_mutex);
    return odom_wall;
  }

  void publish(Velocity v) {
    geometry_msgs::Twist t;
    t.linear.x = v.linear;
    t.angular.z = v.angular;
    cmd_vel.publish(t);
  }

  void command(Velocity v) {
    std::lock_guard lock(mutex);
    held = v;
    commanded = Wall::now();
    zeros_due = v.linear == 0 && v.angular == 0 ? kZerosAfterStop : 0;
    publish(v);
    if (lockstep) lockstep_held = v, allow(granted, v);
  }

  // Republishes a moving command while the caller keeps commanding, then a few zeros
  // (wall time: a paused /clock must not silence it, nor a playback that is thinking).
  void republish() {
    std::unique_lock lock(mutex);
    auto period = std::chrono::duration<double>(1.0 / options.republish_hz);
    while (!ending) {
      woken.wait_for(lock, period, [this] { return ending.load(); });
      if (ending) break;
      bool moving = held.linear != 0 || held.angular != 0;
      if (moving && since(commanded) > kCallerSilence) {  // the caller hangs: the robot stops
        held = {}, zeros_due = kZerosAfterStop, moving = false;
      }
      if (moving) {
        publish(held);
      } else if (zeros_due > 0) {
        --zeros_due;
        publish({});
      }
    }
  }

  RosRobotOptions options;
  ros::NodeHandle node;
  ros::CallbackQueue queue;
  ros::Publisher cmd_vel;
  ros::Subscriber clock, odom, scan, truth, fiducials, sonar, bumpers;
  ros::Publisher lockstep_topic;

  mutable std::mutex frame_mutex;  // what the callbacks write, read for display too
  bool simulated = false, lockstep = false;
  bool heard_clock = false, heard_odom = false, heard_scan = false, heard_fiducials = false;
  bool heard_sonar = false, heard_bumpers = false;
  ros::Time begun, clock_at, odom_at, scan_at, truth_at, fiducials_at, sonar_at, bumpers_at;
  std::optional<RangeScan> laser;
  std::vector<RangeScan> sonars;
  Wall::time_point odom_wall;
  SensorFrame frame;

  std::mutex mutex;  // the held command
  std::condition_variable woken;
  std::atomic<bool> ending{false};
  Velocity held, lockstep_held;  // the command republished; the one the simulator holds
  ros::Time granted;              // lockstep: how far the simulator may advance
  Wall::time_point commanded;
  int zeros_due = 0;
  std::thread republisher;
};

std::unique_ptr<RosRobot> RosRobot::connect(const RosRobotOptions& options, std::string& error) {
  if (!ros_init_once("spbd", options.connect_timeout, error, options.cancelled)) return nullptr;
  try {
    auto impl = std::make_unique<Impl>(options);
    auto until = Wall::now() + std::chrono::duration<double>(options.connect_timeout);
    bool settled = false;
    while (!settled || !impl->first_frame_whole()) {
      impl->queue.callAvailable(ros::WallDuration(0.01));
      if (!settled && impl->heard_odom) impl->settle_clock(), settled = true;
      if (options.cancelled && options.cancelled()) return error = "cancelled while connecting", nullptr;
      if (Wall::now() > until || !ros::ok()) return error = impl->missing(), nullptr;
    }
    impl->begun = impl->granted = impl->odom_at;
    impl->commanded = Wall::now();
    impl->republisher = std::thread([p = impl.get()] { p->republish(); });
    return std::unique_ptr<RosRobot>(new RosRobot(std::move(impl)));
  } catch (const ros::Exception& e) {
    error = e.what();
    return nullptr;
  }
}

RosRobot::RosRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

// Zero, and zero again for a few tenths of a second: a publish is only queued, and the
// last one would be lost with the publisher.
RosRobot::~RosRobot() {
  stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  impl_->ending = true;
  impl_->woken.notify_all();
  if (impl_->republisher.joinable()) impl_->republisher.join();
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
  impl_->command(v);
}

void RosRobot::stop() { act({0, 0}); }

// Sleeps `seconds` of ROS time, taking messages in as they come; bounded in wall time
// too, so that a /clock that stops cannot hang playback (sense() then says it is stale).
void RosRobot::wait(double seconds) {
  if (impl_->lockstep) return impl_->wait_in_lockstep(seconds);
  ros::Time until = impl_->now() + ros::Duration(seconds);
  auto wall_until = Wall::now() + std::chrono::duration<double>(seconds + impl_->options.stale_after);
  while (ros::ok() && impl_->now() < until && Wall::now() < wall_until) impl_->queue.callAvailable(ros::WallDuration(0.001));
}

double RosRobot::time() const { return (impl_->now() - impl_->begun).toSec(); }

std::string RosRobot::label() const { return "ros:" + impl_->node.getNamespace(); }

}  // namespace spbd::robot
