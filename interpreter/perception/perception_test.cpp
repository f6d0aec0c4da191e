// The standard predicate models on synthetic frames, each test run twice: through the
// native twins and through Lua alone.
#include "spbd/perception/perception.h"

#include <gtest/gtest.h>

#include "perception/perception_test_support.h"

namespace spbd::perception {
namespace {

using namespace testing;

class Models : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { use({}); }
  void use(std::vector<std::string> files) {
    Options o;
    o.native = GetParam();
    o.model_files = std::move(files);
    auto created = Perception::create(o);
    ASSERT_TRUE(created.errors.empty()) << created.errors[0].text();
    p_.emplace(std::move(*created.perception));
    look();
  }
  void look() { p_->look(frame_, ctx_); }
  bool holds(const Atom& a) {
    Verdict v = p_->test(a);
    EXPECT_FALSE(v.error) << v.error->text();
    return v.holds;
  }
  std::vector<std::string> observed(std::string_view predicate) {
    std::vector<std::string> out;
    Observation o = p_->observe();
    for (const ModelError& e : o.errors) ADD_FAILURE() << e.text();
    for (const Atom& a : o.atoms)
      if (a.predicate == predicate) out.push_back(to_text(a, p_->find(a.predicate)));
    return out;
  }

  std::optional<Perception> p_;
  robot::SensorFrame frame_ = frame_at(0, 0, 0);
  Context ctx_ = context_with();
};

INSTANTIATE_TEST_SUITE_P(NativeAndLua, Models, ::testing::Values(true, false),
                         [](const auto& p) { return p.param ? "native" : "lua"; });

TEST_P(Models, EveryStandardModelIsNativeOnlyWhenAsked) {
  for (const ModelInfo& m : p_->models()) EXPECT_EQ(m.native, GetParam()) << m.name;
  EXPECT_EQ(p_->models().size(), 9u);
}

TEST_P(Models, AtHoldsWithinItsTolerance) {
  frame_ = frame_at(1.0, 2.0, 0);
  look();
  EXPECT_TRUE(holds(atom("at", {n(1.0999), n(2.0)})));
  EXPECT_TRUE(holds(atom("at", {n(1.0), n(1.9001)})));
  EXPECT_TRUE(holds(atom("at", {n(1.07), n(2.07)})));   // 0.099 away, diagonally
  EXPECT_FALSE(holds(atom("at", {n(1.1001), n(2.0)})));
  EXPECT_FALSE(holds(atom("at", {n(1.071), n(2.071)}))); // 0.1004 away
  EXPECT_EQ(observed("at"), std::vector<std::string>{"at(1, 2)"});
}

TEST_P(Models, AtUsesOdometryWithoutATruePose) {
  frame_ = frame_at(0, 0, 0);
  frame_.true_pose.reset();
  frame_.odometry = {3, 4, 0};
  look();
  EXPECT_TRUE(holds(atom("at", {n(3), n(4)})));
}

TEST_P(Models, OrientationWrapsAround) {
  frame_ = frame_at(0, 0, deg(359));
  look();
  EXPECT_TRUE(holds(atom("orientation", {n(deg(1))})));
  EXPECT_TRUE(holds(atom("orientation", {n(deg(-1))})));
  EXPECT_TRUE(holds(atom("orientation", {n(deg(363.9))})));
  EXPECT_FALSE(holds(atom("orientation", {n(deg(4.1))})));
  EXPECT_FALSE(holds(atom("orientation", {n(deg(180))})));
  EXPECT_EQ(observed("orientation"), std::vector<std::string>{"orientation(-1)"});
  frame_ = frame_at(0, 0, deg(179));
  look();
  EXPECT_TRUE(holds(atom("orientation", {n(deg(-179))})));
  EXPECT_TRUE(holds(atom("orientation", {n(deg(183.5))})));
  EXPECT_FALSE(holds(atom("orientation", {n(deg(-175.9))})));
}

TEST_P(Models, MovedByCountsFromTheStartOfTheMotorState) {
  ctx_.origin.begin({1, 1, 0});
  frame_ = frame_at(1.996, 1, 0);
  look();
  EXPECT_TRUE(holds(atom("movedBy", {n(1.0)})));
  EXPECT_TRUE(holds(atom("movedBy", {n(-1.0)})));  // the sign is ignored
  EXPECT_FALSE(holds(atom("movedBy", {n(1.0065)})));
  EXPECT_EQ(observed("movedBy"), std::vector<std::string>{"movedBy(1)"});
  frame_ = frame_at(1, 0.5, 0);  // backwards, sideways: still the distance
  look();
  EXPECT_TRUE(holds(atom("movedBy", {n(0.5)})));
  EXPECT_FALSE(holds(atom("movedBy", {n(0.52)})));
}

TEST_P(Models, TurnedBySumsTheTurnTickByTick) {
  ctx_.origin.begin({0, 0, deg(170)});
  for (double yaw = 170; yaw <= 170 + 270; yaw += 9) ctx_.origin.follow({0, 0, deg(yaw)});
  frame_ = frame_at(0, 0, deg(170 + 270));
  look();
  EXPECT_NEAR(ctx_.origin.turned(), deg(270), 1e-9);
  EXPECT_TRUE(holds(atom("turnedBy", {n(deg(270))})));
  EXPECT_TRUE(holds(atom("turnedBy", {n(deg(-268.5))})));
  EXPECT_FALSE(holds(atom("turnedBy", {n(deg(272.5))})));
  EXPECT_EQ(observed("turnedBy"), std::vector<std::string>{"turnedBy(270)"});
}

TEST_P(Models, TurnedByHoldsAtTheEdgeOfItsTolerance) {
  ctx_.origin.begin({0, 0, 0});
  ctx_.origin.follow({0, 0, deg(-88.1)});  // clockwise
  look();
  EXPECT_TRUE(holds(atom("turnedBy", {n(deg(90))})));
  EXPECT_FALSE(holds(atom("turnedBy", {n(deg(90.2))})));
}

TEST_P(Models, ObjectSpottedLeftCenterRight) {
  ctx_ = context_with({{"intruder", 7, std::nullopt}, {"target", 3, std::nullopt}});
  frame_.fiducials = {{7, 2.0, deg(15)}, {3, 4.0, deg(9.9)}, {12, 1.0, deg(-10.5)}};
  look();
  EXPECT_TRUE(holds(atom("objectSpotted", {w("intruder"), w("left")})));
  EXPECT_TRUE(holds(atom("objectSpotted", {n(7), w("left")})));
  EXPECT_FALSE(holds(atom("objectSpotted", {w("intruder"), w("center")})));
  EXPECT_TRUE(holds(atom("objectSpotted", {w("target"), w("center")})));
  EXPECT_TRUE(holds(atom("objectSpotted", {n(12), w("right")})));
  EXPECT_TRUE(holds(atom("objectSpotted", {any(), w("right")})));
  EXPECT_TRUE(holds(atom("objectSpotted", {w("target"), any()})));
  EXPECT_FALSE(holds(atom("objectSpotted", {n(5), any()})));
  EXPECT_EQ(observed("objectSpotted"),
            (std::vector<std::string>{"objectSpotted(intruder, left)", "objectSpotted(target, center)",
                                      "objectSpotted(12, right)"}));
}

TEST_P(Models, ObjectSpottedTooFarToReadIsSeenButNotKnown) {
  ctx_ = context_with({{"intruder", 7, std::nullopt}});
  frame_.fiducials = {{0, 6.5, 0}};
  look();
  EXPECT_TRUE(holds(atom("objectSpotted", {any(), w("center")})));
  EXPECT_FALSE(holds(atom("objectSpotted", {w("intruder"), w("center")})));
}

TEST_P(Models, UnknownObjectNamesAreErrorsThatListTheObjects) {
  ctx_ = context_with({{"intruder", 7, std::nullopt}, {"target", 3, std::nullopt}});
  look();
  Verdict v = p_->test(atom("objectSpotted", {w("intrudr"), w("center")}));
  EXPECT_FALSE(v.holds);
  ASSERT_TRUE(v.error);
  EXPECT_EQ(v.error->text(),
            "error: in the model of objectSpotted: argument 1 (what): there is no object named 'intrudr' "
            "(the objects: intruder, target)");
  v = p_->test(atom("near", {w("robot"), n(2.5)}));
  ASSERT_TRUE(v.error);
  EXPECT_NE(v.error->message.find("whole number"), std::string::npos);
}

TEST_P(Models, WrongArgumentsAreErrorsNotCrashes) {
  for (const Atom& a : {atom("at", {n(1)}), atom("at", {w("front"), n(1)}), atom("adjacent", {w("up")}),
                        atom("obstacle", {w("front"), w("close")}), atom("nowhere", {})}) {
    Verdict v = p_->test(a);
    EXPECT_FALSE(v.holds);
    EXPECT_TRUE(v.error) << a.predicate;
  }
}

TEST_P(Models, AdjacentFromTheBumper) {
  frame_.bumpers.back = true;
  look();
  EXPECT_TRUE(holds(atom("adjacent", {w("back")})));
  EXPECT_TRUE(holds(atom("adjacent", {any()})));
  EXPECT_FALSE(holds(atom("adjacent", {w("front")})));
  EXPECT_FALSE(holds(atom("clear", {w("back")})));
  EXPECT_EQ(observed("adjacent"), std::vector<std::string>{"adjacent(back)"});
}

TEST_P(Models, AdjacentFromRangesAtTheEdgeOfItsDistance) {
  frame_.scans = {beam(0, 0.25 + 0.0999)};  // 0.0999 m beyond the front of the footprint
  look();
  EXPECT_TRUE(holds(atom("adjacent", {w("front")})));
  frame_.scans = {beam(0, 0.25 + 0.1001)};
  look();
  EXPECT_FALSE(holds(atom("adjacent", {w("front")})));
  frame_.scans = {beam(deg(90), 0.2 + 0.05)};  // the left side reaches 0.2 m
  look();
  EXPECT_TRUE(holds(atom("adjacent", {w("left")})));
  EXPECT_FALSE(holds(atom("adjacent", {w("right")})));
}

TEST_P(Models, SidesAreSectorsOfTheirHalfWidth) {
  // 44.9 degrees off the front is the front's; 45.1 is the left's.
  frame_.scans = {beam(deg(44.9), 0.3)};
  look();
  EXPECT_TRUE(holds(atom("obstacle", {w("front"), w("near")})));
  EXPECT_FALSE(holds(atom("obstacle", {w("left"), any()})));
  frame_.scans = {beam(deg(45.1), 0.3)};
  look();
  EXPECT_FALSE(holds(atom("obstacle", {w("front"), any()})));
  EXPECT_TRUE(holds(atom("obstacle", {w("left"), w("near")})));
  // The back's sector straddles the angle where bearings wrap.
  frame_.scans = {beam(deg(-170), 1.0)};
  look();
  EXPECT_TRUE(holds(atom("obstacle", {w("back"), w("far")})));
}

TEST_P(Models, ClearAndObstacleBands) {
  frame_.scans = {empty_laser(), beam(deg(180), 0.25 + 0.8)};
  look();
  EXPECT_TRUE(holds(atom("clear", {w("front")})));
  EXPECT_FALSE(holds(atom("clear", {w("back")})));
  EXPECT_FALSE(holds(atom("clear", {any()})));
  EXPECT_TRUE(holds(atom("obstacle", {w("back"), w("far")})));
  EXPECT_FALSE(holds(atom("obstacle", {w("back"), w("near")})));
  EXPECT_FALSE(holds(atom("obstacle", {w("front"), any()})));
  EXPECT_EQ(observed("clear"), (std::vector<std::string>{"clear(front)", "clear(left)", "clear(right)"}));
  EXPECT_EQ(observed("obstacle"), std::vector<std::string>{"obstacle(back, far)"});
  frame_.scans = {beam(deg(180), 0.25 + 2.01)};
  look();
  EXPECT_TRUE(holds(atom("clear", {any()})));
  EXPECT_FALSE(holds(atom("obstacle", {any(), any()})));
}

TEST_P(Models, NearFromTheFinderOrFromWhereTheWorldSaysItIs) {
  ctx_ = context_with({{"intruder", 7, std::nullopt}, {"chair", 0, robot::Point2D{0.5, 0.5}}});
  frame_.fiducials = {{7, 0.99, deg(30)}};
  look();
  EXPECT_TRUE(holds(atom("near", {w("robot"), w("intruder")})));
  EXPECT_TRUE(holds(atom("near", {w("intruder"), w("robot")})));
  EXPECT_TRUE(holds(atom("near", {w("robot"), w("chair")})));
  EXPECT_TRUE(holds(atom("near", {w("robot"), any()})));
  EXPECT_FALSE(holds(atom("near", {w("robot"), w("robot")})));
  EXPECT_EQ(observed("near"), (std::vector<std::string>{"near(robot, intruder)", "near(robot, chair)"}));
  frame_ = frame_at(2, 2, 0);
  look();
  EXPECT_FALSE(holds(atom("near", {w("robot"), w("intruder")})));  // neither seen nor placed
  EXPECT_FALSE(holds(atom("near", {w("robot"), any()})));
}

TEST_P(Models, ParameterOverridesFromAUserFileTakeEffect) {
  // A file of this instance's own: the native and Lua instances run at once under ctest -j.
  std::string path = ::testing::TempDir() + (GetParam() ? "tuned_native.lua" : "tuned_lua.lua");
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("tune(\"at\", { tolerance = 0.5 })\ntune(\"objectSpotted\", { center = deg(20) })\n", f);
  std::fclose(f);
  use({path});
  frame_ = frame_at(1.0, 0, 0);
  frame_.fiducials = {{4, 1.0, deg(15)}};
  look();
  EXPECT_TRUE(holds(atom("at", {n(1.45), n(0)})));
  EXPECT_TRUE(holds(atom("objectSpotted", {n(4), w("center")})));
  EXPECT_EQ(p_->find("at")->params.at("tolerance"), 0.5);
  EXPECT_EQ(p_->find("at")->native, GetParam());  // tuning keeps the native twin
}

TEST_P(Models, TuningAtRunTimeTakesEffect) {
  frame_ = frame_at(1.0, 0, 0);
  look();
  EXPECT_FALSE(holds(atom("at", {n(1.3), n(0)})));
  EXPECT_TRUE(p_->tune("at", "tolerance", 0.35));
  EXPECT_TRUE(holds(atom("at", {n(1.3), n(0)})));
  EXPECT_FALSE(p_->tune("at", "tolerence", 0.35));
  EXPECT_FALSE(p_->tune("nowhere", "tolerance", 0.35));
}

TEST_P(Models, AchieveNamesTheCommand) {
  EXPECT_EQ(p_->achieve("at"), "goto");
  EXPECT_EQ(p_->achieve("orientation"), "turn_to");
  EXPECT_EQ(p_->achieve("movedBy"), "move_by");
  EXPECT_EQ(p_->achieve("turnedBy"), "turn_by");
  EXPECT_EQ(p_->achieve("near"), std::nullopt);
}

TEST_P(Models, DrawGivesShapesInWorldCoordinates) {
  frame_ = frame_at(1, 1, deg(90));
  look();
  std::vector<Shape> at = p_->draw(atom("at", {n(2), n(3)}));
  ASSERT_EQ(at.size(), 1u);
  EXPECT_EQ(at[0].kind, Shape::Kind::Circle);
  EXPECT_DOUBLE_EQ(at[0].x, 2);
  EXPECT_DOUBLE_EQ(at[0].radius, 0.10);
  std::vector<Shape> front = p_->draw(atom("adjacent", {w("front")}));
  ASSERT_EQ(front.size(), 1u);
  EXPECT_EQ(front[0].kind, Shape::Kind::Sector);
  EXPECT_DOUBLE_EQ(front[0].from, deg(45));   // the robot faces +y: its front is 45..135
  EXPECT_DOUBLE_EQ(front[0].to, deg(135));
  EXPECT_DOUBLE_EQ(front[0].radius, 0.25 + 0.10);
  EXPECT_EQ(p_->draw(atom("adjacent", {any()})).size(), 4u);
}

TEST(Perception, AtomsAsTextInDegrees) {
  auto created = Perception::create();
  ASSERT_TRUE(created.perception);
  Perception& p = *created.perception;
  EXPECT_EQ(to_text({"orientation", {Arg::of(deg(90))}}, p.find("orientation")), "orientation(90)");
  EXPECT_EQ(to_text({"at", {Arg::of(1.0234), Arg::of(-0.004)}}, p.find("at")), "at(1.02, 0)");
  EXPECT_EQ(to_text({"near", {Arg::of(std::string("robot")), Arg::any()}}, p.find("near")), "near(robot, _)");
}

// Each standard model says its atom as a sentence for the page, in the text's units.
TEST(Perception, AtomsAsSentencesFromTheirModels) {
  auto created = Perception::create();
  ASSERT_TRUE(created.perception);
  Perception& p = *created.perception;
  auto word = [](const char* w) { return Arg::of(std::string(w)); };
  EXPECT_EQ(p.describe({"movedBy", {Arg::of(1.45)}}), "moved 1.45 m");
  EXPECT_EQ(p.describe({"movedBy", {Arg::of(-0.5)}}), "moved 0.5 m");
  EXPECT_EQ(p.describe({"turnedBy", {Arg::of(deg(90))}}), "turned 90°");
  EXPECT_EQ(p.describe({"orientation", {Arg::of(deg(-45))}}), "faces -45°");
  EXPECT_EQ(p.describe({"at", {Arg::of(1.5), Arg::of(2.0)}}), "is at (1.5, 2)");
  EXPECT_EQ(p.describe({"at", {Arg::of(-0.004), Arg::of(-1.256)}}), "is at (0, -1.26)");
  EXPECT_EQ(p.describe({"objectSpotted", {word("target"), word("left")}}), "sees the target on the left");
  EXPECT_EQ(p.describe({"objectSpotted", {Arg::any(), word("center")}}), "sees something straight ahead");
  EXPECT_EQ(p.describe({"adjacent", {word("front")}}), "touching something in front");
  EXPECT_EQ(p.describe({"clear", {word("back")}}), "nothing close behind");
  EXPECT_EQ(p.describe({"obstacle", {word("left"), word("near")}}), "something near on the left");
  EXPECT_EQ(p.describe({"near", {word("robot"), word("intruder")}}), "the robot is near the intruder");
  std::vector<ModelError> errors;
  EXPECT_EQ(p.describe({"flying", {}}, &errors), "");
  EXPECT_EQ(p.describe({"movedBy", {}}, &errors), "");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[1].message, "movedBy takes 1 argument, not 0");
}

TEST(Perception, ModelErrorsSayFileAndLine) {
  ModelError e{"at", "my.lua", 12, "boom"};
  EXPECT_EQ(e.text(), "my.lua:12: error: in the model of at: boom");
}

TEST(MotionOrigin, TurnsAreUnwrapped) {
  MotionOrigin o;
  o.begin({0, 0, deg(179)});
  o.follow({0, 0, deg(-179)});  // 2 degrees counter-clockwise across the wrap
  EXPECT_NEAR(o.turned(), deg(2), 1e-12);
  for (int i = 0; i < 36; ++i) o.follow({0, 0, deg(-179 - 10.0 * (i + 1))});
  EXPECT_NEAR(o.turned(), deg(2 - 360), 1e-9);
}

}  // namespace
}  // namespace spbd::perception
