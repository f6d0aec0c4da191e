// Recording a demonstration while the robot is driven: the motor state classified from
// the commanded velocities each tick, and at each transition the time, the pose and
// every predicate observed (the paper, Section V: "significant events during
// demonstration occur when a change in the robot's state takes place").
//
// Three drivers, each a library object so that the CLI, the REPL and the studio share
// them: to pointed waypoints (goto), by a drive script of motor states held for some
// seconds, and from a velocity log. Recorder talks to the robot only through Robot.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/control/planner.h"
#include "spbd/demo/recording.h"
#include "spbd/perception/perception.h"
#include "spbd/robot/robot.h"

namespace spbd::demo {

// The thresholds of the classifier (docs/demonstration.md gives the reasoning).
struct ClassifierOptions {
  double linear_enter = 0.05;   // m/s: faster than this is forward (or backward)...
  double linear_exit = 0.02;    // ...and it stays so until slower than this
  double angular_enter = 0.15;  // rad/s: turning faster than this, not going, is a turn...
  double angular_exit = 0.05;   // ...until slower than this
  double dwell = 0.3;           // seconds a new state must last before it counts (0: at once)
};

// The motor state commanded, with hysteresis: a new state is taken only when the
// commanded velocity has crossed the entering threshold and stayed in the new state for
// `dwell` seconds; the transition is then dated back to when the new state began.
class MotorClassifier {
 public:
  explicit MotorClassifier(ClassifierOptions options = {}) : options_(options) {}

  // What one command does.
  enum class Event {
    None,       // nothing changes
    Candidate,  // a new state may begin now (pending until it has lasted `dwell`)
    Dropped,    // the pending state ended too soon: it was noise
    Replaced,   // the pending state gave way to another candidate, beginning now
    Committed,  // the pending state has lasted: it is the state now, since pending_since()
  };
  Event classify(robot::Velocity command, double time);
  // Takes the pending state at once (the end of a recording); false if none.
  bool commit_pending();

  MotorState state() const { return state_; }
  double state_since() const { return state_since_; }  // when the state began
  std::optional<MotorState> pending() const { return pending_; }
  double pending_since() const { return pending_since_; }
  // The state a command is, ignoring dwell, with the hysteresis of being in `current`.
  MotorState raw_state(robot::Velocity command, MotorState current) const;

 private:
  ClassifierOptions options_;
  MotorState state_ = MotorState::Neutral;
  std::optional<MotorState> pending_;
  double pending_since_ = 0;
  double state_since_ = 0;
};

// What a driver asks for at one tick.
struct DriveCommand {
  robot::Velocity velocity;
  bool done = false;                // the drive has ended (velocity is ignored)
  bool failed = false;              // ...because it could not go on
  std::string reason;               // why it ended, for a person
  std::optional<size_t> arrived;    // the waypoint reached at this tick
  // Live driving: the commands given since the last tick (the recording writes them),
  // and the command this tick carries out, or whose pause it is.
  std::vector<GivenCommand> given;
  std::optional<size_t> command;
};

class Driver {
 public:
  virtual ~Driver() = default;
  // The command for the tick of `frame`; `now` is seconds since the recording began.
  virtual DriveCommand next(const robot::SensorFrame& frame, double now) = 0;
  // Fills in how it drives (driven_by, source, waypoints).
  virtual void describe(RecordingHeader& header) const = 0;
};

// The velocities of the drive script's motor states: playback's (robot::MotorSpeeds,
// the robot's own when its description has them), so that a script moves as its program will.
using robot::MotorSpeeds;
// The velocity a motor state is driven at.
robot::Velocity velocity_of(MotorState state, const MotorSpeeds& speeds);
// The motor state of that name ("turn_left"), if it is one.
std::optional<MotorState> motor_state_named(std::string_view name);

// A drive script: one motor state held for some seconds a line.
struct DriveLine {
  MotorState state = MotorState::Neutral;
  double seconds = 0;
};
struct DriveScript {
  std::vector<DriveLine> lines;
  std::string text;  // as read, kept in the recording
};
// "forward 2.5" lines, '#' comments, blank lines; diagnostics with offsets into `text`.
std::optional<DriveScript> parse_drive_script(std::string_view text, std::vector<syntax::Diagnostic>& diagnostics);

// A velocity log: from `time` on, the velocity commanded is (linear, angular).
struct VelocitySample {
  double time = 0;  // seconds since the start, increasing
  robot::Velocity velocity;
};
struct VelocityLog {
  std::vector<VelocitySample> samples;
  std::string text;
};
// "t linear angular" lines in SI units (s, m/s, rad/s), '#' comments, blank lines.
std::optional<VelocityLog> parse_velocity_log(std::string_view text, std::vector<syntax::Diagnostic>& diagnostics);

struct WaypointOptions {
  double pause = 0.5;  // seconds the robot stands at each waypoint, as a user would before pointing again
  double tolerance = 0.10;  // metres from a waypoint that reach it (the at predicate's)
};

// "x,y x,y ..." (metres): the places pointed at, in order; diagnostics with offsets into `text`.
std::optional<std::vector<robot::Point2D>> parse_waypoints(std::string_view text,
                                                           std::vector<syntax::Diagnostic>& diagnostics);

std::unique_ptr<Driver> drive_to_waypoints(std::vector<robot::Point2D> waypoints, control::Planner planner,
                                           const robot::MotionLimits& limits, WaypointOptions options = {});
std::unique_ptr<Driver> drive_by_script(DriveScript script, MotorSpeeds speeds = {});
std::unique_ptr<Driver> drive_by_log(VelocityLog log);

// A waypoint given and not yet reached, with the number repoint() knows it by (0 for the
// first goto given, in the order given), so that a page can tell which one a finger drags.
struct WaypointAhead {
  size_t index = 0;
  robot::Point2D point;
};

// Driven live, by commands given while the recording runs: the REPL's goto, forward and
// turn, the studio's taps and drags. Each command is carried out in turn (goto through a
// planned path, as a waypoint; move_by, turn_by and turn_to through their controllers;
// a motor state held for some seconds at the robot's speeds), and the robot stands still
// for a moment after each, as it does when a user waits before giving the next. With no
// command it stands still; it never ends the recording by itself.
class LiveDriver : public Driver {
 public:
  LiveDriver(control::Planner planner, const robot::MotionLimits& limits, MotorSpeeds speeds = {},
             WaypointOptions options = {});
  ~LiveDriver() override;

  // Queues a command (GivenCommand's names and SI units); why not, when it is not one.
  std::optional<std::string> give(const std::string& name, std::vector<double> args);
  // Moves waypoint `index` (a goto given before and not yet reached) to `point`: the robot
  // heads for the new place at once if it was on its way there.
  std::optional<std::string> repoint(size_t index, robot::Point2D point);
  // Puts a new waypoint at `point` into the path, just before waypoint `before` (one not
  // yet reached): the user bent the path between two waypoints. If the robot was on its
  // way to `before`, it heads for the new one first. The new waypoint's index is the next
  // one, as a tap's would be; why not, when `before` is not ahead.
  std::optional<std::string> insert(size_t before, robot::Point2D point);
  // A motor state held as a person holds a button: given again while it is under way
  // (nothing queued after it), its hold is extended to `seconds` from now instead of
  // queued anew, so a button that keeps saying "held" keeps the robot going, and one that
  // falls silent lets it stop. Why not, when `state` is not a motor state or seconds <= 0.
  std::optional<std::string> hold(const std::string& state, double seconds);
  // The button let go: the motor state under way ends now (the pause after it follows)
  // and any still queued is dropped.
  void release();
  // Drops the command under way and those queued: the robot stops.
  void cancel();
  // Nothing under way or queued, and the pause after the last command is over.
  bool idle() const;
  // The reason the last command failed (a goto that found no way), once.
  std::optional<std::string> take_failure();
  // Where the robot is headed: the waypoints given and not yet reached, in order.
  std::vector<WaypointAhead> waypoints_ahead() const;
  // The planned path still to go of the goto under way (its corners to the waypoint);
  // empty when no goto runs.
  std::vector<robot::Point2D> path_ahead() const;

  DriveCommand next(const robot::SensorFrame& frame, double now) override;
  void describe(RecordingHeader& header) const override;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

struct RecorderOptions {
  double tick = 0.1;          // seconds of robot time per sample
  double max_time = 600;      // seconds before the recording ends; 0: never
  double path_every = 0.5;    // seconds between samples of the travelled path
  ClassifierOptions classifier;
};

// Records a demonstration. begin(), then tick() until it returns false, then finish();
// or record() for all three. The robot is stopped however the recording ends (finish()
// and the destructor both stop it).
class Recorder {
 public:
  // Each line of the recording as it is made goes to `sink` (a RecordingWriter's add).
  using Sink = std::function<void(const std::string& line)>;

  Recorder(robot::Robot& robot, perception::Perception& perception, perception::Context context,
           RecorderOptions options = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void on_line(Sink sink) { sink_ = std::move(sink); }
  // `header` gives the world, seed and robot; begin() adds the start, the tick and the driver's part.
  void begin(Driver& driver, RecordingHeader header);
  // One tick: sense, ask the driver, classify, record, act. False once it has ended.
  bool tick();
  // Ends the recording (if tick() has not), stops the robot, records the end.
  const Recording& finish(const std::string& why = "stopped by the user");
  const Recording& record(Driver& driver, RecordingHeader header);

  const Recording& recording() const { return recording_; }
  // What the predicates are asked with now: relative ones measure from where the
  // current motor state began (for queries while the demonstration runs).
  const perception::Context& context() const { return context_; }
  bool ended() const { return ended_; }
  // How it ended: the drive came to its end, could not go on (a goto failed), ran out
  // of time, or was stopped by finish() before either.
  enum class Ending { Running, Done, Failed, TimedOut, Stopped };
  Ending ending() const { return ending_; }

 private:
  void emit(const std::string& line);
  Transition observe_transition(const robot::SensorFrame& frame, MotorState from, MotorState to);
  void commit(const robot::SensorFrame& frame);
  void sample_path(const robot::SensorFrame& frame);
  void take_given(std::vector<GivenCommand>& given);
  void end(const robot::SensorFrame& frame, std::string reason, Ending ending);

  robot::Robot& robot_;
  perception::Perception& perception_;
  perception::Context context_;
  perception::MotionOrigin pending_origin_;
  RecorderOptions options_;
  MotorClassifier classifier_;
  Driver* driver_ = nullptr;
  Sink sink_;
  Recording recording_;
  std::optional<Transition> pending_;
  MotorState state_ = MotorState::Neutral;  // the state recorded last
  double start_time_ = 0;
  double next_path_ = 0;
  bool begun_ = false;
  bool ended_ = false;
  Ending ending_ = Ending::Running;
};

}  // namespace spbd::demo
