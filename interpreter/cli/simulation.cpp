// Loading the models, the world and the simulator for run and demo record, and a
// session for the REPL and the studio.
#include "cli/simulation.h"

#include <iostream>
#include <numbers>

#include "spbd/perception/world_objects.h"
#include "spbd/world/loader.h"

namespace spbd::cli {

std::optional<perception::Perception> load_perception(const std::vector<std::string>& model_files) {
  perception::Options po;
  po.model_files = model_files;
  auto created = perception::Perception::create(po);
  for (const perception::ModelError& e : created.errors) std::cerr << e.text() << "\n";
  return std::move(created.perception);
}

std::optional<Simulation> load_simulation(const std::string& command, const std::string& path,
                                          const std::vector<double>& start, uint64_t seed) {
  world::WorldDiagnostics ds;
  world::LoadOptions load;
  if (start.size() == 3) load.start = robot::Pose2D{start[0], start[1], start[2] * std::numbers::pi / 180};
  std::optional<world::World> w = world::load_world(path, load, ds);
  std::cerr << ds.render();
  if (!w) return std::nullopt;
  if (w->robots.empty()) return std::cerr << "spbd " << command << ": " << path << ": the world has no robot\n", std::nullopt;
  Simulation s;
  s.sim = std::make_unique<world::Simulator>(std::move(*w), seed);
  s.map = world::map_of(s.sim->world());
  s.objects = perception::objects_of(s.sim->world());
  return s;
}

std::unique_ptr<session::Session> open_session(const std::string& world, const std::vector<std::string>& model_files,
                                               uint64_t seed) {
  session::Options so;
  so.world = world;
  so.model_files = model_files;
  so.seed = seed;
  session::Reply opened;
  std::unique_ptr<session::Session> s = session::Session::open(so, opened);
  std::cerr << opened.text;
  return s;
}

}  // namespace spbd::cli
