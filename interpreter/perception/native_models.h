// Native twins of the standard predicate models: the same answers as stdlib/models/*.lua
// (their specification: native_models_test.cpp runs both on a corpus of frames and
// requires identical answers), computed the same way, operation for operation, so that
// even the edges of every tolerance agree.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/perception/perception.h"

namespace spbd::perception {

enum Side { kFront, kBack, kLeft, kRight };  // the order of SIDES in _common.lua
std::optional<Side> side_named(std::string_view word);

// The directions of each sensor's beams (directions_of() in _common.lua), kept from
// frame to frame.
class BeamDirections {
 public:
  struct Beams {
    double yaw = 0, first = 0, step = 0;
    size_t n = 0;
    std::vector<double> cos, sin;
  };
  const Beams& of(const robot::RangeScan& scan);

 private:
  std::map<std::string, Beams, std::less<>> by_sensor_;
};

// One frame as the native twins see it; what several models need is worked out once.
class Scene {
 public:
  Scene(const robot::SensorFrame& frame, const Context& context, BeamDirections& beams);
  const robot::SensorFrame& frame;
  const Context& context;
  robot::Pose2D pose;                // best_pose(frame)
  std::array<double, 4> reach{};     // how far the footprint reaches on each side
  // clearance() of _common.lua.
  double clearance(Side side, double half_width);
  bool bumper(Side side) const;

 private:
  BeamDirections& beams_;
  std::vector<std::pair<double, std::array<double, 4>>> clearances_;  // by half width
  std::array<double, 4> clearances(double half_width) const;
};

// The reach of a footprint on each side (front: its largest x, back: minus its smallest
// x, left: its largest y, right: minus its smallest y); the radius where it has none.
std::array<double, 4> reach_of(const robot::RobotDescription* robot);

class NativeModel {
 public:
  virtual ~NativeModel() = default;
  // Reads the parameters (as the Lua model holds them, after tuning).
  virtual void configure(const std::map<std::string, double>& params) = 0;
  // The host has checked the arguments: their number and kinds, and object names.
  virtual bool test(const std::vector<Arg>& args, Scene& scene) const = 0;
  virtual void observe(Scene& scene, std::vector<std::vector<Arg>>& out) const = 0;
};

// The twin of a standard model; null when it has none.
std::unique_ptr<NativeModel> native_twin(std::string_view predicate);

}  // namespace spbd::perception
