#include "spbd/perception/world_objects.h"

#include <gtest/gtest.h>

namespace spbd::perception {
namespace {

world::WorldObject box(std::string name, double side, int fiducial = 0) {
  world::WorldObject o;
  o.name = std::move(name);
  o.pose = {2, 3, 0};
  o.shapes = {{{-side / 2, -side / 2}, {side / 2, -side / 2}, {side / 2, side / 2}, {-side / 2, side / 2}}};
  o.fiducial_return = fiducial;
  return o;
}

TEST(WorldObjects, ThingsNotWallsAndMovingOnesWithoutAPlace) {
  world::World w;
  w.objects = {box("chair", 0.5), box("north", 14), box("beacon", 14, 4), box("", 0.3, 2), box("intruder", 0.4, 9)};
  w.objects.back().motion = world::Motion{{{0, 0}, {1, 1}}, 0.3, true};
  std::vector<WorldObject> things = objects_of(w);
  ASSERT_EQ(things.size(), 3u);
  EXPECT_EQ(things[0].name, "chair");
  ASSERT_TRUE(things[0].where);
  EXPECT_EQ(things[0].where->x, 2);
  EXPECT_EQ(things[1].name, "beacon");
  EXPECT_EQ(things[1].fiducial_id, 4);
  EXPECT_EQ(things[2].name, "intruder");
  EXPECT_FALSE(things[2].where);
}

}  // namespace
}  // namespace spbd::perception
