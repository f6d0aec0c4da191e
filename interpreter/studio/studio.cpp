// The studio's server: the page, the JSON API over one Session, the event stream, and
// the simulation thread that plays the session back in real time.
#include "spbd/studio/studio.h"

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "spbd/program/edit_json.h"
#include "spbd/storage/files.h"
#include "studio/editor_files.h"

namespace spbd::studio {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr size_t kTraceKept = 500;           // trace lines a late page can still catch up on
constexpr size_t kMaxPageFileBytes = size_t{4} << 20;
constexpr double kFastestSpeed = 100;  // the most times real time asked for; a hold counts this when fastest

// What the simulation thread does with the session's playback.
enum class Mode { Idle, Running, Paused, Stepping, Demonstrating };

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Idle: return "idle";
    case Mode::Running: return "running";
    case Mode::Paused: return "paused";
    case Mode::Stepping: return "stepping";
    case Mode::Demonstrating: return "demonstrating";
  }
  return "idle";
}

void send_json(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body, "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  std::string m = message;
  while (!m.empty() && m.back() == '\n') m.pop_back();
  send_json(res, status, json{{"error", m}}.dump());
}

std::string content_type(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".md") return "text/markdown; charset=utf-8";
  return "application/octet-stream";
}

// A request body that must be a JSON object; nullopt (and a 400 sent) when it is not.
std::optional<json> body_object(const httplib::Request& req, httplib::Response& res) {
  json j = json::parse(req.body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    send_error(res, 400, "the request body is not a JSON object");
    return std::nullopt;
  }
  return j;
}

}  // namespace

class Studio::Impl {
 public:
  Impl(std::unique_ptr<session::Session> s, Options o) : options(std::move(o)), session(std::move(s)) {}

  Options options;
  std::unique_ptr<session::Session> session;
  std::string folder;  // resolved
  std::string file;    // resolved, inside folder

  std::mutex m;  // guards the session and everything below it
  Mode mode = Mode::Idle;
  std::string outcome;                                 // what the last playback came to, for people
  std::deque<std::pair<uint64_t, std::string>> trace;  // (number, JSON line), the last kTraceKept
  uint64_t trace_count = 0;
  bool transition = false;  // a guard held (or a break or branch fired) in the last tick
  bool quitting = false;
  Clock::time_point next_tick;  // when the simulation thread's next tick is due
  // Robot time to wall time for playback (1 real time, 2, 5, ...; 0 as fast as the page
  // still gets answers); a demonstration is always shown in real time.
  double speed = 1;
  std::condition_variable wake;

  httplib::Server server;
  int port = 0;
  std::thread simulation;

  void routes();
  void simulate();
  void tick();
  bool allowed(const httplib::Request& req, httplib::Response& res) const;
  void page_file(const std::string& name, httplib::Response& res) const;

  // All of these run with `m` held.
  std::string state() const;
  std::string event(bool laser, uint64_t& seen) const;
  void settle();
  void answer(httplib::Response& res, const session::Reply& r);
  // The text after a change: saved, or the change taken back and a 500 sent.
  bool saved(httplib::Response& res);
  void start(Mode how, const std::string& what);

  void on_text(const httplib::Request& req, httplib::Response& res);
  void on_edit(const httplib::Request& req, httplib::Response& res);
  void on_run(const httplib::Request& req, httplib::Response& res);
  void on_drive(const httplib::Request& req, httplib::Response& res);
  void on_place(const httplib::Request& req, httplib::Response& res);
  void on_hold(const httplib::Request& req, httplib::Response& res);
  void on_release(httplib::Response& res);
  void on_reset(httplib::Response& res);
  void on_speed(const httplib::Request& req, httplib::Response& res);
  void on_control(const std::string& what, httplib::Response& res);
  void on_open(const httplib::Request& req, httplib::Response& res);
  void on_save_as(const httplib::Request& req, httplib::Response& res);
  void on_demo(const std::string& what, const httplib::Request& req, httplib::Response& res);
  void on_events(const httplib::Request& req, httplib::Response& res);
  void on_transitions(const httplib::Request& req, httplib::Response& res);
  void on_restore(const httplib::Request& req, httplib::Response& res);
};

// --- state ---------------------------------------------------------------------------

std::string Studio::Impl::state() const {
  std::error_code ec;
  std::string relative = fs::relative(session->path(), folder, ec).string();
  return "{\"document\":" + session->document_json() + ",\"text\":" + json(session->text()).dump() +
         ",\"robot\":" + session->robot_json(false) + ",\"mode\":\"" + mode_name(mode) +
         "\",\"outcome\":" + json(outcome).dump() + ",\"file\":" + json(relative).dump() +
         ",\"speed\":" + json(speed).dump() + "}";
}

// One event of the stream: the robot, the mode, the document's version, new trace lines.
std::string Studio::Impl::event(bool laser, uint64_t& seen) const {
  json lines = json::array();
  for (const auto& [n, line] : trace)
    if (n >= seen) lines.push_back(json::parse(line, nullptr, false));
  seen = trace_count;
  return "{\"robot\":" + session->robot_json(laser) + ",\"mode\":\"" + mode_name(mode) +
         "\",\"outcome\":" + json(outcome).dump() + ",\"version\":" + std::to_string(session->version()) +
         ",\"trace\":" + lines.dump() + "}";
}

// A change of the text ends what ran; the mode follows the session. While a
// demonstration is recorded, time goes on (the recorder sees the robot stand still too).
void Studio::Impl::settle() {
  if (session->demonstrating()) mode = Mode::Demonstrating;
  else if (mode != Mode::Idle && !session->running()) mode = Mode::Idle;
}

void Studio::Impl::answer(httplib::Response& res, const session::Reply& r) {
  settle();
  send_json(res, 200, "{\"ok\":" + std::string(r.ok ? "true" : "false") + ",\"message\":" + json(r.text).dump() +
                          ",\"state\":" + state() + "}");
}

bool Studio::Impl::saved(httplib::Response& res) {
  session::Reply r = session->save();
  if (r.ok) return true;
  session->undo();
  send_error(res, 500, "not saved, so not changed: " + r.text);
  return false;
}

// What runs now goes on in real time; a task or drive begun takes its first tick at once,
// so that a tap's command reaches the robot before the tap is answered.
void Studio::Impl::start(Mode how, const std::string& what) {
  mode = session->demonstrating() ? Mode::Demonstrating : session->running() ? how : Mode::Idle;
  outcome = what;
  if (mode == Mode::Running || mode == Mode::Demonstrating) next_tick = Clock::now(), tick();
  wake.notify_all();
}

// --- the simulation thread -----------------------------------------------------------

// One control tick of what runs (with `m` held), and when the next is due: the robot's
// time kept to the wall clock's, never catching up in a burst; a robot whose clock goes
// on by itself (ROS) is not waited for, as it would drive on meanwhile.
void Studio::Impl::tick() {
  transition = false;
  double before = session->time();
  // The robot is not stopped between ticks (a real one would stand still most of the
  // time): only when what runs pauses.
  session::Reply r = session->advance({session::Advance::Until::Ticks, 1, false});
  if (mode == Mode::Demonstrating) {
    if (!r.ok) outcome = r.text;  // a goto that failed: the recording goes on
  } else if (!session->running()) {
    mode = Mode::Idle, outcome = r.text;
  } else if (mode == Mode::Stepping && transition) {
    mode = Mode::Paused, outcome = "paused at " + session->running_task();
    session->halt();
  }
  Clock::time_point now = Clock::now();
  if (session->robot_keeps_time()) {  // its wait() took the tick's time: on at once, the lock let go a moment
    next_tick = now + std::chrono::milliseconds(1);
    return;
  }
  double pace = mode == Mode::Demonstrating ? 1 : speed;
  if (pace <= 0) {  // as fast as possible: the lock let go a moment between ticks
    next_tick = now + std::chrono::milliseconds(1);
    return;
  }
  next_tick = std::max(next_tick, now) + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(std::max(session->time() - before, 0.01) / pace));
}

// While something runs: a tick whenever one is due. The lock is free while it waits.
void Studio::Impl::simulate() {
  std::unique_lock lock(m);
  while (!quitting) {
    settle();
    if (mode != Mode::Running && mode != Mode::Stepping && mode != Mode::Demonstrating) wake.wait(lock);
    else if (Clock::now() < next_tick) wake.wait_until(lock, next_tick);  // woken early: look again
    else tick();
  }
}

// --- requests ------------------------------------------------------------------------

bool Studio::Impl::allowed(const httplib::Request& req, httplib::Response& res) const {
  if (options.allow_remote) return true;
  if (!local_host(req.get_header_value("Host")))
    return send_error(res, 403, "the studio answers only requests to this machine (Host: " +
                                    req.get_header_value("Host") + "); start it with --allow-remote for others"),
           false;
  if (req.has_header("Origin") && !local_origin(req.get_header_value("Origin"), port))
    return send_error(res, 403, "requests from pages of other sites are refused (Origin: " +
                                    req.get_header_value("Origin") + ")"),
           false;
  return true;
}

void Studio::Impl::page_file(const std::string& name, httplib::Response& res) const {
  if (!options.editor_dir.empty()) {
    storage::ReadResult read = storage::read_file((fs::path(options.editor_dir) / name).string(), kMaxPageFileBytes);
    if (!read.text) return send_error(res, 404, "no such file: " + name);
    res.set_header("Cache-Control", "no-cache");
    return res.set_content(*read.text, content_type(name));
  }
  for (const EmbeddedFile& f : editor_files())
    if (f.path == "editor/" + name) {
      res.set_header("Cache-Control", "no-cache");
      return res.set_content(std::string(f.text), content_type(name));
    }
  send_error(res, 404, "no such file: " + name);
}

void Studio::Impl::on_text(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("text") || !(*body)["text"].is_string())
    return send_error(res, 400, "a text change is {\"text\": \"...\"}, with an optional \"version\"");
  std::lock_guard lock(m);
  if (body->contains("version") &&
      (!(*body)["version"].is_number_unsigned() || (*body)["version"].get<uint64_t>() != session->version()))
    return send_json(res, 409, json{{"error", "the text has changed since this page read it (now version " +
                                                  std::to_string(session->version()) + ")"},
                                    {"version", session->version()}}.dump());
  uint64_t before = session->version();
  session::Reply r = session->replace_text((*body)["text"].get<std::string>());
  if (session->version() != before && !saved(res)) return;
  if (session->version() == before) session->save();  // unchanged, but on disk as acknowledged
  answer(res, r);
}

void Studio::Impl::on_edit(const httplib::Request& req, httplib::Response& res) {
  if (!body_object(req, res)) return;
  program::EditFromJson parsed = program::edit_from_json(req.body);
  if (!parsed.edit) return send_error(res, 400, parsed.error);
  std::lock_guard lock(m);
  session::Reply r = session->edit_json(req.body);
  if (!r.ok) return send_error(res, 422, r.text);
  if (!saved(res)) return;
  answer(res, r);
}

void Studio::Impl::on_run(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("task") || !(*body)["task"].is_string())
    return send_error(res, 400, "run is {\"task\": \"name\", \"args\": {\"side\": \"1.5\"}}");
  std::vector<std::string> args;
  if (body->contains("args")) {
    if (!(*body)["args"].is_object()) return send_error(res, 400, "\"args\" is an object of name: value");
    for (const auto& [name, value] : (*body)["args"].items())
      args.push_back(name + "=" + (value.is_string() ? value.get<std::string>() : value.dump()));
  }
  if (body->contains("from_start") && !(*body)["from_start"].is_boolean())
    return send_error(res, 400, "\"from_start\" is true (from where its demonstration began) or false (from here)");
  std::lock_guard lock(m);
  std::string task = (*body)["task"].get<std::string>();
  if (body->value("from_start", false)) {
    session::Reply placed = session->put_at_demonstration_start(task);
    if (!placed.ok) return send_error(res, 422, "not run: " + placed.text);
  }
  session::Reply r = session->begin(task, args);
  if (!r.ok) return send_error(res, 422, r.text);
  start(Mode::Running, session->running() ? "running " + task : r.text);
  answer(res, r);
}

void Studio::Impl::on_drive(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  std::string command = body->value("command", "goto");
  std::vector<double> values;
  if (body->contains("values") && (*body)["values"].is_array())
    for (const json& v : (*body)["values"])
      if (v.is_number() && std::isfinite(v.get<double>())) values.push_back(v.get<double>());
      else return send_error(res, 400, "\"values\" are numbers (metres, degrees)");
  else return send_error(res, 400, "drive is {\"command\": \"goto\", \"values\": [x, y]}");
  if (command != "goto" && command != "move_by" && command != "turn_by" && command != "turn_to")
    return send_error(res, 400, "drive's command is goto, move_by, turn_by or turn_to, not '" + command + "'");
  std::lock_guard lock(m);
  session::Reply r = session->drive(command, values);
  if (!r.ok) return send_error(res, 422, r.text);
  start(Mode::Running, session->demonstrating() ? "demonstrating: " + command + " queued"
                       : session->running()      ? "driving: " + command
                                                 : r.text);
  answer(res, r);
}

// A drive button held: {"state": "forward", "seconds": 1}, said again while it is held
// (the page repeats it, so that a page that falls silent lets the robot stop).
void Studio::Impl::on_hold(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("state") || !(*body)["state"].is_string() || !body->contains("seconds") || !(*body)["seconds"].is_number())
    return send_error(res, 400, "hold is {\"state\": \"forward\", \"seconds\": 1}");
  std::lock_guard lock(m);
  std::string state = (*body)["state"].get<std::string>();
  // Said for seconds of wall time: as many more of robot time as playback runs faster.
  double pace = session->demonstrating() ? 1 : speed <= 0 ? kFastestSpeed : speed;
  session::Reply r = session->hold(state, (*body)["seconds"].get<double>() * pace);
  if (!r.ok) return send_error(res, 422, r.text);
  std::string said = session->demonstrating() ? "demonstrating: " + state + " held" : state + " held";
  // Ticking already (a hold said again, a demonstration): on at its pace, not a tick now.
  if (mode == Mode::Running || mode == Mode::Demonstrating) outcome = said;
  else start(Mode::Running, said);
  answer(res, r);
}

// The drive button let go: the robot stops.
void Studio::Impl::on_release(httplib::Response& res) {
  std::lock_guard lock(m);
  session::Reply r = session->release();
  if (!r.ok) return send_error(res, 422, r.text);
  if (!session->demonstrating()) mode = Mode::Idle, outcome = r.text;
  wake.notify_all();
  answer(res, r);
}

// Playback's pace: {"speed": 1} (real time), 2, 5, ..., or 0 (as fast as possible).
void Studio::Impl::on_speed(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("speed") || !(*body)["speed"].is_number() || (*body)["speed"].get<double>() < 0 ||
      (*body)["speed"].get<double>() > kFastestSpeed)
    return send_error(res, 400, "speed is {\"speed\": 1} (real time), up to " + std::to_string(static_cast<int>(kFastestSpeed)) +
                                    " times as fast, or 0 (as fast as possible)");
  std::lock_guard lock(m);
  speed = (*body)["speed"].get<double>();
  next_tick = Clock::now();
  wake.notify_all();
  answer(res, {true, ""});
}

// The whole world back as its file starts it.
void Studio::Impl::on_reset(httplib::Response& res) {
  std::lock_guard lock(m);
  session::Reply r = session->reset_world();
  if (!r.ok) return send_error(res, 422, r.text);
  mode = Mode::Idle, outcome = r.text;
  wake.notify_all();
  answer(res, r);
}

// The robot carried: {"x", "y", "a"?} (metres, degrees; without "a", as it faces), or
// {"start": true}, back where its world starts it. What ran ends.
void Studio::Impl::on_place(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  std::lock_guard lock(m);
  session::Reply r;
  if (body->value("start", false)) {
    r = session->put_back();
  } else {
    auto number = [&](const char* key) -> std::optional<double> {
      if (!body->contains(key) || !(*body)[key].is_number()) return std::nullopt;
      return (*body)[key].get<double>();
    };
    std::optional<double> x = number("x"), y = number("y"), a = number("a");
    if (!x || !y || (body->contains("a") && !a))
      return send_error(res, 400, "place is {\"x\": metres, \"y\": metres, \"a\": degrees} or {\"start\": true}");
    r = session->place({*x, *y, a ? *a * std::numbers::pi / 180 : session->pose().yaw});
  }
  if (!r.ok) return send_error(res, 422, r.text);
  mode = Mode::Idle, outcome = r.text;
  wake.notify_all();
  answer(res, r);
}

void Studio::Impl::on_control(const std::string& what, httplib::Response& res) {
  std::lock_guard lock(m);
  settle();
  if (what == "undo") {
    session::Reply r = session->undo();
    if (!r.ok) return send_error(res, 409, r.text);
    session::Reply s = session->save();
    if (!s.ok) return send_error(res, 500, "undone, but not saved: " + s.text);
    return answer(res, r);
  }
  if (what == "stop") {
    bool moving = session->running() || session->demonstrating();
    session::Reply r = moving ? session->stop() : session::Reply{true, "nothing is running\n"};
    if (moving) outcome = r.text;
    mode = Mode::Idle;
    return answer(res, r);
  }
  if (!session->running()) return send_error(res, 409, "nothing is running: run a task first");
  if (what == "pause") mode = Mode::Paused, outcome = "paused at " + session->running_task(), session->halt();
  if (what == "continue") start(Mode::Running, "running " + session->running_task());
  if (what == "step") start(Mode::Stepping, "stepping to the next transition");
  answer(res, {true, outcome + "\n"});
}

// Demonstration: start (to a .json file of the folder, or the session's choice of
// demo_N.json beside the document), stop, compile (a new task of the text, saved),
// repoint (a waypoint dragged), insert (the path between two waypoints bent).
void Studio::Impl::on_demo(const std::string& what, const httplib::Request& req, httplib::Response& res) {
  json body = req.body.empty() ? json::object() : json::parse(req.body, nullptr, false);
  if (!body.is_object()) return send_error(res, 400, "the request body is not a JSON object");
  std::lock_guard lock(m);
  session::Reply r;
  if (what == "start") {
    std::string path;
    if (body.contains("path")) {
      std::string error;
      if (!body["path"].is_string()) return send_error(res, 400, "\"path\" is a file name, such as demo_1.json");
      path = path_inside(folder, body["path"].get<std::string>(), error, ".json");
      if (path.empty()) return send_error(res, 403, error);
    }
    r = session->demo_start(path);
    std::string into = fs::path(session->demo_path()).lexically_proximate(folder).string();
    // Said in the page's words: what to touch, not the REPL's commands.
    if (r.ok) start(Mode::Demonstrating, "demonstrating into " + into + ": tap the floor or hold the drive buttons; Stop demonstrating ends it");
  } else if (what == "stop") {
    r = session->demo_stop();
    if (r.ok) mode = Mode::Idle, outcome = r.text;
  } else if (what == "compile") {
    if (body.contains("name") && !body["name"].is_string()) return send_error(res, 400, "\"name\" is a task name");
    std::string before = session->text();
    r = session->demo_compile(body.value("name", ""));
    session::Reply kept = r.ok ? session->save() : session::Reply{};
    if (!kept.ok) {  // a definition has no undo: the old text is put back
      session->replace_text(before);
      return send_error(res, 500, "not saved, so not compiled into the text: " + kept.text);
    }
  } else if (what == "repoint") {
    if (!body["index"].is_number_unsigned() || !body["x"].is_number() || !body["y"].is_number())
      return send_error(res, 400, "repoint is {\"index\": 0, \"x\": 1.5, \"y\": 2}");
    r = session->demo_repoint(body["index"].get<size_t>(), body["x"].get<double>(), body["y"].get<double>());
  } else {
    if (!body["before"].is_number_unsigned() || !body["x"].is_number() || !body["y"].is_number())
      return send_error(res, 400, "insert is {\"before\": 0, \"x\": 1.5, \"y\": 2}");
    r = session->demo_insert(body["before"].get<size_t>(), body["x"].get<double>(), body["y"].get<double>());
  }
  if (!r.ok) return send_error(res, 409, r.text);
  answer(res, r);
}

void Studio::Impl::on_open(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("path") || !(*body)["path"].is_string())
    return send_error(res, 400, "open is {\"path\": \"file.task\"}, relative to the studio's folder");
  std::string error;
  std::string path = path_inside(folder, (*body)["path"].get<std::string>(), error);
  if (path.empty()) return send_error(res, 403, error);
  if (body->contains("create") && !(*body)["create"].is_boolean()) return send_error(res, 400, "\"create\" is true or false");
  bool create = body->value("create", false);
  std::lock_guard lock(m);
  std::error_code ec;
  if (create && fs::exists(path, ec)) return send_error(res, 409, (*body)["path"].get<std::string>() + " exists already: open it");
  session::Reply r = create ? session->open(path) : session->load(path);
  if (create && r.ok) r = session->save();  // on disk at once, as the page says
  if (session->path() != path || !r.ok) return send_error(res, create ? 500 : 404, r.text);
  mode = Mode::Idle;
  answer(res, r);
}

// The document saved under another name of the folder ({"path"}), which it then is;
// never over a file that exists.
void Studio::Impl::on_save_as(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("path") || !(*body)["path"].is_string())
    return send_error(res, 400, "save as is {\"path\": \"file.task\"}, relative to the studio's folder");
  std::string error;
  std::string path = path_inside(folder, (*body)["path"].get<std::string>(), error);
  if (path.empty()) return send_error(res, 403, error);
  std::lock_guard lock(m);
  std::error_code ec;
  if (fs::exists(path, ec)) return send_error(res, 409, (*body)["path"].get<std::string>() + " exists already: choose another name");
  session::Reply r = session->save(path);
  if (!r.ok) return send_error(res, 500, r.text);
  answer(res, r);
}

// The transitions of the recording a task came from, for restoring one by touch.
void Studio::Impl::on_transitions(const httplib::Request& req, httplib::Response& res) {
  if (!req.has_param("task")) return send_error(res, 400, "transitions is /api/transitions?task=NAME");
  std::lock_guard lock(m);
  json found = json::parse(session->transitions_json(req.get_param_value("task")));
  if (!found["ok"].get<bool>()) return send_error(res, 422, found["message"].get<std::string>());
  res.set_content(found.dump(), "application/json");
}

void Studio::Impl::on_restore(const httplib::Request& req, httplib::Response& res) {
  auto body = body_object(req, res);
  if (!body) return;
  if (!body->contains("task") || !(*body)["task"].is_string() || !(*body)["transition"].is_number_unsigned())
    return send_error(res, 400, "restore is {\"task\": \"demo_1\", \"transition\": 3}");
  std::lock_guard lock(m);
  session::Reply r = session->restore((*body)["task"].get<std::string>(), (*body)["transition"].get<size_t>());
  if (!r.ok) return send_error(res, 422, r.text);
  if (!saved(res)) return;
  answer(res, r);
}

void Studio::Impl::on_events(const httplib::Request& req, httplib::Response& res) {
  bool laser = req.has_param("laser") && req.get_param_value("laser") == "1";
  auto seen = std::make_shared<uint64_t>(0);
  {
    std::lock_guard lock(m);
    *seen = trace_count;  // a new page reads the past from /api/state, not the stream
  }
  auto period = std::chrono::duration<double>(1.0 / std::max(options.events_per_second, 1.0));
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider("text/event-stream", [this, laser, seen, period](size_t, httplib::DataSink& sink) {
    std::string data;
    {
      std::unique_lock lock(m);
      if (wake.wait_for(lock, period, [this] { return quitting; })) return sink.done(), false;
      data = "data: " + event(laser, *seen) + "\n\n";
    }
    return sink.write(data.data(), data.size());
  });
}

void Studio::Impl::routes() {
  server.set_payload_max_length(options.max_request_bytes);
  server.new_task_queue = [] { return new httplib::ThreadPool(16); };  // each open page holds one for its stream
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return allowed(req, res) ? httplib::Server::HandlerResponse::Unhandled : httplib::Server::HandlerResponse::Handled;
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413) send_error(res, 413, "the request is larger than the studio takes");
    else send_error(res, res.status, "no such page or request");
  });
  server.Get("/", [this](const httplib::Request&, httplib::Response& res) { page_file("index.html", res); });
  server.Get(R"(/([A-Za-z0-9_-]+\.[a-z]+))", [this](const httplib::Request& req, httplib::Response& res) {
    page_file(req.matches[1], res);
  });
  server.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(m);
    settle();
    send_json(res, 200, state());
  });
  server.Get("/api/world", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(m);
    send_json(res, 200, session->world_json());
  });
  server.Get("/api/predicates", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(m);
    send_json(res, 200, session->predicates_json());
  });
  server.Get("/api/render", [this](const httplib::Request&, httplib::Response& res) {
    std::string error, png;
    {
      std::lock_guard lock(m);
      png = session->overhead_png(error);
    }
    if (png.empty()) return send_error(res, 500, error);
    res.set_header("Cache-Control", "no-store");
    res.set_content(png, "image/png");
  });
  server.Get("/api/files", [this](const httplib::Request&, httplib::Response& res) {
    json files = json::array();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.is_regular_file() && e.path().extension() == ".task") files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    send_json(res, 200, json{{"files", files}}.dump());
  });
  server.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) { on_events(req, res); });
  server.Post("/api/text", [this](const httplib::Request& req, httplib::Response& res) { on_text(req, res); });
  server.Post("/api/edit", [this](const httplib::Request& req, httplib::Response& res) { on_edit(req, res); });
  server.Post("/api/run", [this](const httplib::Request& req, httplib::Response& res) { on_run(req, res); });
  server.Post("/api/drive", [this](const httplib::Request& req, httplib::Response& res) { on_drive(req, res); });
  server.Post("/api/place", [this](const httplib::Request& req, httplib::Response& res) { on_place(req, res); });
  server.Post("/api/hold", [this](const httplib::Request& req, httplib::Response& res) { on_hold(req, res); });
  server.Post("/api/release", [this](const httplib::Request&, httplib::Response& res) { on_release(res); });
  server.Post("/api/reset", [this](const httplib::Request&, httplib::Response& res) { on_reset(res); });
  server.Post("/api/speed", [this](const httplib::Request& req, httplib::Response& res) { on_speed(req, res); });
  server.Post("/api/open", [this](const httplib::Request& req, httplib::Response& res) { on_open(req, res); });
  server.Post("/api/save_as", [this](const httplib::Request& req, httplib::Response& res) { on_save_as(req, res); });
  server.Get("/api/transitions", [this](const httplib::Request& req, httplib::Response& res) { on_transitions(req, res); });
  server.Post("/api/restore", [this](const httplib::Request& req, httplib::Response& res) { on_restore(req, res); });
  for (const char* what : {"start", "stop", "compile", "repoint", "insert"})
    server.Post(std::string("/api/demo/") + what,
                [this, w = std::string(what)](const httplib::Request& req, httplib::Response& res) { on_demo(w, req, res); });
  for (const char* what : {"undo", "pause", "continue", "step", "stop"})
    server.Post(std::string("/api/") + what,
                [this, w = std::string(what)](const httplib::Request&, httplib::Response& res) { on_control(w, res); });
}

// --- the studio ------------------------------------------------------------------------

std::unique_ptr<Studio> Studio::open(std::unique_ptr<session::Session> session, Options options,
                                     session::Reply& reply) {
  std::error_code ec;
  fs::path file = fs::absolute(options.file.empty() ? "untitled.task" : options.file, ec);
  std::string folder = options.folder.empty() ? file.parent_path().string() : options.folder;
  folder = fs::weakly_canonical(fs::absolute(folder, ec), ec).string();
  std::string error;
  std::string inside = path_inside(folder, fs::path(file).lexically_proximate(folder).string(), error);
  if (inside.empty()) return reply = {false, "spbd studio: " + error + "\n"}, nullptr;
  reply = fs::exists(inside, ec) ? session->load(inside) : session->save(inside);
  if (session->path() != inside) return reply.ok = false, nullptr;
  auto impl = std::make_unique<Impl>(std::move(session), std::move(options));
  impl->folder = folder;
  impl->file = inside;
  impl->session->on_event([raw = impl.get()](const runtime::TraceEvent& e) {
    raw->trace.emplace_back(raw->trace_count++, runtime::to_jsonl(e));
    if (raw->trace.size() > kTraceKept) raw->trace.pop_front();
    if (e.kind == runtime::TraceEvent::Kind::Holds || e.kind == runtime::TraceEvent::Kind::Break ||
        e.kind == runtime::TraceEvent::Kind::Branch)
      raw->transition = true;
  });
  impl->routes();
  return std::unique_ptr<Studio>(new Studio(std::move(impl)));
}

Studio::Studio(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Studio::~Studio() {
  stop();
  if (impl_->simulation.joinable()) impl_->simulation.join();
}

bool Studio::bind(std::string& error) {
  std::string host = impl_->options.host;
  if (!impl_->options.allow_remote && host != "127.0.0.1" && host != "localhost" && host != "::1")
    return error = "the studio listens on " + host + " only with --allow-remote", false;
  int port = impl_->options.port == 0 ? impl_->server.bind_to_any_port(host)
                                      : (impl_->server.bind_to_port(host, impl_->options.port) ? impl_->options.port : -1);
  if (port <= 0) return error = "cannot listen on " + host + ":" + std::to_string(impl_->options.port) +
                                " (in use? try --port 0 for any free port)", false;
  impl_->port = port;
  return true;
}

int Studio::port() const { return impl_->port; }

std::string Studio::address() const {
  std::string host = impl_->options.host == "0.0.0.0" || impl_->options.host.empty() ? "127.0.0.1" : impl_->options.host;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

void Studio::serve() {
  {
    std::lock_guard lock(impl_->m);
    if (impl_->quitting) return;
  }
  if (!impl_->simulation.joinable()) impl_->simulation = std::thread([this] { impl_->simulate(); });
  impl_->server.listen_after_bind();
}

void Studio::stop() {
  {
    std::lock_guard lock(impl_->m);
    impl_->quitting = true;
    impl_->wake.notify_all();
  }
  impl_->server.stop();
}

}  // namespace spbd::studio
