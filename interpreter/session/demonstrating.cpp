// The session's demonstration: recording while the user drives the robot live, saving
// the recording, and compiling it into a task of the document.
#include <filesystem>
#include <numbers>

#include "session/session_impl.h"
#include "spbd/demo/compile.h"
#include "spbd/perception/world_objects.h"

namespace spbd::session {

namespace {

namespace fs = std::filesystem;

// demo_1.json, demo_2.json, ...: the first that is not there, beside the document.
std::string free_recording_path(const std::string& document) {
  fs::path folder = document.empty() ? fs::path() : fs::path(document).parent_path();
  for (int n = 1;; ++n) {
    fs::path p = folder / ("demo_" + std::to_string(n) + ".json");
    std::error_code ec;
    if (!fs::exists(p, ec) && !fs::exists(p.string() + ".partial", ec)) return p.string();
  }
}

// What a demonstration's goto plans on: the backend's map, or none (an empty grid, on
// which a goto says the robot is off the map).
world::OccupancyGrid map_or_none(const Backend& backend) {
  return backend.map() ? *backend.map() : world::OccupancyGrid();
}

std::string summary(const demo::Recording& r, const std::string& path) {
  double seconds = r.end ? r.end->time : 0;
  return "recorded " + std::to_string(r.transitions.size()) + " transitions in " + number_text(seconds) + " s: " +
         path + "\n";
}

}  // namespace

Reply Session::demo_start(const std::string& requested) {
  if (impl_->demo) return failure("a demonstration is being recorded already (to " + impl_->demo->path + "): demo stop first");
  if (impl_->playback) return failure("a task is running: stop it before demonstrating");
  std::string path = requested.empty() ? free_recording_path(impl_->path) : requested;
  std::error_code ec;
  if (fs::exists(path, ec)) return failure(path + " is there already: name another file (demo start FILE.json)");
  auto d = std::make_unique<Impl::Demonstration>();
  d->path = path;
  d->writer = std::make_unique<demo::RecordingWriter>(path);
  if (!d->writer->error().empty()) return failure(d->writer->error());

  robot::Robot& robot = impl_->robot();
  const robot::RobotDescription& description = robot.description();
  control::PlannerOptions po;
  po.seed = static_cast<uint32_t>(impl_->options.seed);
  d->driver = std::make_unique<demo::LiveDriver>(control::Planner(map_or_none(*impl_->backend), control::Footprint::of(description), po), description.limits,
                                                 description.motor_speeds.value_or(robot::MotorSpeeds{}));
  demo::RecorderOptions ro;
  ro.max_time = 0;  // the user ends it; the live driver stands still between commands
  perception::Context context = impl_->context;
  d->recorder = std::make_unique<demo::Recorder>(robot, impl_->perception, std::move(context), ro);
  demo::RecordingWriter* writer = d->writer.get();
  d->recorder->on_line([writer](const std::string& line) { writer->add(line); });
  demo::RecordingHeader header;
  header.world = impl_->options.world;
  header.seed = impl_->options.seed;
  header.robot = description.name;
  d->recorder->begin(*d->driver, header);
  impl_->demo = std::move(d);
  return {true, "recording a demonstration to " + path + ": drive the robot (goto, forward, turn), then demo stop\n"};
}

Reply Session::demo_stop() {
  if (!impl_->demo) return failure("no demonstration is being recorded: demo start first");
  std::unique_ptr<Impl::Demonstration> d = std::move(impl_->demo);
  const demo::Recording& r = d->recorder->finish("stopped by the user");
  std::string error = d->writer->error().empty() ? d->writer->finish() : d->writer->error();
  impl_->recorded = r;
  impl_->recorded_path = d->path;
  impl_->context.origin.begin(perception::best_pose(impl_->robot().sense()));
  if (!error.empty()) return failure(error + " (what was recorded is kept in " + d->writer->partial_path() + ")");
  return {true, summary(r, d->path)};
}

Reply Session::demo_compile(const std::string& requested) {
  if (impl_->demo) return failure("a demonstration is being recorded: demo stop first, then compile it");
  if (!impl_->recorded) return failure("nothing has been demonstrated yet: demo start, drive, demo stop");
  std::string name = requested.empty() ? demo::task_name_for(impl_->recorded_path) : requested;
  if (auto bad = demo::bad_task_name(name)) return failure(*bad);
  std::string from = impl_->path.empty() ? impl_->recorded_path : demo::path_from_task(impl_->recorded_path, impl_->path);
  std::string text = demo::compile(*impl_->recorded, name, from);
  Reply defined = define(text, {"demo", 1, 1, ""});
  if (!defined.ok) return defined;
  return {true, text + defined.text};
}

Reply Session::demo_repoint(size_t index, double x, double y) {
  if (!impl_->demo) return failure("no demonstration is being recorded: demo start first");
  if (auto why = impl_->demo->driver->repoint(index, {x, y})) return failure(*why);
  return {true, "waypoint " + std::to_string(index) + " moved to (" + number_text(x) + ", " + number_text(y) + ")\n"};
}

Reply Session::demo_insert(size_t before, double x, double y) {
  if (!impl_->demo) return failure("no demonstration is being recorded: demo start first");
  if (auto why = impl_->demo->driver->insert(before, {x, y})) return failure(*why);
  return {true, "a waypoint at (" + number_text(x) + ", " + number_text(y) + ") put in before waypoint " +
                    std::to_string(before) + "\n"};
}

bool Session::demonstrating() const { return impl_->demo != nullptr; }

std::string Session::demo_path() const { return impl_->demo ? impl_->demo->path : impl_->recorded_path; }

// A drive command while demonstrating: the live driver's, in its SI units.
Reply Session::Impl::drive_demo(const std::string& command, const std::vector<double>& values) {
  std::vector<double> si = values;
  if (command == "turn_by" || command == "turn_to")
    for (double& a : si) a *= std::numbers::pi / 180;
  if (auto why = demo->driver->give(command, si)) return failure(*why);
  return {true, ""};
}

// Runs the recording: to the end of what was given (End), some ticks or seconds, or the
// next transition recorded. Cancelling drops the commands and stops the robot; the
// recording goes on. End and Transition are bounded by max_time, so that a command that
// never ends cannot hang the session.
Reply Session::Impl::advance_demo(const Advance& how, const std::function<bool()>& cancelled) {
  bool waits = how.until == Advance::Until::End || how.until == Advance::Until::Transition;
  if (how.until == Advance::Until::Transition && demo->driver->idle())
    return failure("the robot stands still: no transition will come until it is driven (goto, forward, turn)");
  double start = backend->time();
  size_t transitions = demo->recorder->recording().transitions.size();
  for (long ticks = 1;; ++ticks) {
    demo->recorder->tick();
    robot::Pose2D p = backend->pose();
    trail.push_back({p.x, p.y});
    double now = backend->time();
    bool done = (how.until == Advance::Until::End && demo->driver->idle()) ||
                (how.until == Advance::Until::Ticks && ticks >= std::lround(how.amount)) ||
                (how.until == Advance::Until::Seconds && now >= start + how.amount - 1e-9) ||
                (how.until == Advance::Until::Transition && demo->recorder->recording().transitions.size() > transitions);
    bool interrupted = cancelled && cancelled();
    bool too_long = waits && now >= start + options.max_time - 1e-9;
    std::optional<std::string> failed = demo->driver->take_failure();
    if (interrupted || too_long || failed) demo->driver->cancel();  // what was queued after a failure goes too
    if (failed || done || interrupted || too_long) {
      if (how.stop_after || failed || interrupted || too_long) robot().stop();
      std::string said = std::string(interrupted ? "stopped" : too_long ? "gave up" : "at") + " " + number_text(now) +
                         " s, " + runtime::pose_text(p) + ", recording (" +
                         std::to_string(demo->recorder->recording().transitions.size()) + " transitions)\n";
      if (failed) return failure(*failed + "\n" + said);
      return {!too_long, said};
    }
  }
}

}  // namespace spbd::session
