// spbd studio [FILE.task] [--world W] [--port 8080] [--allow-remote]: the touch editor,
// served on this machine; prints its address and serves until Ctrl-C.
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/robot_choice.h"
#include "spbd/session/session.h"
#include "spbd/studio/studio.h"

namespace spbd::cli {
namespace {

struct StudioOptions {
  std::string file, world, robot = "sim", ros_topics = "stage_ros", map_topic, editor, host = "127.0.0.1";
  std::vector<std::string> models;
  int port = 8080;
  uint64_t seed = 1;
  bool allow_remote = false;
};

std::atomic<bool> stopping{false};
extern "C" void on_stop_signal(int) { stopping = true; }

int serve(const StudioOptions& o) {
  // A simulated robot's world defaults to the example hall; a ROS robot's room to none.
  std::string world = o.world.empty() && o.robot == "sim" ? SPBD_EXAMPLE_WORLD : o.world;
  std::optional<session::BackendOptions> wanted =
      backend_options("studio", {o.robot, o.ros_topics, o.map_topic, world, {}, o.seed});
  if (!wanted) return kExitUsage;
  std::unique_ptr<session::Session> s = open_session(*wanted, o.models);
  if (!s) return kExitDiagnostics;
  studio::Options to;
  to.file = o.file;
  to.editor_dir = o.editor;
  to.port = o.port;
  to.allow_remote = o.allow_remote;
  to.host = o.allow_remote && o.host == "127.0.0.1" ? "0.0.0.0" : o.host;
  session::Reply loaded;
  std::unique_ptr<studio::Studio> studio = studio::Studio::open(std::move(s), to, loaded);
  if (!studio) return std::cerr << loaded.text, kExitUsage;
  std::cerr << loaded.text;  // the file's diagnostics, if any: the page shows them too
  std::string error;
  if (!studio->bind(error)) return std::cerr << "spbd studio: " << error << "\n", kExitUsage;
  std::cout << "spbd studio: " << studio->address() << " (Ctrl-C stops it)" << std::endl;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::thread watcher([&] {
    while (!stopping) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    studio->stop();
  });
  studio->serve();
  stopping = true;
  watcher.join();
  return kExitOk;
}

}  // namespace

Run add_studio(CLI::App& app) {
  auto* cmd = app.add_subcommand("studio", "The touch editor: a web page on this machine showing the robot's world, "
                                           "the .task text beside it, playback and driving by tapping.");
  auto o = std::make_shared<StudioOptions>();
  cmd->add_option("file", o->file, "the FILE.task to edit (created if missing; default: untitled.task here); "
                                   "the studio reads and writes files only in its folder");
  cmd->add_option("--world", o->world,
                  "a Stage worldfile or a ROS map (default: the example hall when simulated; none for a ROS robot)");
  add_robot_option(cmd, o->robot, o->ros_topics, o->map_topic);
  cmd->add_option("--port", o->port, "the port (default 8080; 0: any free one)")->check(CLI::Range(0, 65535));
  cmd->add_option("--host", o->host, "the address to listen on (default 127.0.0.1; others need --allow-remote)");
  cmd->add_flag("--allow-remote", o->allow_remote,
                "listen on every address and answer any Host and Origin: only on a network you trust");
  cmd->add_option("--editor", o->editor, "serve the page from this folder (editor/ of the source) instead of "
                                         "the copy built into spbd");
  cmd->add_option("--models", o->models, "a Lua file of predicate models; repeatable")
      ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->footer("Open the printed address in a browser. Exit status: 0 after Ctrl-C, 1 when the world or the models "
              "cannot be read, 2 when the file is outside its folder or the port cannot be had.");
  return [o] { return serve(*o); };
}

}  // namespace spbd::cli
