// The overhead tracker: ArUco detection with sub-pixel corners, then pixels to floor.
#include "spbd/robot/overhead_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/aruco.hpp>

namespace spbd::robot {

std::vector<TrackedMarker> track_markers(const CameraImage& image, const ViewCalibration& cal) {
  std::vector<TrackedMarker> out;
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3)
    return out;
  cv::Mat m(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.bgr.data()));
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params->cornerRefinementWinSize = 3;  // markers may be small: a few pixels a cell
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(m, dict, corners, ids, params);
  for (size_t i = 0; i < ids.size(); ++i) {
    const auto& c = corners[i];  // top-left, top-right, bottom-right, bottom-left of the marker
    // Corners are at pixel centres' coordinates; the calibration is of pixel corners.
    auto world = [&](cv::Point2f p) { return cal.to_world(p.x + 0.5, p.y + 0.5); };
    Point2D tl = world(c[0]), tr = world(c[1]), br = world(c[2]), bl = world(c[3]);
    double x = (tl.x + tr.x + br.x + bl.x) / 4, y = (tl.y + tr.y + br.y + bl.y) / 4;
    // The heading from all four sides: the left and right sides point up, the top and
    // bottom sides point right (a quarter turn clockwise of up).
    double rx = (tr.x - tl.x) + (br.x - bl.x), ry = (tr.y - tl.y) + (br.y - bl.y);
    double ux = (tl.x - bl.x) + (tr.x - br.x) - ry, uy = (tl.y - bl.y) + (tr.y - br.y) + rx;
    out.push_back({ids[i], {x, y, std::atan2(uy, ux)}});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

}  // namespace spbd::robot
