// What each kind of step does when it begins and while it holds the robot; guards.
#include <algorithm>
#include <cmath>

#include "runtime/playback_impl.h"

namespace spbd::runtime {

using program::Guard;
using program::Step;

namespace {

constexpr double kStallTimeout = 1.0;  // seconds stalled in a motor state before playback fails

robot::Velocity velocity_of(program::MotorState state, const robot::MotorSpeeds& m) {
  switch (state) {
    case program::MotorState::Neutral: return {0, 0};
    case program::MotorState::Forward: return {m.forward, 0};
    case program::MotorState::Backward: return {-m.backward, 0};
    case program::MotorState::TurnLeft: return {0, m.turn};
    case program::MotorState::TurnRight: return {0, -m.turn};
  }
  return {0, 0};
}

// A command stops within its own tolerance, or the tolerance of the predicate it
// achieves if that is tighter, so that the predicate holds when the command is done.
double tolerance(const perception::Perception& p, std::string_view predicate, double own) {
  const perception::ModelInfo* m = p.find(predicate);
  if (!m) return own;
  auto it = m->params.find("tolerance");
  return it == m->params.end() ? own : std::min(own, it->second);
}

}  // namespace

Frame Frame::of_block(const program::Block& block, const program::Task* task, std::shared_ptr<const Bindings> bindings) {
  Frame f;
  f.kind = block.kind == program::Block::Kind::Loop ? Kind::Loop
           : block.kind == program::Block::Kind::Or ? Kind::Or
                                                    : Kind::Sequence;
  f.block = &block;
  for (const Step& s : block.steps) f.steps.push_back(&s);
  f.task = task;
  f.bindings = std::move(bindings);
  return f;
}

Frame Frame::of_step(const program::Step& step, const program::Task* task, std::shared_ptr<const Bindings> bindings) {
  Frame f;
  f.kind = Kind::Single;
  f.steps = {&step};
  f.task = task;
  f.bindings = std::move(bindings);
  return f;
}

// Begins a step. True when the step now holds the robot (a motor state or a command);
// false when it pushed a frame for its block or task, or playback ended.
bool Playback::Impl::enter(const Step& step, Frame& frame) {
  switch (step.kind) {
    case Step::Kind::Motor:
      context_.origin.begin(perception::best_pose(frame_));
      holding_ = &step;
      stalled_since_.reset();
      emit(TraceEvent::Kind::Step, step.where, text_of(step.said));
      return true;
    case Step::Kind::Achieve: {
      if (step.goal.kind == program::Guard::Kind::And) return enter_place_and_heading(step, frame.bindings.get());
      auto command = perception_.achieve(step.goal.predicate);
      if (!command) {
        finish(Outcome::Error, "nothing achieves " + step.goal.predicate, step.where);
        return false;
      }
      return enter_command(step, *command, step.goal.args, frame.bindings.get());
    }
    case Step::Kind::Command: return enter_command(step, step.name, step.values, frame.bindings.get());
    case Step::Kind::Call: return enter_call(step, frame);
    case Step::Kind::Block: {
      if (step.block->kind == program::Block::Kind::Loop && step.block->count) {
        auto count = resolve(*step.block->count, frame.bindings.get());
        if (!count) return false;
        double n = count->number;
        if (count->kind != program::Value::Kind::Number || n < 0 || n != std::floor(n) || n > 1e9) {
          finish(Outcome::Error, "the count of 'loop' must be a whole number, 0 or more; it is " + count->text,
                 step.block->count->where);
          return false;
        }
        if (n == 0) return step_completed(), false;  // repeats nothing
        Frame loop = Frame::of_block(*step.block, frame.task, frame.bindings);
        loop.count = static_cast<long>(n);
        frames_.push_back(std::move(loop));
        return false;
      }
      frames_.push_back(Frame::of_block(*step.block, frame.task, frame.bindings));
      return false;
    }
  }
  return false;
}

bool Playback::Impl::enter_call(const Step& step, Frame& frame) {
  const program::Task* task = program_.find(step.name);
  if (!task) {
    finish(Outcome::Error, "there is no task named '" + step.name + "'", step.where);
    return false;
  }
  auto bindings = bind(*task, step.args, frame.bindings, step.where);
  if (!bindings) return false;
  emit(TraceEvent::Kind::Task, step.where, "task " + task->name);
  push_task(*task, std::move(bindings));
  return false;
}

// achieve at(x, y) and orientation(a) (the checker allows no other pair): a goto that
// arrives facing a.
bool Playback::Impl::enter_place_and_heading(const Step& step, const Bindings* bindings) {
  const program::Guard *place = nullptr, *heading = nullptr;
  for (const program::Guard& goal : step.goal.operands) {
    auto command = perception_.achieve(goal.predicate);
    if (command == "goto") place = &goal;
    if (command == "turn_to") heading = &goal;
  }
  if (!place || !heading) {
    finish(Outcome::Error, "'achieve' with 'and' needs a place (at) and a heading (orientation)", step.where);
    return false;
  }
  return enter_command(step, "goto", place->args, bindings, heading);
}

bool Playback::Impl::enter_command(const Step& step, const std::string& command,
                                   const std::vector<program::Value>& values, const Bindings* bindings,
                                   const program::Guard* heading) {
  auto args = numbers(values, bindings);
  if (!args) return false;
  std::optional<double> facing;
  if (heading) {
    auto angle = numbers(heading->args, bindings);
    if (!angle) return false;
    if (angle->size() != 1) {
      finish(Outcome::Error, heading->predicate + " takes one number, the heading", heading->where);
      return false;
    }
    facing = angle->front();
  }
  controller_ = controller_for(command, *args, step.where, facing);
  if (!controller_) return false;
  context_.origin.begin(perception::best_pose(frame_));
  emit(TraceEvent::Kind::Step, step.where, text_of(step.said));
  controller_->start(frame_);
  return true;
}

std::optional<std::vector<double>> Playback::Impl::numbers(const std::vector<program::Value>& values,
                                                           const Bindings* bindings) {
  std::vector<double> out;
  for (const program::Value& v : values) {
    auto value = resolve(v, bindings);
    if (!value) return std::nullopt;
    if (value->kind != program::Value::Kind::Number) {
      finish(Outcome::Error, "expected a number, not '" + value->text + "'", v.where);
      return std::nullopt;
    }
    out.push_back(value->number);
  }
  return out;
}

const control::Planner& Playback::Impl::planner() {
  if (!planner_) {
    control::PlannerOptions o;
    o.seed = static_cast<uint32_t>(options_.seed);
    planner_.emplace(*options_.map, control::Footprint::of(robot_.description()), o);
  }
  return *planner_;
}

// A controller for the command, with the tolerance of the predicate it achieves.
std::unique_ptr<control::Controller> Playback::Impl::controller_for(const std::string& command,
                                                                    const std::vector<double>& v,
                                                                    program::SourceRange where,
                                                                    std::optional<double> heading) {
  const robot::MotionLimits& limits = robot_.description().limits;
  size_t arity = command == "goto" ? 2 : 1;
  if (v.size() != arity) {
    finish(Outcome::Error, command + " takes " + std::to_string(arity) + " numbers", where);
    return nullptr;
  }
  if (command == "goto") {
    if (!options_.map) {
      finish(Outcome::Error, "goto needs a map of the world to plan on", where);
      return nullptr;
    }
    control::GotoOptions o;
    o.tolerance = tolerance(perception_, "at", o.tolerance);
    o.heading = heading;
    if (heading) o.heading_tolerance = tolerance(perception_, "orientation", o.heading_tolerance);
    return std::make_unique<control::GotoController>(planner(), robot::Point2D{v[0], v[1]}, limits, o);
  }
  if (command == "turn_to" || command == "turn_by") {
    control::TurnOptions o;
    o.tolerance = tolerance(perception_, command == "turn_to" ? "orientation" : "turnedBy", o.tolerance);
    if (command == "turn_to") return std::make_unique<control::TurnToController>(v[0], limits, o);
    return std::make_unique<control::TurnByController>(v[0], limits, o);
  }
  if (command == "move_by") {
    control::MoveOptions o;
    o.tolerance = tolerance(perception_, "movedBy", o.tolerance);
    return std::make_unique<control::MoveByController>(v[0], limits, o);
  }
  finish(Outcome::Error, "there is no command '" + command + "'", where);
  return nullptr;
}

// The step holds the robot this tick (true), or it is over (false: the next step may
// begin at once, or playback ended).
bool Playback::Impl::hold(const Step& step) {
  Frame& f = frames_.back();
  if (step.kind == Step::Kind::Motor) {
    if (!step.until || holds(*step.until, f.bindings.get())) {
      if (outcome_ != Outcome::Running) return false;
      if (step.until) emit(TraceEvent::Kind::Holds, step.until->where, text_of(step.until->where) + " holds");
      step_completed();
      return false;
    }
    if (outcome_ != Outcome::Running) return false;
    velocity_ = velocity_of(step.motor, motors_);
    if (!frame_.stalled) return stalled_since_.reset(), true;
    if (!stalled_since_) stalled_since_ = now_;
    if (now_ - *stalled_since_ >= kStallTimeout)
      finish(Outcome::Failed, "the robot is stuck against an obstacle while in " + text_of(step.said), step.where);
    return outcome_ == Outcome::Running;
  }
  if (step.kind == Step::Kind::Achieve) {
    bool done = holds(step.goal, f.bindings.get());
    if (outcome_ != Outcome::Running) return false;
    if (done) {
      emit(TraceEvent::Kind::Holds, step.goal.where, text_of(step.goal.where) + " holds");
      step_completed();
      return false;
    }
  }
  control::TickResult r = controller_->tick(frame_);
  if (r.status == control::Status::Running) return velocity_ = r.velocity, true;
  if (r.status == control::Status::Failed) {
    finish(Outcome::Failed, controller_->describe() + ": " + r.reason, step.where);
    return false;
  }
  emit(TraceEvent::Kind::Done, step.where, controller_->describe() + " done");
  step_completed();
  return false;
}

// The guard of a leading `neutral until G`, with the bindings it is tested in.
const Guard* Playback::Impl::entry_condition(const Step& step) const {
  auto leading = [](const Step& s) -> const Guard* {
    return s.kind == Step::Kind::Motor && s.motor == program::MotorState::Neutral && s.until ? &*s.until : nullptr;
  };
  if (step.kind == Step::Kind::Block) return step.block->steps.empty() ? nullptr : leading(step.block->steps[0]);
  if (step.kind == Step::Kind::Call) {
    const program::Task* task = program_.find(step.name);
    return task && !task->body.steps.empty() ? leading(task->body.steps[0]) : nullptr;
  }
  return leading(step);
}

// An or chooses its first child whose entry condition holds; false while none does.
bool Playback::Impl::choose(Frame& f) {
  for (size_t k = 0; k < f.steps.size(); ++k) {
    const Step& child = *f.steps[k];
    const Guard* g = entry_condition(child);
    std::shared_ptr<const Bindings> bindings = f.bindings;
    if (g && child.kind == Step::Kind::Call) {
      bindings = bind(*program_.find(child.name), child.args, f.bindings, child.where);
      if (!bindings) return false;
    }
    bool eligible = !g || holds(*g, bindings.get());
    if (outcome_ != Outcome::Running) return false;
    if (!eligible) continue;
    f.next = k;
    f.chosen = true;
    f.entered = false;
    emit(TraceEvent::Kind::Step, child.where, "or: " + text_of(child.said));
    return true;
  }
  velocity_ = {0, 0};
  return false;
}

bool Playback::Impl::holds(const Guard& g, const Bindings* bindings) {
  switch (g.kind) {
    case Guard::Kind::Atom: {
      auto atom = atom_of(g, bindings);
      if (!atom) return false;
      perception::Verdict v = perception_.test(*atom);
      if (v.error) finish(Outcome::Error, v.error->text(), g.where);
      return v.holds;
    }
    case Guard::Kind::And:
      for (const Guard& o : g.operands)
        if (!holds(o, bindings) || outcome_ != Outcome::Running) return false;
      return true;
    case Guard::Kind::Or:
      for (const Guard& o : g.operands)
        if (holds(o, bindings) || outcome_ != Outcome::Running) return outcome_ == Outcome::Running;
      return false;
    case Guard::Kind::Not: return !holds(g.operands.at(0), bindings) && outcome_ == Outcome::Running;
  }
  return false;
}

std::optional<perception::Atom> Playback::Impl::atom_of(const Guard& g, const Bindings* bindings) {
  perception::Atom atom{g.predicate, {}};
  for (const program::Value& v : g.args) {
    auto value = resolve(v, bindings);
    if (!value) return std::nullopt;
    switch (value->kind) {
      case program::Value::Kind::Number: atom.args.push_back(perception::Arg::of(value->number)); break;
      case program::Value::Kind::Any: atom.args.push_back(perception::Arg::any()); break;
      default: atom.args.push_back(perception::Arg::of(value->text)); break;
    }
  }
  return atom;
}

}  // namespace spbd::runtime
