// ROS map_server maps (a YAML file naming an image) read into an occupancy grid.
//
// As map_server's main.cpp and image_loader.cpp: `image` (relative to the YAML file's
// folder unless absolute), `resolution` (metres a pixel), `origin: [x, y, yaw]` (the
// lower-left corner of the lower-left pixel), `negate`, `occupied_thresh`, `free_thresh`
// are required; `mode` (trinary, scale or raw) defaults to trinary. The image's top row is
// the highest y. A pixel's channels are averaged (alpha too in trinary mode, not in scale
// or raw mode), negated if asked, and p = (255 - average) / 255.
//
// spbd's grid is binary: a cell is free only where map_server would publish 0 (trinary
// and scale: p < free_thresh and not p > occupied_thresh; raw: an average below 1).
// Occupied (100), unknown (-1) and scale mode's in-between costs (1-99) are all occupied,
// as a planner treats unknown space: not known to be free, so not driven into.
//
// The YAML is read by a small reader of the flat format map files use: `key: value` lines,
// `#` comments, plain or quoted scalars, [a, b, c] lists (or "- item" lines under a key).
// Unknown keys are warnings; missing keys and bad values are errors, with file:line:col.
#pragma once

#include <optional>
#include <string>

#include "spbd/world/occupancy_grid.h"
#include "spbd/world/world_diagnostic.h"

namespace spbd::world {

struct RosMap {
  OccupancyGrid grid;
  std::string image_path;  // the image file as resolved from the YAML file's folder
};

// nullopt when the map cannot be loaded; the reasons are in `diagnostics` (whose texts
// keep the YAML file, for carets).
std::optional<RosMap> load_ros_map(const std::string& yaml_path, WorldDiagnostics& diagnostics);

}  // namespace spbd::world
