// Rendering the overhead view with OpenCV.
#include "spbd/world/overhead_view.h"

#include <cmath>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "spbd/storage/files.h"
#include "world/png.h"

namespace spbd::world {
namespace {

// Stage's colour names that worlds use most; anything else is drawn grey.
cv::Scalar colour(const std::string& name) {
  static const std::map<std::string, cv::Scalar> known = {
      {"black", {0, 0, 0}},        {"white", {255, 255, 255}}, {"red", {0, 0, 220}},     {"green", {0, 160, 0}},
      {"blue", {220, 0, 0}},       {"yellow", {0, 220, 220}},  {"orange", {0, 140, 255}}, {"cyan", {220, 220, 0}},
      {"magenta", {220, 0, 220}},  {"gray", {128, 128, 128}}, {"grey", {128, 128, 128}}, {"gray30", {77, 77, 77}},
      {"gray50", {128, 128, 128}}, {"gray90", {230, 230, 230}}, {"brown", {42, 42, 165}}, {"purple", {128, 0, 128}}};
  auto it = known.find(name);
  return it == known.end() ? cv::Scalar(110, 110, 110) : it->second;
}

class Painter {
 public:
  Painter(const Simulator& sim, const ViewOptions& o) : sim_(sim), o_(o) {
    const OccupancyGrid& g = sim.world().grid;
    cal_.metres_per_pixel = 1.0 / o.pixels_per_metre;
    double w = g.width() * g.resolution(), h = g.height() * g.resolution();
    if (w <= 0 || h <= 0) w = h = 20, cal_.left = -10, cal_.top = 10;
    else cal_.left = g.origin_x(), cal_.top = g.origin_y() + h;
    img_ = cv::Mat(static_cast<int>(std::ceil(h * o.pixels_per_metre)), static_cast<int>(std::ceil(w * o.pixels_per_metre)),
                   CV_8UC3, cv::Scalar(245, 245, 245));
  }

  OverheadView paint() {
    if (o_.grid) grid_lines();
    walls();
    for (size_t i = 0; i < sim_.world().objects.size(); ++i) object(i);
    for (const auto& t : o_.trails) trail(t);
    for (size_t i = 0; i < sim_.robot_count(); ++i) robot(i);
    OverheadView v;
    v.calibration = cal_;
    v.image.width = img_.cols, v.image.height = img_.rows;
    v.image.bgr.assign(img_.data, img_.data + img_.total() * 3);
    return v;
  }

 private:
  cv::Point2f px(Point2D p) const { return {static_cast<float>(cal_.u_of(p.x)), static_cast<float>(cal_.v_of(p.y))}; }
  cv::Point ipx(Point2D p) const { return {static_cast<int>(std::lround(cal_.u_of(p.x))), static_cast<int>(std::lround(cal_.v_of(p.y)))}; }

  void grid_lines() {
    cv::Scalar line(225, 225, 225);
    Point2D tl = cal_.to_world(0, 0), br = cal_.to_world(img_.cols, img_.rows);
    for (double x = std::ceil(tl.x); x <= br.x; x += 1) cv::line(img_, ipx({x, tl.y}), ipx({x, br.y}), line, 1);
    for (double y = std::ceil(br.y); y <= tl.y; y += 1) cv::line(img_, ipx({tl.x, y}), ipx({br.x, y}), line, 1);
  }

  void walls() {
    const OccupancyGrid& g = sim_.world().grid;
    double r = g.resolution();
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x)
        if (g.occupied(x, y)) {
          Point2D a{g.origin_x() + x * r, g.origin_y() + (y + 1) * r}, b{g.origin_x() + (x + 1) * r, g.origin_y() + y * r};
          cv::rectangle(img_, ipx(a), ipx(b) - cv::Point(1, 1), cv::Scalar(70, 70, 70), cv::FILLED);
        }
  }

  void polygon(const std::vector<Point2D>& world_points, cv::Scalar c) {
    std::vector<cv::Point> pts;
    for (Point2D p : world_points) pts.push_back(ipx(p));
    cv::fillPoly(img_, std::vector<std::vector<cv::Point>>{pts}, c, cv::LINE_AA);
  }

  void label(const std::string& text, Point2D at, cv::Scalar c) {
    cv::putText(img_, text, ipx(at) + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, c, 1, cv::LINE_AA);
  }

  void object(size_t i) {
    const WorldObject& o = sim_.world().objects[i];
    Pose2D p = sim_.object_pose(i);
    for (const auto& s : o.shapes) {
      std::vector<Point2D> w;
      for (Point2D q : s) w.push_back(to_world(p, q));
      polygon(w, colour(o.color));
    }
    if (o_.labels) label(o.name + (o.fiducial_return ? " #" + std::to_string(o.fiducial_return) : ""), {p.x, p.y}, {20, 20, 20});
  }

  void trail(const std::vector<Point2D>& t) {
    for (size_t k = 1; k < t.size(); ++k) cv::line(img_, px(t[k - 1]), px(t[k]), cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
  }

  static Point2D to_world(Pose2D p, Point2D q) {
    double c = std::cos(p.yaw), s = std::sin(p.yaw);
    return {p.x + c * q.x - s * q.y, p.y + s * q.x + c * q.y};
  }

  void robot(size_t i) {
    const auto& d = sim_.world().robots[i].description;
    Pose2D p = sim_.true_pose(i);
    if (o_.laser) laser(i, p);
    std::vector<Point2D> fp;
    for (Point2D q : d.footprint) fp.push_back(to_world(p, q));
    polygon(fp, colour(sim_.world().robots[i].color));
    marker(static_cast<int>(i), p);
    // The heading: an arrow from the marker's front edge, so that it never hides the marker.
    Point2D tail = to_world(p, {o_.marker_size * 0.8, 0}), nose = to_world(p, {d.radius + 0.15, 0});
    cv::arrowedLine(img_, px(tail), px(nose), cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.4);
    if (o_.labels) label(d.name, to_world(p, {0, d.radius}), {0, 0, 120});
  }

  void laser(size_t i, Pose2D p) {
    robot::SensorFrame f = sim_.frame(i);
    for (const auto& s : f.scans) {
      Pose2D at{p.x, p.y, p.yaw};
      Point2D o = to_world(at, {s.mount.x, s.mount.y});
      for (size_t k = 0; k < s.ranges.size(); ++k) {
        double a = p.yaw + s.mount.yaw + s.angle_min + static_cast<double>(k) * s.angle_increment;
        Point2D hit{o.x + s.ranges[k] * std::cos(a), o.y + s.ranges[k] * std::sin(a)};
        cv::line(img_, px(o), px(hit), cv::Scalar(80, 80, 255), 1, cv::LINE_AA);
      }
    }
  }

  // The marker on the robot's back: a white quiet zone, then the ArUco pattern, its top
  // edge toward the robot's heading.
  void marker(int id, Pose2D p) {
    if (id >= 50) return;  // DICT_4X4_50 has 50 markers
    double s = o_.marker_size;
    auto corners = [&](double half) {
      Point2D up{std::cos(p.yaw), std::sin(p.yaw)}, right{std::sin(p.yaw), -std::cos(p.yaw)};
      auto at = [&](double u, double r) { return px({p.x + half * (u * up.x + r * right.x), p.y + half * (u * up.y + r * right.y)}); };
      return std::vector<cv::Point2f>{at(1, -1), at(1, 1), at(-1, 1), at(-1, -1)};  // tl, tr, br, bl
    };
    std::vector<cv::Point2f> quiet = corners(s * 0.75);
    std::vector<cv::Point> q(quiet.begin(), quiet.end());
    cv::fillConvexPoly(img_, q, cv::Scalar(255, 255, 255), cv::LINE_AA);
    cv::Mat pattern;
    auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    cv::aruco::drawMarker(dict, id, 120, pattern, 1);
    cv::Mat bgr;
    cv::cvtColor(pattern, bgr, cv::COLOR_GRAY2BGR);
    std::vector<cv::Point2f> src{{0, 0}, {120, 0}, {120, 120}, {0, 120}};
    cv::Mat h = cv::getPerspectiveTransform(src, corners(s / 2));
    cv::Mat warped, mask;
    cv::warpPerspective(bgr, warped, h, img_.size(), cv::INTER_LINEAR);
    cv::warpPerspective(cv::Mat(120, 120, CV_8U, cv::Scalar(255)), mask, h, img_.size(), cv::INTER_NEAREST);
    warped.copyTo(img_, mask);
  }

  const Simulator& sim_;
  const ViewOptions& o_;
  ViewCalibration cal_;
  cv::Mat img_;
};

}  // namespace

OverheadView render_overhead(const Simulator& sim, const ViewOptions& options) { return Painter(sim, options).paint(); }

// Encoded with libpng and written atomically: a render never leaves half a picture.
std::string save_png(const CameraImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0) return "cannot save '" + path + "': the image is empty";
  std::string why;
  auto bytes = detail::encode_png_bgr(image.bgr.data(), image.width, image.height, why);
  if (!bytes) return "cannot save '" + path + "': " + why;
  return storage::save_atomically(path, *bytes);
}

}  // namespace spbd::world
