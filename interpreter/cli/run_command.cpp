// spbd run FILE --world W [--robot ros]: play a task back on a robot (simulated, or over ROS) and trace it.
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/robot_choice.h"
#include "cli/signals.h"
#include "spbd/program/program.h"
#include "spbd/runtime/playback.h"
#include "spbd/storage/files.h"
#include "spbd/syntax/diagnostic.h"
#include "spbd/world/overhead_view.h"
#include "spbd/world/simulator.h"
#include "spbd/session/backend.h"

namespace spbd::cli {
namespace {

constexpr int kExitTimedOut = 3;
constexpr int kExitFailed = 4;

constexpr size_t kMaxTaskFileBytes = size_t{64} << 20;

struct RunOptions {
  std::string file, task, world, robot = "sim", ros_topics = "stage_ros", map_topic, trace = "text", trace_file, render;
  std::vector<std::string> args, models;
  std::vector<double> start, motors;
  uint64_t seed = 1;
  double max_time = 600;
  bool realtime = false;
};

int exit_status(runtime::Outcome outcome) {
  switch (outcome) {
    case runtime::Outcome::Completed:
    case runtime::Outcome::Broken: return kExitOk;
    case runtime::Outcome::TimedOut: return kExitTimedOut;
    case runtime::Outcome::Failed: return kExitFailed;
    default: return kExitDiagnostics;
  }
}

std::optional<program::CheckResult> read_program(const RunOptions& o, const perception::Perception& p) {
  storage::ReadResult read = storage::read_file(o.file, kMaxTaskFileBytes);
  if (!read.text) return std::cerr << "spbd run: " << read.error << "\n", std::nullopt;
  std::string text = *read.text;
  program::CheckResult checked = program::check_text(std::move(text), runtime::catalog_of(p));
  syntax::SourceText source(o.file, *read.text);
  std::cerr << syntax::render_all(checked.diagnostics, source);
  if (!checked.ok()) return std::nullopt;
  if (checked.program.tasks.empty()) return std::cerr << "spbd run: " << o.file << " has no tasks\n", std::nullopt;
  return checked;
}

std::optional<std::map<std::string, program::Value>> read_args(const RunOptions& o, const program::Task& task) {
  std::map<std::string, program::Value> args;
  for (const std::string& a : o.args) {
    size_t eq = a.find('=');
    std::string error;
    std::optional<program::Value> v;
    if (eq == std::string::npos) error = "--arg takes name=value, not '" + a + "'";
    else v = runtime::argument_value(task, a.substr(0, eq), a.substr(eq + 1), error);
    if (!v) return std::cerr << "spbd run: " << error << "\n", std::nullopt;
    args[a.substr(0, eq)] = *v;
  }
  return args;
}

int render(const session::Backend& backend, const std::string& path, std::vector<robot::Point2D> trail) {
  const world::Simulator* sim = backend.simulator();
  if (!sim) return std::cerr << "spbd run: --render draws a simulated robot's world, not " << backend.label() << "'s\n", kExitUsage;
  world::ViewOptions view;
  view.trails = {std::move(trail)};
  std::string error = world::save_png(world::render_overhead(*sim, view).image, path);
  if (!error.empty()) std::cerr << "spbd run: " << error << "\n";
  return error.empty() ? kExitOk : kExitUsage;
}

int play(const RunOptions& o) {
  std::optional<perception::Perception> perception = load_perception(o.models);
  if (!perception) return kExitDiagnostics;
  auto checked = read_program(o, *perception);
  if (!checked) return kExitDiagnostics;
  const program::Task* task = o.task.empty() ? &checked->program.tasks.back() : checked->program.find(o.task);
  if (!task) return std::cerr << "spbd run: " << o.file << " has no task named '" << o.task << "'\n", kExitUsage;
  auto args = read_args(o, *task);
  if (!args) return kExitUsage;

  // SIGINT or SIGTERM: playback ends as stopped, the robot is told to stop, the trace ends
  // with its end event, and spbd exits as killed by the signal would (128 + its number).
  stop_on_signals();
  std::optional<session::BackendOptions> wanted =
      backend_options("run", {o.robot, o.ros_topics, o.map_topic, o.world, o.start, o.seed});
  if (!wanted) return kExitUsage;
  std::unique_ptr<session::Backend> backend = open_robot(*wanted);
  if (!backend) return stop_signal() ? 128 + stop_signal() : kExitDiagnostics;

  std::ofstream file;
  if (!o.trace_file.empty() && !(file.open(o.trace_file), file))
    return std::cerr << "spbd run: cannot write '" << o.trace_file << "'\n", kExitUsage;
  std::ostream& out = o.trace_file.empty() ? std::cout : file;

  runtime::PlaybackOptions options;
  options.max_time = o.max_time;
  if (o.motors.size() == 3) options.motors = robot::MotorSpeeds{o.motors[0], o.motors[1], o.motors[2] * std::numbers::pi / 180};
  options.map = backend->map();
  options.objects = backend->objects();
  options.seed = o.seed;
  options.file_name = o.file;
  std::vector<robot::Point2D> trail;
  runtime::Playback playback(checked->program, *perception, backend->robot(), options);
  // Line by line, flushed: a trace cut short by a crash keeps every event before it.
  playback.on_event([&](const runtime::TraceEvent& e) {
    out << (o.trace == "jsonl" ? runtime::to_jsonl(e) : runtime::to_text(e)) << std::endl;
  });
  playback.begin(task->name, *args);
  auto started = std::chrono::steady_clock::now();
  int stopped_by = 0;
  while (playback.tick() == runtime::Outcome::Running) {
    if (int sig = stop_signal()) {
      playback.stop(std::string("stopped by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM"));
      stopped_by = sig;
      break;
    }
    robot::Pose2D p = backend->pose();
    trail.push_back({p.x, p.y});
    if (o.realtime && !backend->keeps_time()) std::this_thread::sleep_until(started + std::chrono::duration<double>(backend->time()));
  }
  for (const std::string& line : perception->take_printed()) std::cerr << line << "\n";
  int status = stopped_by ? 128 + stopped_by : exit_status(playback.outcome());
  if (!o.render.empty() && render(*backend, o.render, std::move(trail)) != kExitOk && status == kExitOk) status = kExitUsage;
  return status;
}

}  // namespace

Run add_run(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Play a task back on a robot: simulated (default) or over ROS (--robot ros).");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("file", o->file, "the .task file")->required();
  cmd->add_option("--task", o->task, "the task to run (default: the file's last task)");
  cmd->add_option("--arg", o->args, "name=value: an argument of the task (metres, degrees, words); repeatable")
      ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--world", o->world,
                  "a Stage worldfile (.world) or a ROS map (.yaml): the world simulated, or the ROS robot's room "
                  "(its map and things; optional with --robot ros)");
  add_robot_option(cmd, o->robot, o->ros_topics, o->map_topic);
  cmd->add_option("--start", o->start, "x,y,a: where the robot starts on a map (metres, degrees)")
      ->delimiter(',')->expected(3);
  cmd->add_option("--models", o->models, "a Lua file of predicate models: tunings, your own predicates; repeatable")
      ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->add_option("--max-time", o->max_time, "seconds of robot time before it times out (default 600)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--trace", o->trace, "text (default) or jsonl")->check(CLI::IsMember({"text", "jsonl"}));
  cmd->add_option("--trace-file", o->trace_file, "write the trace to this file instead of standard output");
  cmd->add_option("--render", o->render, "write the overhead view at the end, with the path, to this PNG file");
  cmd->add_option("--motors", o->motors,
                  "forward,backward,turn: the motor states' speeds (m/s, m/s, degrees/s; default the robot's "
                  "motor_speeds, else 0.3,0.2,28.6)")
      ->delimiter(',')->expected(3)->check(CLI::NonNegativeNumber);
  cmd->add_flag("--realtime", o->realtime, "pace playback to the wall clock");
  cmd->footer("Exit status: 0 completed (or ended by a break at the top), 1 errors in the program, the\n"
              "world or a model, 2 bad usage, 3 timed out, 4 failed (an unreachable goal, a collision);\n"
              "130 or 143 after SIGINT or SIGTERM (the robot stopped, the trace ended with 'stopped').");
  return [o] { return play(*o); };
}

}  // namespace spbd::cli
