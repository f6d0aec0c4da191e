// Benchmarks of the REPL's session: opening it on the example hall (the world, the
// simulator, the map, the models), and each command that does not advance robot time,
// fed through the REPL as typed, with all five examples loaded. Targets (issue 7): the
// REPL starts within 300 ms (the whole process: bench/README.md has that figure too),
// and the prompt is back within 50 ms of such a command.
#include <benchmark/benchmark.h>

#include "spbd/repl/repl.h"
#include "spbd/session/session.h"

using namespace spbd;

namespace {

session::Options hall() {
  session::Options o;
  o.world = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";
  return o;
}

void BM_OpenSession(benchmark::State& state) {
  for (auto _ : state) {
    session::Reply reply;
    auto s = session::Session::open(hall(), reply);
    if (!s) return state.SkipWithError(reply.text.c_str());
    benchmark::DoNotOptimize(s.get());
  }
}

// One command as typed, with the paper's brave patrolling loaded.
void BM_Command(benchmark::State& state, const char* line) {
  session::Reply reply;
  auto s = session::Session::open(hall(), reply);
  if (!s) return state.SkipWithError(reply.text.c_str());
  size_t printed = 0;
  repl::Terminal t;
  t.print = [&](const std::string& text) { printed += text.size(); };
  repl::Repl r(*s, t);
  r.feed("load " SPBD_SOURCE_DIR "/examples/t04_brave_patrolling.task");
  for (auto _ : state) r.feed(line);
  state.counters["bytes_printed"] = static_cast<double>(printed) / static_cast<double>(state.iterations() + 1);
}

}  // namespace

BENCHMARK(BM_OpenSession)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, facts, "facts")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, query_any, "? near(robot, _)")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, query, "? at(0, 0)")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, check, "check")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, fmt, "fmt")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, show, "show")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, define, "task hop { forward until movedBy(0.5) }")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_Command, mistake, "goto 1 x")->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_MAIN();
