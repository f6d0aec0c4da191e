// For demo's tests only: the standard predicate models, made once, and a recording's
// motor-state transitions as one line.
#pragma once

#include <string>

#include "spbd/demo/recording.h"
#include "spbd/perception/perception.h"

namespace spbd::demo::testing {

inline perception::Perception& models() {
  static perception::Perception p = std::move(*perception::Perception::create().perception);
  return p;
}

// "neutral->forward forward->neutral "
inline std::string states(const Recording& r) {
  std::string out;
  for (const Transition& t : r.transitions)
    out += std::string(program::motor_state_name(t.from)) + "->" + std::string(program::motor_state_name(t.to)) + " ";
  return out;
}

}  // namespace spbd::demo::testing
