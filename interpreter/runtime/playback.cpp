// The executor: a stack of running blocks (frames), outermost first, and the step that
// holds the robot now (a motor state until its guard holds, or a command's controller).
#include "spbd/runtime/playback.h"

#include <cmath>

#include "runtime/playback_impl.h"
#include "spbd/control/controller.h"

namespace spbd::runtime {

using program::Guard;
using program::Step;

namespace {

constexpr int kInstantStepsPerTick = 1000;  // steps that pass at once, before a tick yields

}  // namespace

std::vector<robot::Point2D> Playback::Impl::path_ahead() const {
  auto go = dynamic_cast<const control::GotoController*>(controller_.get());
  return go ? go->path_ahead() : std::vector<robot::Point2D>{};
}

Playback::Impl::Impl(const program::Program& program, perception::Perception& perception, robot::Robot& robot,
                     PlaybackOptions options)
    : program_(program),
      perception_(perception),
      robot_(robot),
      options_(std::move(options)),
      motors_(options_.motors.value_or(robot.description().motor_speeds.value_or(robot::MotorSpeeds{}))),
      source_(options_.file_name, program.tree ? program.tree->text() : std::string_view{}) {
  context_.robot = &robot_.description();
  context_.objects = options_.objects;
  context_.map = options_.map;
}

Playback::Impl::~Impl() {
  if (outcome_ == Outcome::Running && begun_) robot_.stop();
}

// --- events ------------------------------------------------------------------------

std::string Playback::Impl::place(program::SourceRange where) const {
  if (where.begin == 0 && where.end == 0) return {};
  syntax::LineCol lc = source_.locate(where.begin);
  return source_.name() + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.column);
}

// The first line of the text a range covers, without the blanks it ends in.
std::string Playback::Impl::text_of(program::SourceRange where) const {
  std::string_view text = source_.text();
  if (where.end <= where.begin || where.end > text.size()) return {};
  std::string_view s = text.substr(where.begin, where.end - where.begin);
  s = s.substr(0, s.find('\n'));
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return std::string(s);
}

void Playback::Impl::emit(TraceEvent::Kind kind, program::SourceRange where, std::string text) {
  TraceEvent e;
  e.kind = kind;
  e.time = now_;
  e.pose = perception::best_pose(frame_);
  e.task = frames_.empty() || !frames_.back().task ? top_task_ : frames_.back().task->name;
  e.where = place(where);
  e.text = std::move(text);
  if (sink_) sink_(e);
}

void Playback::Impl::finish(Outcome outcome, std::string reason, program::SourceRange where) {
  if (outcome_ != Outcome::Running) return;
  robot_.stop();
  controller_.reset();
  outcome_ = outcome;
  reason_ = std::move(reason);
  TraceEvent::Kind kind = outcome == Outcome::Error    ? TraceEvent::Kind::Error
                          : outcome == Outcome::Failed ? TraceEvent::Kind::Failed
                                                       : TraceEvent::Kind::End;
  emit(kind, where, std::string(outcome_name(outcome)) + (reason_.empty() ? "" : ": " + reason_));
}

// --- beginning ---------------------------------------------------------------------

void Playback::Impl::begin(const std::string& name, const std::map<std::string, program::Value>& args) {
  begun_ = true;
  frame_ = robot_.sense();
  start_time_ = frame_.time;
  last_frame_time_ = frame_.time;
  const program::Task* task = program_.find(name);
  if (!task) return finish(Outcome::Error, "there is no task named '" + name + "'");
  for (const auto& [param, value] : args)
    if (!task->find_param(param))
      return finish(Outcome::Error, "the task " + name + " has no parameter '" + param + "'");
  auto bindings = bind(*task, args, {}, {});
  if (!bindings) return;
  top_task_ = name;
  emit(TraceEvent::Kind::Start, task->where, "run " + name);
  push_task(*task, std::move(bindings));
}

// The values of a task's parameters: the call's arguments (resolved in the caller's
// bindings), else the defaults. Null (and playback ends in an error) if one is missing.
std::shared_ptr<const Bindings> Playback::Impl::bind(const program::Task& task,
                                                     const std::map<std::string, program::Value>& args,
                                                     const std::shared_ptr<const Bindings>& caller,
                                                     program::SourceRange where) {
  auto bindings = std::make_shared<Bindings>();
  for (const program::Param& p : task.params) {
    auto it = args.find(p.name);
    if (it != args.end()) {
      auto value = resolve(it->second, caller.get());
      if (!value) return nullptr;
      (*bindings)[p.name] = *value;
    } else if (p.default_value) {
      (*bindings)[p.name] = *p.default_value;
    } else {
      finish(Outcome::Error, "the task " + task.name + " needs a value for its parameter '" + p.name + "'", where);
      return nullptr;
    }
  }
  return bindings;
}

std::optional<program::Value> Playback::Impl::resolve(const program::Value& v, const Bindings* bindings) {
  if (v.kind != program::Value::Kind::Param) return v;
  if (bindings)
    if (auto it = bindings->find(v.text); it != bindings->end()) return it->second;
  finish(Outcome::Error, "the parameter '" + v.text + "' has no value here", v.where);
  return std::nullopt;
}

void Playback::Impl::push_task(const program::Task& task, std::shared_ptr<const Bindings> bindings) {
  Frame f = Frame::of_block(task.body, &task, std::move(bindings));
  frames_.push_back(std::move(f));
}

// --- ticks -------------------------------------------------------------------------

Outcome Playback::Impl::tick() {
  if (outcome_ != Outcome::Running) return outcome_;
  if (!begun_) return finish(Outcome::Error, "playback was not begun"), outcome_;
  sense();
  if (outcome_ == Outcome::Running) watch_over_blocks();
  if (outcome_ == Outcome::Running) advance();
  if (outcome_ != Outcome::Running) return outcome_;
  robot_.act(velocity_);
  robot_.wait(options_.tick);
  elapsed_ += options_.tick;
  if (options_.max_time > 0 && elapsed_ >= options_.max_time - 1e-9)
    finish(Outcome::TimedOut, "still running after " + std::to_string(static_cast<long>(options_.max_time)) + " s");
  return outcome_;
}

void Playback::Impl::sense() {
  robot_.sense_into(frame_);  // its scans' storage reused, step after step
  if (!frame_.fault.empty()) return finish(Outcome::Error, frame_.fault);
  now_ = frame_.time - start_time_;
  if (frame_.time > last_frame_time_) {
    last_frame_time_ = frame_.time;
    stale_since_ = elapsed_;
  } else if (elapsed_ - stale_since_ > options_.sensor_timeout) {
    return finish(Outcome::Error, "no new sensor data for " + std::to_string(elapsed_ - stale_since_) + " s");
  }
  perception_.look(frame_, context_);
  context_.origin.follow(perception::best_pose(frame_));
}

// Tests, outermost first, every running block's break conditions, then its branches;
// the first that holds acts.
void Playback::Impl::watch_over_blocks() {
  for (size_t i = 0; i < frames_.size(); ++i) {
    const program::Block* block = frames_[i].block;
    if (!block) continue;
    for (const Guard& g : block->breaks) {
      bool held = holds(g, frames_[i].bindings.get());
      if (outcome_ != Outcome::Running) return;
      if (held) return break_at(i, g);
    }
    for (const program::Branch& b : block->branches) {
      bool held = holds(b.when, frames_[i].bindings.get());
      if (outcome_ != Outcome::Running) return;
      if (held) return branch_at(i, b);
    }
  }
}

// The block of frame i ends, and so does every loop that was repeating it; the
// enclosing sequence goes on with its next step, in the same tick.
void Playback::Impl::break_at(size_t i, const Guard& g) {
  std::string ended = frames_[i].task && &frames_[i].task->body == frames_[i].block ? frames_[i].task->name : "the block";
  frames_.resize(i + 1);
  emit(TraceEvent::Kind::Break, g.where, "break when " + text_of(g.where) + ": ends " + ended);
  frames_.pop_back();
  while (!frames_.empty() && frames_.back().kind == Frame::Kind::Loop) {
    emit(TraceEvent::Kind::Break, frames_.back().block->where, "and the loop repeating it");
    frames_.pop_back();
  }
  leave_step();
  if (frames_.empty()) return finish(Outcome::Broken, "break when " + text_of(g.where), g.where);
  step_completed();
}

// The block of frame i is abandoned, and the branch's step runs in its place.
void Playback::Impl::branch_at(size_t i, const program::Branch& b) {
  Frame replaced = std::move(frames_[i]);
  frames_.resize(i);
  leave_step();
  emit(TraceEvent::Kind::Branch, b.where, text_of(b.where));
  frames_.push_back(Frame::of_step(*b.then, replaced.task, replaced.bindings));
}

void Playback::Impl::leave_step() {
  controller_.reset();
  holding_ = nullptr;
  velocity_ = {0, 0};
}

// Runs steps until one holds the robot for this tick, or playback ends.
void Playback::Impl::advance() {
  velocity_ = {0, 0};
  for (int budget = kInstantStepsPerTick; budget > 0 && outcome_ == Outcome::Running; --budget) {
    if (frames_.empty()) return finish(Outcome::Completed, {});
    Frame& f = frames_.back();
    if (f.kind == Frame::Kind::Or && !f.chosen && !choose(f)) return;  // waiting in neutral
    if (f.next >= f.steps.size()) {
      end_frame();
      continue;
    }
    const Step& step = *f.steps[f.next];
    if (!f.entered) {
      f.entered = true;
      if (!enter(step, f)) continue;  // it pushed a frame, or ended playback
    }
    if (!hold(step)) continue;
    return;
  }
}

// The frame on top has run all its steps: a loop repeats, anything else ends.
void Playback::Impl::end_frame() {
  Frame& f = frames_.back();
  if (f.kind == Frame::Kind::Loop) {
    ++f.iterations;
    if (!f.count || f.iterations < *f.count) {
      f.next = 0;
      f.entered = false;
      return;
    }
  }
  bool task_body = f.task && &f.task->body == f.block;
  std::string name = task_body ? f.task->name : "";
  frames_.pop_back();
  if (task_body && !frames_.empty()) emit(TraceEvent::Kind::Done, {}, "task " + name + " done");
  if (!frames_.empty()) step_completed();
}

void Playback::Impl::step_completed() {
  Frame& f = frames_.back();
  if (f.kind == Frame::Kind::Or) f.next = f.steps.size();  // an or runs one child
  else ++f.next;
  f.entered = false;
  leave_step();
}

}  // namespace spbd::runtime
