// An overhead camera's image and its calibration to the floor: what the simulator
// renders and what a real camera above the robots gives.
#pragma once

#include <cstdint>
#include <vector>

#include "spbd/robot/robot.h"

namespace spbd::robot {

// An 8-bit BGR image, rows from the top.
struct CameraImage {
  int width = 0, height = 0;
  std::vector<uint8_t> bgr;
};

// How image pixels map to the floor: pixel (u, v) has its top-left corner at world
// (left + u * metres_per_pixel, top - v * metres_per_pixel); y is up in the world.
struct ViewCalibration {
  double metres_per_pixel = 0.02;
  double left = 0;
  double top = 0;
  Point2D to_world(double u, double v) const { return {left + u * metres_per_pixel, top - v * metres_per_pixel}; }
  double u_of(double x) const { return (x - left) / metres_per_pixel; }
  double v_of(double y) const { return (top - y) / metres_per_pixel; }
};

}  // namespace spbd::robot
