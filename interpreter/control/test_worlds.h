// For control's tests and benchmarks only: hand-built rooms, and the example hall with
// its walls on the planner's map.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/geometry.h"
#include "spbd/world/loader.h"
#include "spbd/world/world.h"

namespace spbd::control::testing {

// A room of w x h metres with its lower-left corner at (x0, y0), walls one cell thick.
inline world::OccupancyGrid room(double x0, double y0, double w, double h, double resolution = 0.05) {
  int nx = static_cast<int>(std::lround(w / resolution)), ny = static_cast<int>(std::lround(h / resolution));
  world::OccupancyGrid g(nx, ny, resolution, x0, y0);
  for (int i = 0; i < nx; ++i) g.set_occupied(i, 0, true), g.set_occupied(i, ny - 1, true);
  for (int j = 0; j < ny; ++j) g.set_occupied(0, j, true), g.set_occupied(nx - 1, j, true);
  return g;
}

// Fills the rectangle [x0, x1] x [y0, y1] (metres).
inline void fill(world::OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int cy = g.cell_y(y0); cy <= g.cell_y(y1); ++cy)
    for (int cx = g.cell_x(x0); cx <= g.cell_x(x1); ++cx) g.set_occupied(cx, cy, true);
}

inline bool inside(const std::vector<Point2D>& poly, Point2D p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2D &a = poly[i], &b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

// The world's grid with its still objects (walls, pillars, boxes) drawn in: the map a
// planner is given of a Stage world whose walls are models rather than a floorplan.
// Objects named in `leave_out` are not drawn (the planner does not know of them).
inline world::OccupancyGrid static_map(const world::World& w, const std::vector<std::string>& leave_out = {}) {
  world::OccupancyGrid g = w.grid;
  for (const world::WorldObject& o : w.objects) {
    if (o.motion || !o.obstacle_return || std::find(leave_out.begin(), leave_out.end(), o.name) != leave_out.end()) continue;
    for (const auto& shape : o.shapes) {
      std::vector<Point2D> poly;
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (Point2D p : shape) {
        poly.push_back(to_world(o.pose, p));
        x0 = std::min(x0, poly.back().x), y0 = std::min(y0, poly.back().y);
        x1 = std::max(x1, poly.back().x), y1 = std::max(y1, poly.back().y);
      }
      for (int cy = std::max(0, g.cell_y(y0)); cy <= std::min(g.height() - 1, g.cell_y(y1)); ++cy)
        for (int cx = std::max(0, g.cell_x(x0)); cx <= std::min(g.width() - 1, g.cell_x(x1)); ++cx) {
          Point2D c{g.origin_x() + (cx + 0.5) * g.resolution(), g.origin_y() + (cy + 0.5) * g.resolution()};
          if (inside(poly, c)) g.set_occupied(cx, cy, true);
        }
    }
  }
  return g;
}

// examples/worlds/patrol.world, found from this file (the unit tests get no source dir).
inline world::World patrol_world() {
  auto path = (std::filesystem::path(__FILE__).parent_path() / "../../examples/worlds/patrol.world").lexically_normal();
  world::WorldDiagnostics diagnostics;
  auto w = world::load_world(path.string(), {}, diagnostics);
  if (!w) throw std::runtime_error(diagnostics.render());
  return std::move(*w);
}

}  // namespace spbd::control::testing
