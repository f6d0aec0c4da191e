// The recording file: JSON Lines, one object a line (docs/recording.md), and its reader.
#include "spbd/demo/recording.h"

#include <algorithm>
#include <cerrno>
#include <limits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "spbd/storage/files.h"

namespace spbd::demo {
namespace {

using nlohmann::json;

constexpr MotorState kStates[] = {MotorState::Neutral, MotorState::Forward, MotorState::Backward,
                                  MotorState::TurnLeft, MotorState::TurnRight};
constexpr DrivenBy kDrivers[] = {DrivenBy::Waypoints, DrivenBy::DriveScript, DrivenBy::VelocityLog, DrivenBy::Commands};

// What a live command may be: the commands of the language, a motor state held, or stop.
constexpr const char* kLiveCommands[] = {"goto", "move_by", "turn_by", "turn_to", "neutral", "forward",
                                         "backward", "turn_left", "turn_right", "stop"};

// Six decimals (micrometres, microradians) keep the file short and the same on every machine.
double tidy(double v) {
  double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;
}

json pose_json(const robot::Pose2D& p) { return json::array({tidy(p.x), tidy(p.y), tidy(p.yaw)}); }

json arg_json(const perception::Arg& a) {
  switch (a.kind) {
    case perception::Arg::Kind::Number: return tidy(a.number);
    case perception::Arg::Kind::Word: return a.word;
    case perception::Arg::Kind::Any: break;
  }
  return "_";
}

json atom_json(const ObservedAtom& o) {
  json args = json::array();
  for (const perception::Arg& a : o.atom.args) args.push_back(arg_json(a));
  return {{"predicate", o.atom.predicate}, {"args", args}, {"text", o.text}};
}

}  // namespace

std::string_view driven_by_name(DrivenBy d) {
  switch (d) {
    case DrivenBy::Waypoints: return "waypoints";
    case DrivenBy::DriveScript: return "drive_script";
    case DrivenBy::VelocityLog: return "velocity_log";
    case DrivenBy::Commands: return "commands";
  }
  return "waypoints";
}

bool place_waypoint(RecordingHeader& header, size_t index, robot::Point2D point) {
  std::vector<robot::Point2D>& ws = header.waypoints;
  if (index > ws.size()) return false;
  if (index == ws.size()) ws.push_back(point);
  else ws[index] = point;
  return true;
}

std::string header_line(const RecordingHeader& h) {
  json waypoints = json::array();
  for (const robot::Point2D& p : h.waypoints) waypoints.push_back(json::array({tidy(p.x), tidy(p.y)}));
  int version = h.driven_by == DrivenBy::Commands ? 2 : 1;  // the least version that reads it
  json j = {{"format", kRecordingFormat}, {"version", version}, {"world", h.world},
            {"seed", h.seed}, {"robot", h.robot}, {"start", pose_json(h.start)}, {"tick", tidy(h.tick)},
            {"driven_by", driven_by_name(h.driven_by)}, {"waypoints", waypoints}, {"source", h.source}};
  return j.dump();
}

std::string transition_line(const Transition& t, size_t index) {
  json observed = json::array();
  for (const ObservedAtom& o : t.observed) observed.push_back(atom_json(o));
  json j = {{"type", "transition"}, {"index", index}, {"t", tidy(t.time)}, {"pose", pose_json(t.pose)},
            {"from", program::motor_state_name(t.from)}, {"to", program::motor_state_name(t.to)}};
  if (t.waypoint) j["waypoint"] = *t.waypoint;
  if (t.command) j["command"] = *t.command;
  j["observed"] = observed;
  if (!t.errors.empty()) j["errors"] = t.errors;
  return j.dump();
}

std::string path_line(const PathSample& s) {
  return json{{"type", "path"}, {"t", tidy(s.time)}, {"pose", pose_json(s.pose)}}.dump();
}

std::string command_line(const GivenCommand& c, size_t index) {
  json args = json::array();
  for (double a : c.args) args.push_back(tidy(a));
  json j = {{"type", "command"}, {"index", index}, {"t", tidy(c.time)}, {"command", c.name}, {"args", args}};
  if (c.waypoint) j["waypoint"] = *c.waypoint;
  return j.dump();
}

std::string end_line(const RecordingEnd& e) {
  return json{{"type", "end"}, {"t", tidy(e.time)}, {"pose", pose_json(e.pose)}, {"reason", e.reason}}.dump();
}

// The lines by time, as a recorder writes them (a command before what it causes). The
// header's waypoints are those of the waypoint driver; a live recording's come from its
// command lines.
std::string recording_text(const Recording& r) {
  RecordingHeader header = r.header;
  if (header.driven_by == DrivenBy::Commands) header.waypoints.clear();
  std::string out = header_line(header) + "\n";
  size_t p = 0, c = 0;
  auto until = [&](double t) {
    while (true) {
      bool path = p < r.path.size() && r.path[p].time <= t;
      bool command = c < r.commands.size() && r.commands[c].time <= t;
      if (!path && !command) return;
      if (command && (!path || r.commands[c].time <= r.path[p].time)) out += command_line(r.commands[c], c) + "\n", ++c;
      else out += path_line(r.path[p++]) + "\n";
    }
  };
  for (size_t i = 0; i < r.transitions.size(); ++i) {
    until(r.transitions[i].time);
    out += transition_line(r.transitions[i], i) + "\n";
  }
  until(std::numeric_limits<double>::infinity());
  if (r.end) out += end_line(*r.end) + "\n";
  return out;
}

// --- reading -------------------------------------------------------------------------

namespace {

// One line being read: its JSON, and where its text begins in the file.
struct Line {
  std::string_view text;
  uint32_t begin = 0;
  int number = 0;
};

class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {}
  ReadRecording read();

 private:
  std::vector<Line> split() const;
  bool read_header(const Line& line, Recording& r);
  bool read_record(const Line& line, const json& j, Recording& r);
  bool read_transition(const Line& line, const json& j, Recording& r);
  bool read_command(const Line& line, const json& j, Recording& r);
  std::optional<size_t> index(const Line& line, const json& j, std::string_view field);
  void error(const Line& line, size_t column, std::string message);
  void error_at_field(const Line& line, std::string_view field, std::string message);
  std::optional<double> number(const Line& line, const json& j, std::string_view field);
  std::optional<robot::Pose2D> pose(const Line& line, const json& j, std::string_view field);
  std::optional<MotorState> state(const Line& line, const json& j, std::string_view field);
  std::optional<std::string> string(const Line& line, const json& j, std::string_view field);
  std::optional<ObservedAtom> atom(const Line& line, const json& j);

  std::string_view text_;
  std::vector<syntax::Diagnostic> diagnostics_;
  bool failed_ = false;
};

std::vector<Line> Reader::split() const {
  std::vector<Line> lines;
  size_t at = 0;
  for (int n = 1; at < text_.size(); ++n) {
    size_t nl = text_.find('\n', at);
    size_t stop = nl == std::string_view::npos ? text_.size() : nl;
    std::string_view t = text_.substr(at, stop - at);
    if (!t.empty() && t.back() == '\r') t.remove_suffix(1);
    lines.push_back({t, static_cast<uint32_t>(at), n});
    at = nl == std::string_view::npos ? text_.size() : nl + 1;
  }
  return lines;
}

void Reader::error(const Line& line, size_t column, std::string message) {
  uint32_t at = line.begin + static_cast<uint32_t>(std::min(column, line.text.size()));
  diagnostics_.push_back({syntax::Severity::Error, at, at + 1, std::move(message), {}});
  failed_ = true;
}

// Points at the field's name in the line, so the message's column is the field's.
void Reader::error_at_field(const Line& line, std::string_view field, std::string message) {
  size_t at = line.text.find("\"" + std::string(field) + "\"");
  error(line, at == std::string_view::npos ? 0 : at, std::move(message));
}

std::optional<double> Reader::number(const Line& line, const json& j, std::string_view field) {
  auto it = j.find(std::string(field));
  if (it == j.end()) return error(line, 0, "the record has no '" + std::string(field) + "'"), std::nullopt;
  if (!it->is_number()) return error_at_field(line, field, "'" + std::string(field) + "' must be a number"), std::nullopt;
  return it->get<double>();
}

std::optional<std::string> Reader::string(const Line& line, const json& j, std::string_view field) {
  auto it = j.find(std::string(field));
  if (it == j.end()) return error(line, 0, "the record has no '" + std::string(field) + "'"), std::nullopt;
  if (!it->is_string()) return error_at_field(line, field, "'" + std::string(field) + "' must be a string"), std::nullopt;
  return it->get<std::string>();
}

std::optional<robot::Pose2D> Reader::pose(const Line& line, const json& j, std::string_view field) {
  auto it = j.find(std::string(field));
  if (it == j.end()) return error(line, 0, "the record has no '" + std::string(field) + "'"), std::nullopt;
  if (!it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() || !(*it)[2].is_number())
    return error_at_field(line, field, "'" + std::string(field) + "' must be [x, y, yaw] (metres, radians)"), std::nullopt;
  return robot::Pose2D{(*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>()};
}

std::optional<MotorState> Reader::state(const Line& line, const json& j, std::string_view field) {
  auto name = string(line, j, field);
  if (!name) return std::nullopt;
  for (MotorState s : kStates)
    if (program::motor_state_name(s) == *name) return s;
  error_at_field(line, field, "'" + *name + "' is not a motor state (neutral, forward, backward, turn_left, turn_right)");
  return std::nullopt;
}

std::optional<ObservedAtom> Reader::atom(const Line& line, const json& j) {
  if (!j.is_object() || !j.contains("predicate") || !j["predicate"].is_string() || !j.contains("args") ||
      !j["args"].is_array() || !j.contains("text") || !j["text"].is_string())
    return error_at_field(line, "observed", "each observed atom must be {\"predicate\", \"args\", \"text\"}"), std::nullopt;
  ObservedAtom o;
  o.atom.predicate = j["predicate"].get<std::string>();
  o.text = j["text"].get<std::string>();
  for (const json& a : j["args"]) {
    if (a.is_number()) o.atom.args.push_back(perception::Arg::of(a.get<double>()));
    else if (a.is_string() && a.get<std::string>() == "_") o.atom.args.push_back(perception::Arg::any());
    else if (a.is_string()) o.atom.args.push_back(perception::Arg::of(a.get<std::string>()));
    else return error_at_field(line, "observed", "an atom's arguments are numbers and words"), std::nullopt;
  }
  return o;
}

bool Reader::read_header(const Line& line, Recording& r) {
  json j = json::parse(line.text.begin(), line.text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("format") || j["format"] != kRecordingFormat)
    return error(line, 0, "not an spbd recording (its first line is not {\"format\": \"spbd-recording\", ...})"), false;
  if (!j.contains("version") || !j["version"].is_number_integer())
    return error_at_field(line, j.contains("version") ? "version" : "format", "the recording has no whole-number 'version'"), false;
  int version = j["version"].get<int>();
  if (version > kRecordingVersion)
    return error_at_field(line, "version", "the recording has format version " + std::to_string(version) +
                                               ", newer than this spbd reads (" + std::to_string(kRecordingVersion) +
                                               "): use a newer spbd"), false;
  if (version < 1) return error_at_field(line, "version", "the recording's version must be 1 or more"), false;
  RecordingHeader& h = r.header;
  auto world = string(line, j, "world"), robot = string(line, j, "robot"), source = string(line, j, "source");
  auto driven = string(line, j, "driven_by");
  auto seed = number(line, j, "seed"), tick = number(line, j, "tick");
  auto start = pose(line, j, "start");
  if (!world || !robot || !source || !driven || !seed || !tick || !start) return false;
  h.world = *world, h.robot = *robot, h.source = *source, h.start = *start, h.tick = *tick;
  if (!j["seed"].is_number_unsigned()) return error_at_field(line, "seed", "'seed' must be a whole number, 0 or more"), false;
  h.seed = j["seed"].get<uint64_t>();
  bool known = false;
  for (DrivenBy d : kDrivers)
    if (driven_by_name(d) == *driven) h.driven_by = d, known = true;
  if (!known)
    return error_at_field(line, "driven_by", "'driven_by' must be waypoints, drive_script, velocity_log or commands"), false;
  if (h.driven_by == DrivenBy::Commands && version < 2)
    return error_at_field(line, "driven_by", "a recording driven by commands has version 2 or more"), false;
  const json& w = j.contains("waypoints") ? j["waypoints"] : json::array();
  if (!w.is_array()) return error_at_field(line, "waypoints", "'waypoints' must be a list of [x, y]"), false;
  for (const json& p : w) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      return error_at_field(line, "waypoints", "'waypoints' must be a list of [x, y]"), false;
    h.waypoints.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return true;
}

bool Reader::read_transition(const Line& line, const json& j, Recording& r) {
  auto index = number(line, j, "index"), t = number(line, j, "t");
  auto p = pose(line, j, "pose");
  auto from = state(line, j, "from"), to = state(line, j, "to");
  if (!index || !t || !p || !from || !to) return false;
  if (*index != static_cast<double>(r.transitions.size()))
    return error_at_field(line, "index", "transition " + std::to_string(static_cast<long>(*index)) + " is out of order: " +
                                             std::to_string(r.transitions.size()) + " was due"), false;
  Transition tr{*t, *p, *from, *to, std::nullopt, std::nullopt, {}, {}};
  if (j.contains("waypoint")) {
    if (!j["waypoint"].is_number_unsigned() || j["waypoint"].get<size_t>() >= r.header.waypoints.size())
      return error_at_field(line, "waypoint", "'waypoint' must be the index of one of the header's waypoints"), false;
    tr.waypoint = j["waypoint"].get<size_t>();
  }
  if (j.contains("command")) {
    if (!j["command"].is_number_unsigned() || j["command"].get<size_t>() >= r.commands.size())
      return error_at_field(line, "command", "'command' must be the index of a command given before it"), false;
    tr.command = j["command"].get<size_t>();
  }
  if (!j.contains("observed") || !j["observed"].is_array())
    return error_at_field(line, j.contains("observed") ? "observed" : "type", "a transition needs its 'observed' list"), false;
  for (const json& a : j["observed"]) {
    auto o = atom(line, a);
    if (!o) return false;
    tr.observed.push_back(std::move(*o));
  }
  if (j.contains("errors") && j["errors"].is_array())
    for (const json& e : j["errors"])
      if (e.is_string()) tr.errors.push_back(e.get<std::string>());
  r.transitions.push_back(std::move(tr));
  return true;
}

std::optional<size_t> Reader::index(const Line& line, const json& j, std::string_view field) {
  auto it = j.find(std::string(field));
  if (it == j.end()) return error(line, 0, "the record has no '" + std::string(field) + "'"), std::nullopt;
  if (!it->is_number_unsigned())
    return error_at_field(line, field, "'" + std::string(field) + "' must be a whole number, 0 or more"), std::nullopt;
  return it->get<size_t>();
}

// A live command; a goto's waypoint is a new one (the next index) or one it moves.
bool Reader::read_command(const Line& line, const json& j, Recording& r) {
  if (r.header.driven_by != DrivenBy::Commands)
    return error_at_field(line, "type", "a command record belongs to a recording driven by commands"), false;
  auto k = index(line, j, "index");
  auto t = number(line, j, "t");
  auto name = string(line, j, "command");
  if (!k || !t || !name) return false;
  if (*k != r.commands.size())
    return error_at_field(line, "index", "command " + std::to_string(*k) + " is out of order: " +
                                             std::to_string(r.commands.size()) + " was due"), false;
  if (std::find(std::begin(kLiveCommands), std::end(kLiveCommands), *name) == std::end(kLiveCommands))
    return error_at_field(line, "command", "'" + *name + "' is not a command a demonstration is driven by"), false;
  GivenCommand c{*t, *name, {}, std::nullopt};
  if (!j.contains("args") || !j["args"].is_array())
    return error_at_field(line, j.contains("args") ? "args" : "type", "a command needs its 'args' list"), false;
  for (const json& a : j["args"]) {
    if (!a.is_number()) return error_at_field(line, "args", "a command's arguments are numbers"), false;
    c.args.push_back(a.get<double>());
  }
  if (j.contains("waypoint")) {
    auto w = index(line, j, "waypoint");
    if (!w) return false;
    if (c.name != "goto" || c.args.size() != 2)
      return error_at_field(line, "waypoint", "only a goto with its x and y has a 'waypoint'"), false;
    if (!place_waypoint(r.header, *w, {c.args[0], c.args[1]}))
      return error_at_field(line, "waypoint", "waypoint " + std::to_string(*w) + " is not the next one (" +
                                                  std::to_string(r.header.waypoints.size()) + ") nor one given before"),
             false;
    c.waypoint = w;
  }
  r.commands.push_back(std::move(c));
  return true;
}

bool Reader::read_record(const Line& line, const json& j, Recording& r) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    return error(line, 0, "each record after the header must be an object with a 'type'"), false;
  std::string type = j["type"].get<std::string>();
  if (type == "transition") return read_transition(line, j, r);
  if (type == "command") return read_command(line, j, r);
  if (type == "path") {
    auto t = number(line, j, "t");
    auto p = pose(line, j, "pose");
    if (!t || !p) return false;
    r.path.push_back({*t, *p});
    return true;
  }
  if (type == "end") {
    auto t = number(line, j, "t");
    auto p = pose(line, j, "pose");
    auto reason = string(line, j, "reason");
    if (!t || !p || !reason) return false;
    r.end = RecordingEnd{*t, *p, *reason};
    return true;
  }
  error_at_field(line, "type", "unknown record type '" + type + "' (transition, command, path or end)");
  return false;
}

void warn_cut_short(std::vector<syntax::Diagnostic>& ds, uint32_t at, std::string message) {
  ds.push_back({syntax::Severity::Warning, at, at + 1, std::move(message), {}});
}

ReadRecording Reader::read() {
  std::vector<Line> lines = split();
  while (!lines.empty() && lines.back().text.find_first_not_of(" \t") == std::string_view::npos) lines.pop_back();
  if (lines.empty()) {
    diagnostics_.push_back({syntax::Severity::Error, 0, 0, "not an spbd recording (the file is empty)", {}});
    return {std::nullopt, std::move(diagnostics_)};
  }
  Recording r;
  if (!read_header(lines[0], r)) return {std::nullopt, std::move(diagnostics_)};
  for (size_t i = 1; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (r.end) return error(line, 0, "there is more after the recording's end record"), ReadRecording{std::nullopt, std::move(diagnostics_)};
    json j;
    try {
      j = json::parse(line.text.begin(), line.text.end());
    } catch (const json::parse_error& e) {
      bool last = i + 1 == lines.size();
      if (last) {  // the crash case: the line being written when it stopped
        warn_cut_short(diagnostics_, line.begin, "the recording was cut short: line " + std::to_string(line.number) +
                                                     " is incomplete; read up to line " + std::to_string(line.number - 1));
        return {std::move(r), std::move(diagnostics_)};
      }
      size_t column = e.byte > 0 ? e.byte - 1 : 0;
      error(line, column, "not a JSON record: " + std::string(e.what()).substr(std::string(e.what()).find(':') + 2));
      return {std::nullopt, std::move(diagnostics_)};
    }
    if (!read_record(line, j, r)) return {std::nullopt, std::move(diagnostics_)};
  }
  if (!r.end)
    warn_cut_short(diagnostics_, lines.back().begin, "the recording was cut short: it has no end record; read up to line " +
                                                         std::to_string(lines.back().number));
  return {std::move(r), std::move(diagnostics_)};
}

}  // namespace

ReadRecording read_recording(std::string_view text) { return Reader(text).read(); }

// --- writing -------------------------------------------------------------------------

RecordingWriter::RecordingWriter(std::string path) : path_(std::move(path)) {
  partial_ = std::fopen(partial_path().c_str(), "wb");
  if (!partial_) error_ = "cannot write '" + partial_path() + "': " + std::strerror(errno);
}

RecordingWriter::~RecordingWriter() {
  if (partial_) std::fclose(partial_);  // the partial file stays: the recording did not finish
}

// Each line reaches the file at once, so a crash loses at most the line being made.
void RecordingWriter::add(const std::string& line) {
  text_ += line + "\n";
  if (!partial_) return;
  if (std::fputs((line + "\n").c_str(), partial_) < 0 || std::fflush(partial_) != 0)
    error_ = "cannot write '" + partial_path() + "': " + std::strerror(errno);
}

std::string RecordingWriter::finish() {
  if (partial_) std::fclose(partial_), partial_ = nullptr;
  std::string error = storage::save_atomically(path_, text_);
  if (error.empty()) {
    std::error_code ignored;
    std::filesystem::remove(partial_path(), ignored);
  }
  return error;
}

}  // namespace spbd::demo
