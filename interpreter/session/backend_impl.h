// What the backends share inside session/: the world a backend loads, and the ROS backend's
// opening (ros_backend.cpp with SPBD_ROS; without it, an error that says how to build it).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "spbd/session/backend.h"

namespace spbd::session {

// The world of `o.world` with `o.start`; nullopt when it cannot be loaded. `error` holds
// the rendered diagnostics either way (warnings too).
std::optional<world::World> load_backend_world(const BackendOptions& o, std::string& error);

// Why `ns` cannot be a ROS namespace, if it cannot.
std::optional<std::string> bad_ros_namespace(const std::string& ns);

std::unique_ptr<Backend> open_ros_backend(const BackendOptions& o, std::string& error);

}  // namespace spbd::session
