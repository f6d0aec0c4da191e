// ROS messages as spbd's sensor data (ros_frames.h).
#include "robot/ros/ros_frames.h"

#include <algorithm>
#include <cmath>

namespace spbd::robot::ros_frames {

Pose2D pose_of(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  return {p.position.x, p.position.y, std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
}

const SensorDescription* first_laser(const RobotDescription& d) {
  for (const SensorDescription& s : d.sensors)
    if (s.kind == SensorDescription::Kind::Laser) return &s;
  return nullptr;
}

RangeScan laser_scan_of(const sensor_msgs::LaserScan& m, const RobotDescription& d) {
  RangeScan s;
  s.sensor = "laser";
  if (const SensorDescription* laser = first_laser(d)) s.mount = laser->mount;
  s.angle_min = m.angle_min;
  s.angle_increment = m.angle_increment;
  s.range_min = m.range_min;
  s.range_max = m.range_max;
  s.ranges.reserve(m.ranges.size());
  for (float r : m.ranges) {
    if (std::isinf(r) && r < 0) s.ranges.push_back(m.range_min);
    else if (!std::isfinite(r) || r < m.range_min || r > m.range_max) s.ranges.push_back(m.range_max);
    else s.ranges.push_back(r);
  }
  return s;
}

namespace {

// A sonar's scan as the simulator gives it, every sample at range `r` (a transducer
// reports one range, its cone's nearest).
RangeScan sonar_scan(const SensorDescription& d, double r) {
  RangeScan s;
  int n = lay_out_scan(d, s);
  s.ranges.assign(static_cast<size_t>(n), static_cast<float>(r));
  return s;
}

}  // namespace

std::vector<RangeScan> sonar_scans_of(const sensor_msgs::PointCloud& m, const RobotDescription& d) {
  std::vector<RangeScan> out;
  size_t k = 0;
  for (const SensorDescription& s : d.sensors) {
    if (s.kind != SensorDescription::Kind::Sonar) continue;
    if (k == m.points.size()) break;
    const geometry_msgs::Point32& p = m.points[k++];
    double r = std::hypot(p.x - s.mount.x, p.y - s.mount.y);
    out.push_back(sonar_scan(s, r >= s.range_max - 1e-3 ? s.range_max : r));  // a point is only a float's worth
  }
  return out;
}

Bumpers bumpers_of(const spbd_msgs::Bumpers& m) {
  return {m.front != 0, m.back != 0, m.left != 0, m.right != 0};  // ROS's bool is a uint8
}

std::vector<RangeScan> scans_in_order(const RobotDescription& d, const std::optional<RangeScan>& laser,
                                      const std::vector<RangeScan>& sonars) {
  std::vector<RangeScan> out;
  size_t sonar = 0;
  bool laser_placed = false;
  for (const SensorDescription& s : d.sensors) {
    if (s.kind == SensorDescription::Kind::Laser && laser && !laser_placed) out.push_back(*laser), laser_placed = true;
    if (s.kind == SensorDescription::Kind::Sonar && sonar < sonars.size()) out.push_back(sonars[sonar++]);
  }
  return out;
}

}  // namespace spbd::robot::ros_frames
