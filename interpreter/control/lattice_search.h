// For control's tests and benchmarks only: the exhaustive search that says whether a
// footprint path exists, and how long the shortest one is, to hold the planner against.
// Slow but exact at its resolution: Dijkstra over a lattice of poses (every `spacing`
// metres, eight headings a compass point apart), moving as a differential robot does
// (a step ahead along the heading, or an eighth of a turn on the spot), every pose and
// every move checked with the same PoseSpace the planner uses. The robot's motions
// here are a subset of the planner's, so a way found here is one the planner may take.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <vector>

#include "control/geometry.h"
#include "control/pose_space.h"

namespace spbd::control::testing {

class Lattice {
 public:
  Lattice(const PoseSpace& space, double spacing) : space_(space), spacing_(spacing) {
    const world::OccupancyGrid& g = space.map().grid();
    nx_ = static_cast<int>(g.width() * g.resolution() / spacing);
    ny_ = static_cast<int>(g.height() * g.resolution() / spacing);
    fits_.resize(static_cast<size_t>(nx_) * static_cast<size_t>(ny_) * 8);
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x)
        for (int k = 0; k < 8; ++k) fits_[index(x, y, k)] = space.fits(pose(x, y, k));
  }

  Point2D point(int x, int y) const {
    const world::OccupancyGrid& g = space_.map().grid();
    return {g.origin_x() + (x + 0.5) * spacing_, g.origin_y() + (y + 0.5) * spacing_};
  }
  Pose2D pose(int x, int y, int k) const {
    Point2D p = point(x, y);
    return {p.x, p.y, wrap_angle(k * std::numbers::pi / 4)};
  }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool fits(int x, int y, int k) const { return fits_[index(x, y, k)]; }
  bool fits_some_heading(int x, int y) const {
    for (int k = 0; k < 8; ++k)
      if (fits(x, y, k)) return true;
    return false;
  }

  // The length of the shortest way (metres driven; turns on the spot cost nothing) from
  // the pose (x, y, k) to every lattice point, at any heading; infinity where none.
  std::vector<double> distances_from(int x, int y, int k) const {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    std::vector<double> best(fits_.size(), kNone);
    using Entry = std::pair<double, size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    if (!fits(x, y, k)) return reduce(best);
    best[index(x, y, k)] = 0;
    open.push({0, index(x, y, k)});
    static constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    while (!open.empty()) {
      auto [d, i] = open.top();
      open.pop();
      if (d > best[i]) continue;
      int h = static_cast<int>(i % 8), cx = static_cast<int>((i / 8) % static_cast<size_t>(nx_)),
          cy = static_cast<int>(i / 8 / static_cast<size_t>(nx_));
      auto relax = [&](int tx, int ty, int tk, double cost) {
        size_t j = index(tx, ty, tk);
        if (d + cost < best[j]) best[j] = d + cost, open.push({best[j], j});
      };
      for (int turn : {1, 7}) {
        int tk = (h + turn) % 8;
        if (fits(cx, cy, tk) && space_.turn_fits(point(cx, cy), pose(cx, cy, h).yaw, pose(cx, cy, tk).yaw)) relax(cx, cy, tk, 0);
      }
      int tx = cx + kDx[h], ty = cy + kDy[h];
      if (tx < 0 || ty < 0 || tx >= nx_ || ty >= ny_ || !fits(tx, ty, h)) continue;
      if (space_.drive_fits(point(cx, cy), point(tx, ty), pose(cx, cy, h).yaw))
        relax(tx, ty, h, spacing_ * ((h % 2) ? std::numbers::sqrt2 : 1.0));
    }
    return reduce(best);
  }

 private:
  size_t index(int x, int y, int k) const {
    return (static_cast<size_t>(y) * static_cast<size_t>(nx_) + static_cast<size_t>(x)) * 8 + static_cast<size_t>(k);
  }
  // The nearest heading's distance at each lattice point.
  std::vector<double> reduce(const std::vector<double>& by_pose) const {
    std::vector<double> out(by_pose.size() / 8);
    for (size_t i = 0; i < out.size(); ++i) {
      out[i] = by_pose[i * 8];
      for (size_t k = 1; k < 8; ++k) out[i] = std::min(out[i], by_pose[i * 8 + k]);
    }
    return out;
  }

  const PoseSpace& space_;
  double spacing_;
  int nx_ = 0, ny_ = 0;
  std::vector<bool> fits_;
};

}  // namespace spbd::control::testing
