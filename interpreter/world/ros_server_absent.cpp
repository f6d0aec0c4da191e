// serve_over_ros when spbd is built without ROS (world/ros/ has the real one).
#include "spbd/world/ros_server.h"

#ifndef SPBD_WITH_ROS
namespace spbd::world {

bool serve_over_ros(Simulator&, const RosServeOptions&, const std::function<bool()>&, std::string& error) {
  error = "this spbd was built without ROS (configure with -DSPBD_ROS=ON, with Debian's ROS packages: ./setup.sh "
          "installs them)";
  return false;
}

}  // namespace spbd::world
#endif
