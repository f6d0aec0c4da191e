// Pose from an overhead camera, as in the paper (Section IV, there with ARToolkitPlus):
// the ArUco marker on each robot's back, found in the image with OpenCV, gives the
// robot's position (the marker's centre) and heading (toward the marker's top edge).
#pragma once

#include <vector>

#include "spbd/robot/camera.h"

namespace spbd::robot {

struct TrackedMarker {
  int id = 0;     // the marker's id in OpenCV's DICT_4X4_50
  Pose2D pose;    // on the floor, in the world frame
};

// Every marker found in `image`, sorted by id.
std::vector<TrackedMarker> track_markers(const CameraImage& image, const ViewCalibration& calibration);

}  // namespace spbd::robot
