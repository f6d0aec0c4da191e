// The three ways to drive a demonstration: waypoints (goto), a drive script, a velocity log.
#include <charconv>
#include <cmath>

#include "spbd/control/controller.h"
#include "spbd/demo/recorder.h"
#include "spbd/syntax/token.h"

namespace spbd::demo {
namespace {

// --- reading the drive script and the velocity log ------------------------------------

struct Word {
  std::string_view text;
  uint32_t offset = 0;
};

// The words of each line, comments dropped; blank lines give no entry.
std::vector<std::vector<Word>> lines_of_words(std::string_view text) {
  std::vector<std::vector<Word>> lines;
  std::vector<Word> line;
  size_t i = 0;
  auto flush = [&] {
    if (!line.empty()) lines.push_back(std::move(line));
    line.clear();
  };
  while (i < text.size()) {
    char c = text[i];
    if (c == '\n') flush(), ++i;
    else if (c == '#') while (i < text.size() && text[i] != '\n') ++i;
    else if (c == ' ' || c == '\t' || c == '\r' || c == ',') ++i;
    else {
      size_t start = i;
      while (i < text.size() && std::string_view(" \t\r\n#,").find(text[i]) == std::string_view::npos) ++i;
      line.push_back({text.substr(start, i - start), static_cast<uint32_t>(start)});
    }
  }
  flush();
  return lines;
}

std::optional<double> number_of(std::string_view s) {
  double v = 0;
  const char* first = s.data();
  if (!s.empty() && s[0] == '+') ++first;
  auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

void report(std::vector<syntax::Diagnostic>& ds, const Word& w, std::string message) {
  ds.push_back({syntax::Severity::Error, w.offset, static_cast<uint32_t>(w.offset + w.text.size()), std::move(message), {}});
}

std::string not_a_state(std::string_view word) {
  std::vector<std::string_view> states(std::begin(syntax::kMotorStates), std::end(syntax::kMotorStates));
  std::string_view near = syntax::closest_word(word, states);
  return "'" + std::string(word) + "' is not a motor state" +
         (near.empty() ? " (neutral, forward, backward, turn_left, turn_right)" : "; did you mean '" + std::string(near) + "'?");
}

std::optional<DriveLine> drive_line(const std::vector<Word>& ws, std::vector<syntax::Diagnostic>& ds) {
  auto state = motor_state_named(ws[0].text);
  if (!state) return report(ds, ws[0], not_a_state(ws[0].text)), std::nullopt;
  if (ws.size() < 2)
    return report(ds, ws[0], "'" + std::string(ws[0].text) + "' needs the seconds to hold it: " +
                                 std::string(ws[0].text) + " 2.5"), std::nullopt;
  auto seconds = number_of(ws[1].text);
  if (!seconds || *seconds <= 0)
    return report(ds, ws[1], "the seconds must be a positive number, not '" + std::string(ws[1].text) + "'"), std::nullopt;
  if (ws.size() > 2)
    return report(ds, ws[2], "a line holds one motor state and its seconds; '" + std::string(ws[2].text) + "' is extra"),
           std::nullopt;
  return DriveLine{*state, *seconds};
}

std::optional<VelocitySample> log_line(const std::vector<Word>& ws, double last, std::vector<syntax::Diagnostic>& ds) {
  if (ws.size() != 3)
    return report(ds, ws.size() > 3 ? ws[3] : ws[0],
                  "a line holds three numbers: the time (s), the linear (m/s) and the angular velocity (rad/s)"),
           std::nullopt;
  double v[3];
  for (int i = 0; i < 3; ++i) {
    auto n = number_of(ws[i].text);
    if (!n) return report(ds, ws[i], "'" + std::string(ws[i].text) + "' is not a number"), std::nullopt;
    v[i] = *n;
  }
  if (v[0] < 0) return report(ds, ws[0], "the time must not be negative"), std::nullopt;
  if (v[0] <= last)
    return report(ds, ws[0], "the times must increase: " + std::string(ws[0].text) + " comes after a later or equal time"),
           std::nullopt;
  return VelocitySample{v[0], {v[1], v[2]}};
}

// --- the drivers -----------------------------------------------------------------------

DriveCommand ended(std::string reason) {
  DriveCommand c;
  c.done = true;
  c.reason = std::move(reason);
  return c;
}

DriveCommand moving(robot::Velocity v) {
  DriveCommand c;
  c.velocity = v;
  return c;
}

class ScriptDriver : public Driver {
 public:
  ScriptDriver(DriveScript script, MotorSpeeds speeds) : script_(std::move(script)), speeds_(speeds) {}

  // Each line holds its state from where the lines before it ended.
  DriveCommand next(const robot::SensorFrame&, double now) override {
    double end = 0;
    for (const DriveLine& line : script_.lines) {
      end += line.seconds;
      if (now < end - 1e-9) return moving(velocity_of(line.state, speeds_));
    }
    return ended("the drive script ended");
  }
  void describe(RecordingHeader& h) const override {
    h.driven_by = DrivenBy::DriveScript;
    h.source = script_.text;
  }

 private:
  DriveScript script_;
  MotorSpeeds speeds_;
};

class LogDriver : public Driver {
 public:
  explicit LogDriver(VelocityLog log) : log_(std::move(log)) {}

  // The latest sample at or before now; nothing is commanded before the first.
  DriveCommand next(const robot::SensorFrame&, double now) override {
    if (log_.samples.empty() || now >= log_.samples.back().time - 1e-9) return ended("the velocity log ended");
    robot::Velocity v;
    for (const VelocitySample& s : log_.samples)
      if (s.time <= now + 1e-9) v = s.velocity;
    return moving(v);
  }
  void describe(RecordingHeader& h) const override {
    h.driven_by = DrivenBy::VelocityLog;
    h.source = log_.text;
  }

 private:
  VelocityLog log_;
};

// Each waypoint through goto; at each, the robot stands still for a moment, as it does
// when a user points at the next place only once the robot has arrived (Section IV).
class WaypointDriver : public Driver {
 public:
  WaypointDriver(std::vector<robot::Point2D> waypoints, control::Planner planner, const robot::MotionLimits& limits,
                 WaypointOptions options)
      : waypoints_(std::move(waypoints)), planner_(std::move(planner)), limits_(limits), options_(options) {}

  DriveCommand next(const robot::SensorFrame& frame, double now) override {
    if (pause_until_) {
      if (now < *pause_until_ - 1e-9) return {};
      pause_until_.reset();
    }
    if (next_ >= waypoints_.size()) return ended("the last waypoint was reached");
    if (!goto_) {
      control::GotoOptions o;
      o.tolerance = options_.tolerance;
      goto_ = std::make_unique<control::GotoController>(planner_, waypoints_[next_], limits_, o);
    }
    control::TickResult r = goto_->tick(frame);
    if (r.status == control::Status::Failed) {
      DriveCommand c = ended(goto_->describe() + " failed: " + r.reason);
      c.failed = true;
      return c;
    }
    if (r.status == control::Status::Running) return moving(r.velocity);
    DriveCommand arrived;
    arrived.arrived = next_++;
    goto_.reset();
    if (next_ < waypoints_.size()) pause_until_ = now + options_.pause;
    return arrived;
  }
  void describe(RecordingHeader& h) const override {
    h.driven_by = DrivenBy::Waypoints;
    h.waypoints = waypoints_;
  }

 private:
  std::vector<robot::Point2D> waypoints_;
  control::Planner planner_;
  robot::MotionLimits limits_;
  WaypointOptions options_;
  size_t next_ = 0;
  std::unique_ptr<control::GotoController> goto_;
  std::optional<double> pause_until_;
};

}  // namespace

robot::Velocity velocity_of(MotorState s, const MotorSpeeds& speeds) {
  switch (s) {
    case MotorState::Forward: return {speeds.forward, 0};
    case MotorState::Backward: return {-speeds.backward, 0};
    case MotorState::TurnLeft: return {0, speeds.turn};
    case MotorState::TurnRight: return {0, -speeds.turn};
    case MotorState::Neutral: break;
  }
  return {};
}

std::optional<MotorState> motor_state_named(std::string_view word) {
  for (MotorState s : {MotorState::Neutral, MotorState::Forward, MotorState::Backward, MotorState::TurnLeft,
                       MotorState::TurnRight})
    if (program::motor_state_name(s) == word) return s;
  return std::nullopt;
}

std::optional<DriveScript> parse_drive_script(std::string_view text, std::vector<syntax::Diagnostic>& ds) {
  DriveScript script;
  script.text = std::string(text);
  size_t errors = ds.size();
  for (const auto& ws : lines_of_words(text))
    if (auto line = drive_line(ws, ds)) script.lines.push_back(*line);
  if (ds.size() > errors) return std::nullopt;
  if (script.lines.empty()) {
    ds.push_back({syntax::Severity::Error, 0, 0, "the drive script holds no motor states (lines like: forward 2.5)", {}});
    return std::nullopt;
  }
  return script;
}

std::optional<VelocityLog> parse_velocity_log(std::string_view text, std::vector<syntax::Diagnostic>& ds) {
  VelocityLog log;
  log.text = std::string(text);
  size_t errors = ds.size();
  double last = -1;
  for (const auto& ws : lines_of_words(text))
    if (auto s = log_line(ws, last, ds)) log.samples.push_back(*s), last = s->time;
  if (ds.size() > errors) return std::nullopt;
  if (log.samples.empty()) {
    ds.push_back({syntax::Severity::Error, 0, 0, "the velocity log holds no samples (lines like: 0.0 0.3 0.0)", {}});
    return std::nullopt;
  }
  return log;
}

std::optional<std::vector<robot::Point2D>> parse_waypoints(std::string_view text, std::vector<syntax::Diagnostic>& ds) {
  std::vector<robot::Point2D> points;
  size_t errors = ds.size();
  for (size_t i = 0; i < text.size();) {
    if (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r') {
      ++i;
      continue;
    }
    size_t start = i;
    while (i < text.size() && std::string_view(" \t\r\n").find(text[i]) == std::string_view::npos) ++i;
    Word w{text.substr(start, i - start), static_cast<uint32_t>(start)};
    size_t comma = w.text.find(',');
    auto x = comma == std::string_view::npos ? std::nullopt : number_of(w.text.substr(0, comma));
    auto y = comma == std::string_view::npos ? std::nullopt : number_of(w.text.substr(comma + 1));
    if (!x || !y) report(ds, w, "a waypoint is x,y in metres with no space: 1.5,-2; not '" + std::string(w.text) + "'");
    else points.push_back({*x, *y});
  }
  if (ds.size() > errors) return std::nullopt;
  if (points.empty()) {
    ds.push_back({syntax::Severity::Error, 0, 0, "no waypoints given (\"x,y x,y ...\", metres)", {}});
    return std::nullopt;
  }
  return points;
}

std::unique_ptr<Driver> drive_to_waypoints(std::vector<robot::Point2D> waypoints, control::Planner planner,
                                           const robot::MotionLimits& limits, WaypointOptions options) {
  return std::make_unique<WaypointDriver>(std::move(waypoints), std::move(planner), limits, options);
}

std::unique_ptr<Driver> drive_by_script(DriveScript script, MotorSpeeds speeds) {
  return std::make_unique<ScriptDriver>(std::move(script), speeds);
}

std::unique_ptr<Driver> drive_by_log(VelocityLog log) { return std::make_unique<LogDriver>(std::move(log)); }

}  // namespace spbd::demo
