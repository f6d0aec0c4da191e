// Playback's public face, and its trace as text and as JSON lines.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "runtime/playback_impl.h"

namespace spbd::runtime {

namespace {

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.00"
  return s;
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

}  // namespace

std::string_view outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::Running: return "running";
    case Outcome::Completed: return "completed";
    case Outcome::Broken: return "broken";
    case Outcome::TimedOut: return "timed out";
    case Outcome::Failed: return "failed";
    case Outcome::Error: return "error";
    case Outcome::Stopped: return "stopped";
  }
  return "?";
}

std::string_view kind_name(TraceEvent::Kind kind) {
  constexpr std::string_view names[] = {"start", "task", "step", "holds", "break", "branch", "done", "failed",
                                        "error", "end"};
  return names[static_cast<size_t>(kind)];
}

std::string pose_text(const robot::Pose2D& p) {
  return "(" + fixed(p.x, 2) + ", " + fixed(p.y, 2) + ", " + fixed(degrees(p.yaw), 0) + ")";
}

std::string to_text(const TraceEvent& e) {
  std::string pose = pose_text(e.pose);
  std::string line = fixed(e.time, 1);
  line.insert(0, line.size() < 7 ? 7 - line.size() : 0, ' ');
  line += "  " + pose;
  line.append(line.size() < 32 ? 32 - line.size() : 1, ' ');
  if (!e.where.empty()) line += e.where + "  ";
  return line + e.text;
}

std::string to_jsonl(const TraceEvent& e) {
  return "{\"t\": " + fixed(e.time, 2) + ", \"event\": " + json_string(kind_name(e.kind)) +
         ", \"task\": " + json_string(e.task) + ", \"where\": " + json_string(e.where) +
         ", \"text\": " + json_string(e.text) + ", \"pose\": [" + fixed(e.pose.x, 3) + ", " + fixed(e.pose.y, 3) +
         ", " + fixed(degrees(e.pose.yaw), 1) + "]}";
}

std::vector<std::string> Playback::Impl::where() const {
  std::vector<std::string> out;
  if (outcome_ != Outcome::Running) return out;
  for (const Frame& f : frames_) {
    std::string name = f.task ? f.task->name : "";
    if (f.next < f.steps.size()) name += ": " + text_of(f.steps[f.next]->said);
    out.push_back(std::move(name));
  }
  return out;
}

Playback::Playback(const program::Program& program, perception::Perception& perception, robot::Robot& robot,
                   PlaybackOptions options)
    : impl_(std::make_unique<Impl>(program, perception, robot, std::move(options))) {}
Playback::~Playback() = default;

void Playback::on_event(std::function<void(const TraceEvent&)> sink) { impl_->set_sink(std::move(sink)); }
void Playback::begin(const std::string& task, const std::map<std::string, program::Value>& args) {
  impl_->begin(task, args);
}
Outcome Playback::tick() { return impl_->tick(); }

Result Playback::run() {
  while (impl_->tick() == Outcome::Running) {
  }
  return impl_->result();
}

void Playback::stop(const std::string& why) { impl_->finish(Outcome::Stopped, why); }
Outcome Playback::outcome() const { return impl_->outcome(); }
Result Playback::result() const { return impl_->result(); }
std::vector<std::string> Playback::where() const { return impl_->where(); }
std::vector<robot::Point2D> Playback::path_ahead() const { return impl_->path_ahead(); }

}  // namespace spbd::runtime
