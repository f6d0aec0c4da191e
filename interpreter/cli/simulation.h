// What the subcommands that drive the simulated robot share (run, demo record): the
// predicate models, the world loaded from its file, the simulator, its map and objects.
// Errors are printed, prefixed by the command's name ("spbd run: ...").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/perception/perception.h"
#include "spbd/session/session.h"
#include "spbd/world/occupancy_grid.h"
#include "spbd/world/simulator.h"

namespace spbd::cli {

// The standard models and the user's files; nullopt (errors printed) if one fails.
std::optional<perception::Perception> load_perception(const std::vector<std::string>& model_files);

struct Simulation {
  std::unique_ptr<world::Simulator> sim;
  world::OccupancyGrid map;                     // what goto plans on
  std::vector<perception::WorldObject> objects;  // what predicates may name
};

// The world of `path` (a worldfile or a map; `start` = x, y, degrees, for a map) in the
// simulator with `seed`; nullopt (diagnostics printed) if it cannot be loaded or has no robot.
std::optional<Simulation> load_simulation(const std::string& command, const std::string& path,
                                          const std::vector<double>& start, uint64_t seed);

// A session on `world` with the models and the seed (the REPL's and the studio's); null
// (the diagnostics printed) if the world or a model cannot be read.
std::unique_ptr<session::Session> open_session(const std::string& world, const std::vector<std::string>& model_files,
                                               uint64_t seed);

}  // namespace spbd::cli
