// The things of a world as perception knows them: what near() and objectSpotted() may name.
#pragma once

#include <vector>

#include "spbd/perception/perception.h"
#include "spbd/world/world.h"

namespace spbd::perception {

// The world's named things: every named object that carries a fiducial, and every other
// named object small enough to be a thing rather than a wall (both sides of its bounding
// box at most 1.5 m). Those that do not move come with their place; those that move
// (waypoints) come without, since a real robot would only know them from its sensors.
std::vector<WorldObject> objects_of(const world::World& world);

}  // namespace spbd::perception
