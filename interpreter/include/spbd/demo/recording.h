// A recording of a demonstration: the motor-state transitions, each with the time, the
// pose and every predicate observed then, and a sampled path; and its file format
// (docs/recording.md): JSON Lines, written line by line as the demonstration goes on,
// so that a crash loses at most the last line.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "spbd/perception/perception.h"
#include "spbd/program/program.h"
#include "spbd/robot/robot.h"
#include "spbd/syntax/diagnostic.h"

namespace spbd::demo {

using program::MotorState;

inline constexpr const char* kRecordingFormat = "spbd-recording";
// The newest version this spbd reads and writes. A recording is written with the least
// version that reads it: 1, unless it was driven by live commands (2).
inline constexpr int kRecordingVersion = 2;

// How the robot was driven.
// How the robot was driven: to waypoints given at the start, by a drive script, from a
// velocity log, or live, by commands given while the demonstration ran (the REPL's
// goto, forward and turn; the studio's taps).
enum class DrivenBy { Waypoints, DriveScript, VelocityLog, Commands };
std::string_view driven_by_name(DrivenBy d);

struct RecordingHeader {
  std::string world;          // the world file, as given
  uint64_t seed = 1;
  std::string robot;          // the robot's name
  robot::Pose2D start;        // metres, radians
  double tick = 0.1;          // seconds between samples of the motor state
  DrivenBy driven_by = DrivenBy::Waypoints;
  std::string source;         // the drive script or velocity log, when one was given
  std::vector<robot::Point2D> waypoints;  // pointed at, in order (Waypoints; for Commands, as the gotos give them)
};

// A command given live (DrivenBy::Commands): "goto" (x, y in metres), "move_by" (m),
// "turn_by" and "turn_to" (radians), a motor state held for some seconds, or "stop"
// (the user cancelled what was under way and queued).
struct GivenCommand {
  double time = 0;                  // seconds since the recording began
  std::string name;
  std::vector<double> args;         // SI units
  std::optional<size_t> waypoint;   // a goto's waypoint: a new one, or one it moves (a drag)
};

// A live goto's waypoint into the header: the next one is added, one given before is
// moved there (a drag). False, and nothing changed, for an index beyond the next.
bool place_waypoint(RecordingHeader& header, size_t index, robot::Point2D point);

// An observed atom: the measured values (SI units) and the text in the .task's units.
struct ObservedAtom {
  perception::Atom atom;
  std::string text;  // "orientation(90)", "at(1.02, 0)"
};

struct Transition {
  double time = 0;                   // seconds since the recording began
  robot::Pose2D pose;                // the true pose when the robot gives one, else odometry
  MotorState from = MotorState::Neutral;
  MotorState to = MotorState::Neutral;
  std::optional<size_t> waypoint;    // the waypoint (index) the robot had just reached
  std::optional<size_t> command;     // live: the command (index) carried out when the new state began
  std::vector<ObservedAtom> observed;
  std::vector<std::string> errors;   // models that failed here (their atoms are missing)
};

struct PathSample {
  double time = 0;
  robot::Pose2D pose;
};

struct RecordingEnd {
  double time = 0;
  robot::Pose2D pose;
  std::string reason;  // "the drive script ended", "goto(3.00, 4.00) failed: ..."
};

struct Recording {
  RecordingHeader header;
  std::vector<Transition> transitions;
  std::vector<PathSample> path;
  std::vector<GivenCommand> commands;  // live commands, in the order given
  std::optional<RecordingEnd> end;  // none when the recording was cut short
};

// One line of the file (without its line feed) for each part.
std::string header_line(const RecordingHeader& header);
std::string transition_line(const Transition& transition, size_t index);
std::string path_line(const PathSample& sample);
std::string command_line(const GivenCommand& command, size_t index);
std::string end_line(const RecordingEnd& end);
// The whole file.
std::string recording_text(const Recording& recording);

struct ReadRecording {
  std::optional<Recording> recording;          // also when cut short (with a warning)
  std::vector<syntax::Diagnostic> diagnostics;  // offsets into the text read
};

// Reads a recording's text: a foreign file, a newer version or a bad field is an
// error; a recording cut short (no end line, an incomplete last line) is read up to its
// last whole line with a warning.
ReadRecording read_recording(std::string_view text);

// Writes a recording as it is made: each line goes to `path`.partial at once (flushed),
// and finish() saves the whole text at `path` atomically and removes the partial file.
// A crash leaves the partial file, which read_recording() reads with a warning.
class RecordingWriter {
 public:
  explicit RecordingWriter(std::string path);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // An error message when the partial file cannot be written; empty when all is well.
  const std::string& error() const { return error_; }
  void add(const std::string& line);
  // Saves `path`; an error message, or empty.
  std::string finish();
  std::string partial_path() const { return path_ + ".partial"; }

 private:
  std::string path_;
  std::string text_;
  std::FILE* partial_ = nullptr;
  std::string error_;
};

}  // namespace spbd::demo
