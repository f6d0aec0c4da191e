// Controllers carry out one motion command each on a robot: goto(x, y), turn_to(a),
// move_by(d), turn_by(a). Playback makes one per command, calls start() with the frame
// of the tick the command begins on, then tick() with every frame until the status is
// Done or Failed, commanding the velocity each tick returns.
//
// Promises of every controller: the velocity returned is within the robot's
// MotionLimits (the backend limits acceleration); Done and Failed come with zero
// velocity and are final (later ticks repeat them); a robot stalled or pressing a bumper
// for longer than stall_timeout fails the command. Poses come from frame.true_pose when
// the backend knows it, else from frame.odometry.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spbd/control/planner.h"
#include "spbd/robot/robot.h"

namespace spbd::control {

using robot::Pose2D;

enum class Status { Running, Done, Failed };

struct TickResult {
  robot::Velocity velocity;
  Status status = Status::Running;
  std::string reason;  // for a user, when Failed: "the robot is stuck against an obstacle at (3.10, 0.00)"
};

// What every controller shares.
struct ControllerOptions {
  double stall_timeout = 1.0;  // seconds stalled (frame.stalled or a bumper) before the command fails
  double braking = 0.5;        // the fraction of the acceleration limits planned for slowing to the goal
  double min_speed = 0.03;     // m/s: the least speed short of the goal, so the last centimetres are covered
  double min_turn_rate = 0.05; // rad/s: the same for turning
  // A command that begins in contact (a bumper pressed, or the last step a collision)
  // first backs the robot out of it: away from the contact, at `way_out_speed`, until
  // it is clear and `way_out` metres from where it was. A move_by that leaves the
  // contact by itself needs none.
  double way_out = 0.10;       // metres
  double way_out_speed = 0.1;  // m/s
};

class Controller {
 public:
  Controller(const robot::MotionLimits& limits, const ControllerOptions& options);
  virtual ~Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // The command begins: relative commands measure from the pose in `frame`.
  void start(const robot::SensorFrame& frame);
  // The velocity to command now, and whether the command still runs. Starts the
  // command first if start() was not called.
  TickResult tick(const robot::SensorFrame& frame);

  Status status() const { return status_; }
  const std::string& reason() const { return reason_; }
  // The command as the text would write it: "goto(3.00, 4.00)", "turn_by(270)".
  virtual std::string describe() const = 0;

 protected:
  // The command's own start; a reason when it cannot run at all (the command fails).
  virtual std::optional<std::string> begin(const Pose2D& pose, const robot::SensorFrame& frame) = 0;
  // The velocity wanted now (it is clamped to the limits afterwards), or Done / Failed.
  virtual TickResult steer(const Pose2D& pose, const robot::SensorFrame& frame) = 0;
  // Whether the command's own motion takes the robot out of this contact (no way out
  // is needed first).
  virtual bool leaves(const robot::Bumpers& /*contact*/) const { return false; }

  const robot::MotionLimits& limits() const { return limits_; }
  // The fastest speed (m/s or rad/s) from which the robot still stops within `remaining`
  // braking at options.braking of `accel`, kept within [floor, ceiling].
  double approach_speed(double remaining, double accel, double floor, double ceiling) const;
  // A turn rate toward `error` radians away, slowing as it closes.
  double turn_rate_toward(double error) const;
  static TickResult running(robot::Velocity v) { return {v, Status::Running, {}}; }
  static TickResult done() { return {{}, Status::Done, {}}; }
  static TickResult failed(std::string reason) { return {{}, Status::Failed, std::move(reason)}; }

 private:
  TickResult finish(TickResult result);
  bool stalled_too_long(const robot::SensorFrame& frame);
  void begin_command(const robot::SensorFrame& frame);
  std::optional<TickResult> way_out(const robot::SensorFrame& frame);
  robot::Velocity clamp(robot::Velocity v) const;

  robot::MotionLimits limits_;
  ControllerOptions options_;
  bool started_ = false;
  Status status_ = Status::Running;
  std::string reason_;
  std::optional<double> stalled_since_;
  // Backing out of a contact before the command begins: the direction (-1 back, +1
  // ahead), from where; nullopt once out (or when none was needed).
  std::optional<double> way_out_direction_;
  Pose2D way_out_from_;
};

struct TurnOptions {
  double tolerance = 0.035;  // radians (2 degrees) from the target heading or angle
  ControllerOptions common = {};
};

// turn_to(a): face heading `a` (radians in the world frame), turning the shorter way.
class TurnToController : public Controller {
 public:
  TurnToController(double heading, const robot::MotionLimits& limits, const TurnOptions& options = {});
  std::string describe() const override;

 protected:
  std::optional<std::string> begin(const Pose2D& pose, const robot::SensorFrame& frame) override;
  TickResult steer(const Pose2D& pose, const robot::SensorFrame& frame) override;

 private:
  double heading_;
  TurnOptions options_;
};

// turn_by(a): turn by `a` radians, signed (counter-clockwise positive) and not wrapped:
// turn_by(270 degrees) turns three quarters of a circle to the left.
class TurnByController : public Controller {
 public:
  TurnByController(double angle, const robot::MotionLimits& limits, const TurnOptions& options = {});
  std::string describe() const override;
  double turned() const { return turned_; }  // radians so far, unwrapped

 protected:
  std::optional<std::string> begin(const Pose2D& pose, const robot::SensorFrame& frame) override;
  TickResult steer(const Pose2D& pose, const robot::SensorFrame& frame) override;

 private:
  double angle_;
  TurnOptions options_;
  double turned_ = 0;
  double last_yaw_ = 0;
};

struct MoveOptions {
  double tolerance = 0.02;    // metres from the distance asked
  double heading_gain = 2.0;  // rad/s per radian of drift from the starting heading
  ControllerOptions common = {};
};

// move_by(d): straight ahead for d > 0, straight back for d < 0, along the heading the
// robot had at the start.
class MoveByController : public Controller {
 public:
  MoveByController(double distance, const robot::MotionLimits& limits, const MoveOptions& options = {});
  std::string describe() const override;
  double moved() const { return moved_; }  // metres so far along the starting heading, signed

 protected:
  std::optional<std::string> begin(const Pose2D& pose, const robot::SensorFrame& frame) override;
  TickResult steer(const Pose2D& pose, const robot::SensorFrame& frame) override;
  bool leaves(const robot::Bumpers& contact) const override;

 private:
  double distance_;
  MoveOptions options_;
  Pose2D origin_;
  double moved_ = 0;
};

struct GotoOptions {
  double tolerance = 0.10;       // metres from the goal (the `at` predicate's tolerance)
  double lookahead = 0.4;        // metres along the path to the point pure pursuit steers for
  double speed = 1.0;            // the fraction of the robot's top speed to cruise at
  double turn_in_place = 1.05;   // radians (60 degrees): a target further off the nose is turned to first
  int max_replans = 5;           // replans for obstacles not on the map before the command fails
  double horizon = 3.0;          // metres of the path ahead that the laser watches
  double map_tolerance = 0.10;   // metres: a laser hit this close to the map's obstacles is one of them
  // On a path planned for the footprint (Plan::tight):
  double align = 0.035;          // radians (2 degrees): how square the robot turns to a leg before driving it
  // Metres short of a corner at which a leg is done: within the planner's turn_slack,
  // where it checked the corner's turn; at a corner the plan says to turn exactly at, the
  // robot comes to it at its least speed for the last `exact_approach` metres and ends
  // the leg within `exact_end` (within the planner's exact_slack).
  double leg_end = 0.01;
  double exact_approach = 0.05;
  double exact_end = 0.003;
  // The heading to arrive at (achieve at(x, y) and orientation(a)): planned for, and
  // turned to on the spot at the goal, within `heading_tolerance`. On a tight path the
  // goal is then come to as an exact corner is.
  std::optional<double> heading = std::nullopt;
  double heading_tolerance = 0.035;
  double slow_clearance = 0.5;   // metres beyond the inscribed circle below which the robot slows ...
  double slowest = 0.3;          // ... down to this fraction of its cruise
  ControllerOptions common = {};
};

// goto(x, y): plan a path, follow it by pure pursuit, slow down for the goal, and plan
// again when the laser shows something that is not on the map across the way ahead. A
// path planned for the footprint through a tight place is driven leg by leg instead:
// square to each leg on the spot, along it, slower near obstacles.
class GotoController : public Controller {
 public:
  // `planner` is copied cheaply (its map is shared until the controller adds obstacles).
  GotoController(Planner planner, Point2D goal, const robot::MotionLimits& limits, const GotoOptions& options = {});
  std::string describe() const override;

  const std::vector<Point2D>& path() const { return path_; }  // the path being followed
  // The corners of the path still to go (after the segment the robot is on), to the goal;
  // empty before the first tick planned it.
  std::vector<Point2D> path_ahead() const;
  int replans() const { return replans_; }
  const Planner& planner() const { return planner_; }

 protected:
  std::optional<std::string> begin(const Pose2D& pose, const robot::SensorFrame& frame) override;
  TickResult steer(const Pose2D& pose, const robot::SensorFrame& frame) override;

 private:
  std::optional<std::string> replan(const Pose2D& from);
  std::string still_blocked() const;
  void advance(Point2D at);
  Point2D lookahead_point(Point2D at) const;
  double remaining(Point2D at) const;
  std::vector<Point2D> unknown_hits(const Pose2D& pose, const robot::SensorFrame& frame) const;
  bool blocks_the_way(const std::vector<Point2D>& hits, Point2D at) const;
  robot::Velocity pursue(const Pose2D& pose);
  robot::Velocity drive_leg(const Pose2D& pose);
  bool at_goal(Point2D at) const;
  bool next_leg(Point2D at);
  bool exact_corner(size_t corner) const;
  double clearance_speed(Point2D at) const;

  Planner planner_;
  Point2D goal_;
  GotoOptions options_;
  std::vector<Point2D> path_;
  size_t segment_ = 0;  // the path segment the robot is on; it only moves forward
  int replans_ = 0;
  bool turning_in_place_ = false;
  bool tight_ = false;          // the path is driven leg by leg (Plan::tight)
  std::vector<double> via_;     // of the plan
  std::vector<bool> exact_;     // of the plan: corners to come to at the least speed, and turn right at
  bool squared_ = false;        // to the current leg, on a tight path
  bool via_turned_ = false;     // to the via heading of the corner the leg starts at
  bool arrived_ = false;        // at the goal, turning to the heading asked for
};

}  // namespace spbd::control
