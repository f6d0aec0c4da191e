// --ros-topics: the drivers' presets, and renamings on top of them.
#include <gtest/gtest.h>

#include "spbd/robot/ros_robot.h"

namespace spbd::robot {
namespace {

TEST(RosTopics, APresetIsTheDriversNames) {
  std::string error;
  auto t = RosTopics::parse("rosaria", error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->cmd_vel, "RosAria/cmd_vel");
  EXPECT_EQ(t->odom, "RosAria/pose");
  EXPECT_EQ(t->sonar, "RosAria/sonar");
  EXPECT_EQ(t->ground_truth, "");
  EXPECT_EQ(RosTopics::parse("stage_ros", error)->scan, "base_scan");
}

TEST(RosTopics, TopicsAreRenamedOnTopOfAPresetAndAnEmptyOneIsNone) {
  std::string error;
  auto t = RosTopics::parse("rosaria,scan=front/scan,truth=/mocap/odom,sonar=", error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->scan, "front/scan");
  EXPECT_EQ(t->ground_truth, "/mocap/odom");
  EXPECT_EQ(t->sonar, "");
  EXPECT_EQ(t->odom, "RosAria/pose");  // the rest as the preset has them
}

TEST(RosTopics, AnythingElseSaysWhatItTakes) {
  std::string error;
  EXPECT_FALSE(RosTopics::parse("stage", error));
  EXPECT_NE(error.find("'stage' is no preset"), std::string::npos) << error;
  EXPECT_FALSE(RosTopics::parse("p2os,laser=scan", error));
  EXPECT_NE(error.find("not 'laser=scan'"), std::string::npos) << error;
  EXPECT_FALSE(RosTopics::parse("p2os,odom", error));
  EXPECT_NE(error.find("not 'odom'"), std::string::npos) << error;
  EXPECT_FALSE(RosTopics::parse("p2os,odom=a b", error));
  EXPECT_NE(error.find("--ros-topics takes a preset (stage_ros, rosaria or p2os)"), std::string::npos) << error;
}

}  // namespace
}  // namespace spbd::robot
