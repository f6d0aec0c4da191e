// Playback's insides: the frames of running blocks and the executor's state, shared by
// playback.cpp (the order of things in a tick) and steps.cpp (what each step does).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/control/controller.h"
#include "spbd/control/planner.h"
#include "spbd/runtime/playback.h"
#include "spbd/syntax/diagnostic.h"

namespace spbd::runtime {

// The values of a task's parameters, by name.
using Bindings = std::map<std::string, program::Value>;

// A running block: a task's body, an and/or/loop block, or the one step of a branch.
struct Frame {
  enum class Kind { Sequence, Loop, Or, Single };
  Kind kind = Kind::Sequence;
  const program::Block* block = nullptr;  // its breaks and branches; null for Single
  std::vector<const program::Step*> steps;
  const program::Task* task = nullptr;    // the innermost task it belongs to
  std::shared_ptr<const Bindings> bindings;
  size_t next = 0;                 // the step running, or to run
  bool entered = false;            // whether steps[next] has begun
  bool chosen = false;             // Or: whether a child was chosen (it is steps[next])
  long iterations = 0;             // Loop: times run to the end
  std::optional<long> count;       // Loop: times to run; none: forever

  static Frame of_block(const program::Block& block, const program::Task* task,
                        std::shared_ptr<const Bindings> bindings);
  static Frame of_step(const program::Step& step, const program::Task* task,
                       std::shared_ptr<const Bindings> bindings);
};

class Playback::Impl {
 public:
  Impl(const program::Program& program, perception::Perception& perception, robot::Robot& robot,
       PlaybackOptions options);
  ~Impl();

  void begin(const std::string& task, const std::map<std::string, program::Value>& args);
  Outcome tick();
  void finish(Outcome outcome, std::string reason, program::SourceRange where = {});
  void set_sink(std::function<void(const TraceEvent&)> sink) { sink_ = std::move(sink); }
  Outcome outcome() const { return outcome_; }
  Result result() const { return {outcome_, reason_, now_}; }
  std::vector<std::string> where() const;
  std::vector<robot::Point2D> path_ahead() const;

 private:
  // playback.cpp: the order of things
  std::string place(program::SourceRange where) const;
  std::string text_of(program::SourceRange where) const;
  void emit(TraceEvent::Kind kind, program::SourceRange where, std::string text);
  std::shared_ptr<const Bindings> bind(const program::Task& task, const std::map<std::string, program::Value>& args,
                                       const std::shared_ptr<const Bindings>& caller, program::SourceRange where);
  std::optional<program::Value> resolve(const program::Value& v, const Bindings* bindings);
  void push_task(const program::Task& task, std::shared_ptr<const Bindings> bindings);
  void sense();
  void watch_over_blocks();
  void break_at(size_t i, const program::Guard& g);
  void branch_at(size_t i, const program::Branch& b);
  void leave_step();
  void advance();
  void end_frame();
  void step_completed();

  // steps.cpp: what each step does
  bool enter(const program::Step& step, Frame& frame);
  bool hold(const program::Step& step);
  bool choose(Frame& frame);
  const program::Guard* entry_condition(const program::Step& step) const;
  bool holds(const program::Guard& g, const Bindings* bindings);
  std::optional<perception::Atom> atom_of(const program::Guard& g, const Bindings* bindings);
  std::unique_ptr<control::Controller> controller_for(const std::string& command, const std::vector<double>& values,
                                                      program::SourceRange where, std::optional<double> heading = std::nullopt);
  std::optional<std::vector<double>> numbers(const std::vector<program::Value>& values, const Bindings* bindings);
  bool enter_call(const program::Step& step, Frame& frame);
  bool enter_command(const program::Step& step, const std::string& command, const std::vector<program::Value>& values,
                     const Bindings* bindings, const program::Guard* heading = nullptr);
  bool enter_place_and_heading(const program::Step& step, const Bindings* bindings);
  const control::Planner& planner();

  const program::Program& program_;
  perception::Perception& perception_;
  robot::Robot& robot_;
  PlaybackOptions options_;
  robot::MotorSpeeds motors_;  // options_.motors, else the robot's own, else the defaults
  syntax::SourceText source_;
  perception::Context context_;
  std::function<void(const TraceEvent&)> sink_;
  std::optional<control::Planner> planner_;

  std::vector<Frame> frames_;
  const program::Step* holding_ = nullptr;  // the motor step holding the robot
  std::unique_ptr<control::Controller> controller_;  // the command running
  robot::Velocity velocity_;
  std::optional<double> stalled_since_;

  robot::SensorFrame frame_;
  bool begun_ = false;
  double start_time_ = 0, last_frame_time_ = 0;
  double now_ = 0;        // robot time since playback began (from the frames)
  double elapsed_ = 0;    // ticks times their length
  double stale_since_ = 0;
  Outcome outcome_ = Outcome::Running;
  std::string reason_;
  std::string top_task_;  // the task begun: named by the events after it has ended
};

}  // namespace spbd::runtime
