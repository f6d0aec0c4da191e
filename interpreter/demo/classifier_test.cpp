// The motor-state classifier on synthetic velocity sequences: thresholds, hysteresis, dwell.
#include <gtest/gtest.h>

#include <sstream>

#include "spbd/demo/recorder.h"

namespace spbd::demo {
namespace {

// The states taken, as "t state" (t the time the state began), for commands 0.1 s apart.
std::string transitions(const std::vector<robot::Velocity>& commands, ClassifierOptions options = {}) {
  MotorClassifier c(options);
  std::ostringstream out;
  for (size_t i = 0; i < commands.size(); ++i)
    if (c.classify(commands[i], 0.1 * static_cast<double>(i)) == MotorClassifier::Event::Committed)
      out << c.state_since() << " " << program::motor_state_name(c.state()) << "\n";
  return out.str();
}

std::vector<robot::Velocity> repeat(robot::Velocity v, int n) { return std::vector<robot::Velocity>(n, v); }

std::vector<robot::Velocity> operator+(std::vector<robot::Velocity> a, const std::vector<robot::Velocity>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Classifier, EachStateFromItsVelocity) {
  MotorClassifier c;
  EXPECT_EQ(c.raw_state({0.3, 0}, MotorState::Neutral), MotorState::Forward);
  EXPECT_EQ(c.raw_state({-0.2, 0}, MotorState::Neutral), MotorState::Backward);
  EXPECT_EQ(c.raw_state({0, 0.5}, MotorState::Neutral), MotorState::TurnLeft);
  EXPECT_EQ(c.raw_state({0, -0.5}, MotorState::Neutral), MotorState::TurnRight);
  EXPECT_EQ(c.raw_state({0.01, 0.1}, MotorState::Neutral), MotorState::Neutral);
  // Going wins over turning: a path follower steering is still going forward.
  EXPECT_EQ(c.raw_state({0.3, 0.9}, MotorState::Neutral), MotorState::Forward);
}

TEST(Classifier, HysteresisHoldsAStateBetweenItsThresholds) {
  MotorClassifier c;
  // 0.03 m/s is below the entering threshold (0.05) and above the leaving one (0.02).
  EXPECT_EQ(c.raw_state({0.03, 0}, MotorState::Neutral), MotorState::Neutral);
  EXPECT_EQ(c.raw_state({0.03, 0}, MotorState::Forward), MotorState::Forward);
  EXPECT_EQ(c.raw_state({0.01, 0}, MotorState::Forward), MotorState::Neutral);
  EXPECT_EQ(c.raw_state({0, 0.1}, MotorState::Neutral), MotorState::Neutral);
  EXPECT_EQ(c.raw_state({0, 0.1}, MotorState::TurnLeft), MotorState::TurnLeft);
}

TEST(Classifier, NoiseAroundStandingStillMakesNoTransition) {
  std::vector<robot::Velocity> noise;
  for (int i = 0; i < 50; ++i) noise.push_back({i % 2 ? 0.015 : -0.012, i % 3 ? 0.04 : -0.06});
  EXPECT_EQ(transitions(noise), "");
}

TEST(Classifier, APathFollowersCorrectionsStayForward) {
  std::vector<robot::Velocity> run;
  for (int i = 0; i < 40; ++i) run.push_back({0.28 + 0.02 * (i % 2), i % 2 ? 0.3 : -0.3});
  EXPECT_EQ(transitions(repeat({}, 2) + run + repeat({}, 5)), "0.2 forward\n4.2 neutral\n");
}

TEST(Classifier, AShortBlipIsDroppedAndTheStateDatesFromItsStart) {
  // Forward from 0.2 s; a 0.2 s dip to zero (shorter than the 0.3 s dwell) is not a stop;
  // the turn from 2.0 s is, dated from when it began, not from when it was confirmed.
  auto commands = repeat({}, 2) + repeat({0.3, 0}, 8) + repeat({0, 0}, 2) + repeat({0.3, 0}, 8) +
                  repeat({0, 0.5}, 10) + repeat({}, 4);
  EXPECT_EQ(transitions(commands), "0.2 forward\n2 turn_left\n3 neutral\n");
}

TEST(Classifier, ThresholdsAndDwellAreOptions) {
  ClassifierOptions fussy;
  fussy.dwell = 0;
  fussy.linear_enter = 0.01;
  fussy.linear_exit = 0.005;
  auto commands = repeat({0.02, 0}, 3) + repeat({0, 0}, 1) + repeat({0.02, 0}, 3);
  EXPECT_EQ(transitions(commands, fussy), "0 forward\n0.3 neutral\n0.4 forward\n");
  EXPECT_EQ(transitions(commands), "");
}

TEST(Classifier, APendingStateGivesWayToAnother) {
  MotorClassifier c;
  EXPECT_EQ(c.classify({0, 0.5}, 0.0), MotorClassifier::Event::Candidate);
  EXPECT_EQ(c.classify({0.3, 0}, 0.1), MotorClassifier::Event::Replaced);
  EXPECT_EQ(c.classify({0.3, 0}, 0.2), MotorClassifier::Event::None);
  EXPECT_EQ(c.classify({0.3, 0}, 0.4), MotorClassifier::Event::Committed);
  EXPECT_EQ(c.state(), MotorState::Forward);
  EXPECT_DOUBLE_EQ(c.state_since(), 0.1);
  EXPECT_FALSE(c.commit_pending());
}

}  // namespace
}  // namespace spbd::demo
