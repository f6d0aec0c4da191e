#include "spbd/perception/world_objects.h"

#include <algorithm>
#include <limits>

namespace spbd::perception {

namespace {

constexpr double kLargestThing = 1.5;  // metres: anything bigger without a fiducial is a wall

bool is_small(const world::WorldObject& o) {
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (const auto& shape : o.shapes)
    for (const robot::Point2D& p : shape) {
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
      lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    }
  return hi_x - lo_x <= kLargestThing && hi_y - lo_y <= kLargestThing;
}

}  // namespace

std::vector<WorldObject> objects_of(const world::World& world) {
  std::vector<WorldObject> out;
  for (const world::WorldObject& o : world.objects) {
    if (o.name.empty() || (o.fiducial_return == 0 && !is_small(o))) continue;
    WorldObject thing{o.name, o.fiducial_return, std::nullopt};
    if (!o.motion) thing.where = robot::Point2D{o.pose.x, o.pose.y};
    out.push_back(std::move(thing));
  }
  return out;
}

}  // namespace spbd::perception
