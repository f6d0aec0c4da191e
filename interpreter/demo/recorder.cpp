// The recorder: drives the robot tick by tick and records each motor-state transition.
#include <cmath>

#include "spbd/demo/recorder.h"

namespace spbd::demo {

Recorder::Recorder(robot::Robot& robot, perception::Perception& perception, perception::Context context,
                   RecorderOptions options)
    : robot_(robot), perception_(perception), context_(std::move(context)), options_(options),
      classifier_(options.classifier) {}

Recorder::~Recorder() { robot_.stop(); }

void Recorder::emit(const std::string& line) {
  if (sink_) sink_(line);
}

void Recorder::begin(Driver& driver, RecordingHeader header) {
  driver_ = &driver;
  robot::SensorFrame frame = robot_.sense();
  start_time_ = frame.time;
  robot::Pose2D pose = perception::best_pose(frame);
  header.start = pose;
  header.tick = options_.tick;
  driver.describe(header);
  recording_.header = std::move(header);
  emit(header_line(recording_.header));
  context_.origin.begin(pose);
  begun_ = true;
  sample_path(frame);
}

// What holds at a transition: relative predicates measure from where the state being
// left began, as they will in playback (docs/predicates.md).
Transition Recorder::observe_transition(const robot::SensorFrame& frame, MotorState from, MotorState to) {
  perception_.look(frame, context_);
  perception::Observation seen = perception_.observe();
  Transition t;
  t.time = frame.time - start_time_;
  t.pose = perception::best_pose(frame);
  t.from = from;
  t.to = to;
  for (perception::Atom& a : seen.atoms) {
    std::string text = perception::to_text(a, perception_.find(a.predicate));
    t.observed.push_back({std::move(a), std::move(text)});
  }
  for (const perception::ModelError& e : seen.errors) t.errors.push_back(e.text());
  return t;
}

// The pending transition becomes part of the recording; the new state's relative
// predicates measure from where it began.
void Recorder::commit(const robot::SensorFrame&) {
  if (!pending_) return;
  state_ = pending_->to;
  emit(transition_line(*pending_, recording_.transitions.size()));
  recording_.transitions.push_back(std::move(*pending_));
  pending_.reset();
  context_.origin = pending_origin_;
}

void Recorder::sample_path(const robot::SensorFrame& frame) {
  double now = frame.time - start_time_;
  if (now < next_path_ - 1e-9) return;
  PathSample s{now, perception::best_pose(frame)};
  recording_.path.push_back(s);
  emit(path_line(s));
  next_path_ = now + options_.path_every;
}

// Live commands go into the recording as they are given; a goto's waypoint is a new
// one, or one it moves.
void Recorder::take_given(std::vector<GivenCommand>& given) {
  for (GivenCommand& g : given) {
    emit(command_line(g, recording_.commands.size()));
    if (g.waypoint) place_waypoint(recording_.header, *g.waypoint, {g.args[0], g.args[1]});
    recording_.commands.push_back(std::move(g));
  }
}

bool Recorder::tick() {
  if (!begun_ || ended_) return false;
  robot::SensorFrame frame = robot_.sense();
  if (!frame.fault.empty()) return end(frame, frame.fault, Ending::Failed), false;  // stale data: stop
  double now = frame.time - start_time_;
  robot::Pose2D pose = perception::best_pose(frame);
  context_.origin.follow(pose);
  pending_origin_.follow(pose);
  if (options_.max_time > 0 && now >= options_.max_time - 1e-9) {
    end(frame, "the recording reached its time limit (" + std::to_string(static_cast<long>(options_.max_time)) + " s)",
        Ending::TimedOut);
    return false;
  }
  DriveCommand command = driver_->next(frame, now);
  take_given(command.given);
  if (command.done) return end(frame, command.reason, command.failed ? Ending::Failed : Ending::Done), false;
  switch (classifier_.classify(command.velocity, now)) {
    case MotorClassifier::Event::Candidate:
    case MotorClassifier::Event::Replaced:
      pending_ = observe_transition(frame, state_, *classifier_.pending());
      pending_->command = command.command;
      pending_origin_.begin(pose);
      break;
    case MotorClassifier::Event::Dropped: pending_.reset(); break;
    case MotorClassifier::Event::Committed:
      if (classifier_.state_since() >= now - 1e-9) {  // taken at once (no dwell): observe it now
        pending_ = observe_transition(frame, state_, classifier_.state());
        pending_->command = command.command;
        pending_origin_.begin(pose);
      }
      commit(frame);
      break;
    case MotorClassifier::Event::None: break;
  }
  // The waypoint reached is the stop that its goto ends with.
  if (command.arrived && pending_ && pending_->to == MotorState::Neutral) pending_->waypoint = command.arrived;
  sample_path(frame);
  robot_.act(command.velocity);
  robot_.wait(options_.tick);
  return true;
}

// However it ends, the robot stops, and the state it was in ends with a transition to
// neutral, so the last motion is in the recording with what held when it ended.
void Recorder::end(const robot::SensorFrame& frame, std::string reason, Ending ending) {
  robot_.stop();
  if (pending_ && classifier_.commit_pending()) commit(frame);
  if (state_ != MotorState::Neutral) {
    pending_ = observe_transition(frame, state_, MotorState::Neutral);
    commit(frame);
  }
  RecordingEnd e{frame.time - start_time_, perception::best_pose(frame), std::move(reason)};
  recording_.end = e;
  emit(end_line(e));
  ended_ = true;
  ending_ = ending;
}

const Recording& Recorder::finish(const std::string& why) {
  if (begun_ && !ended_) end(robot_.sense(), why, Ending::Stopped);
  robot_.stop();
  return recording_;
}

const Recording& Recorder::record(Driver& driver, RecordingHeader header) {
  begin(driver, std::move(header));
  while (tick()) {
  }
  return finish();
}

}  // namespace spbd::demo
