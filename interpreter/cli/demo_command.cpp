// spbd demo record | compile: record a demonstration on a robot (simulated or over ROS), and
// compile a recording to a .task program with guessed guards.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "cli/commands.h"
#include "cli/robot_choice.h"
#include "cli/signals.h"
#include "spbd/control/planner.h"
#include "spbd/demo/compile.h"
#include "spbd/demo/recorder.h"
#include "spbd/program/program.h"
#include "spbd/storage/files.h"

namespace spbd::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kExitTimedOut = 3;
constexpr int kExitFailed = 4;
constexpr size_t kMaxInputBytes = size_t{256} << 20;

struct RecordOptions {
  std::string world, robot = "sim", ros_topics = "stage_ros", map_topic, waypoints, drive, velocity_log, rosbag, out;
  robot::BagTopics bag_topics;
  std::vector<std::string> models;
  std::vector<double> start;
  std::vector<double> going, turning;  // the classifier's thresholds, entering and leaving; empty: its defaults
  double dwell = demo::ClassifierOptions{}.dwell;
  uint64_t seed = 1;
  double max_time = 600;
};

struct CompileOptions {
  std::string recording, name, out;
  bool force = false, explain = false;
};

struct StepOptions {
  std::string recording, task_file, task;
  size_t transition = 1;  // counted from 1
};

// The driver the options ask for, with its source read and checked; null (errors
// printed) when the options or the file are wrong.
std::unique_ptr<demo::Driver> make_driver(const RecordOptions& o, session::Backend& backend) {
  int given = !o.waypoints.empty() + !o.drive.empty() + !o.velocity_log.empty();
  if (given != 1)
    return std::cerr << "spbd demo record: give one of --waypoints, --drive, --velocity-log or --rosbag\n", nullptr;
  std::vector<syntax::Diagnostic> ds;
  if (!o.waypoints.empty()) {
    auto points = demo::parse_waypoints(o.waypoints, ds);
    std::cerr << syntax::render_all(ds, syntax::SourceText("--waypoints", o.waypoints));
    if (!points) return nullptr;
    const robot::RobotDescription& robot = backend.description();
    if (!backend.map())
      return std::cerr << "spbd demo record: --waypoints plans on a map: give the robot's --world\n", nullptr;
    control::PlannerOptions po;
    po.seed = static_cast<uint32_t>(o.seed);
    return demo::drive_to_waypoints(*points, control::Planner(*backend.map(), control::Footprint::of(robot), po), robot.limits);
  }
  const std::string& path = o.drive.empty() ? o.velocity_log : o.drive;
  storage::ReadResult read = storage::read_file(path, kMaxInputBytes);
  if (!read.text) return std::cerr << "spbd demo record: " << read.error << "\n", nullptr;
  std::unique_ptr<demo::Driver> driver;
  if (!o.drive.empty()) {
    auto speeds = backend.description().motor_speeds.value_or(robot::MotorSpeeds{});
    if (auto script = demo::parse_drive_script(*read.text, ds)) driver = demo::drive_by_script(std::move(*script), speeds);
  } else if (auto log = demo::parse_velocity_log(*read.text, ds)) {
    driver = demo::drive_by_log(std::move(*log));
  }
  std::cerr << syntax::render_all(ds, syntax::SourceText(path, *read.text));
  return driver;
}

// The classifier the options ask for; nullopt (the error printed) when a pair of
// thresholds does not enter above where it leaves, which would flip the state each tick.
std::optional<demo::ClassifierOptions> classifier_of(const RecordOptions& o) {
  demo::ClassifierOptions c;
  auto pair = [](const std::vector<double>& v, const char* flag, const char* unit, double scale, double& enter,
                 double& exit) {
    if (v.empty()) return true;
    if (!(v[0] > v[1]))
      return std::cerr << "spbd demo record: " << flag << " takes ENTER,EXIT (" << unit << ") with ENTER above EXIT, not "
                       << v[0] << "," << v[1] << "\n", false;
    enter = v[0] * scale, exit = v[1] * scale;
    return true;
  };
  if (!pair(o.going, "--going", "m/s", 1, c.linear_enter, c.linear_exit)) return std::nullopt;
  if (!pair(o.turning, "--turning", "degrees/s", std::numbers::pi / 180, c.angular_enter, c.angular_exit))
    return std::nullopt;
  c.dwell = o.dwell;
  return c;
}

int exit_status(demo::Recorder::Ending ending) {
  switch (ending) {
    case demo::Recorder::Ending::TimedOut: return kExitTimedOut;
    case demo::Recorder::Ending::Failed: return kExitFailed;
    default: return kExitOk;
  }
}

// The robot and its driver: a bag's (--rosbag: its commands drive the recorder, its frames
// are what the robot sensed), or the robot --robot names with the driver the options ask for.
struct Demonstrated {
  std::unique_ptr<session::Backend> backend;
  std::unique_ptr<demo::Driver> driver;
  int status = kExitOk;
};

Demonstrated robot_and_driver(const RecordOptions& o) {
  Demonstrated d;
  if (!o.rosbag.empty()) {
    if (!o.waypoints.empty() || !o.drive.empty() || !o.velocity_log.empty() || o.robot != "sim")
      return std::cerr << "spbd demo record: --rosbag is the whole demonstration: no --waypoints, --drive, "
                          "--velocity-log or --robot with it\n", d.status = kExitUsage, std::move(d);
    std::string error;
    auto bag = session::open_bag(o.rosbag, o.bag_topics, o.world, error);
    if (!bag) return std::cerr << "spbd demo record: " << error, d.status = kExitDiagnostics, std::move(d);
    d.backend = std::move(bag->backend);
    d.driver = demo::drive_by_log(std::move(bag->commands));
    return d;
  }
  std::optional<session::BackendOptions> wanted =
      backend_options("demo record", {o.robot, o.ros_topics, o.map_topic, o.world, o.start, o.seed});
  if (!wanted) return d.status = kExitUsage, std::move(d);
  if (!(d.backend = open_robot(*wanted))) return d.status = kExitDiagnostics, std::move(d);
  if (!(d.driver = make_driver(o, *d.backend))) d.status = kExitUsage;
  return d;
}

int record(const RecordOptions& o) {
  std::optional<demo::ClassifierOptions> classifier = classifier_of(o);
  if (!classifier) return kExitUsage;
  std::optional<perception::Perception> perception = load_perception(o.models);
  if (!perception) return kExitDiagnostics;
  stop_on_signals();
  Demonstrated d = robot_and_driver(o);
  if (d.status != kExitOk) return d.status;
  std::unique_ptr<session::Backend>& backend = d.backend;
  std::unique_ptr<demo::Driver>& driver = d.driver;
  demo::RecordingWriter writer(o.out);
  if (!writer.error().empty()) return std::cerr << "spbd demo record: " << writer.error() << "\n", kExitUsage;

  robot::Robot& robot = backend->robot();
  perception::Context context;
  context.robot = &robot.description();
  context.objects = backend->objects();
  context.map = backend->map();
  demo::RecorderOptions options;
  options.max_time = o.max_time;
  options.classifier = *classifier;
  demo::Recorder recorder(robot, *perception, std::move(context), options);
  recorder.on_line([&](const std::string& line) { writer.add(line); });
  demo::RecordingHeader header;
  header.world = o.world;
  header.seed = o.seed;
  header.robot = robot.description().name;
  recorder.begin(*driver, header);
  int stopped_by = 0;
  while (recorder.tick())
    if ((stopped_by = stop_signal())) break;
  const demo::Recording& r =
      recorder.finish(stopped_by ? std::string("stopped by ") + (stopped_by == SIGINT ? "SIGINT" : "SIGTERM")
                 : "stopped by the user");

  std::string error = writer.error().empty() ? writer.finish() : writer.error();
  if (!error.empty()) return std::cerr << "spbd demo record: " << error << "\n", kExitUsage;
  std::cout << "recorded " << r.transitions.size() << " transitions in " << r.end->time << " s (" << r.end->reason
            << "): " << o.out << "\n";
  return stopped_by ? 128 + stopped_by : exit_status(recorder.ending());
}

// The recording of `path`, its diagnostics printed; nullopt when it cannot be read.
std::optional<demo::Recording> load_recording(const std::string& command, const std::string& path) {
  storage::ReadResult read = storage::read_file(path, kMaxInputBytes);
  if (!read.text) return std::cerr << "spbd demo " << command << ": " << read.error << "\n", std::nullopt;
  demo::ReadRecording rr = demo::read_recording(*read.text);
  std::cerr << syntax::render_all(rr.diagnostics, syntax::SourceText(path, *read.text));
  return std::move(rr.recording);
}

int compile(const CompileOptions& o) {
  storage::ReadResult read = storage::read_file(o.recording, kMaxInputBytes);
  if (!read.text) return std::cerr << "spbd demo compile: " << read.error << "\n", kExitUsage;
  demo::ReadRecording rr = demo::read_recording(*read.text);
  std::cerr << syntax::render_all(rr.diagnostics, syntax::SourceText(o.recording, *read.text));
  if (!rr.recording) return kExitDiagnostics;
  std::string name = o.name.empty() ? demo::task_name_for(o.recording) : o.name;
  if (auto bad = demo::bad_task_name(name)) return std::cerr << "spbd demo compile: " << *bad << "\n", kExitUsage;
  if (o.explain)
    for (size_t i = 0; i < rr.recording->transitions.size(); ++i) {
      const demo::Transition& t = rr.recording->transitions[i];
      demo::GuessedStep g = demo::guess_step(*rr.recording, i);
      std::cout << "transition " << i << " (" << program::motor_state_name(t.from) << " -> "
                << program::motor_state_name(t.to) << "): " << (g.kept ? "kept" : "left out") << ", " << g.why << "\n";
    }
  std::string from = o.out == "-" ? o.recording : demo::path_from_task(o.recording, o.out);
  std::string text = demo::compile(*rr.recording, name, from);
  if (o.out == "-") return std::cout << text, kExitOk;
  if (!o.force && fs::exists(o.out))
    return std::cerr << "spbd demo compile: '" << o.out << "' exists; give --force to overwrite it\n", kExitUsage;
  std::string error = storage::save_atomically(o.out, text);
  if (!error.empty()) return std::cerr << "spbd demo compile: " << error << "\n", kExitUsage;
  return kExitOk;
}

// The step of one transition, to restore it with `spbd edit FILE insert TASK N TEXT`:
// with --in and --task, N (where it goes among the task's steps) comes first.
int step(const StepOptions& o) {
  std::optional<demo::Recording> r = load_recording("step", o.recording);
  if (!r) return kExitDiagnostics;
  if (o.transition < 1 || o.transition > r->transitions.size())
    return std::cerr << "spbd demo step: the recording has " << r->transitions.size() << " transitions (1 to "
                     << r->transitions.size() << "), not " << o.transition << "\n", kExitUsage;
  size_t index = o.transition - 1;  // counted from 1, as transitions are listed
  std::string text = demo::guess_step(*r, index).text;
  if (o.task_file.empty()) return std::cout << text << "\n", kExitOk;
  storage::ReadResult read = storage::read_file(o.task_file, kMaxInputBytes);
  if (!read.text) return std::cerr << "spbd demo step: " << read.error << "\n", kExitUsage;
  program::CheckResult checked = program::check_text(*read.text);
  std::cerr << syntax::render_all(checked.diagnostics, syntax::SourceText(o.task_file, *read.text));
  if (!checked.ok()) return kExitDiagnostics;
  const program::Task* task = checked.program.find(o.task);
  if (!task) return std::cerr << "spbd demo step: " << o.task_file << " has no task named '" << o.task << "'\n", kExitUsage;
  std::cout << demo::restore_position(demo::match_task(*r, *task), index) + 1 << "\t" << text << "\n";
  return kExitOk;
}

void add_step(CLI::App& demo, std::shared_ptr<StepOptions> o) {
  auto* cmd = demo.add_subcommand("step", "Print the step of one transition of a recording (to restore it).");
  cmd->add_option("recording", o->recording, "the recording")->required();
  cmd->add_option("transition", o->transition, "the transition's number (1 is the first)")->required();
  auto* in = cmd->add_option("--in", o->task_file, "a .task file compiled from the recording: print first where the step goes");
  cmd->add_option("--task", o->task, "the task of --in the step belongs to")->needs(in);
  in->needs(cmd->get_option("--task"));
  cmd->footer("Prints the step's text; with --in and --task, its place among the task's steps (1 is the\n"
              "first), a tab, then the text: what 'spbd edit FILE insert TASK PLACE TEXT' takes.\n"
              "Exit status: 0, 1 the recording or the task file is not readable, 2 bad usage.");
}

void add_record(CLI::App& demo, std::shared_ptr<RecordOptions> o) {
  auto* cmd = demo.add_subcommand("record", "Drive a robot (simulated, or over ROS) and record the demonstration.");
  cmd->add_option("--world", o->world,
                  "a Stage worldfile (.world) or a ROS map (.yaml): the world simulated, or the ROS robot's room");
  add_robot_option(cmd, o->robot, o->ros_topics, o->map_topic);
  cmd->add_option("--waypoints", o->waypoints, "\"x,y x,y ...\": drive to each place in turn (metres), through goto");
  cmd->add_option("--drive", o->drive, "a drive script: lines 'STATE SECONDS', e.g. 'forward 2.5'");
  cmd->add_option("--velocity-log", o->velocity_log, "a velocity log: lines 't linear angular' (s, m/s, rad/s)");
  cmd->add_option("--rosbag", o->rosbag,
                  "a ROS bag of a demonstration on a robot: its cmd_vel drives the recording, its own sensor data "
                  "give the predicates (with --world: the room's map and things)");
  cmd->add_option("--cmd-vel", o->bag_topics.cmd_vel, "the bag's velocity commands (default /cmd_vel)");
  cmd->add_option("--odom", o->bag_topics.odom, "the bag's odometry (default /odom)");
  cmd->add_option("--scan", o->bag_topics.scan, "the bag's laser (default /base_scan)");
  cmd->add_option("--truth", o->bag_topics.ground_truth, "the bag's true pose (default /base_pose_ground_truth)");
  cmd->add_option("--fiducials", o->bag_topics.fiducials, "the bag's spbd_msgs/FiducialArray (default /fiducials)");
  cmd->add_option("--sonar", o->bag_topics.sonar, "the bag's sonars, sensor_msgs/PointCloud as RosAria's (default /sonar)");
  cmd->add_option("--bumpers", o->bag_topics.bumpers, "the bag's spbd_msgs/Bumpers (default /bumpers)");
  cmd->add_option("--start", o->start, "x,y,a: where the robot starts on a map (metres, degrees)")->delimiter(',')->expected(3);
  cmd->add_option("--models", o->models, "a Lua file of predicate models; repeatable")
      ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--going", o->going,
                  "ENTER,EXIT: a run is commanded faster than ENTER m/s (either way), until slower than EXIT "
                  "(default 0.05,0.02)")
      ->delimiter(',')->expected(2)->check(CLI::NonNegativeNumber);
  cmd->add_option("--turning", o->turning,
                  "ENTER,EXIT: a turn is turning faster than ENTER degrees/s, not going, until slower than EXIT "
                  "(default 8.6,2.9)")
      ->delimiter(',')->expected(2)->check(CLI::NonNegativeNumber);
  cmd->add_option("--dwell", o->dwell, "seconds a new motor state must last to count (default 0.3; 0: at once)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->add_option("--max-time", o->max_time, "seconds of robot time before the recording ends (default 600)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", o->out, "the recording to write (JSON Lines; FILE.partial while it runs)")->required();
  cmd->footer("Exit status: 0 recorded, 1 errors in the world or a model, 2 bad usage or unreadable files,\n"
              "3 the time limit ended it, 4 a goto failed (the recording up to there is written).");
}

void add_compile(CLI::App& demo, std::shared_ptr<CompileOptions> o) {
  auto* cmd = demo.add_subcommand("compile", "Compile a recording to a .task program, each guard a guess.");
  cmd->add_option("recording", o->recording, "the recording (from spbd demo record)")->required();
  cmd->add_option("--name", o->name, "the task's name (default: from the recording's file name)");
  cmd->add_option("-o,--output", o->out, "the .task file to write, or - for standard output")->required();
  cmd->add_flag("--force", o->force, "overwrite the .task file if it exists");
  cmd->add_flag("--explain", o->explain, "say for each transition which rule guessed its step");
  cmd->footer("Exit status: 0 written, 1 the recording is not readable, 2 bad usage or files.");
}

}  // namespace

Run add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Record a demonstration; compile a recording to a .task program.");
  cmd->require_subcommand(1);
  cmd->footer("Run 'spbd demo record --help' (or compile, step) for a command's options.\n"
              "docs/demonstration.md says how a recording is made and how its guards are guessed.");
  auto r = std::make_shared<RecordOptions>();
  auto c = std::make_shared<CompileOptions>();
  auto st = std::make_shared<StepOptions>();
  add_record(*cmd, r);
  add_compile(*cmd, c);
  add_step(*cmd, st);
  return [cmd, r, c, st] {
    if (cmd->got_subcommand("record")) return record(*r);
    return cmd->got_subcommand("step") ? step(*st) : compile(*c);
  };
}

}  // namespace spbd::cli
