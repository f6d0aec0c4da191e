// The motor state of a commanded velocity, with hysteresis and a dwell time.
#include "spbd/demo/recorder.h"

namespace spbd::demo {

// Going wins over turning: a path follower steers while it goes, and its corrections
// are part of going forward. The exit thresholds apply to the state the robot is in,
// so a velocity hovering at a threshold does not flip the state back and forth.
MotorState MotorClassifier::raw_state(robot::Velocity v, MotorState current) const {
  const ClassifierOptions& o = options_;
  if (v.linear > (current == MotorState::Forward ? o.linear_exit : o.linear_enter)) return MotorState::Forward;
  if (v.linear < -(current == MotorState::Backward ? o.linear_exit : o.linear_enter)) return MotorState::Backward;
  if (v.angular > (current == MotorState::TurnLeft ? o.angular_exit : o.angular_enter)) return MotorState::TurnLeft;
  if (v.angular < -(current == MotorState::TurnRight ? o.angular_exit : o.angular_enter)) return MotorState::TurnRight;
  return MotorState::Neutral;
}

MotorClassifier::Event MotorClassifier::classify(robot::Velocity command, double time) {
  MotorState raw = raw_state(command, state_);
  if (raw == state_) {
    if (!pending_) return Event::None;
    pending_.reset();
    return Event::Dropped;
  }
  if (!pending_ || *pending_ != raw) {
    bool replaced = pending_.has_value();
    pending_ = raw;
    pending_since_ = time;
    if (options_.dwell <= 0) return commit_pending(), Event::Committed;
    return replaced ? Event::Replaced : Event::Candidate;
  }
  if (time - pending_since_ < options_.dwell - 1e-9) return Event::None;
  commit_pending();
  return Event::Committed;
}

bool MotorClassifier::commit_pending() {
  if (!pending_) return false;
  state_ = *pending_;
  state_since_ = pending_since_;
  pending_.reset();
  return true;
}

}  // namespace spbd::demo
