// Loading a World: a Stage worldfile (.world), or a ROS map_server map (.yaml) with a
// Pioneer 3-DX on it. Mistakes are diagnostics with file:line:col, never a crash.
#pragma once

#include <optional>
#include <string>

#include "spbd/world/world.h"
#include "spbd/world/world_diagnostic.h"
#include "spbd/world/worldfile.h"

namespace spbd::world {

struct LoadOptions {
  std::optional<Pose2D> start;   // for a map: where the robot starts (default the origin)
  std::string robot_name = "robot";
};

std::optional<World> load_world(const std::string& path, const LoadOptions& options, WorldDiagnostics& diagnostics);

// The World a parsed worldfile describes. Models and properties spbd does not simulate
// are reported once each (file and line) as warnings, and skipped.
World build_world(const Worldfile& file, WorldDiagnostics& diagnostics);

}  // namespace spbd::world
