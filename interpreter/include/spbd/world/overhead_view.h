// The overhead camera view of a simulated world, rendered with OpenCV: floor and walls,
// objects with their names, each robot with its heading and an ArUco marker on its back,
// optional laser rays and trails. The same view a real overhead camera gives, so that
// pose tracking from the markers (robot/overhead_tracker.h) works on both.
#pragma once

#include <string>
#include <vector>

#include "spbd/robot/camera.h"
#include "spbd/world/simulator.h"

namespace spbd::world {

using robot::CameraImage;
using robot::ViewCalibration;

struct ViewOptions {
  double pixels_per_metre = 50;
  bool grid = true;    // a line every metre
  bool laser = false;  // each robot's laser rays
  bool labels = true;  // object names (or fiducial ids) and robot names
  double marker_size = 0.24;  // metres: the side of the ArUco marker on each robot's back
  std::vector<std::vector<robot::Point2D>> trails;  // polylines in world coordinates
};

struct OverheadView {
  CameraImage image;
  ViewCalibration calibration;
};

// Robot i carries ArUco marker i of OpenCV's DICT_4X4_50, its top edge toward the heading.
OverheadView render_overhead(const Simulator& sim, const ViewOptions& options);

// Writes a PNG; returns an error message, empty on success.
std::string save_png(const CameraImage& image, const std::string& path);

}  // namespace spbd::world
