// The map a planner gets: what a map of the room would show.
#include "spbd/world/bitmap.h"
#include "spbd/world/world.h"
#include "world/geometry.h"

namespace spbd::world {

OccupancyGrid map_of(const World& world) {
  OccupancyGrid map = world.grid;
  for (const WorldObject& o : world.objects) {
    if (o.motion || !o.obstacle_return) continue;
    for (const auto& shape : o.shapes) {
      Polygon placed;
      for (const Point2D& p : transform(o.pose, shape)) placed.emplace_back(p.x, p.y);
      rasterise_polygon(map, placed);
    }
  }
  return map;
}

}  // namespace spbd::world
