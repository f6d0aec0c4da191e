// The studio's latency over its HTTP API (issue 8's targets: a tap to the robot's first
// command within 50 ms; a text edit of a 1,000-line file to the updated state within
// 100 ms), with an httplib client against a studio on a free port of this machine.
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "spbd/studio/studio.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A studio over `text` in a folder of its own, served on a thread.
struct Served {
  explicit Served(const std::string& text) {
    folder = fs::temp_directory_path() / "spbd_studio_bench";
    fs::remove_all(folder);
    fs::create_directories(folder);
    std::ofstream(folder / "bench.task", std::ios::binary) << text;
    spbd::session::Options so;
    so.world = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";
    spbd::session::Reply r;
    auto s = spbd::session::Session::open(so, r);
    spbd::studio::Options o;
    o.file = (folder / "bench.task").string();
    o.port = 0;
    studio = spbd::studio::Studio::open(std::move(s), o, r);
    std::string error;
    if (!studio || !studio->bind(error)) std::abort();
    thread = std::thread([this] { studio->serve(); });
  }
  ~Served() {
    studio->stop();
    thread.join();
    fs::remove_all(folder);
  }
  fs::path folder;
  std::unique_ptr<spbd::studio::Studio> studio;
  std::thread thread;
};

// 1,000 lines: 100 demonstrated tasks of 8 steps with poses and seen atoms, and comments.
std::string thousand_lines() {
  std::string text;
  for (int t = 0; t < 100; ++t) {
    text += "# demonstration " + std::to_string(t) + "\n";
    text += "task demo_" + std::to_string(t) + " {\n";
    for (int k = 0; k < 7; ++k)
      text += "  forward until movedBy(0." + std::to_string(k + 1) + ") @(" + std::to_string(k) + ", 0.50, 90) guessed seen { at(" +
              std::to_string(k) + ", 0.50) clear(front) }\n";
    text += "}\n";
  }
  return text;
}

// From the tap's request to the first control tick of the drive (the robot commanded).
void BM_TapToFirstCommand(benchmark::State& state) {
  Served served("task idle { neutral }\n");
  httplib::Client c("127.0.0.1", served.studio->port());
  double worst = 0;
  int n = 0;
  for (auto _ : state) {
    double before = json::parse(c.Get("/api/state")->body)["robot"]["time"];
    // Back and forth, so that the goal is never where the robot stands.
    std::string tap = n++ % 2 ? R"j({"command": "goto", "values": [0, -0.5]})j" : R"j({"command": "goto", "values": [0, 1]})j";
    auto begun = Clock::now();
    c.Post("/api/drive", tap, "application/json");
    while (json::parse(c.Get("/api/state")->body)["robot"]["time"].get<double>() <= before)
      if (Clock::now() - begun > std::chrono::seconds(2)) return state.SkipWithError("the robot was never commanded");
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - begun).count();
    worst = std::max(worst, ms);
    state.SetIterationTime(ms / 1000);
    state.PauseTiming();
    c.Post("/api/stop", "", "application/json");
    state.ResumeTiming();
  }
  state.counters["worst_ms"] = worst;
}
BENCHMARK(BM_TapToFirstCommand)->UseManualTime()->Iterations(30)->Unit(benchmark::kMillisecond);

// A one-character edit of a 1,000-line text: sent, checked, saved, and the new state back.
void BM_TextEditToState(benchmark::State& state) {
  std::string text = thousand_lines();
  Served served(text);
  httplib::Client c("127.0.0.1", served.studio->port());
  double worst = 0;
  int n = 0;
  for (auto _ : state) {
    std::string edited = text;
    edited[edited.find("movedBy(0.1)") + 8] = static_cast<char>('1' + n++ % 9);
    auto begun = Clock::now();
    auto res = c.Post("/api/text", json{{"text", edited}}.dump(), "application/json");
    json answer = json::parse(res->body);
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - begun).count();
    if (answer["state"]["document"]["tasks"].size() != 100) state.SkipWithError("the edit was not taken");
    worst = std::max(worst, ms);
    state.SetIterationTime(ms / 1000);
  }
  state.counters["worst_ms"] = worst;
  state.counters["lines"] = 1000;
}
BENCHMARK(BM_TextEditToState)->UseManualTime()->Iterations(30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
