// The heart of the paper: a task taught once still does what the user meant when the
// room has changed. Each test plays an example task back in a changed copy of the
// example hall and asserts the outcome, not only a trace: the target moved, the
// intruder coming from the other side, the robot starting elsewhere, a box on the way
// that is not on the map.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/changed_worlds.h"
#include "spbd/perception/world_objects.h"
#include "spbd/runtime/playback.h"
#include "spbd/session/backend.h"

namespace spbd {
namespace {

using hall::distance;
using hall::object;

struct Played {
  runtime::Result result;
  std::vector<runtime::TraceEvent> events;
  robot::Pose2D end;
  std::vector<robot::Point2D> objects_at_end;  // in the world's order
  size_t collisions = 0;
};

// Plays the example file's last task in `w`; the planner's map is that of `mapped`
// (the same room unless a test hides something from it).
Played play(const std::string& example, world::World w, const world::World& mapped, double max_time) {
  std::ifstream in(std::filesystem::path(SPBD_SOURCE_DIR) / "examples" / example);
  std::stringstream text;
  text << in.rdbuf();
  program::CheckResult checked = program::check_text(text.str());
  EXPECT_TRUE(checked.ok());
  auto created = perception::Perception::create();
  world::OccupancyGrid map = world::map_of(mapped);
  std::unique_ptr<session::Backend> backend = session::simulated_backend(std::move(w), 1);
  const world::Simulator& sim = *backend->simulator();
  runtime::PlaybackOptions options;
  options.max_time = max_time;
  options.map = &map;  // not the backend's: a test may hide something from the planner
  options.objects = backend->objects();
  Played out;
  runtime::Playback playback(checked.program, *created.perception, backend->robot(), options);
  playback.on_event([&](const runtime::TraceEvent& e) { out.events.push_back(e); });
  playback.begin(checked.program.tasks.back().name);
  out.result = playback.run();
  out.end = sim.true_pose(0);
  for (size_t k = 0; k < sim.world().objects.size(); ++k) {
    robot::Pose2D p = sim.object_pose(k);
    out.objects_at_end.push_back({p.x, p.y});
  }
  out.collisions = sim.collisions().size();
  return out;
}

void expect_adjacent(const Played& p, const world::World& w, const std::string& name, double half_size) {
  EXPECT_TRUE(hall::adjacent(p.end, p.objects_at_end[hall::index_of(w, name)], half_size)) << "the " << name;
}

TEST(ChangedWorld, NaiveTrackingFindsATargetMovedByAMetreAndMore) {
  for (const hall::Change& moved : hall::targets_moved()) {
    world::World w = hall::changed(moved);
    const robot::Pose2D& at = object(w, "target").pose;
    ASSERT_GE(distance({at.x, at.y}, {-1.5, 3}), 1.0) << moved.name;
    Played p = play("t03_naive_tracking.task", w, w, 120);
    EXPECT_EQ(p.result.outcome, runtime::Outcome::Broken) << p.result.reason;
    EXPECT_NE(p.result.reason.find("adjacent(front)"), std::string::npos);
    expect_adjacent(p, w, "target", 0.15);
  }
}

TEST(ChangedWorld, BravePatrollingCatchesAnIntruderComingFromTheOtherSide) {
  world::World w = hall::changed(hall::intruder_from_the_other_side());
  Played p = play("t04_brave_patrolling.task", w, w, 300);
  EXPECT_EQ(p.result.outcome, runtime::Outcome::Completed) << p.result.reason;
  bool spotted = false;
  int vertices = 0;
  for (const runtime::TraceEvent& e : p.events) {
    if (e.kind == runtime::TraceEvent::Kind::Break && e.text.find("intruder") != std::string::npos) spotted = true;
    double x, y;
    if (!spotted && e.kind == runtime::TraceEvent::Kind::Done && std::sscanf(e.text.c_str(), "goto(%lf, %lf)", &x, &y) == 2) {
      EXPECT_LT(distance({e.pose.x, e.pose.y}, {x, y}), 0.3) << e.text;
      ++vertices;
    }
  }
  EXPECT_TRUE(spotted);
  EXPECT_GE(vertices, 2);  // it patrolled before it saw the intruder
  expect_adjacent(p, w, "intruder", 0.2);
  EXPECT_EQ(p.collisions, 0u);
}

TEST(ChangedWorld, TrajectoryFollowingDrawsTheFourFromAShiftedStart) {
  world::World w = hall::changed(hall::start_shifted());
  ASSERT_LT(distance({w.robots[0].start.x, w.robots[0].start.y}, {1.0, 1.5}), 1e-9);
  Played p = play("t02_trajectory_following.task", w, w, 120);
  EXPECT_EQ(p.result.outcome, runtime::Outcome::Completed) << p.result.reason;
  // The first stroke: 2 m along the starting heading, from wherever the robot started.
  const runtime::TraceEvent* first = nullptr;
  for (const runtime::TraceEvent& e : p.events)
    if (e.kind == runtime::TraceEvent::Kind::Holds && e.text == "movedBy(2.0) holds") first = first ? first : &e;
  ASSERT_TRUE(first);
  EXPECT_LT(distance({first->pose.x, first->pose.y}, {1.0, 3.5}), 0.1);
  // Then home, absolutely.
  EXPECT_LT(distance({p.end.x, p.end.y}, {0, 0}), 0.2);
  EXPECT_EQ(p.collisions, 0u);
}

TEST(ChangedWorld, PatrollingGoesAroundABoxThatIsNotOnTheMap) {
  world::World mapped = hall::hall();
  world::World w = mapped;
  world::WorldObject box;
  box.name = "box";
  box.pose = {5, 0, 0};
  box.shapes = {{{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}};
  w.objects.push_back(box);
  Played p = play("t04_brave_patrolling.task", w, mapped, 60);
  bool reached = false;
  for (const runtime::TraceEvent& e : p.events)
    if (e.kind == runtime::TraceEvent::Kind::Done && e.text == "goto(10, 0) done") {
      reached = true;
      EXPECT_LT(distance({e.pose.x, e.pose.y}, {10, 0}), 0.3);
    }
  EXPECT_TRUE(reached) << p.result.reason;
  EXPECT_EQ(p.collisions, 0u);
}

}  // namespace
}  // namespace spbd
