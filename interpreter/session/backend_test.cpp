// The backends: --robot's forms, the simulated robot through the seam, a session on a
// backend an embedding program opened itself.
#include "spbd/session/backend.h"

#include <gtest/gtest.h>

#include <cmath>

#include "spbd/session/session.h"
#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace spbd::session {
namespace {

constexpr const char* kHall = SPBD_SOURCE_DIR "/examples/worlds/patrol.world";

TEST(RobotChoice, SimRosAndRosWithANamespace) {
  std::string error;
  auto sim = parse_robot_choice("sim", error);
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->kind, RobotChoice::Kind::Sim);
  auto ros = parse_robot_choice("ros", error);
  ASSERT_TRUE(ros);
  EXPECT_EQ(ros->kind, RobotChoice::Kind::Ros);
  EXPECT_EQ(ros->ros_namespace, "");
  auto named = parse_robot_choice("ros:robot_1/", error);
  ASSERT_TRUE(named);
  EXPECT_EQ(named->ros_namespace, "robot_1");
  EXPECT_EQ(named->text(), "ros:robot_1");
}

TEST(RobotChoice, AnythingElseSaysWhatItTakes) {
  std::string error;
  EXPECT_FALSE(parse_robot_choice("stage", error));
  EXPECT_EQ(error, "--robot takes sim, ros or ros:NAMESPACE (as ros:robot_0), not 'stage'");
  EXPECT_FALSE(parse_robot_choice("ros:1robot", error));
  EXPECT_EQ(error, "'1robot' is not a ROS namespace: letters, digits, _ and /, each part beginning with a letter");
  EXPECT_FALSE(parse_robot_choice("ros:a b", error));
  EXPECT_FALSE(parse_robot_choice("ros:_x", error));         // roscpp refuses it: no exception later
  EXPECT_FALSE(parse_robot_choice("ros:fleet/_x", error));
  EXPECT_TRUE(parse_robot_choice("ros:/fleet/robot_10", error)) << error;
}

TEST(Backend, TheSimulatedOneIsTheWorldsFirstRobotWithItsMapAndThings) {
  BackendOptions o;
  o.world = kHall;
  std::string error;
  std::unique_ptr<Backend> b = open_backend(o, error);
  ASSERT_TRUE(b) << error;
  EXPECT_EQ(b->label(), "sim");
  ASSERT_NE(b->map(), nullptr);
  EXPECT_GT(b->map()->occupied_count(), 0u);
  ASSERT_NE(b->simulator(), nullptr);
  EXPECT_EQ(b->description().name, b->simulator()->world().robots.at(0).description.name);
  EXPECT_FALSE(b->objects().empty());
  b->robot().act({0.3, 0});
  b->robot().wait(1.0);
  EXPECT_NEAR(b->time(), 1.0, 1e-9);
  EXPECT_GT(b->pose().x, b->simulator()->world().robots.at(0).start.x);
  EXPECT_EQ(b->frame().time, b->time());
}

TEST(Backend, AWorldThatCannotBeLoadedSaysWhere) {
  BackendOptions o;
  o.world = "no/such.world";
  std::string error;
  EXPECT_FALSE(open_backend(o, error));
  EXPECT_NE(error.find("no/such.world"), std::string::npos) << error;
}

TEST(Backend, RosWithoutTheRosPartSaysHowToBuildIt) {
  if (has_ros()) GTEST_SKIP() << "this build has the ROS backend (robot/ros/ tests it)";
  BackendOptions o;
  o.robot.kind = RobotChoice::Kind::Ros;
  std::string error;
  EXPECT_FALSE(open_backend(o, error));
  EXPECT_NE(error.find("built without ROS"), std::string::npos) << error;
}

TEST(Backend, ASessionOpensOnABackendOpenedByTheEmbeddingProgram) {
  world::WorldDiagnostics ds;
  auto w = world::load_world(kHall, {}, ds);
  ASSERT_TRUE(w) << ds.render();
  Options o;
  o.world = kHall;
  Reply r;
  auto s = Session::open(simulated_backend(std::move(*w), 1), o, r);
  ASSERT_TRUE(s) << r.text;
  robot::Pose2D before = s->pose();
  ASSERT_TRUE(s->drive("move_by", {0.5}).ok);
  Reply moved = s->advance({});
  EXPECT_TRUE(moved.ok) << moved.text;
  EXPECT_NEAR(std::hypot(s->pose().x - before.x, s->pose().y - before.y), 0.5, 0.05);
  EXPECT_FALSE(Session::open(nullptr, o, r));
  EXPECT_EQ(r.text, "no robot to drive: the backend is null\n");
}

}  // namespace
}  // namespace spbd::session
