// What the subcommands that drive a robot share (run, demo record, repl, studio): the
// --robot option, and the models and the robot opened through the session's backends.
// Errors are printed, prefixed by the command's name ("spbd run: ...").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "spbd/perception/perception.h"
#include "spbd/session/backend.h"
#include "spbd/session/session.h"

namespace spbd::cli {


// The standard models and the user's files; nullopt (errors printed) if one fails.
std::optional<perception::Perception> load_perception(const std::vector<std::string>& model_files);

struct RobotWanted {
  std::string robot = "sim";  // as --robot took it
  std::string ros_topics = "stage_ros";  // as --ros-topics took it
  std::string map_topic;      // as --map-topic took it ("": the world's map)
  std::string world;          // sim: required; ros: the room, optional
  std::vector<double> start;  // x, y, degrees; empty: the world's
  uint64_t seed = 1;
};

// Adds to `cmd` --robot sim|ros|ros:NAMESPACE, --ros-topics stage_ros|rosaria|p2os (the
// names of a ROS robot's topics) and --map-topic TOPIC (its map from a ROS topic).
void add_robot_option(CLI::App* cmd, std::string& robot, std::string& topics, std::string& map_topic);

// The backend's options as asked for; nullopt (the usage error printed) when --robot is
// none of its forms, or a simulated robot has no --world.
std::optional<session::BackendOptions> backend_options(const std::string& command, const RobotWanted& wanted);

// The backend of `options`; null (diagnostics printed) if it cannot be opened.
std::unique_ptr<session::Backend> open_robot(const session::BackendOptions& options);

// A session on that robot with the models (the REPL's and the studio's); null (the
// diagnostics printed) if the robot, its world or a model cannot be had.
std::unique_ptr<session::Session> open_session(const session::BackendOptions& options,
                                               const std::vector<std::string>& model_files);

}  // namespace spbd::cli
