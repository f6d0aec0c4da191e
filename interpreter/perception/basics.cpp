// The small things of the public header: poses, the motion origin, atoms as text, errors.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "perception/signature.h"
#include "spbd/perception/perception.h"

namespace spbd::perception {

namespace {

double wrap(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a <= 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

// A number with at most `decimals` places, without trailing zeros: 1.5, -0.01, 90.
std::string number_text(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

}  // namespace

void MotionOrigin::begin(const robot::Pose2D& pose) {
  start_ = pose;
  last_yaw_ = pose.yaw;
  turned_ = 0;
  ++changes_;
}

// Adds the smallest turn from the last heading: frames come at 10 Hz or faster, and no
// robot turns half a circle in a tenth of a second.
void MotionOrigin::follow(const robot::Pose2D& pose) {
  turned_ += wrap(pose.yaw - last_yaw_);
  last_yaw_ = pose.yaw;
  ++changes_;
}

robot::Pose2D best_pose(const robot::SensorFrame& frame) {
  return frame.true_pose ? *frame.true_pose : frame.odometry;
}

std::string ModelError::text() const {
  std::string out;
  if (!file.empty()) out += file + ":" + std::to_string(line) + ": ";
  out += "error: ";
  if (!predicate.empty()) out += "in the model of " + predicate + ": ";
  return out + message;
}

std::string to_text(const Atom& atom, const ModelInfo* model, int decimals) {
  std::optional<Signature> sig;
  if (model) {
    std::string ignored;
    sig = parse_signature(model->signature, ignored);
  }
  std::string out = atom.predicate + "(";
  for (size_t i = 0; i < atom.args.size(); ++i) {
    const Arg& arg = atom.args[i];
    if (i) out += ", ";
    bool angle = sig && i < sig->kinds.size() && sig->kinds[i] == Kind::Angle;
    switch (arg.kind) {
      case Arg::Kind::Number:
        out += number_text(angle ? arg.number * 180 / std::numbers::pi : arg.number, decimals);
        break;
      case Arg::Kind::Word: out += arg.word; break;
      case Arg::Kind::Any: out += "_"; break;
    }
  }
  return out + ")";
}

}  // namespace spbd::perception
