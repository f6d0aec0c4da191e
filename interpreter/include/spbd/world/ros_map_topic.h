// The planner's map from a running ROS node (world/ros/, built with SPBD_ROS; `--map-topic`):
// the first nav_msgs/OccupancyGrid on a topic, as map_server, a SLAM node or `spbd ros
// serve` publish it (latched, so that a late subscriber has it at once).
//
// As for map files (ros_map.h), spbd's grid is binary: a cell is free only where the map
// says 0; occupied (100), unknown (-1) and costs in between are all occupied, as a planner
// treats unknown space. The map is taken once, when connecting: one that changes later
// (a SLAM node's) is not followed.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "spbd/world/occupancy_grid.h"

namespace spbd::world {

// The first map on `topic` of the master at ROS_MASTER_URI, waited for `timeout` wall
// seconds; nullopt, with `error` saying why (no master, no map in time, a map spbd cannot
// take: rotated, empty, too large, its data not width x height), when there is none.
std::optional<OccupancyGrid> map_from_topic(const std::string& topic, double timeout, std::string& error,
                                            const std::function<bool()>& cancelled = {});

}  // namespace spbd::world
