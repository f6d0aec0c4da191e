// Running a simulation without a screen: every robot driven at a fixed velocity for a
// while, each step and collision reported as an event (for `spbd sim`, tests, benches).
#pragma once

#include <functional>
#include <string>

#include "spbd/world/simulator.h"

namespace spbd::world {

struct HeadlessRun {
  double duration = 10;       // seconds of robot time
  robot::Velocity drive;      // commanded to every robot
  bool realtime = false;      // pace steps to the wall clock
};

struct SimEvent {
  enum class Kind { Pose, Collision };
  Kind kind = Kind::Pose;
  double time = 0;
  std::string robot;
  Pose2D pose;
  std::string with;  // Collision: what was hit
};

// Steps `sim` until `run.duration`; calls `on_event` with every robot's pose after each
// step, and with each collision as it happens. Every robot is stopped at the end.
void run_headless(Simulator& sim, const HeadlessRun& run, const std::function<void(const SimEvent&)>& on_event);

// One JSON object on one line: {"t":1.5,"event":"pose","robot":"r0","pose":[x,y,a_degrees]}.
// Numbers are printed with fixed precision (4 decimals for metres, 2 for degrees), so
// that traces compare equal on every machine.
std::string to_jsonl(const SimEvent& event);

}  // namespace spbd::world
