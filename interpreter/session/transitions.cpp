// The transitions a task was compiled from: listed with the step each became, and
// restored into the task when the user discarded one (Section VI: "discard or restore").
#include <algorithm>
#include <filesystem>

#include "session/session_impl.h"
#include "spbd/demo/compile.h"
#include "spbd/demo/recording.h"
#include "spbd/storage/files.h"

namespace spbd::session {

namespace {

constexpr size_t kMaxRecordingBytes = size_t{256} << 20;

// The recording of `task` as the document names it, read; or why not.
std::optional<demo::Recording> recording_of(const program::Task& task, const std::string& document, Reply& why) {
  if (!task.recording) return why = failure("task '" + task.name + "' was not compiled from a recording (it has no from \"...\")"),
                              std::nullopt;
  std::filesystem::path path(*task.recording);
  if (path.is_relative() && !document.empty()) path = std::filesystem::path(document).parent_path() / path;
  storage::ReadResult read = storage::read_file(path.string(), kMaxRecordingBytes);
  if (!read.text) return why = failure(read.error), std::nullopt;
  demo::ReadRecording rr = demo::read_recording(*read.text);
  if (!rr.recording) return why = failure(syntax::render_all(rr.diagnostics, syntax::SourceText(path.string(), *read.text))),
                            std::nullopt;
  return std::move(rr.recording);
}

// "  3  forward -> neutral  (1.92, 0.00, 0)  step 1  (kept: the robot reached a waypoint ...)"
std::string listing_line(const TransitionView& v) {
  std::string states = v.from + " -> " + v.to;
  states.resize(std::max<size_t>(states.size(), 24), ' ');
  std::string pose = runtime::pose_text(v.pose);
  pose.resize(std::max<size_t>(pose.size(), 20), ' ');
  std::string step = v.step ? "step " + std::to_string(*v.step) : "not in the task";
  return "  " + std::to_string(v.number) + "  " + states + pose + step + "  (" + v.why + ")\n";
}

}  // namespace

Transitions Session::transitions(const std::string& name) const {
  Transitions out;
  const program::Task* task = impl_->checked->program.find(name);
  if (!task) return out.reply = failure("there is no task named '" + name + "'"), out;
  std::optional<demo::Recording> r = recording_of(*task, impl_->path, out.reply);
  if (!r) return out;
  std::vector<std::optional<size_t>> matches = demo::match_task(*r, *task);
  for (size_t i = 0; i < r->transitions.size(); ++i) {
    const demo::Transition& t = r->transitions[i];
    demo::GuessedStep g = demo::guess_step(*r, i);
    TransitionView v{i + 1, t.pose, t.time, std::string(program::motor_state_name(t.from)),
                     std::string(program::motor_state_name(t.to)), std::nullopt, g.text,
                     (g.kept ? "kept: " : "left out: ") + g.why, {}};
    for (size_t k = 0; k < matches.size(); ++k)
      if (matches[k] == i) v.step = k + 1;
    for (const demo::ObservedAtom& o : t.observed) v.observed.push_back(o.text);
    out.reply.text += listing_line(v);
    out.list.push_back(std::move(v));
  }
  if (out.list.empty()) out.reply.text = "the recording has no transitions\n";
  return out;
}

Reply Session::put_at_demonstration_start(const std::string& name) {
  const program::Task* task = impl_->checked->program.find(name);
  if (!task) return failure("there is no task named '" + name + "'");
  Reply why;
  std::optional<demo::Recording> r = recording_of(*task, impl_->path, why);
  if (!r) return why;
  Reply placed = place(r->header.start);
  if (placed.ok) placed.text = "where the demonstration of '" + name + "' began: " + placed.text;
  return placed;
}

Reply Session::restore(const std::string& name, size_t number) {
  const program::Task* task = impl_->checked->program.find(name);
  if (!task) return failure("there is no task named '" + name + "'");
  Reply why;
  std::optional<demo::Recording> r = recording_of(*task, impl_->path, why);
  if (!r) return why;
  if (number < 1 || number > r->transitions.size())
    return failure("the recording of '" + name + "' has " + std::to_string(r->transitions.size()) + " transitions (1 to " +
                   std::to_string(r->transitions.size()) + "), not " + std::to_string(number));
  size_t index = number - 1;
  std::vector<std::optional<size_t>> matches = demo::match_task(*r, *task);
  for (size_t k = 0; k < matches.size(); ++k)
    if (matches[k] == index) return failure("transition " + std::to_string(number) + " is step " + std::to_string(k + 1) +
                                            " of '" + name + "' already");
  size_t place = demo::restore_position(matches, index) + 1;
  return edit({"insert", name, std::to_string(place), demo::guess_step(*r, index).text});
}

}  // namespace spbd::session
