// --map-topic: the first nav_msgs/OccupancyGrid on a topic, read into an OccupancyGrid.
#include "spbd/world/ros_map_topic.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <nav_msgs/OccupancyGrid.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "spbd/robot/ros_robot.h"
#include "spbd/world/bitmap.h"

namespace spbd::world {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Why spbd cannot take map `m`, if it cannot.
std::string unusable(const nav_msgs::OccupancyGrid& m) {
  const auto& info = m.info;
  if (!(info.resolution > 0) || !std::isfinite(info.resolution))
    return "its resolution is " + number(info.resolution) + " m a cell";
  if (info.width == 0 || info.height == 0) return "it is empty (" + std::to_string(info.width) + " x " + std::to_string(info.height) + " cells)";
  size_t cells = static_cast<size_t>(info.width) * static_cast<size_t>(info.height);
  if (cells > kMaxMapPixels || info.width > (1u << 30) || info.height > (1u << 30))
    return "it has more than the " + std::to_string(kMaxMapPixels) + " cells spbd allows";
  if (m.data.size() != cells)
    return "its data hold " + std::to_string(m.data.size()) + " cells, not width x height = " + std::to_string(cells);
  const auto& q = info.origin.orientation;
  double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  if (std::abs(yaw) > 1e-6 || std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6)
    return "its origin is rotated (by " + number(yaw * 180 / M_PI) + " degrees), which spbd does not support";
  if (!std::isfinite(info.origin.position.x) || !std::isfinite(info.origin.position.y)) return "its origin is not a number";
  return "";
}

OccupancyGrid grid_of(const nav_msgs::OccupancyGrid& m) {
  int w = static_cast<int>(m.info.width), h = static_cast<int>(m.info.height);
  OccupancyGrid g(w, h, m.info.resolution, m.info.origin.position.x, m.info.origin.position.y);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (m.data[static_cast<size_t>(y) * m.info.width + static_cast<size_t>(x)] != 0) g.set_occupied(x, y, true);
  return g;
}

}  // namespace

std::optional<OccupancyGrid> map_from_topic(const std::string& topic, double timeout, std::string& error,
                                            const std::function<bool()>& cancelled) {
  std::string why;
  if (!robot::ros_init_once("spbd", timeout, why, cancelled)) return error = why, std::nullopt;
  ros::NodeHandle node;
  ros::CallbackQueue queue;
  node.setCallbackQueue(&queue);
  nav_msgs::OccupancyGrid::ConstPtr map;
  ros::Subscriber sub = node.subscribe<nav_msgs::OccupancyGrid>(
      topic, 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { map = m; });
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!map && ros::ok() && std::chrono::steady_clock::now() < until && !(cancelled && cancelled()))
    queue.callAvailable(ros::WallDuration(0.01));
  if (!map) {
    error = "no map on " + sub.getTopic() + " within " + number(timeout) + " s (is map_server running?";
    return error += sub.getNumPublishers() ? " it publishes, but sent no map)" : " nothing publishes there)", std::nullopt;
  }
  if (std::string bad = unusable(*map); !bad.empty()) return error = "the map on " + sub.getTopic() + ": " + bad, std::nullopt;
  return grid_of(*map);
}

}  // namespace spbd::world
