// The native twins against their specification, the Lua models: on a corpus of random
// frames (edges of every tolerance included) and of frames from the simulator, every
// atom's test and every observation must be identical, bit for bit.
#include "perception/native_models.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "perception/perception_test_support.h"
#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace spbd::perception {
namespace {

using namespace testing;

// Random frames and contexts from one seed.
class Corpus {
 public:
  explicit Corpus(uint64_t seed) : rng_(seed) {}

  Context context() {
    Context c = context_with({{"intruder", 7, std::nullopt},
                              {"target", 3, robot::Point2D{uniform(-3, 3), uniform(-3, 3)}},
                              {"chair", 0, robot::Point2D{uniform(-3, 3), uniform(-3, 3)}}});
    c.origin.begin(pose());
    for (int i = 0; i < 20; ++i) c.origin.follow({0, 0, uniform(-4, 4)});
    return c;
  }

  robot::SensorFrame frame() {
    robot::SensorFrame f = frame_at(0, 0, 0);
    f.true_pose = pose();
    if (coin()) f.true_pose.reset();
    f.odometry = pose();
    f.bumpers = {coin(0.2), coin(0.2), coin(0.2), coin(0.2)};
    f.scans.push_back(laser());
    for (int s = 0; s < 16; ++s) f.scans.push_back(sonar(s));
    int fiducials = static_cast<int>(uniform(0, 6));
    for (int k = 0; k < fiducials; ++k) f.fiducials.push_back(fiducial());
    return f;
  }

  // Atoms near the edges of the standard parameters around the frame's pose.
  std::vector<Atom> atoms(const robot::SensorFrame& f) {
    robot::Pose2D p = best_pose(f);
    std::vector<Atom> out;
    for (double e : {-0.1001, -0.0999, 0.0, 0.0999, 0.1001, 0.5}) {
      out.push_back(atom("at", {n(p.x + e), n(p.y)}));
      out.push_back(atom("at", {n(p.x + e * 0.7071), n(p.y - e * 0.7071)}));
      out.push_back(atom("movedBy", {n(uniform(-3, 3))}));
    }
    for (double e : {-5.01, -4.99, 0.0, 4.99, 5.01, 180.0, 359.0})
      out.push_back(atom("orientation", {n(p.yaw + deg(e))}));
    for (double a : {0.0, 45.0, 90.0, -90.0, 150.0, 270.0, 400.0, uniform(-400, 400)})
      out.push_back(atom("turnedBy", {n(deg(a))}));
    std::vector<Arg> objects = {w("intruder"), w("target"), w("chair"), w("robot"), n(7), n(3), n(12), any()};
    for (const Arg& o : objects) {
      for (const char* b : {"left", "center", "right"}) out.push_back(atom("objectSpotted", {o, w(b)}));
      out.push_back(atom("objectSpotted", {o, any()}));
      for (const Arg& o2 : objects) out.push_back(atom("near", {o, o2}));
    }
    for (const char* side : {"front", "back", "left", "right", "_"}) {
      Arg s = std::string_view(side) == "_" ? any() : w(side);
      out.push_back(atom("adjacent", {s}));
      out.push_back(atom("clear", {s}));
      for (const char* band : {"near", "far", "_"})
        out.push_back(atom("obstacle", {s, std::string_view(band) == "_" ? any() : w(band)}));
    }
    return out;
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool coin(double p = 0.5) { return uniform(0, 1) < p; }
  robot::Pose2D pose() { return {uniform(-3, 3), uniform(-3, 3), uniform(-7, 7)}; }
  // A range: often nothing, sometimes at the edges of the standard distances.
  float range(double reach) {
    double r = uniform(0, 1);
    if (r < 0.3) return 8.0f;
    if (r < 0.5) {
      const double edges[] = {0.0999, 0.1001, 0.4999, 0.5001, 0.9999, 1.0001, 1.9999, 2.0001};
      return static_cast<float>(reach + edges[static_cast<size_t>(uniform(0, 8))]);
    }
    return static_cast<float>(uniform(0.05, 7.9));
  }
  robot::RangeScan laser() {
    robot::RangeScan s = empty_laser();
    for (float& r : s.ranges) r = range(0.25);
    return s;
  }
  robot::RangeScan sonar(int k) {
    double a = deg(k < 8 ? -90 + 180.0 * k / 7 : 90 + 180.0 * (k - 8) / 7);
    robot::RangeScan s = beam(a, 0, 5.0);
    s.mount.x = 0.2 * std::cos(a), s.mount.y = 0.15 * std::sin(a);
    s.ranges[0] = std::min(range(0.2), 5.0f);
    return s;
  }
  robot::FiducialDetection fiducial() {
    const int ids[] = {7, 3, 12, 0};
    double b = uniform(0, 1) < 0.3 ? (uniform(0, 1) < 0.5 ? deg(10) : -deg(10)) : uniform(-1.6, 1.6);
    return {ids[static_cast<size_t>(uniform(0, 4))], uniform(0.3, 1.5), b};
  }
  std::mt19937_64 rng_;
};

Perception make(bool native) {
  Options o;
  o.native = native;
  auto created = Perception::create(o);
  EXPECT_TRUE(created.errors.empty()) << created.errors[0].text();
  return std::move(*created.perception);
}

// Runs both on one frame; returns how many answers were compared.
size_t compare(Perception& native, Perception& lua, const robot::SensorFrame& f, const Context& c,
               const std::vector<Atom>& atoms) {
  native.look(f, c);
  lua.look(f, c);
  size_t compared = 0;
  for (const Atom& a : atoms) {
    Verdict vn = native.test(a), vl = lua.test(a);
    EXPECT_EQ(vn.holds, vl.holds) << to_text(a, native.find(a.predicate));
    EXPECT_EQ(vn.error.has_value(), vl.error.has_value()) << to_text(a, native.find(a.predicate));
    ++compared;
  }
  Observation on = native.observe(), ol = lua.observe();
  EXPECT_TRUE(on.errors.empty());
  EXPECT_TRUE(ol.errors.empty()) << ol.errors[0].text();
  EXPECT_EQ(on.atoms, ol.atoms);
  return compared + on.atoms.size();
}

TEST(NativeTwins, AnswerAsTheLuaModelsOnRandomFrames) {
  Perception native = make(true), lua = make(false);
  Corpus corpus(20261214);
  size_t compared = 0, held = 0;
  for (int i = 0; i < 300; ++i) {
    Context c = corpus.context();
    robot::SensorFrame f = corpus.frame();
    std::vector<Atom> atoms = corpus.atoms(f);
    compared += compare(native, lua, f, c, atoms);
    native.look(f, c);
    for (const Atom& a : atoms) held += native.test(a).holds;
  }
  EXPECT_GT(compared, 45000u);
  // Both answers occur often: the corpus is not one where everything is false.
  EXPECT_GT(held, compared / 20);
  EXPECT_LT(held, compared / 2);
}

TEST(NativeTwins, AnswerAsTheLuaModelsOnSimulatedFrames) {
  std::filesystem::path world_file =
      std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "examples" / "worlds" / "patrol.world";
  world::WorldDiagnostics ds;
  auto world = world::load_world(world_file.string(), {}, ds);
  ASSERT_TRUE(world) << world_file;
  world::Simulator sim(std::move(*world), 7);
  Context c;
  c.robot = &sim.robot(0).description();
  for (size_t k = 0; k < sim.world().objects.size(); ++k) {
    const auto& o = sim.world().objects[k];
    if (o.fiducial_return) c.objects.push_back({o.name, o.fiducial_return, std::nullopt});
  }
  Perception native = make(true), lua = make(false);
  Corpus corpus(3);
  sim.robot(0).act({0.3, 0.4});
  c.origin.begin(best_pose(sim.frame(0)));
  size_t spotted = 0;
  for (int step = 0; step < 200; ++step) {
    sim.step();
    robot::SensorFrame f = sim.frame(0);
    c.origin.follow(best_pose(f));
    spotted += !f.fiducials.empty();
    compare(native, lua, f, c, corpus.atoms(f));
  }
  EXPECT_GT(spotted, 0u);  // the target and the intruder were in view at times
}

}  // namespace
}  // namespace spbd::perception
