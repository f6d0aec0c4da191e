// The Pioneer 3-DX as spbd simulates it by default (after Stage's pioneer.inc, sick.inc).
#include <numbers>

#include "spbd/world/world.h"

namespace spbd::world {

robot::RobotDescription pioneer3dx(const std::string& name) {
  constexpr double kDeg = std::numbers::pi / 180;
  robot::RobotDescription d;
  d.name = name;
  // 45.5 cm x 38.1 cm, the axle 4 cm ahead of the centre of the body (pioneer.inc's origin).
  d.footprint = {{0.1875, -0.1905}, {0.1875, 0.1905}, {-0.2675, 0.1905}, {-0.2675, -0.1905}};
  d.radius = 0.329;
  // pioneer.inc: velocity_bounds [-0.5 0.5 ... -90 90], acceleration_bounds [-0.5 0.5 ... -90 90]
  d.limits = {0.5, 90 * kDeg, 0.5, 90 * kDeg};
  using K = robot::SensorDescription::Kind;
  d.sensors.push_back({K::Laser, "laser", {0.0, 0, 0}, 0.0, 8.0, 180 * kDeg, 180});  // SICK LMS200
  d.sensors.push_back({K::Fiducial, "fiducial", {0, 0, 0}, 0.0, 8.0, 180 * kDeg, 0, 5.0});  // Stage's defaults
  return d;
}

}  // namespace spbd::world
