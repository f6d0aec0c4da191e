// OMPL, and nothing else of the planner: RRTConnect in R^2 (the robot is a disc, so its
// heading does not matter to collisions), a validity checker and a motion validator that
// ask the FreeSpace rule at the grid's resolution, and a simplifier with fixed attempts.
#include "control/ompl_search.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <mutex>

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

std::shared_ptr<ob::RealVectorStateSpace> plane_of(const world::OccupancyGrid& g) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin_x());
  bounds.setHigh(0, g.origin_x() + g.width() * g.resolution());
  bounds.setLow(1, g.origin_y());
  bounds.setHigh(1, g.origin_y() + g.height() * g.resolution());
  space->setBounds(bounds);
  return space;
}

void simplify(og::PathSimplifier& simplifier, og::PathGeometric& path, unsigned steps) {
  unsigned patience = std::max(1u, steps / 4);  // attempts in a row without a gain before giving up
  simplifier.reduceVertices(path, steps, patience);
  simplifier.shortcutPath(path, steps, patience);
  simplifier.reduceVertices(path, steps, patience);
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
  auto rrt = std::make_shared<og::RRTConnect>(si);
  rrt->setRange(options.range);
  setup.setPlanner(rrt);

  ob::ScopedState<ob::RealVectorStateSpace> start(plane), goal(plane);
  start[0] = from.x, start[1] = from.y, goal[0] = to.x, goal[1] = to.y;
  setup.setStartAndGoalStates(start, goal);

  ob::IterationTerminationCondition iterations(options.max_iterations);
  ob::PlannerTerminationCondition stop =
      ob::plannerOrTerminationCondition(iterations, ob::timedPlannerTerminationCondition(options.time_cap));
  ob::PlannerStatus status = setup.solve(stop);

  SearchResult result;
  result.iterations = iterations.getTimesCalled();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.timed_out = result.iterations < options.max_iterations;
    return result;
  }
  og::PathGeometric& path = setup.getSolutionPath();
  simplify(*setup.getPathSimplifier(), path, options.simplify_steps);
  for (unsigned i = 0; i < static_cast<unsigned>(path.getStateCount()); ++i) result.path.push_back(point_of(path.getState(i)));
  return result;
}

}  // namespace spbd::control
