// The live driver: commands given while a demonstration runs, carried out in turn.
#include <algorithm>
#include <cmath>
#include <deque>

#include "spbd/control/controller.h"
#include "spbd/demo/recorder.h"

namespace spbd::demo {
namespace {

// A command waiting or under way.
struct Order {
  size_t index = 0;  // in the order given (the recording's command index)
  std::string name;
  std::vector<double> args;
  std::optional<size_t> waypoint;
};

// Why `name` with `args` is not a command the live driver carries out; nullopt when it is.
std::optional<std::string> bad_command(const std::string& name, const std::vector<double>& args) {
  for (double a : args)
    if (!std::isfinite(a)) return name + " needs finite numbers";
  if (name == "goto") return args.size() == 2 ? std::nullopt : std::optional<std::string>("goto takes x and y");
  if (name == "move_by" || name == "turn_by" || name == "turn_to")
    return args.size() == 1 ? std::nullopt : std::optional<std::string>(name + " takes one number");
  if (motor_state_named(name)) {
    if (args.size() != 1 || args[0] <= 0) return name + " takes the seconds to hold it, more than 0";
    return std::nullopt;
  }
  return "'" + name + "' is not a command to drive by (goto, move_by, turn_by, turn_to, or a motor state)";
}

}  // namespace

struct LiveDriver::State {
  State(control::Planner p, const robot::MotionLimits& l, MotorSpeeds s, WaypointOptions o)
      : planner(std::move(p)), limits(l), speeds(s), options(o) {}

  control::Planner planner;
  robot::MotionLimits limits;
  MotorSpeeds speeds;
  WaypointOptions options;

  std::deque<Order> queue;
  std::optional<Order> current;
  std::unique_ptr<control::Controller> controller;  // the current goto, move or turn
  double hold_end = 0;                              // the current motor state's end
  std::optional<double> pause_until;                // standing still after a command
  std::optional<size_t> last;                       // the command whose pause it is
  double now = 0;

  std::vector<GivenCommand> given;                  // since the last tick
  size_t given_count = 0;
  std::vector<robot::Point2D> waypoints;            // every waypoint given, by index
  std::optional<std::string> failure;

  size_t record(std::string name, std::vector<double> args, std::optional<size_t> waypoint) {
    given.push_back({0, std::move(name), std::move(args), waypoint});
    return given_count++;
  }
  void start(const Order& order, double at);
  robot::Velocity carry_out(const robot::SensorFrame& frame, double at, DriveCommand& out);
  void finish(double at);
};

void LiveDriver::State::start(const Order& order, double at) {
  if (auto s = motor_state_named(order.name)) {
    hold_end = at + order.args[0];
    return;
  }
  if (order.name == "goto") {
    control::GotoOptions o;
    o.tolerance = options.tolerance;
    controller = std::make_unique<control::GotoController>(planner, waypoints[*order.waypoint], limits, o);
  } else if (order.name == "move_by") {
    controller = std::make_unique<control::MoveByController>(order.args[0], limits);
  } else if (order.name == "turn_by") {
    controller = std::make_unique<control::TurnByController>(order.args[0], limits);
  } else {
    controller = std::make_unique<control::TurnToController>(order.args[0], limits);
  }
}

// The velocity of the command under way this tick; ends it when it is done or failed.
robot::Velocity LiveDriver::State::carry_out(const robot::SensorFrame& frame, double at, DriveCommand& out) {
  if (auto s = motor_state_named(current->name)) {
    if (at < hold_end - 1e-9) return velocity_of(*s, speeds);
    finish(at);
    return {};
  }
  if (!controller) start(*current, at);  // a goto whose waypoint was moved starts again
  control::TickResult r = controller->tick(frame);
  if (r.status == control::Status::Running) return r.velocity;
  if (r.status == control::Status::Failed) failure = controller->describe() + " failed: " + r.reason;
  else if (current->waypoint) out.arrived = current->waypoint;
  finish(at);
  return {};
}

void LiveDriver::State::finish(double at) {
  last = current->index;
  current.reset();
  controller.reset();
  pause_until = at + options.pause;
}

LiveDriver::LiveDriver(control::Planner planner, const robot::MotionLimits& limits, MotorSpeeds speeds,
                       WaypointOptions options)
    : state_(std::make_unique<State>(std::move(planner), limits, speeds, options)) {}

LiveDriver::~LiveDriver() = default;

std::optional<std::string> LiveDriver::give(const std::string& name, std::vector<double> args) {
  if (auto bad = bad_command(name, args)) return bad;
  std::optional<size_t> waypoint;
  if (name == "goto") {
    waypoint = state_->waypoints.size();
    state_->waypoints.push_back({args[0], args[1]});
  }
  size_t index = state_->record(name, args, waypoint);
  state_->queue.push_back({index, name, std::move(args), waypoint});
  return std::nullopt;
}

std::optional<std::string> LiveDriver::repoint(size_t index, robot::Point2D point) {
  State& s = *state_;
  Order* order = s.current && s.current->waypoint == index ? &*s.current : nullptr;
  for (Order& o : s.queue)
    if (o.waypoint == index) order = &o;
  if (!order)
    return index < s.waypoints.size() ? "waypoint " + std::to_string(index) + " was reached already"
                                      : "there is no waypoint " + std::to_string(index);
  if (!std::isfinite(point.x) || !std::isfinite(point.y)) return "a waypoint needs finite numbers";
  s.waypoints[index] = point;
  order->args = {point.x, point.y};
  s.record("goto", order->args, index);
  if (order == &*s.current) s.controller.reset();
  return std::nullopt;
}

std::optional<std::string> LiveDriver::insert(size_t before, robot::Point2D point) {
  State& s = *state_;
  bool on_its_way = s.current && s.current->waypoint == before;
  auto queued = std::find_if(s.queue.begin(), s.queue.end(), [&](const Order& o) { return o.waypoint == before; });
  if (!on_its_way && queued == s.queue.end())
    return before < s.waypoints.size() ? "waypoint " + std::to_string(before) + " was reached already"
                                       : "there is no waypoint " + std::to_string(before);
  if (!std::isfinite(point.x) || !std::isfinite(point.y)) return "a waypoint needs finite numbers";
  size_t waypoint = s.waypoints.size();
  s.waypoints.push_back(point);
  Order order{s.record("goto", {point.x, point.y}, waypoint), "goto", {point.x, point.y}, waypoint};
  if (!on_its_way) {
    s.queue.insert(queued, std::move(order));
    return std::nullopt;
  }
  // The goto under way waits behind the new one, and starts again when its turn comes.
  s.queue.push_front(std::move(*s.current));
  s.queue.push_front(std::move(order));
  s.current.reset();
  s.controller.reset();
  return std::nullopt;
}

std::optional<std::string> LiveDriver::hold(const std::string& state, double seconds) {
  State& s = *state_;
  if (!motor_state_named(state)) return "'" + state + "' is not a motor state (forward, backward, turn_left, turn_right, neutral)";
  if (auto bad = bad_command(state, {seconds})) return bad;
  if (s.current && s.current->name == state && s.queue.empty()) {
    s.hold_end = std::max(s.hold_end, s.now + seconds);
    return std::nullopt;
  }
  if (!s.queue.empty() && s.queue.back().name == state) return std::nullopt;  // held on: it starts after the pause
  return give(state, {seconds});
}

void LiveDriver::release() {
  State& s = *state_;
  std::erase_if(s.queue, [](const Order& o) { return motor_state_named(o.name).has_value(); });
  if (s.current && motor_state_named(s.current->name)) s.hold_end = std::min(s.hold_end, s.now);
}

void LiveDriver::cancel() {
  State& s = *state_;
  if (!s.current && s.queue.empty()) return;
  s.last = s.record("stop", {}, std::nullopt);
  s.current.reset();
  s.queue.clear();
  s.controller.reset();
  s.pause_until.reset();
}

bool LiveDriver::idle() const {
  const State& s = *state_;
  return !s.current && s.queue.empty() && (!s.pause_until || s.now >= *s.pause_until - 1e-9);
}

std::optional<std::string> LiveDriver::take_failure() {
  std::optional<std::string> f = std::move(state_->failure);
  state_->failure.reset();
  return f;
}

std::vector<WaypointAhead> LiveDriver::waypoints_ahead() const {
  const State& s = *state_;
  std::vector<WaypointAhead> ahead;
  auto add = [&](const Order& o) {
    if (o.waypoint) ahead.push_back({*o.waypoint, s.waypoints[*o.waypoint]});
  };
  if (s.current) add(*s.current);
  for (const Order& o : s.queue) add(o);
  return ahead;
}

std::vector<robot::Point2D> LiveDriver::path_ahead() const {
  auto go = dynamic_cast<const control::GotoController*>(state_->controller.get());
  return go ? go->path_ahead() : std::vector<robot::Point2D>{};
}

DriveCommand LiveDriver::next(const robot::SensorFrame& frame, double now) {
  State& s = *state_;
  s.now = now;
  DriveCommand out;
  out.given = std::move(s.given);
  s.given.clear();
  for (GivenCommand& g : out.given) g.time = now;
  if (!s.current && s.pause_until && now < *s.pause_until - 1e-9) {
    out.command = s.last;
    return out;
  }
  s.pause_until.reset();
  if (!s.current) {
    if (s.queue.empty()) return out;
    s.current = std::move(s.queue.front());
    s.queue.pop_front();
    s.start(*s.current, now);
  }
  out.command = s.current->index;
  out.velocity = s.carry_out(frame, now, out);
  return out;
}

void LiveDriver::describe(RecordingHeader& h) const {
  h.driven_by = DrivenBy::Commands;
  h.source.clear();
  h.waypoints.clear();  // they come with the gotos, in the recording's command lines
}

}  // namespace spbd::demo
