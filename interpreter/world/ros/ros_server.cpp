// `spbd ros serve`: the simulator stepped and published as stage_ros publishes Stage's
// robots. One step: the robots' commands (those silent for longer than the watchdog are
// stopped), the world stepped, /clock, then each robot's odometry, true pose, laser,
// fiducials and TF, all stamped with the simulated time.
//
// With --lockstep the world waits before each step until every robot's client has allowed
// it (spbd_msgs/Lockstep on robot_N/lockstep, with the command to hold), as a simulator in
// lockstep with its controllers does; meanwhile the last frame is sent again at 10 Hz of
// wall time, so that clients can connect and none takes the pause for a dead simulator.
#include "spbd/world/ros_server.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <spbd_msgs/Bumpers.h>
#include <spbd_msgs/FiducialArray.h>
#include <spbd_msgs/Lockstep.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "spbd/robot/ros_robot.h"

namespace spbd::world {

namespace {

geometry_msgs::Quaternion quaternion_of(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

geometry_msgs::Pose pose_msg(const robot::Pose2D& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x;
  m.position.y = p.y;
  m.orientation = quaternion_of(p.yaw);
  return m;
}

geometry_msgs::TransformStamped transform(const ros::Time& at, const std::string& parent, const std::string& child,
                                          const robot::Pose2D& p, double z = 0) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = at;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.translation.z = z;
  t.transform.rotation = quaternion_of(p.yaw);
  return t;
}

// Where the odometry's frame lies in the world: the true pose composed with the inverse
// of the odometry's.
robot::Pose2D placement(const robot::Pose2D& truth, const robot::Pose2D& odometry) {
  double yaw = truth.yaw - odometry.yaw, c = std::cos(yaw), s = std::sin(yaw);
  return {truth.x - (c * odometry.x - s * odometry.y), truth.y - (s * odometry.x + c * odometry.y), yaw};
}

// The world's occupancy grid as map_server publishes a map: row 0 at the bottom, 100 for
// an occupied cell, 0 for a free one, in the frame "map".
nav_msgs::OccupancyGrid map_msg(const OccupancyGrid& g, const ros::Time& at) {
  nav_msgs::OccupancyGrid m;
  m.header.stamp = at;
  m.header.frame_id = "map";
  m.info.map_load_time = at;
  m.info.resolution = static_cast<float>(g.resolution());
  m.info.width = static_cast<uint32_t>(g.width());
  m.info.height = static_cast<uint32_t>(g.height());
  m.info.origin.position.x = g.origin_x();
  m.info.origin.position.y = g.origin_y();
  m.info.origin.orientation.w = 1;
  m.data.resize(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()));
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      m.data[static_cast<size_t>(y) * static_cast<size_t>(g.width()) + static_cast<size_t>(x)] = g.occupied(x, y) ? 100 : 0;
  return m;
}

// One step's messages of one robot, kept to be sent again while a lockstep world waits.
struct RobotMessages {
  nav_msgs::Odometry odom, truth;
  std::optional<sensor_msgs::LaserScan> scan;
  std::optional<sensor_msgs::PointCloud> sonar;
  spbd_msgs::FiducialArray fiducials;
  spbd_msgs::Bumpers bumpers;
};

// One robot's topics, in robot_N/ when the world has several.
struct ServedRobot {
  size_t index = 0;
  std::string prefix;  // "" or "robot_0/": of its frames, as of its topics
  ros::Publisher odom, truth, scan, sonar, fiducials, bumpers;
  ros::Subscriber cmd_vel, lockstep;
  RobotMessages last;
  robot::Velocity command;
  double allowed = -1;  // lockstep: simulated time its client lets the world advance to
  robot::Velocity held; // lockstep: the command its client holds meanwhile
  double heard_at = -1;  // simulated time of its last cmd_vel; -1: none yet
  std::chrono::steady_clock::time_point heard_wall;
  bool fresh = false;    // a cmd_vel came since the last step
};

class Server {
 public:
  Server(Simulator& sim, const RosServeOptions& o) : sim_(sim), options_(o) {
    node_.setCallbackQueue(&queue_);
    clock_ = node_.advertise<rosgraph_msgs::Clock>("/clock", 1);
    map_ = node_.advertise<nav_msgs::OccupancyGrid>("/map", 1, true);
    // As stage_ros's: every robot back at its start (answered between two steps).
    reset_ = node_.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
        "/reset_positions", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
          sim_.put_robots_back();
          publish_again();  // a lockstep world waits: its clients must see the robots moved now
          return true;
        });
    bool several = sim.robot_count() > 1;
    robots_.resize(sim.robot_count());
    for (size_t i = 0; i < robots_.size(); ++i) serve_robot(i, several ? "robot_" + std::to_string(i) + "/" : "");
    ros::Time at(std::max(sim.time(), 1e-3));
    map_.publish(map_msg(map_of(sim.world()), at));
  }

  // Steps until stopped; every robot stands still at the end.
  void run(const std::function<bool()>& stopping) {
    auto begun = std::chrono::steady_clock::now();
    double started = sim_.time();
    if (options_.lockstep) publish_step();  // the first frame, which the clients wait for
    while (ros::ok() && !(stopping && stopping())) {
      if (options_.max_time > 0 && sim_.time() - started >= options_.max_time - 1e-9) break;
      queue_.callAvailable();
      if (options_.lockstep && !await_clients(stopping)) break;
      command_robots();
      sim_.step();
      publish_step();
      if (options_.rate > 0)
        std::this_thread::sleep_until(begun + std::chrono::duration<double>((sim_.time() - started) / options_.rate));
    }
    for (size_t i = 0; i < sim_.robot_count(); ++i) sim_.robot(i).act({0, 0});
  }

 private:
  // Lockstep: waits until every robot's client allows the next step (false: told to stop
  // meanwhile), sending the last frame again every tenth of a second of wall time.
  bool await_clients(const std::function<bool()>& stopping) {
    auto sent = std::chrono::steady_clock::now(), begun = sent;
    bool said = false;
    while (!all_allow_a_step()) {
      if (!ros::ok() || (stopping && stopping())) return false;
      if (!said && std::chrono::steady_clock::now() - begun > std::chrono::seconds(2)) said = true, say_who_is_awaited();
      queue_.callAvailable(ros::WallDuration(0.005));
      if (std::chrono::steady_clock::now() - sent > std::chrono::milliseconds(100)) {
        send_clock();
        for (const ServedRobot& r : robots_) send(r);
        sent = std::chrono::steady_clock::now();
      }
    }
    return true;
  }

  // Once a pause is long: the robots whose clients the world waits for.
  void say_who_is_awaited() const {
    std::string who;
    for (const ServedRobot& r : robots_)
      if (r.allowed < sim_.time() + sim_.world().step * 1e-6)
        who += (who.empty() ? "" : ", ") + (r.prefix.empty() ? "the robot" : r.prefix.substr(0, r.prefix.size() - 1));
    std::printf("spbd ros serve: at %.1f s, waiting for a lockstep client of %s (spbd run --robot ros...)\n",
                sim_.time(), who.c_str());
    std::fflush(stdout);
  }

  // As the simulator's own robots wait: a step is due while time is short of `allowed`.
  bool all_allow_a_step() const {
    double due = sim_.time() + sim_.world().step * 1e-6;
    for (const ServedRobot& r : robots_)
      if (r.allowed < due) return false;
    return true;
  }

  void serve_robot(size_t i, const std::string& prefix) {
    ServedRobot& r = robots_[i];
    r.index = i;
    r.prefix = prefix;
    ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    r.odom = node_.advertise<nav_msgs::Odometry>(prefix + "odom", 10);
    r.truth = node_.advertise<nav_msgs::Odometry>(prefix + "base_pose_ground_truth", 10);
    r.scan = node_.advertise<sensor_msgs::LaserScan>(prefix + "base_scan", 10);
    r.fiducials = node_.advertise<spbd_msgs::FiducialArray>(prefix + "fiducials", 10);
    r.bumpers = node_.advertise<spbd_msgs::Bumpers>(prefix + "bumpers", 10);
    for (const robot::SensorDescription& s : sim_.world().robots[i].description.sensors)
      if (s.kind == robot::SensorDescription::Kind::Sonar) {
        r.sonar = node_.advertise<sensor_msgs::PointCloud>(prefix + "sonar", 10);
        break;
      }
    r.cmd_vel = node_.subscribe<geometry_msgs::Twist>(
        prefix + "cmd_vel", 10,
        [this, i](const geometry_msgs::Twist::ConstPtr& t) {
          robots_[i].command = {t->linear.x, t->angular.z};
          robots_[i].fresh = true;
        },
        ros::VoidConstPtr(), fast);
    if (!options_.lockstep) return;
    r.lockstep = node_.subscribe<spbd_msgs::Lockstep>(
        prefix + "lockstep", 10,
        [this, i](const spbd_msgs::Lockstep::ConstPtr& m) {
          robots_[i].allowed = std::max(robots_[i].allowed, m->until.toSec());
          robots_[i].held = {m->linear, m->angular};
        },
        ros::VoidConstPtr(), fast);
  }

  // Each robot's latest command; one silent for longer than the watchdog is stopped. The
  // watchdog counts simulated time, as stage_ros's does, but never less than a quarter of a
  // second of wall time: faster than real time, a client republishing at 10 Hz of wall
  // time would otherwise be stopped between two of its commands.
  void command_robots() {
    auto now = std::chrono::steady_clock::now();
    for (ServedRobot& r : robots_) {
      if (options_.lockstep) {
        sim_.robot(r.index).act(r.held);
        continue;
      }
      if (r.fresh) r.heard_at = sim_.time(), r.heard_wall = now, r.fresh = false;
      bool quiet = r.heard_at < 0 || (sim_.time() - r.heard_at > options_.watchdog + 1e-9 &&
                                      now - r.heard_wall > std::chrono::milliseconds(250));
      sim_.robot(r.index).act(quiet ? robot::Velocity{} : r.command);
    }
  }

  void publish_step() {
    ros::Time now(sim_.time());
    send_clock();
    for (ServedRobot& r : robots_) {
      robot::SensorFrame f = sim_.frame(r.index);
      r.last = messages_of(r, f, now);
      send(r);
      send_tf(r, f, now);
    }
  }

  // The robots' messages again, made afresh at the same time, when the world changed
  // between two steps (/reset_positions); TF is left to the next step.
  void publish_again() {
    ros::Time now(sim_.time());
    for (ServedRobot& r : robots_) r.last = messages_of(r, sim_.frame(r.index), now), send(r);
  }

  RobotMessages messages_of(const ServedRobot& r, const robot::SensorFrame& f, const ros::Time& now) const {
    RobotMessages m;
    m.odom.header.stamp = now;
    m.odom.header.frame_id = r.prefix + "odom";
    m.odom.child_frame_id = r.prefix + "base_footprint";
    m.odom.pose.pose = pose_msg(f.odometry);
    m.odom.twist.twist.linear.x = f.velocity.linear;
    m.odom.twist.twist.angular.z = f.velocity.angular;
    m.truth = m.odom;  // stage_ros labels the world's pose "odom" too
    m.truth.pose.pose = pose_msg(sim_.true_pose(r.index));
    if (const robot::RangeScan* laser = first_laser(f)) m.scan = scan_msg(*laser, r.prefix + "base_laser_link", now);
    if (r.sonar) m.sonar = sonar_msg(f, r.prefix + "base_link", now);
    m.bumpers.header.stamp = now;
    m.bumpers.header.frame_id = r.prefix + "base_link";
    m.bumpers.front = f.bumpers.front, m.bumpers.back = f.bumpers.back;
    m.bumpers.left = f.bumpers.left, m.bumpers.right = f.bumpers.right;
    m.bumpers.stalled = f.stalled;
    m.fiducials.header.stamp = now;
    m.fiducials.header.frame_id = r.prefix + "base_link";
    for (const robot::FiducialDetection& d : f.fiducials) {
      spbd_msgs::Fiducial seen;
      seen.id = d.id, seen.range = d.range, seen.bearing = d.bearing;
      m.fiducials.fiducials.push_back(seen);
    }
    return m;
  }

  // map -> odom as a perfect localiser would publish it (odometry starts at zero where the
  // robot starts, and drifts), so that RViz draws each robot where it truly is; then the
  // robot's own chain down to its laser.
  void send_tf(const ServedRobot& r, const robot::SensorFrame& f, const ros::Time& now) {
    tf_.sendTransform(transform(now, "map", r.prefix + "odom", placement(sim_.true_pose(r.index), f.odometry)));
    tf_.sendTransform(transform(now, r.prefix + "odom", r.prefix + "base_footprint", f.odometry));
    tf_.sendTransform(transform(now, r.prefix + "base_footprint", r.prefix + "base_link", {}));
    if (const robot::RangeScan* laser = first_laser(f))
      tf_.sendTransform(transform(now, r.prefix + "base_link", r.prefix + "base_laser_link", laser->mount));
  }

  void send_clock() {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(sim_.time());
    clock_.publish(c);
  }

  // The robot's messages of the last step (TF aside: listeners warn of repeated stamps).
  void send(const ServedRobot& r) {
    r.odom.publish(r.last.odom);
    r.truth.publish(r.last.truth);
    if (r.last.scan) r.scan.publish(*r.last.scan);
    if (r.last.sonar) r.sonar.publish(*r.last.sonar);
    r.fiducials.publish(r.last.fiducials);
    r.bumpers.publish(r.last.bumpers);
  }

  // The robot's first laser (not its sonars), which base_scan carries.
  static const robot::RangeScan* first_laser(const robot::SensorFrame& f) {
    for (const robot::RangeScan& s : f.scans)
      if (s.sensor.rfind("sonar", 0) != 0 && s.ranges.size() >= 2) return &s;
    return nullptr;
  }

  // The sonars as RosAria publishes them: one point per transducer, in their order, where
  // its echo came from in the robot's frame (its cone's nearest; at its range when none).
  static sensor_msgs::PointCloud sonar_msg(const robot::SensorFrame& f, const std::string& frame, const ros::Time& now) {
    sensor_msgs::PointCloud m;
    m.header.stamp = now;
    m.header.frame_id = frame;
    for (const robot::RangeScan& s : f.scans) {
      if (s.sensor.rfind("sonar", 0) != 0 || s.ranges.empty()) continue;
      double r = *std::min_element(s.ranges.begin(), s.ranges.end());
      geometry_msgs::Point32 p;
      p.x = static_cast<float>(s.mount.x + r * std::cos(s.mount.yaw));
      p.y = static_cast<float>(s.mount.y + r * std::sin(s.mount.yaw));
      m.points.push_back(p);
    }
    return m;
  }

  static sensor_msgs::LaserScan scan_msg(const robot::RangeScan& s, const std::string& frame, const ros::Time& now) {
    sensor_msgs::LaserScan m;
    m.header.stamp = now;
    m.header.frame_id = frame;
    m.angle_min = static_cast<float>(s.angle_min);
    m.angle_increment = static_cast<float>(s.angle_increment);
    m.angle_max = static_cast<float>(s.angle_min + s.angle_increment * static_cast<double>(s.ranges.size() - 1));
    m.range_min = static_cast<float>(s.range_min);
    m.range_max = static_cast<float>(s.range_max);
    m.ranges = s.ranges;
    return m;
  }

  Simulator& sim_;
  RosServeOptions options_;
  ros::NodeHandle node_;
  ros::CallbackQueue queue_;
  ros::Publisher clock_, map_;
  ros::ServiceServer reset_;
  std::vector<ServedRobot> robots_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace

bool serve_over_ros(Simulator& sim, const RosServeOptions& options, const std::function<bool()>& stopping,
                    std::string& error) {
  if (!robot::ros_init_once("spbd_ros_serve", options.connect_timeout, error)) return false;
  // Before any robot's node starts: they then keep the time of /clock (roscpp reads it once).
  ros::param::set("/use_sim_time", true);
  ros::param::set("/spbd/lockstep", options.lockstep);  // what RosRobot looks at when connecting
  {
    Server server(sim, options);
    server.run(stopping);
  }
  ros::param::del("/use_sim_time");
  ros::param::del("/spbd/lockstep");
  return true;
}

}  // namespace spbd::world
