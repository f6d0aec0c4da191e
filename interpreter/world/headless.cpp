// Headless runs and their JSON-lines trace.
#include "spbd/world/headless.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

namespace spbd::world {

void run_headless(Simulator& sim, const HeadlessRun& run, const std::function<void(const SimEvent&)>& on_event) {
  size_t n = sim.robot_count();
  for (size_t i = 0; i < n; ++i) sim.robot(i).act(run.drive);
  size_t collisions_seen = sim.collisions().size();
  auto start = std::chrono::steady_clock::now();
  double until = run.duration - sim.world().step * 1e-6;
  while (sim.time() < until) {
    sim.step();
    for (; collisions_seen < sim.collisions().size(); ++collisions_seen) {
      const CollisionEvent& c = sim.collisions()[collisions_seen];
      on_event({SimEvent::Kind::Collision, c.time, c.robot, c.pose, c.with});
    }
    for (size_t i = 0; i < n; ++i)
      on_event({SimEvent::Kind::Pose, sim.time(), sim.robot(i).description().name, sim.true_pose(i), ""});
    if (run.realtime) std::this_thread::sleep_until(start + std::chrono::duration<double>(sim.time()));
  }
  for (size_t i = 0; i < n; ++i) sim.robot(i).stop();
}

namespace {

// JSON string escaping for names (quotes, backslashes, control characters).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += static_cast<char>(c);
  }
  return out + "\"";
}

// Fixed precision, and never "-0.0000": traces compare equal on every machine.
std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

}  // namespace

std::string to_jsonl(const SimEvent& e) {
  std::string pose = "[" + fixed(e.pose.x, 4) + "," + fixed(e.pose.y, 4) + "," +
                     fixed(e.pose.yaw * 180 / std::numbers::pi, 2) + "]";
  std::string out = "{\"t\":" + fixed(e.time, 3) + ",\"event\":" +
                    (e.kind == SimEvent::Kind::Pose ? "\"pose\"" : "\"collision\"") + ",\"robot\":" + quoted(e.robot) +
                    ",\"pose\":" + pose;
  if (e.kind == SimEvent::Kind::Collision) out += ",\"with\":" + quoted(e.with);
  return out + "}";
}

}  // namespace spbd::world
