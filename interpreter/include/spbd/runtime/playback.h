// Playback: runs a checked program's task on a robot, tick by tick, reasoning over
// predicates (docs/semantics.md is the normative description). Each tick: sense, test
// the break conditions and branches of every running block (outermost first), test the
// current step's guard or follow its command, act. Everything it does is a trace event.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/perception/perception.h"
#include "spbd/program/program.h"
#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::runtime {


struct PlaybackOptions {
  double tick = 0.1;             // seconds of robot time per control tick
  double max_time = 0;           // seconds of robot time before it times out; 0: never
  double sensor_timeout = 1.0;   // seconds without a new sensor frame before it stops
  // The motor states' velocities; none: the robot's own (its description's
  // motor_speeds, a worldfile's `motor_speeds`), else robot::MotorSpeeds' defaults.
  std::optional<robot::MotorSpeeds> motors;
  const world::OccupancyGrid* map = nullptr;   // what goto plans on; none: straight lines only
  std::vector<perception::WorldObject> objects; // what predicates may name
  uint64_t seed = 1;                             // for the planner
  std::string file_name = "task";                // for places in the trace: file:line:col
};

enum class Outcome { Running, Completed, Broken, TimedOut, Failed, Error, Stopped };
std::string_view outcome_name(Outcome outcome);

struct TraceEvent {
  enum class Kind { Start, Task, Step, Holds, Break, Branch, Done, Failed, Error, End };
  Kind kind = Kind::Step;
  double time = 0;          // robot time since playback began
  robot::Pose2D pose;       // the robot's pose then
  std::string task;         // the task running
  std::string where;        // "file:line:col" of the text it is about, or ""
  std::string text;         // what happened, for a person
};
std::string_view kind_name(TraceEvent::Kind kind);
// "(1.02, -0.50, 90)": metres with two decimals, whole degrees in (-180, 180], as traces write poses.
std::string pose_text(const robot::Pose2D& pose);
// "  12.30  [pose]  where  text", one line.
std::string to_text(const TraceEvent& event);
// One JSON object: {"t": 12.3, "event": "step", "task": ..., "where": ..., "text": ..., "pose": [x, y, a_deg]}
std::string to_jsonl(const TraceEvent& event);

struct Result {
  Outcome outcome = Outcome::Running;
  std::string reason;  // what ended it, for a person
  double time = 0;
};

// A task's argument as a user types it ("2.5", "90", "front", "intruder", "_"), in
// the units of the text (degrees for an angle), as the value playback binds (SI units).
// Nullopt, with `error` set, when the task has no such parameter or the text does not fit.
std::optional<program::Value> argument_value(const program::Task& task, const std::string& name,
                                             const std::string& text, std::string& error);

// The predicates a program may use with these models: the standard ones and the user's own.
program::Catalog catalog_of(const perception::Perception& perception);

class Playback {
 public:
  // The program, perception and robot must outlive the playback.
  Playback(const program::Program& program, perception::Perception& perception, robot::Robot& robot,
           PlaybackOptions options = {});
  ~Playback();  // stops the robot if playback has not ended
  Playback(const Playback&) = delete;
  Playback& operator=(const Playback&) = delete;

  // Each event as it happens.
  void on_event(std::function<void(const TraceEvent&)> sink);

  // Begins `task` with arguments by parameter name (SI numbers or words); an error
  // (no such task, unknown parameter) ends playback at once.
  void begin(const std::string& task, const std::map<std::string, program::Value>& args = {});
  // One control tick; returns the outcome so far (Running while it goes on).
  Outcome tick();
  // Ticks until the end.
  Result run();
  // Ends playback now, as the user asked (Stopped), and stops the robot.
  void stop(const std::string& why = "stopped by the user");

  Outcome outcome() const;
  Result result() const;
  // The tasks running, outermost first, and the step each is at, as text.
  std::vector<std::string> where() const;
  // The planned path still to go of the goto (or `achieve at`) under way, its corners to
  // the goal; empty when no goto runs.
  std::vector<robot::Point2D> path_ahead() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace spbd::runtime
