// OMPL, and nothing else of the planner: RRTConnect in R^2 (for the disc that holds the
// robot, whose heading does not matter) or in SE(2) (for the footprint), a validity
// checker and a motion validator that ask the FreeSpace or PoseSpace rule at the grid's
// resolution, and a simplifier with fixed attempts.
#include "control/ompl_search.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <mutex>

#include "control/geometry.h"

namespace spbd::control {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Point2D point_of(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

class FreeSpaceChecker : public ob::StateValidityChecker {
 public:
  FreeSpaceChecker(const ob::SpaceInformationPtr& si, const FreeSpace& space) : ob::StateValidityChecker(si), space_(space) {}
  bool isValid(const ob::State* s) const override { return space_.free(point_of(s)); }

 private:
  const FreeSpace& space_;
};

// Every cell the motion crosses, so that not even a corner of one that is not free is cut.
class GridMotionValidator : public ob::MotionValidator {
 public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const FreeSpace& space) : ob::MotionValidator(si), space_(space) {}

  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    bool ok = space_.segment_free(point_of(a), point_of(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    double fraction = space_.free_fraction(point_of(a), point_of(b));
    if (fraction >= 1) return ++valid_, true;
    ++invalid_;
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, fraction, last_valid.first);
    last_valid.second = fraction;
    return false;
  }

 private:
  const FreeSpace& space_;
};

using Se2State = ob::SE2StateSpace::StateType;

constexpr double kGoalBias = 0.1;  // of the poses RRT tries in SE(2), the fraction that are goals

Pose2D pose_of(const ob::State* s) {
  const auto* v = s->as<Se2State>();
  return {v->getX(), v->getY(), v->getYaw()};
}

// SE(2) as a differential robot drives it: between two poses the robot faces the second
// and drives straight to it, so a pose part of the way has the leg's heading (OMPL's own
// SE(2) would turn the heading smoothly, which such a robot cannot do while driving).
class DriveSpace : public ob::SE2StateSpace {
 public:
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    Pose2D a = pose_of(from), b = pose_of(to);
    if (t <= 0 || t >= 1 || control::distance(position(a), position(b)) == 0) return ob::SE2StateSpace::interpolate(from, to, t, state);
    auto* v = state->as<Se2State>();
    v->setXY(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t);
    v->setYaw(std::atan2(b.y - a.y, b.x - a.x));
    enforceBounds(state);  // OMPL's headings are in [-pi, pi)
  }
};

// Poses drawn near the corridor, facing along it (with a fraction drawn over the whole
// map, so that the search is not bound to the corridor), from OMPL's random numbers.
class CorridorSampler : public ob::StateSampler {
 public:
  static constexpr double kUniform = 0.2;   // of the poses drawn over the whole map
  static constexpr double kSpread = 0.08;   // metres about the corridor
  static constexpr double kTurn = 0.4;      // radians about its direction

  CorridorSampler(const ob::StateSpace* space, std::shared_ptr<const std::vector<Pose2D>> corridor)
      : ob::StateSampler(space), uniform_(space->allocDefaultStateSampler()), corridor_(std::move(corridor)) {}

  void sampleUniform(ob::State* state) override {
    if (corridor_->empty() || rng_.uniform01() < kUniform) return uniform_->sampleUniform(state);
    const Pose2D& c = (*corridor_)[static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(corridor_->size()) - 1))];
    auto* v = state->as<Se2State>();
    v->setXY(c.x + rng_.gaussian(0, kSpread), c.y + rng_.gaussian(0, kSpread));
    v->setYaw(c.yaw + rng_.gaussian(0, kTurn));
    space_->enforceBounds(state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    uniform_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double deviation) override {
    uniform_->sampleGaussian(state, mean, deviation);
  }

 private:
  ob::StateSamplerPtr uniform_;
  std::shared_ptr<const std::vector<Pose2D>> corridor_;
};

// The corridor's cells as poses facing along it (toward the cell a few ahead).
std::shared_ptr<const std::vector<Pose2D>> facing_along(const std::vector<Point2D>& corridor) {
  constexpr size_t kAhead = 5;
  auto poses = std::make_shared<std::vector<Pose2D>>();
  for (size_t i = 0; i < corridor.size(); ++i) {
    Point2D a = corridor[i >= kAhead ? i - kAhead : 0], b = corridor[std::min(corridor.size() - 1, i + kAhead)];
    poses->push_back({corridor[i].x, corridor[i].y, std::atan2(b.y - a.y, b.x - a.x)});
  }
  return poses;
}

class PoseChecker : public ob::StateValidityChecker {
 public:
  PoseChecker(const ob::SpaceInformationPtr& si, const PoseSpace& space) : ob::StateValidityChecker(si), space_(space) {}
  bool isValid(const ob::State* s) const override { return space_.fits(pose_of(s)); }

 private:
  const PoseSpace& space_;
};

// A leg as DriveSpace moves along it: turn to face b, drive, turn to b's heading. A leg
// that only turns on the spot is not one: turns happen at the corners of a path. A
// corner's turns are checked anywhere within `slack` of it, where the robot may in fact
// turn when it comes to it by a leg; but the robot turns exactly at its start.
class LegValidator : public ob::MotionValidator {
 public:
  LegValidator(const ob::SpaceInformationPtr& si, const PoseSpace& space, Point2D start, double slack)
      : ob::MotionValidator(si), space_(space), start_(start), slack_(slack) {}

  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::pair<ob::State*, double> ignored{nullptr, 0};
    return checkMotion(a, b, ignored);
  }

  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    Pose2D from = pose_of(a), to = pose_of(b);
    Point2D p = position(from), q = position(to);
    double facing = std::atan2(q.y - p.y, q.x - p.x);
    double fraction = 0;  // how much of the leg was free, when it is not all free
    bool at_start = p.x == start_.x && p.y == start_.y;
    bool ok = control::distance(p, q) > 0 &&
              (at_start ? space_.turn_fits(p, from.yaw, facing) : space_.turn_fits_within(p, slack_, from.yaw, facing));
    if (ok) fraction = space_.drive_fraction(p, q, facing), ok = fraction >= 1;
    if (ok) ok = space_.turn_fits_within(q, slack_, facing, to.yaw), fraction = std::nextafter(1.0, 0.0);
    ok ? ++valid_ : ++invalid_;
    if (!ok && last_valid.first) {
      if (fraction > 0) si_->getStateSpace()->interpolate(a, b, fraction, last_valid.first);
      else si_->copyState(last_valid.first, a);
      last_valid.second = fraction;
    }
    return ok;
  }

 private:
  const PoseSpace& space_;
  Point2D start_;
  double slack_;
};

// OMPL's random numbers come from one process-wide sequence of seeds, handed to each RNG
// as it is constructed. Restarting that sequence from the planner's seed before any OMPL
// object of a plan exists makes the plan a function of its inputs alone. OMPL logs an
// error when the sequence is restarted after RNGs exist (it assumes one sequence per
// run); here the restart is the point, so that one message is silenced.
void restart_random_numbers(uint32_t seed) {
  ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  ompl::msg::setLogLevel(level);
}

// OMPL's informational chatter ("Created 50 states") stays out of spbd's output; its
// warnings and errors still show.
void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

// One plan at a time in the process, since the seed sequence is shared.
std::mutex& ompl_lock() {
  static std::mutex m;
  return m;
}

ob::RealVectorBounds bounds_of(const world::OccupancyGrid& g) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin_x());
  bounds.setHigh(0, g.origin_x() + g.width() * g.resolution());
  bounds.setLow(1, g.origin_y());
  bounds.setHigh(1, g.origin_y() + g.height() * g.resolution());
  return bounds;
}

std::shared_ptr<ob::RealVectorStateSpace> plane_of(const world::OccupancyGrid& g) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(bounds_of(g));
  return space;
}

void simplify(og::PathSimplifier& simplifier, og::PathGeometric& path, unsigned steps) {
  unsigned patience = std::max(1u, steps / 4);  // attempts in a row without a gain before giving up
  simplifier.reduceVertices(path, steps, patience);
  simplifier.shortcutPath(path, steps, patience);
  simplifier.reduceVertices(path, steps, patience);
}

// From each corner, straight on to the farthest later one the robot can drive to from
// there (the legs checked as driven, in the path's order); the corners in between go.
og::PathGeometric shortened_in_order(const ob::SpaceInformation& si, og::PathGeometric& path) {
  const std::vector<ob::State*>& states = path.getStates();
  og::PathGeometric out(path.getSpaceInformation());
  if (states.empty()) return out;
  out.append(states.front());
  for (size_t i = 0; i + 1 < states.size();) {
    size_t j = states.size() - 1;
    while (j > i + 1 && !si.checkMotion(states[i], states[j])) --j;
    out.append(states[j]);
    i = j;
  }
  return out;
}

ob::PlannerPtr rrt_connect(const ob::SpaceInformationPtr& si, const PlannerOptions& options) {
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(options.range);
  return planner;
}

ob::PlannerPtr rrt(const ob::SpaceInformationPtr& si, const PlannerOptions& options) {
  auto planner = std::make_shared<og::RRT>(si);
  planner->setRange(options.range);
  planner->setGoalBias(kGoalBias);
  return planner;
}

// `planner` on `setup` (its space, checkers, start and goal set), to the iteration
// count, with the time cap as a safety net; the path found, simplified. The
// iterations add up over the solves of one search.
og::PathGeometric* solve(og::SimpleSetup& setup, ob::PlannerPtr planner, const PlannerOptions& options, SearchResult& result) {
  setup.setPlanner(std::move(planner));
  ob::IterationTerminationCondition iterations(options.max_iterations);
  ob::PlannerTerminationCondition stop =
      ob::plannerOrTerminationCondition(iterations, ob::timedPlannerTerminationCondition(options.time_cap));
  ob::PlannerStatus status = setup.solve(stop);
  result.iterations += iterations.getTimesCalled();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.timed_out = iterations.getTimesCalled() < options.max_iterations;
    return nullptr;
  }
  og::PathGeometric& path = setup.getSolutionPath();
  og::PathGeometric found = path;
  simplify(*setup.getPathSimplifier(), path, options.simplify_steps);
  // OMPL's simplifier may leave a leg that was only ever checked the other way round,
  // which for a leg is another motion (it turns at its start, then at its end): a path so
  // simplified that cannot be driven in its own order is given up for the path as found,
  // shortened in order.
  if (!path.check()) path = shortened_in_order(*setup.getSpaceInformation(), found);
  return &path;
}

}  // namespace

SearchResult search(const FreeSpace& space, Point2D from, Point2D to, const PlannerOptions& options) {
  std::lock_guard<std::mutex> lock(ompl_lock());
  quiet_ompl();
  restart_random_numbers(options.seed);

  auto plane = plane_of(space.map().grid());
  og::SimpleSetup setup(plane);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker(std::make_shared<FreeSpaceChecker>(si, space));
  si->setMotionValidator(std::make_shared<GridMotionValidator>(si, space));
  ob::ScopedState<ob::RealVectorStateSpace> start(plane), goal(plane);
  start[0] = from.x, start[1] = from.y, goal[0] = to.x, goal[1] = to.y;
  setup.setStartAndGoalStates(start, goal);

  SearchResult result;
  if (og::PathGeometric* path = solve(setup, rrt_connect(si, options), options, result))
    for (unsigned i = 0; i < static_cast<unsigned>(path->getStateCount()); ++i) result.path.push_back(point_of(path->getState(i)));
  return result;
}

SearchResult search_poses(const PoseSpace& space, Pose2D from, const std::vector<Pose2D>& goals,
                          const std::vector<Point2D>& corridor, const PlannerOptions& options) {
  std::lock_guard<std::mutex> lock(ompl_lock());
  quiet_ompl();
  restart_random_numbers(options.seed);

  auto poses = std::make_shared<DriveSpace>();
  poses->setBounds(bounds_of(space.map().grid()));
  auto along = facing_along(corridor);
  poses->setStateSamplerAllocator([along](const ob::StateSpace* s) { return std::make_shared<CorridorSampler>(s, along); });
  og::SimpleSetup setup(poses);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker(std::make_shared<PoseChecker>(si, space));
  si->setMotionValidator(std::make_shared<LegValidator>(si, space, position(from), options.exact_slack));
  auto state_of = [&](Pose2D p) {
    ob::ScopedState<DriveSpace> s(poses);
    s->setXY(p.x, p.y);
    s->setYaw(wrap_angle(p.yaw));
    poses->enforceBounds(s.get());
    return s;
  };
  setup.setStartState(state_of(from));
  auto targets = std::make_shared<ob::GoalStates>(si);
  for (Pose2D g : goals) targets->addState(state_of(g));
  setup.setGoal(targets);

  // RRTConnect first, as in the plane. Its tree grown from the goal gives the poses it
  // adds the heading away from the goal (DriveSpace's), so each asks for a half turn,
  // which a tight place may not allow: where it fails, RRT, whose one tree grows from
  // the start, each pose with the heading the robot arrives with.
  SearchResult result;
  og::PathGeometric* path = solve(setup, rrt_connect(si, options), options, result);
  if (!path && !result.timed_out) {
    setup.clear();
    path = solve(setup, rrt(si, options), options, result);
  }
  if (path)
    for (unsigned i = 0; i < static_cast<unsigned>(path->getStateCount()); ++i) {
      result.poses.push_back(pose_of(path->getState(i)));
      result.path.push_back(position(result.poses.back()));
    }
  return result;
}

}  // namespace spbd::control
