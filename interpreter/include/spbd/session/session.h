// A session: one robot and its world (a Backend: simulated or over ROS), the predicate
// models, a .task document, and the playback in progress. What the REPL and the studio share: each is
// a front end that turns what the user types or touches into these calls.
//
// Every call answers with a Reply: whether it worked, and text for a person (a
// diagnostic with file:line:col, a trace line, a list of facts). No call throws for
// bad input; none leaves the robot moving when a playback ends.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/session/backend.h"
#include "spbd/runtime/playback.h"

namespace spbd::session {

struct Options {
  RobotChoice robot;                   // --robot: sim (the world's first robot) or ros[:NAMESPACE]
  std::string ros_topics = "stage_ros";  // --ros-topics: a ROS robot's topic names
  std::string map_topic;               // --map-topic: a ROS robot's map from a topic ("/map")
  std::string world;                   // a Stage worldfile or a ROS map (.yaml): simulated, or the ROS robot's room
  std::optional<robot::Pose2D> start;  // on a map: where the robot starts
  std::vector<std::string> model_files;
  uint64_t seed = 1;
  double max_time = 600;               // seconds of robot time a playback may take
};

struct Reply {
  bool ok = true;
  std::string text;  // for a person; may be empty; ends with a newline when not
};

// Where a piece of typed text came from, for diagnostics: "repl:12", the column of its
// first byte in that line (1-based), and the whole line as typed (for the caret).
struct TypedAt {
  std::string name = "repl";
  int line = 1;
  int column = 1;
  std::string typed;  // the whole line; empty: the text itself, from column 1
};

// How far to advance a playback.
struct Advance {
  enum class Until { End, Ticks, Transition, Seconds };
  Until until = Until::End;
  double amount = 0;  // ticks or seconds
  // When the advance ends and the playback (or demonstration) goes on, the robot is told
  // to stop: a pause. A caller that ticks on at once (the studio, tick by tick in real
  // time) says false, so that a real robot keeps moving between its ticks, and calls
  // halt() when it pauses.
  bool stop_after = true;
};

// A transition of the recording a task was compiled from, as the editor shows it: a dot
// on the map at its pose, the step it became if the task still has it, what held there.
struct TransitionView {
  size_t number = 1;                 // in the recording, counted from 1 as a person counts
  robot::Pose2D pose;                // metres, radians
  double time = 0;                   // seconds since the recording began
  std::string from, to;              // motor states
  std::optional<size_t> step;        // the task's step (1-based) that came from it; none: left out or discarded
  std::string step_text;             // the step compile writes for it: what restoring inserts
  std::string why;                   // the rule that guessed it, and whether compile kept it
  std::vector<std::string> observed; // what held, as the text writes atoms
};

struct Transitions {
  Reply reply;  // why there are none: no such task, no `from`, an unreadable recording
  std::vector<TransitionView> list;
};

class Session {
 public:
  // Loads the world and the models; errors (with file:line:col) in the reply, and no session.
  static std::unique_ptr<Session> open(const Options& options, Reply& reply);
  // The same on a backend already open (an embedding program's own); `options.world`,
  // `start` and `robot` are then only what recordings and messages name.
  static std::unique_ptr<Session> open(std::unique_ptr<Backend> backend, const Options& options, Reply& reply);
  ~Session();

  // --- the document --------------------------------------------------------------
  Reply load(const std::string& path);
  // load, or, where no file is there yet, a new empty document that save writes there.
  Reply open(const std::string& path);
  Reply save(const std::string& path = "");        // "": where it was loaded from
  Reply check() const;
  Reply formatted() const;                          // the canonical text, or why not
  // Defines or redefines the tasks of `text` (one or more `task` definitions), exactly
  // as typed: a task of the same name is replaced in place, a new one appended.
  Reply define(const std::string& text, const TypedAt& at);
  // An intention-capture edit in its command form ({"choose", "demo_1", "3", "at(1, 0)"};
  // syntax/edit.h, docs/editing.md) applied to the document; undo() takes back the last.
  Reply edit(const std::vector<std::string>& words);
  Reply undo();
  const std::string& path() const;
  const std::string& text() const;
  std::vector<std::string> task_names() const;
  std::vector<std::string> predicate_names() const;

  // --- playback ------------------------------------------------------------------
  // Begins a task of the document; `args` as "name=value" (text units). Stops what ran.
  Reply begin(const std::string& task, const std::vector<std::string>& args);
  // Begins one command: "goto" (x, y), "move_by" (d), "turn_by" (a), "turn_to" (a), in
  // metres and degrees; advance() then carries it out. While demonstrating it is queued
  // behind what the live driver has yet to do. The reply says which.
  Reply drive(const std::string& command, const std::vector<double>& values);
  // Holds a motor state (forward, backward, turn_left, turn_right) as a person holds a
  // drive button: for `seconds` of robot time from now, and said again while it is held,
  // that much longer (not begun again); a hold no longer said runs out and the robot
  // stops, so a page that lost its connection stops the robot. While demonstrating it is
  // recorded as that motor state held; otherwise it runs as that motor state's step.
  Reply hold(const std::string& state, double seconds);
  // The button let go: the held motor state ends now and the robot stops.
  Reply release();
  // Advances the playback; `cancelled` is polled every tick (Ctrl-C): the playback
  // pauses, the robot is stopped and waits. The reply says how it ended or where it is.
  Reply advance(const Advance& how, const std::function<bool()>& cancelled = {});
  Reply stop();
  // Puts the robot at `pose` (a simulated one), ending what ran; refused while a
  // demonstration is recorded, where the robot would not fit, and for a real robot.
  // Relative predicates (movedBy, turnedBy) count from there.
  Reply place(const robot::Pose2D& pose);
  // The robot back where its world starts it (place() at the world's start).
  Reply put_back();
  // The whole world back as its file starts it: the robots at their starts, standing
  // still, the moving objects at theirs, their walks begun anew; the trail drawn so far
  // cleared. What ran ends; refused while a demonstration is recorded, and for a real
  // robot. The robot's clock goes on.
  Reply reset_world();
  // The robot where the demonstration that task `name` was compiled from began (place()
  // at its recording's start): a replay from where it was shown.
  Reply put_at_demonstration_start(const std::string& name);
  // Tells the robot to stop, and nothing else: a paused playback or demonstration goes on
  // when advanced again (the studio's pause).
  void halt();
  bool running() const;   // a playback has begun and not ended (paused or not)
  std::string running_task() const;
  // Each trace event as it happens.
  void on_event(std::function<void(const runtime::TraceEvent&)> sink);

  // --- demonstration (docs/demonstration.md) -----------------------------------------
  // Begins recording a demonstration to `path` (JSON Lines, docs/recording.md; "": the
  // first free demo_N.json beside the document). Until demo_stop(), drive() gives the
  // recording's live driver its commands (a goto is a waypoint pointed at; several queue
  // up as a path), advance() runs the recording, stop() halts the robot and drops what
  // was queued, and the recording goes on. A running playback must be stopped first.
  Reply demo_start(const std::string& path = "");
  // Ends the recording and saves it (atomically); the reply says where, and what it holds.
  Reply demo_stop();
  // Defines task NAME compiled from the last recording (its guesses marked `guessed`), or
  // redefines it in place; NAME "" names it after the recording's file.
  Reply demo_compile(const std::string& name);
  // Moves waypoint `index` of the demonstration (given and not yet reached) to (x, y):
  // the studio's drag of a waypoint, even while the robot heads there.
  Reply demo_repoint(size_t index, double x, double y);
  // Puts a new waypoint at (x, y) into the demonstration's path just before waypoint
  // `before` (not yet reached): the studio's drag of the path between two waypoints.
  Reply demo_insert(size_t before, double x, double y);
  bool demonstrating() const;
  // The transitions of the recording task `task` names (`from "..."`, relative to the
  // document's folder), each with the step it became.
  Transitions transitions(const std::string& task) const;
  // Puts the step of transition `number` (from 1, as transitions() lists them) back into
  // `task`, where it belongs among the steps that came from the recording (an `insert`
  // edit: undo takes it back).
  Reply restore(const std::string& task, size_t number);
  // The recording's file while demonstrating, or the last one's after.
  std::string demo_path() const;

  // --- the robot and its world -----------------------------------------------------
  // `atom` as typed ("near(robot, _)"): whether it holds; with `_`, which atoms hold.
  Reply query(const std::string& atom, const TypedAt& at);
  Reply facts();           // every atom that holds now, with measured values
  Reply show() const;      // pose, time, the running tasks, the last trace lines
  Reply render(const std::string& png_path) const;
  double time() const;     // robot time, seconds
  bool robot_keeps_time() const;  // its clock goes on by itself (Backend::keeps_time)
  robot::Pose2D pose() const;

  // --- for a graphical front end (the studio): the whole text, edits and state as JSON
  // Replaces the whole document with `text`, kept even when it has errors (the reply
  // says them; ok only when it checks cleanly); undo() takes it back. Stops what ran.
  Reply replace_text(const std::string& text);
  // An edit in its JSON form (spbd/program/edit_json.h), as edit() does it.
  Reply edit_json(const std::string& json);
  // Grows by one with every change of the document's text (load, define, edits, undo).
  uint64_t version() const;
  // The document (session/README.md shows the keys): its version, path, whether it
  // checks, the diagnostics with line:col, and each task's steps with their place in the
  // text, guard atoms, and the @(x, y, a) pose and seen { } atoms a demonstration left.
  std::string document_json() const;
  // The world to draw: the floorplan grid as runs of occupied cells, the objects as
  // polygons in world coordinates, the robot's footprint.
  std::string world_json() const;
  // The robot now: time, pose (degrees), what runs and where, the planned path still to
  // go of its goto ("plan"), whether a demonstration is
  // being recorded and the waypoints it has yet to reach, the moving objects' poses, and
  // with `laser` the laser's hit points in world coordinates.
  std::string robot_json(bool laser) const;
  // transitions(task) as JSON: {"ok", "message", "transitions": [{"number" (from 1),
  // "pose", "time", "from", "to", "step" (null: not in the task), "step_text", "why",
  // "observed"}]}.
  std::string transitions_json(const std::string& task) const;
  // The predicates a guard may use, for the editor's picker and its shapes: each with its
  // arguments (name, kind, whether a number, the words a symbolic kind takes), the command
  // that achieves it, its one-line summary and its model's parameters as tuned (metres,
  // radians); and the robot's reach from its centre on each side and its fiducial
  // finder's range and field of view (what the side and spotting predicates measure).
  std::string predicates_json() const;
  // The overhead view (render()'s picture) as PNG bytes; empty, with `error`, on failure.
  std::string overhead_png(std::string& error) const;

  class Impl;

 private:
  explicit Session(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace spbd::session
