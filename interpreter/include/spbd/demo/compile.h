// Compiling a recording to .task text: one step per kept transition, its guard preset
// to spbd's best guess of what the user meant (marked `guessed`), with the pose and the
// other predicates observed there as provenance. docs/demonstration.md gives the rules.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spbd/demo/recording.h"
#include "spbd/program/program.h"

namespace spbd::demo {

// The step a transition compiles to, and whether compile() keeps it.
struct GuessedStep {
  std::string text;    // "forward until movedBy(1.00) @(1.02, 0.00, 0) guessed seen { ... }"
  bool kept = false;
  std::string why;     // the rule that chose the guess (and whether to keep the step)
};

// The step of transition `index` (the text compile() writes for it, whether it keeps it
// or not: what restoring a discarded transition inserts).
GuessedStep guess_step(const Recording& recording, size_t index);

// `task NAME from "PATH" { ... }`, in the canonical layout. `name` must be a name a
// task may have (is_task_name); `recording_path` is written as given.
std::string compile(const Recording& recording, const std::string& name, const std::string& recording_path);

// Whether `name` may name a task: an identifier that is not a keyword, a motor state or
// a command. The reason when not.
std::optional<std::string> bad_task_name(const std::string& name);
// The recording's path as a task file at `task_file` names it (`from "..."`): relative
// to the task file's folder, so that the two can move together.
std::string path_from_task(const std::string& recording, const std::string& task_file);

// A task name made from a recording's file name: "demos/demo 3.json" -> "demo_3".
std::string task_name_for(const std::string& recording_path);

// A step's pose as its `@(x, y, a)` gives it (metres, degrees as written).
struct StepPose {
  double x = 0, y = 0, degrees = 0;
};

// Which transition each step came from, matching the steps' poses (as compile wrote
// them) in order: each step takes the first transition after the previous step's whose
// pose rounds to it; a step that matches none is nullopt.
std::vector<std::optional<size_t>> match_steps(const Recording& recording, const std::vector<StepPose>& steps);

// The transition each step of `task`'s body came from (nullopt for a step without a pose,
// or one that matches none), by match_steps on the poses the text gives.
std::vector<std::optional<size_t>> match_task(const Recording& recording, const program::Task& task);

// Where restoring transition `index` puts its step among steps whose transitions are
// `matches`: after the last step that came from an earlier transition (0: first; the
// edit "insert" counts steps from 1, so it takes this plus one).
size_t restore_position(const std::vector<std::optional<size_t>>& matches, size_t index);

}  // namespace spbd::demo
