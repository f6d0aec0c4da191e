// The session's playback: beginning a task or a drive command, advancing it tick by
// tick (to the end, a number of ticks or seconds, or the next transition), pausing
// when the user cancels, stopping. The robot is stopped whenever playback pauses or ends.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "session/session_impl.h"
#include "spbd/control/footprint.h"
#include "spbd/control/planner.h"
#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/token.h"

namespace spbd::session {

namespace {

// A file as trace lines name it: relative to where spbd was started when it lies there
// (the studio holds its file by its absolute path), else as it is.
std::string shown_path(const std::string& path) {
  std::error_code ec;
  std::filesystem::path here = std::filesystem::current_path(ec);
  if (ec || !std::filesystem::path(path).is_absolute()) return path;
  std::filesystem::path relative = std::filesystem::path(path).lexically_relative(here);
  if (relative.empty() || *relative.begin() == "..") return path;
  return relative.string();
}

// A step that a word asked to run as a task is: a motor state or a command, written out.
std::optional<std::string> step_named(const std::string& word) {
  if (word == "neutral") return "neutral until clear(front)";
  if (word == "forward" || word == "backward") return word + " until movedBy(1)";
  if (syntax::is_motor_state(word)) return word + " until turnedBy(90)";
  if (word == "goto") return "goto(1, 2)";
  if (word == "move_by") return "move_by(0.5)";
  if (syntax::find_command(word)) return word + "(90)";
  return std::nullopt;
}

}  // namespace

Reply Session::begin(const std::string& task, const std::vector<std::string>& args) {
  if (impl_->demo) return failure("a demonstration is being recorded: demo stop before playing a task");
  if (impl_->text.empty()) return failure("there are no tasks yet: define one (task name { ... }) or load FILE.task");
  if (!impl_->checked->ok()) return failure("the tasks have errors; check shows them");
  const program::Task* t = impl_->checked->program.find(task);
  if (!t) {
    if (std::optional<std::string> step = step_named(task))
      return failure("'" + task + "' is a " + (syntax::is_motor_state(task) ? "motor state" : "command") +
                     ", not a task; a task runs it, as in: task go { " + *step + " }");
    std::string names;
    for (const std::string& n : task_names()) names += (names.empty() ? "" : ", ") + n;
    std::vector<std::string> known = task_names();
    std::vector<std::string_view> candidates(known.begin(), known.end());
    std::string_view near = syntax::closest_word(task, candidates);
    if (!near.empty()) return failure("there is no task named '" + task + "'; did you mean '" + std::string(near) + "'?");
    return failure("there is no task named '" + task + "'" + (names.empty() ? "" : " (tasks: " + names + ")"));
  }
  std::map<std::string, program::Value> bound;
  for (const std::string& a : args) {
    size_t eq = a.find('=');
    if (eq == std::string::npos) return failure("an argument is name=value, not '" + a + "'");
    std::string error;
    auto v = runtime::argument_value(*t, a.substr(0, eq), a.substr(eq + 1), error);
    if (!v) return failure(error);
    bound[a.substr(0, eq)] = *v;
  }
  return impl_->begin_program(impl_->checked, task, bound, impl_->path.empty() ? "session" : shown_path(impl_->path));
}

// The reply says what was done with the command: begun (advance() carries it out) or,
// while demonstrating, queued behind what the live driver has yet to do.
Reply Session::drive(const std::string& command, const std::vector<double>& values) {
  std::string args;
  for (double v : values) args += (args.empty() ? "" : ", ") + number_text(v);
  std::string call = command + "(" + args + ")";
  if (impl_->demo) {
    Reply queued = impl_->drive_demo(command, values);
    if (queued.ok) queued.text = call + " queued: the demonstration carries it out as it is advanced\n";
    return queued;
  }
  std::string text = "task drive { " + call + " }\n";
  auto checked = std::make_shared<const program::CheckResult>(program::check_text(text, impl_->catalog));
  if (!checked->ok()) return failure(checked->diagnostics.front().message);
  Reply begun = impl_->begin_program(checked, "drive", {}, "");
  if (begun.ok && running()) begun.text = call + " begun: advancing carries it out\n";
  return begun;
}

Reply Session::hold(const std::string& state, double seconds) {
  Impl& s = *impl_;
  std::optional<program::MotorState> motor = demo::motor_state_named(state);
  if (!motor || *motor == program::MotorState::Neutral)
    return failure("hold takes a motor state that moves (forward, backward, turn_left, turn_right), not '" + state + "'");
  if (!std::isfinite(seconds) || seconds <= 0) return failure("hold takes the seconds to hold it, more than 0");
  if (s.options.max_time > 0) seconds = std::min(seconds, s.options.max_time);  // no longer than a playback may run
  if (s.demo) {
    if (auto why = s.demo->driver->hold(state, seconds)) return failure(*why);
    return {true, ""};
  }
  double now = time();
  if (s.held && s.held->state == state) {
    s.held->until = std::max(s.held->until, now + seconds);
    return {true, ""};
  }
  std::string ended = s.stop_playback().text;
  s.held = Impl::Held{state, now + seconds};
  s.context.origin.begin(perception::best_pose(s.robot().sense()));
  return {true, ended};
}

Reply Session::release() {
  Impl& s = *impl_;
  if (s.demo) return s.demo->driver->release(), Reply{true, ""};
  if (!s.held) return {true, "nothing is held\n"};
  return s.let_go();
}

// The held motor state at the robot's speeds, tick by tick, until it is let go or no
// longer said to be held, or as `how` says.
Reply Session::Impl::advance_held(const Advance& how, const std::function<bool()>& cancelled) {
  double start = backend->time();
  robot::MotorSpeeds speeds = robot().description().motor_speeds.value_or(robot::MotorSpeeds{});
  robot::Velocity velocity = demo::velocity_of(*demo::motor_state_named(held->state), speeds);
  for (long ticks = 1;; ++ticks) {
    robot::SensorFrame sensed = robot().sense();
    if (!sensed.fault.empty()) return let_go(), failure(sensed.fault);
    if (backend->time() >= held->until - 1e-9) return let_go();
    robot().act(velocity);
    robot().wait(runtime::PlaybackOptions{}.tick);  // the ticks of a playback
    robot::Pose2D p = backend->pose();
    trail.push_back({p.x, p.y});
    double now = backend->time();
    bool done = how.until == Advance::Until::End ? false
                : how.until == Advance::Until::Ticks ? ticks >= std::lround(how.amount)
                : how.until == Advance::Until::Seconds ? now >= start + how.amount - 1e-9
                                                       : false;
    bool interrupted = cancelled && cancelled();
    if (interrupted) return let_go();
    if (done) return {true, "at " + number_text(now) + " s, " + runtime::pose_text(p) + ": " + held->state + " held\n"};
  }
}

// The button let go: the robot stops where it is.
Reply Session::Impl::let_go() {
  std::string state = held->state;
  held.reset();
  robot().stop();
  robot::Pose2D p = perception::best_pose(robot().sense());
  context.origin.begin(p);
  return {true, "let go of " + state + " at " + number_text(backend->time()) + " s, " + runtime::pose_text(p) + "\n"};
}

Reply Session::Impl::begin_program(std::shared_ptr<const program::CheckResult> program, const std::string& task,
                                   const std::map<std::string, program::Value>& args, const std::string& file_name) {
  playback.reset();  // stops the robot if something ran
  if (held) let_go();
  playing = std::move(program);
  runtime::PlaybackOptions o;
  o.max_time = options.max_time;
  o.map = backend->map();
  o.objects = backend->objects();
  o.seed = options.seed;
  o.file_name = file_name.empty() ? "drive" : file_name;
  playback = std::make_unique<runtime::Playback>(playing->program, perception, robot(), o);
  double begun_at = backend->time();
  bool driving = file_name.empty();
  playback->on_event([this, begun_at, driving](runtime::TraceEvent e) {
    e.time += begun_at;  // the session's robot time, as its prompt shows
    if (driving && e.kind == runtime::TraceEvent::Kind::Start) return;  // "run drive": the wrapper task
    if (driving) e.where.clear();
    if (e.kind == runtime::TraceEvent::Kind::Holds || e.kind == runtime::TraceEvent::Kind::Break ||
        e.kind == runtime::TraceEvent::Kind::Branch)
      transition_seen = true;
    trace_lines.push_back(runtime::to_text(e));
    if (trace_lines.size() > kTraceLinesKept) trace_lines.pop_front();
    if (sink) sink(e);
  });
  playback->begin(task, args);
  if (playback->outcome() != runtime::Outcome::Running) return end_of(playback->result());
  return {true, ""};
}

Reply Session::advance(const Advance& how, const std::function<bool()>& cancelled) {
  if (impl_->demo) return impl_->advance_demo(how, cancelled);
  if (impl_->held) return impl_->advance_held(how, cancelled);
  auto& pb = impl_->playback;
  if (!pb || pb->outcome() != runtime::Outcome::Running) return failure("nothing is running: run NAME first");
  double until = time() + how.amount;
  long ticks = 0;
  impl_->transition_seen = false;
  while (true) {
    runtime::Outcome o = pb->tick();
    robot::Pose2D p = pose();
    impl_->trail.push_back({p.x, p.y});
    ++ticks;
    if (o != runtime::Outcome::Running) return impl_->end_of(pb->result());
    bool done = (how.until == Advance::Until::Ticks && ticks >= std::lround(how.amount)) ||
                (how.until == Advance::Until::Seconds && time() >= until - 1e-9) ||
                (how.until == Advance::Until::Transition && impl_->transition_seen);
    bool interrupted = cancelled && cancelled();
    if (done || interrupted) {
      if (how.stop_after || interrupted) impl_->robot().stop();
      return {true, std::string(interrupted ? "paused" : "at") + " " + number_text(time()) + " s, " +
                        runtime::pose_text(p) + ": " + running_task() + "\n"};
    }
  }
}

Reply Session::Impl::end_of(const runtime::Result& result) {
  std::string said = std::string(runtime::outcome_name(result.outcome));
  if (!result.reason.empty() && result.reason.rfind(said, 0) == 0) said = result.reason;  // "stopped by the user"
  else if (!result.reason.empty()) said += ": " + result.reason;
  said += " at " + number_text(backend->time()) + " s, " + runtime::pose_text(perception::best_pose(robot().sense())) + "\n";
  bool good = result.outcome == runtime::Outcome::Completed || result.outcome == runtime::Outcome::Broken;
  playback.reset();
  robot().stop();
  context.origin.begin(perception::best_pose(robot().sense()));
  return {good, said};
}

Reply Session::Impl::stop_playback() {
  if (held) return let_go();
  if (!playback) return {true, ""};
  playback->stop();
  return end_of(playback->result());
}

// While demonstrating: the robot stops and what was queued is dropped; the recording goes on.
Reply Session::stop() {
  if (!impl_->demo) return impl_->stop_playback();
  impl_->demo->driver->cancel();
  impl_->robot().stop();
  return {true, "stopped the robot; the demonstration is still being recorded (demo stop ends it)\n"};
}

void Session::halt() { impl_->robot().stop(); }

Reply Session::place(const robot::Pose2D& pose) {
  Impl& s = *impl_;
  if (s.demo) return failure("a demonstration is being recorded: demo stop first (a robot carried away would break it)");
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) return failure("the pose needs finite numbers");
  const world::OccupancyGrid* map = s.backend->map();
  if (map && !control::Planner(*map, control::Footprint::of(s.robot().description())).fits(pose))
    return failure("the robot does not fit at " + runtime::pose_text(pose) + ": it would be in a wall or an object of the map");
  std::string ended = s.playback ? s.stop_playback().text : "";
  if (std::string why = s.backend->place(pose); !why.empty()) return failure(why);
  robot::Pose2D now = perception::best_pose(s.robot().sense());
  s.context.origin.begin(now);
  s.trail.push_back({now.x, now.y});
  return {true, ended + "placed the robot at " + runtime::pose_text(now) + "\n"};
}

Reply Session::put_back() {
  std::optional<robot::Pose2D> start = impl_->backend->start();
  if (!start) return failure("the robot is " + impl_->backend->label() + ": its start is not known, and only a simulated robot can be placed");
  return place(*start);
}

Reply Session::reset_world() {
  Impl& s = *impl_;
  if (s.demo) return failure("a demonstration is being recorded: demo stop first (a world put back would break it)");
  std::string ended = s.playback || s.held ? s.stop_playback().text : "";
  if (std::string why = s.backend->reset_world(); !why.empty()) return failure(why);
  robot::Pose2D now = perception::best_pose(s.robot().sense());
  s.context.origin.begin(now);
  s.trail.clear();
  s.trail.push_back({now.x, now.y});
  size_t moving = 0;
  for (const world::WorldObject& o : s.backend->world()->objects) moving += o.motion.has_value();
  std::string objects = moving == 0 ? "" : moving == 1 ? ", the moving object at its start" : ", the " + std::to_string(moving) + " moving objects at their starts";
  return {true, ended + "the world as its file starts it: the robot at " + runtime::pose_text(now) + objects + "\n"};
}

bool Session::running() const { return impl_->playback != nullptr || impl_->held; }

std::string Session::running_task() const {
  if (impl_->demo) return "demo";
  if (impl_->held) return impl_->held->state + " held";
  if (!impl_->playback) return "";
  std::vector<std::string> where = impl_->playback->where();
  return where.empty() ? "" : where.back();
}

void Session::on_event(std::function<void(const runtime::TraceEvent&)> sink) { impl_->sink = std::move(sink); }

double Session::time() const { return impl_->backend->time(); }
bool Session::robot_keeps_time() const { return impl_->backend->keeps_time(); }
robot::Pose2D Session::pose() const { return impl_->backend->pose(); }

}  // namespace spbd::session
