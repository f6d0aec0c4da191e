// spbd repl [--world W] [FILE.task...]: the interactive session. On a terminal, lines
// are edited with history and completion and Ctrl-C pauses a running task; from a pipe
// or -e FILE, the same commands are read line by line.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/robot_choice.h"
#include "repl/line_editor.h"
#include "spbd/repl/repl.h"
#include "spbd/session/session.h"

namespace spbd::cli {
namespace {

struct ReplOptions {
  std::string world, robot = "sim", ros_topics = "stage_ros", map_topic, script;
  std::string file;  // the session edits one document
  std::vector<std::string> models;
  uint64_t seed = 1;
  bool echo = false, realtime = false, quiet = false;
};

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted = true; }

std::string history_path() {
  const char* home = std::getenv("HOME");
  return home && *home ? std::string(home) + "/.spbd_history" : "";
}

// Polled every tick while the robot moves: Ctrl-C, the pace of the wall clock, the status line.
std::function<bool()> poll(const session::Session& s, bool realtime, bool terminal) {
  auto started = std::make_shared<std::chrono::steady_clock::time_point>();
  auto robot_start = std::make_shared<double>(-1);
  auto last_status = std::make_shared<std::chrono::steady_clock::time_point>();
  return [&s, realtime, terminal, started, robot_start, last_status] {
    auto now = std::chrono::steady_clock::now();
    if (*robot_start < 0 || s.time() < *robot_start) *started = now, *robot_start = s.time();
    if (realtime && !s.robot_keeps_time()) std::this_thread::sleep_until(*started + std::chrono::duration<double>(s.time() - *robot_start));
    if (terminal && now - *last_status > std::chrono::milliseconds(100)) {
      *last_status = now;
      char t[32];
      std::snprintf(t, sizeof t, "%.1f s", s.time());
      std::cout << "\r\033[K" << t << "  " << s.running_task() << std::flush;
    }
    return interrupted.exchange(false);
  };
}

int session_loop(const ReplOptions& o) {
  // A simulated robot's world defaults to the example hall; a ROS robot's room to none.
  std::string world = o.world.empty() && o.robot == "sim" ? SPBD_EXAMPLE_WORLD : o.world;
  std::optional<session::BackendOptions> wanted =
      backend_options("repl", {o.robot, o.ros_topics, o.map_topic, world, {}, o.seed});
  if (!wanted) return kExitUsage;
  std::unique_ptr<session::Session> s = open_session(*wanted, o.models);
  if (!s) return kExitDiagnostics;
  bool terminal = o.script.empty() && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
  repl::Terminal t;
  t.print = [terminal](const std::string& text) { std::cout << (terminal ? "\r\033[K" : "") << text << std::flush; };
  t.interrupted = poll(*s, o.realtime, terminal);
  repl::Options ro;
  ro.echo = o.echo;
  ro.input = o.script.empty() ? "repl" : o.script;
  repl::Repl repl(*s, t, ro);
  if (!o.file.empty()) repl.feed("open " + o.file);  // a file not there yet is begun, as in the studio
  std::signal(SIGINT, on_interrupt);  // never ends the session: it pauses a task

  if (terminal) {
    if (!o.quiet) std::cout << "spbd repl: " << (world.empty() ? o.robot : world) << " (help lists the commands)\n";
    repl::LineEditor editor(STDIN_FILENO, STDOUT_FILENO, history_path());
    while (!repl.quit()) {
      auto line = editor.read(repl.prompt(), [&](const std::string& l) { return repl.complete(l); });
      if (!line) break;
      editor.remember(*line);
      interrupted = false;
      repl.feed(*line);
    }
  } else {
    std::ifstream script;
    if (!o.script.empty() && !(script.open(o.script), script))
      return std::cerr << "spbd repl: cannot read '" << o.script << "'\n", kExitUsage;
    std::istream& in = o.script.empty() ? std::cin : script;
    for (std::string line; !repl.quit() && std::getline(in, line);) repl.feed(line);
  }
  repl.finish();
  return kExitOk;
}

}  // namespace

Run add_repl(CLI::App& app) {
  auto* cmd = app.add_subcommand("repl", "An interactive session: drive the robot, ask what it perceives, define and run tasks.");
  auto o = std::make_shared<ReplOptions>();
  cmd->add_option("file", o->file, "the FILE.task to work on (begun new if it is not there yet; load replaces it, save writes it)");
  cmd->add_option("--world", o->world,
                  "a Stage worldfile or a ROS map (default: the example hall when simulated; none for a ROS robot)");
  add_robot_option(cmd, o->robot, o->ros_topics, o->map_topic);
  cmd->add_option("-e", o->script, "read the commands from this file instead of the terminal");
  cmd->add_option("--models", o->models, "a Lua file of predicate models; repeatable")
      ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->add_flag("--echo", o->echo, "print each prompt and command read (for transcripts)");
  cmd->add_flag("--realtime", o->realtime, "pace the robot to the wall clock");
  cmd->add_flag("--quiet", o->quiet, "no greeting");
  cmd->footer("Commands: type help. Exit status: 0, or 1 when the world or the models cannot be read.");
  return [o] { return session_loop(*o); };
}

}  // namespace spbd::cli
